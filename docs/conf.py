"""Sphinx configuration of the pcaoa documentation (numpydoc, PyData theme, MyST, sphinx-gallery)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
os.environ.setdefault("MPLBACKEND", "Agg")

import pcaoa  # noqa: E402

project = "pcaoa"
author = "the pcaoa developers"
copyright = "2026, the pcaoa developers"  # noqa: A001
release = version = pcaoa.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "**/generated_gallery/*.ipynb", "**.zip", "STYLE.md"]
root_doc = "index"

# --- API reference: one page per public object, generated from the docstrings ---------------
autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"            # numpydoc shows the types from the docstrings
autodoc_default_options = {"members": False, "show-inheritance": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# Signatures and docstrings are kept in step by tests/test_docs.py (numpydoc's validator, PR01/PR02).
templates_path = ["_templates"]

# --- Markdown pages that already exist at the top of the repository -------------------------
myst_enable_extensions = ["colon_fence", "dollarmath"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]

# --- gallery: every example runs at build time; a broken example breaks the build ---------
sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
    "plot_gallery": "True",
}

html_theme = "pydata_sphinx_theme"
html_title = "pcaoa"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 6,
}
html_static_path: list[str] = []


# --- the optimizer page is generated from the registry: every optimizer with its parameters ---
def _param_row(name: str, spec: object) -> str:
    kind = type(spec).__name__
    extra = []
    for attr in ("low", "high", "choices"):
        val = getattr(spec, attr, None)
        if val not in (None, ()):
            extra.append(f"{attr} {val!r}" if attr != "choices" else " \\| ".join(map(repr, val)))
    doc = str(getattr(spec, "doc", "")).replace("|", "\\|").replace("\n", " ")
    return f"   * - ``{name}``\n     - {kind}\n     - ``{getattr(spec, 'default', None)!r}``\n" \
           f"     - {', '.join(extra) or '—'}\n     - {doc or '—'}\n"


def write_optimizer_page(app: object) -> None:
    """Write ``api/optimizers.rst`` from :func:`pcaoa.describe_optimizers` and each class's ``params``."""
    from pcaoa.errors import MissingDependencyError
    from pcaoa.registry import describe_optimizers, get_optimizer

    out = [
        "Optimizers", "==========", "",
        "Every registered optimizer, generated from the registry at build time: its one-line",
        "description, its reference, the class that implements it and the parameters it accepts",
        "(keyword arguments of :func:`pcaoa.minimize` or ``-p KEY=VALUE`` on the command line).",
        "``variant`` selects the algorithm as the paper describes it (``paper``), the port of the",
        "authors' MATLAB (``authors``) or a documented change beyond the paper.", "",
    ]
    classes = []
    for row in describe_optimizers():
        name = row["name"]
        out += [f".. _optimizer-{name}:", "", f"``{name}``", "-" * (len(name) + 4), "",
                f"{row['description']}", "", f"*Reference:* {row['reference']}", ""]
        try:
            cls = get_optimizer(name)
        except MissingDependencyError as exc:  # an optional extra missing where the docs are built
            out += [f".. note:: {exc}", ""]
            continue
        path = f"{cls.__module__}.{cls.__qualname__}"
        classes.append(path)
        out += [f"Class: :class:`{path}`", ""]
        params = getattr(cls, "params", {}) or {}
        if params:
            out += [".. list-table::", "   :header-rows: 1", "   :widths: 15 10 15 25 35", "",
                    "   * - parameter", "     - kind", "     - default", "     - accepts", "     - meaning"]
            out += [_param_row(k, v).rstrip("\n") for k, v in params.items()]
            out.append("")
    out += ["Classes", "-------", "", ".. autosummary::", "   :toctree: generated", "   :nosignatures:", ""]
    out += [f"   {c}" for c in sorted(set(classes))]
    target = Path(__file__).parent / "api" / "optimizers.rst"
    text = "\n".join(out) + "\n"
    if not target.exists() or target.read_text() != text:
        target.write_text(text)


def setup(app: object) -> dict[str, object]:
    app.connect("config-inited", lambda app, config: write_optimizer_page(app))  # type: ignore[attr-defined]
    return {"parallel_read_safe": True}
