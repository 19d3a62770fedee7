"""The documentation stays true: API docstrings match signatures, README snippets run.

The API pages (``docs/api/*.rst``) list the public objects; every one of them must document each
parameter it takes and no parameter it does not (numpydoc's PR01 / PR02), and a dataclass must
document every field. So changing a public signature without its docstring fails the suite.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
API = ROOT / "docs" / "api"
validate = pytest.importorskip("numpydoc.validate")
docscrape = pytest.importorskip("numpydoc.docscrape")


def api_names() -> list[str]:
    """Fully qualified names listed in the autosummary blocks of the API pages."""
    names: list[str] = []
    for page in sorted(API.glob("*.rst")):
        if page.name == "optimizers.rst":  # generated at build time from the registry (see below)
            continue
        module = ""
        in_block = False
        for line in page.read_text().splitlines():
            m = re.match(r"\.\. currentmodule:: (\S+)", line)
            if m:
                module = m.group(1)
            if line.startswith(".. autosummary::"):
                in_block = True
                continue
            if in_block:
                if line.strip().startswith(":") or not line.strip():
                    continue
                if not line.startswith("   "):
                    in_block = False
                    continue
                names.append(f"{module}.{line.strip()}" if module else line.strip())
    return names


def resolve(name: str) -> object:
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(name)


def optimizer_names() -> list[str]:
    """The classes of the generated optimizer page: every registered optimizer that imports here."""
    from pcaoa.errors import MissingDependencyError
    from pcaoa.registry import get_optimizer, list_optimizers

    out = []
    for name in list_optimizers():
        try:
            cls = get_optimizer(name)
        except MissingDependencyError:
            continue
        out.append(f"{cls.__module__}.{cls.__qualname__}")
    return out


NAMES = api_names() + optimizer_names()


def test_the_api_pages_list_the_core_objects() -> None:
    for needed in ("pcaoa.minimize", "pcaoa.Result", "pcaoa.uav.plan", "pcaoa.benchmarks.get_function"):
        assert needed in NAMES


@pytest.mark.parametrize("name", NAMES)
def test_docstring_matches_signature(name: str) -> None:
    obj = resolve(name)
    assert inspect.getdoc(obj), f"{name} has no docstring"
    if inspect.isclass(obj) and (issubclass(obj, BaseException) or getattr(obj, "_is_protocol", False)):
        return  # exceptions take a message; a Protocol is an interface, never constructed
    from pcaoa.optimizers.base import Optimizer

    if inspect.isclass(obj) and issubclass(obj, Optimizer):
        # the constructor is Optimizer's (documented there); the algorithm's own parameters are
        # the ``params`` specs, listed on the generated optimizer page: each needs its text
        undocumented = sorted(k for k, spec in obj.params.items() if not getattr(spec, "doc", ""))
        assert not undocumented, f"{name}: parameters {undocumented} have no doc in their Param spec"
        return
    if dataclasses.is_dataclass(obj):
        doc = docscrape.ClassDoc(obj) if inspect.isclass(obj) else None
        listed = {n.strip() for sec in ("Attributes", "Parameters") for p in doc[sec] for n in p.name.split(",")}
        fields = {f.name for f in dataclasses.fields(obj) if f.init and not f.name.startswith("_")}
        missing = sorted(fields - listed)
        assert not missing, f"{name}: fields {missing} are not documented (Attributes or Parameters)"
        return
    errors = [msg for code, msg in validate.validate(name)["errors"] if code in ("PR01", "PR02")]
    assert not errors, f"{name}: {errors}"


def readme_snippets() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


@pytest.mark.parametrize("index", range(len(readme_snippets())))
def test_readme_python_snippets_run(index: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    code = readme_snippets()[index]
    exec(compile(code, f"README.md python snippet {index + 1}", "exec"), {"__name__": "__readme__"})
