"""``report.html``: one self-contained interactive page of a ``pcaoa reproduce`` / ``pcaoa bench`` folder.

It gathers what those commands wrote into the folder: every Markdown report (the
tables beside the paper's, the Wilcoxon marks, the bias table, Table 6), with the
verdict cells coloured; interactive convergence curves per function from
``runs.sqlite``; the bias indicators as a chart; and from ``uav_runs.json`` the paths
of Fig. 6 / Fig. 8 over the terrain and the convergence of Fig. 7, infeasible runs
marked as such. Nothing is recomputed: the page only reads stored runs.
"""

from __future__ import annotations

import html
import json
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import PcaoaError
from .html import Section, markdown_to_html, page, plotly_modules, rounded
from .plan_html import COLORS, figure_3d, figure_convergence, figure_top, history_values, terrain_grid

__all__ = ["ReportError", "report_page", "write_report_html", "MD_ORDER"]

#: Markdown reports in the order the page shows them (others follow, sorted)
MD_ORDER = ("table3", "table4", "table5", "bias", "table6", "fig6", "fig7", "fig8", "report")


class ReportError(PcaoaError, ValueError):
    """The folder holds nothing a report can be made of."""


def _md_files(folder: Path) -> list[Path]:
    files = {p.stem: p for p in folder.glob("*.md")}
    ordered = [files.pop(k) for k in MD_ORDER if k in files]
    return ordered + [files[k] for k in sorted(files)]


# -------------------------------------------------------------- benchmarks
def _base(label: str) -> tuple[str, str]:
    name, _, rest = label.partition("[")
    return name, rest.rstrip("]")


def figure_convergence_grid(curves: dict[str, dict[str, dict[str, Any]]], *, ncols: int = 4) -> Any:
    """One panel per function, one line per label (colour = algorithm, dash = its authors' variant)."""
    go, sp = plotly_modules()
    fns = list(curves)
    nrows = max(1, math.ceil(len(fns) / ncols))
    fig = sp.make_subplots(rows=nrows, cols=ncols, subplot_titles=fns, horizontal_spacing=0.06,
                           vertical_spacing=min(0.12, 0.5 / nrows))
    algos: list[str] = []
    labels_seen: set[str] = set()
    for k, fn in enumerate(fns):
        r, c = k // ncols + 1, k % ncols + 1
        positive = True
        for label, cv in curves[fn].items():
            name, variant = _base(label)
            if name not in algos:
                algos.append(name)
            y = np.asarray(cv["value"], dtype=float)
            positive = positive and bool(np.all(y[np.isfinite(y)] > 0))
            fig.add_trace(go.Scatter(
                x=rounded(cv["nit"], 0), y=rounded(y, 10), customdata=rounded(cv["nfev"], 0), mode="lines",
                name=label, legendgroup=label, showlegend=label not in labels_seen,
                line={"color": COLORS[algos.index(name) % len(COLORS)], "width": 1.6,
                      "dash": "dash" if variant == "authors" else "solid"},
                hovertemplate=f"{html.escape(fn)}<br>iteration %{{x}}<br>FEs %{{customdata}}<br>"
                              f"%{{y:.4g}}<extra>{html.escape(label)}</extra>"), r, c)
            labels_seen.add(label)
        if positive:
            fig.update_yaxes(type="log", exponentformat="power", row=r, col=c)
    fig.update_layout(height=max(320, 260 * nrows), margin={"l": 50, "r": 10, "t": 40, "b": 30},
                      legend={"orientation": "h", "y": 1.0 + 40 / max(320, 260 * nrows), "yanchor": "bottom"},
                      hovermode="closest")
    return fig


def figure_bias(table: dict[str, dict[str, Any]]) -> Any:
    """Kudela's indicator per algorithm (log bars; above 10 = centre-biased)."""
    go, _ = plotly_modules()
    items = sorted(table.items(), key=lambda kv: -kv[1]["indicator"] if np.isfinite(kv[1]["indicator"]) else 0)
    labels = [k for k, _ in items]
    vals = [float(v["indicator"]) for _, v in items]
    fig = go.Figure(go.Bar(x=labels, y=vals, marker={"color": ["#d9534f" if v > 10 else "#5cb85c" for v in vals]},
                           hovertemplate="%{x}: %{y:.3g}<extra></extra>", name="indicator"))
    fig.add_hline(y=10, line={"dash": "dash", "color": "#333"}, annotation_text="10: centre-biased above")
    fig.update_layout(yaxis={"type": "log", "title": "bias indicator (moved / plain error)"},
                      margin={"l": 60, "r": 10, "t": 10, "b": 60})
    return fig


def _store_sections(folder: Path) -> list[Section]:
    db = folder / "runs.sqlite"
    if not db.is_file():
        return []
    from ..experiments.report import bias_table, convergence_curves
    from ..experiments.store import ResultStore

    with ResultStore(db) as store:
        rows = store.rows()
    if not rows:
        return []
    labels: list[str] = []
    for r in rows:
        if r["label"] not in labels:
            labels.append(r["label"])
    transforms = sorted({r["transform"] for r in rows}, key=lambda t: (t != "none", t))
    out = []
    for t in transforms:
        curves = convergence_curves(rows, labels, transform=t)
        if not curves:
            continue
        kinds = {bool(np.asarray(c.get("is_error", True))) for fc in curves.values() for c in fc.values()}
        what = "mean best error f − f*" if kinds == {True} else "mean best value"
        out.append(Section(
            f"Convergence per function (transform {t})",
            f"<p class=\"note\">{what} over the runs against iterations (hover shows FEs; the authors' variants "
            "are dashed). Click a legend entry to hide a line, drag to zoom, double-click to reset.</p>",
            [(f"conv-{t}", figure_convergence_grid(curves), "auto")], anchor=f"convergence-{t}"))
    if {"none", "bias"} <= set(transforms):
        table = bias_table(rows, labels)
        if table:
            out.append(Section("Centre bias (Kudela's indicator)", "", [("fig-bias", figure_bias(table), "small")],
                               anchor="bias-chart"))
    return out


# ---------------------------------------------------------------------- UAV
def _uav_sections(folder: Path) -> list[Section]:
    path = folder / "uav_runs.json"
    if not path.is_file():
        return []
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ReportError(f"{path} is not JSON ({exc}); rerun the pcaoa reproduce command that wrote it") from None
    from ..uav.scenario import get_preset

    runs = [r for r in data.values() if isinstance(r, dict)]
    out: list[Section] = []
    by_scenario: dict[str, dict[str, dict[str, Any]]] = defaultdict(dict)
    for r in sorted(runs, key=lambda r: (r["scenario"], r["algorithm"], r["variant"], r["run"])):
        if r.get("path") is not None:
            lab = r["algorithm"] if r["variant"] == "-" else f"{r['algorithm']} ({r['variant']})"
            by_scenario[r["scenario"]].setdefault(lab, r)
    for name in sorted(by_scenario, key=lambda n: (n != "paper", n)):
        sc = get_preset(name)
        grid = terrain_grid(sc, 90)
        first = by_scenario[name]
        paths = {lab: np.asarray(r["path"], dtype=float) for lab, r in first.items()}
        bad = {lab for lab, r in first.items() if not r["feasible"]}
        lines = "".join(f"<li>{html.escape(lab)}: length {r['length']:.2f}, "
                        f"<span class=\"{'v-good' if r['feasible'] else 'v-bad'}\">"
                        f"{'feasible' if r['feasible'] else 'INFEASIBLE'}</span> (run {r['run']}, seed {r['seed']})"
                        "</li>" for lab, r in first.items())
        title = "Fig. 6 — paths on the paper preset" if name == "paper" else f"Fig. 8 — paths on the {name} preset"
        out.append(Section(title, f"<ul>{lines}</ul><p class=\"note\">Infeasible paths are dashed.</p>",
                           [(f"uav3d-{name}", figure_3d(sc, paths, grid=grid, infeasible=bad), "tall"),
                            (f"uavtop-{name}", figure_top(sc, paths, grid=grid, infeasible=bad), "tall")],
                           anchor=f"paths-{name}"))
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in runs:
        if r["scenario"] == "paper" and r.get("history"):
            lab = r["algorithm"] if r["variant"] == "-" else f"{r['algorithm']} ({r['variant']})"
            groups[lab].append(r)
    if groups:
        curves, bad = {}, set()
        for lab, rs in sorted(groups.items()):
            hs = [history_values(r["history"]) for r in rs]
            n = min(len(h[0]) for h in hs)
            best = np.median(np.array([h[2][:n] for h in hs]), axis=0)
            nfeas = sum(bool(r["feasible"]) for r in rs)
            key = f"{lab}: {nfeas}/{len(rs)} feasible"
            curves[key] = {"nit": hs[0][0][:n].tolist(), "nfev": hs[0][1][:n].tolist(),
                           "best": [float(v) if np.isfinite(v) else "inf" for v in best]}
            if 2 * nfeas < len(rs):
                bad.add(key)
        out.append(Section("Fig. 7 — convergence on the paper preset",
                           "<p class=\"note\">Median over runs of the best cost (length + 1000 × violation). Curves "
                           "whose runs are mostly infeasible are dashed and do not set the initial range.</p>",
                           [("fig7", figure_convergence(curves, infeasible=bad), "")], anchor="fig7"))
    return out


# --------------------------------------------------------------------- page
def report_page(folder: str | Path) -> str:
    """The ``report.html`` document of an output folder of ``pcaoa reproduce`` or ``pcaoa bench``.

    Raises
    ------
    ReportError
        If the folder does not exist or holds no report, ``runs.sqlite`` or ``uav_runs.json``.
    """
    d = Path(folder)
    if not d.is_dir():
        raise ReportError(f"{d} is not a folder; give the --out folder of pcaoa reproduce or pcaoa bench")
    sections: list[Section] = []
    md = _md_files(d)
    for p in md:
        sections.append(Section("", markdown_to_html(p.read_text(encoding="utf-8")), anchor=f"md-{p.stem}"))
    sections += _store_sections(d)
    sections += _uav_sections(d)
    if not sections:
        raise ReportError(f"{d} holds no report (*.md), runs.sqlite or uav_runs.json; run pcaoa reproduce or "
                          "pcaoa bench with --out there first")
    toc = "".join(f"<li><a href=\"#{html.escape(s.anchor)}\">{html.escape(_title_of(s, md))}</a></li>"
                  for s in sections if s.anchor)
    sections.insert(0, Section("", f"<p class=\"note\">Folder <code>{html.escape(str(d))}</code>. Verdict colours: "
                                   "<span class=\"v-good\">match / better / +</span> "
                                   "<span class=\"v-near\">≈ / =</span> <span class=\"v-bad\">worse / −</span>.</p>"
                                   f"<ul>{toc}</ul>", anchor="contents"))
    return page(f"pcaoa report: {d.name}", sections)


def _title_of(sec: Section, md: list[Path]) -> str:
    if sec.title:
        return sec.title
    for p in md:
        if sec.anchor == f"md-{p.stem}":
            for line in p.read_text(encoding="utf-8").splitlines():
                if line.startswith("#"):
                    return line.lstrip("#").strip()
            return p.name
    return sec.anchor


def write_report_html(folder: str | Path, out: str | Path | None = None) -> Path:
    """Write ``report.html`` (default: inside ``folder``) and return its path.

    Parameters
    ----------
    folder : str or Path
        The ``--out`` folder of ``pcaoa reproduce`` or ``pcaoa bench``: its ``*.md``
        reports, ``runs.sqlite`` and ``uav_runs.json`` make the page (see
        :func:`report_page`).
    out : str or Path, optional
        The file to write (its parent folders are created); ``None`` writes
        ``folder/report.html``. An existing file is overwritten.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    ReportError
        If ``folder`` does not exist or holds no report, ``runs.sqlite`` or ``uav_runs.json``.
    """
    target = Path(out) if out is not None else Path(folder) / "report.html"
    text = report_page(folder)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text, encoding="utf-8")
    return target
