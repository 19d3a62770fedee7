"""Issue 25: the optimizer guide's class works, and user optimizers reach the CLI (``--import``, entry points)."""

from __future__ import annotations

import json
import re
import textwrap
from pathlib import Path

import pytest

import pcaoa
from pcaoa import registry
from pcaoa.cli import main

GUIDE = Path(__file__).resolve().parents[2] / "docs" / "guide" / "adding-an-optimizer.md"


def guide_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", GUIDE.read_text(encoding="utf-8"), flags=re.S)


@pytest.fixture
def clean_registry(monkeypatch):
    """Names registered by a test are removed afterwards; plugins from the environment are not re-imported."""
    from pcaoa.registries import Registry

    registry.list_optimizers()  # the built-ins first, so that only the test's own names are dropped
    optimizers = Registry.of("optimizer")
    monkeypatch.setattr(optimizers, "_items", dict(optimizers.registered()))
    monkeypatch.setattr(registry, "_PLUGINS_DONE", True)
    monkeypatch.setenv(registry.IMPORT_ENV, "")  # recorded, so what --import adds is undone after the test


def test_the_guides_code_runs_and_respects_the_budget(clean_registry, capsys):
    blocks = guide_blocks()
    assert len(blocks) == 2
    namespace: dict = {"__name__": "guide"}
    for code in blocks:
        exec(compile(code, str(GUIDE), "exec"), namespace)
    res = namespace["res"]
    assert res.nfev <= 2000 and res.fun < 5.0  # random search on a 3-D sphere in [-5, 5]: well below 75
    opt = pcaoa.get_optimizer("random-search")(pcaoa.Problem(lambda X: (X**2).sum(1), [(-1, 1)] * 2), max_iter=3,
                                               rng=0)
    while not opt.stop():
        X = opt.ask()
        opt.tell(X, (X**2).sum(1))
    assert opt.t == 3


def _plugin(tmp_path: Path, name: str) -> Path:
    f = tmp_path / f"{name.replace('-', '_')}.py"
    f.write_text(guide_blocks()[0].replace('"random-search"', f'"{name}"'), encoding="utf-8")
    return f


def test_import_option_makes_a_user_optimizer_visible_to_optimize_and_bench_workers(clean_registry, tmp_path,
                                                                                   capsys):
    f = _plugin(tmp_path, "user-rs")
    assert main(["--import", str(f), "optimize", "-a", "user-rs", "-d", "3", "-i", "5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["algorithm"] == "user-rs"
    out = tmp_path / "bench"
    assert main(["--import", str(f), "bench", "-a", "user-rs", "--functions", "F1", "--dims", "2", "--runs", "2",
                 "--workers", "2", "--iterations", "3", "--out", str(out), "-q", "--no-plots"]) == 0
    assert "user-rs" in (out / "summary.csv").read_text()  # the runs ran in two spawned worker processes


def test_a_module_that_does_not_import_gives_one_line(clean_registry, capsys):
    assert main(["--import", "no_such_module_xyz", "list"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--import no_such_module_xyz" in err[0]


def test_entry_points_of_the_pcaoa_optimizers_group_are_loaded(clean_registry, tmp_path, monkeypatch):
    _plugin(tmp_path, "ep-rs")
    dist = tmp_path / "pcaoa_plugin_demo-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: pcaoa-plugin-demo\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(textwrap.dedent("""\
        [pcaoa.optimizers]
        ep-rs = ep_rs
        """))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(registry, "_PLUGINS_DONE", False)
    assert "ep-rs" in registry.list_optimizers()
