"""Reports of stored experiments: CSV files and Markdown tables laid out like the paper's.

Everything here reads rows of a :class:`~pcaoa.experiments.store.ResultStore`
(plain dicts) and writes text; plots live in :mod:`pcaoa.viz.convergence`.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .paper import agreement, paper_table
from .stats import (
    BIAS_FUNCTIONS,
    ERROR_FLOOR,
    MARK_BETTER,
    MARK_SAME,
    MARK_WORSE,
    bias_indicator,
    bias_ratios,
    cd_groups,
    control_holm,
    final_ranks,
    friedman_ranks,
    friedman_test,
    nemenyi_cd,
    nemenyi_pvalues,
    summarize,
    wilcoxon_holm,
)
from .store import COLUMN_NAMES

__all__ = [
    "Cell", "summarize_rows", "function_order", "write_runs_csv", "write_summary_csv", "paper_layout_md",
    "wilcoxon_md", "side_by_side_md", "convergence_curves", "bias_table", "bias_md", "errors_md", "fmt", "mean_ranks",
    "FriedmanReport", "friedman_md", "friedman_scores_md",
]

Row = Mapping[str, Any]
CellKey = tuple[str, str, int, str, str]  # label, function, dim, transform, protocol


@dataclass
class Cell:
    """Summary of the runs of one algorithm on one (function, dim, transform, protocol)."""

    label: str
    algorithm: str
    variant: str
    function: str
    dim: int
    transform: str
    protocol: str
    f: dict[str, float]
    error: dict[str, float]
    f_star: float | None
    time_mean: float
    nfev_mean: float
    nit_mean: float

    @property
    def n(self) -> int:
        return int(self.f["n"])


def function_order(name: str) -> tuple[int, str]:
    """Sort key putting F2 before F10 (and F6_yao after F6)."""
    m = re.match(r"[A-Za-z]*(\d+)", name)
    return (int(m.group(1)) if m else 10**6, name)


def summarize_rows(rows: Iterable[Row]) -> dict[CellKey, Cell]:
    """Group runs by (label, function, dim, transform, protocol) and summarise each group."""
    groups: dict[CellKey, list[Row]] = defaultdict(list)
    for r in rows:
        groups[(r["label"], r["function"], int(r["dim"]), r["transform"], r["protocol"])].append(r)
    out: dict[CellKey, Cell] = {}
    for key, rs in groups.items():
        f = [math.nan if r["f"] is None else float(r["f"]) for r in rs]
        err = [float(r["error"]) for r in rs if r["error"] is not None]
        fs = rs[0].get("f_star")
        out[key] = Cell(
            label=key[0], algorithm=rs[0]["algorithm"], variant=rs[0]["variant"], function=key[1], dim=key[2],
            transform=key[3], protocol=key[4], f=summarize(f), error=summarize(err),
            f_star=None if fs is None else float(fs),
            time_mean=float(np.mean([r["time_s"] for r in rs])),
            nfev_mean=float(np.mean([r["nfev"] for r in rs])),
            nit_mean=float(np.mean([r["nit"] for r in rs])),
        )
    return out


# ------------------------------------------------------------------------- CSV
def write_runs_csv(rows: Iterable[Row], path: str | Path) -> Path:
    """Every run, one line each (all stored columns but the convergence history and ``extra``)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    cols = [c for c in COLUMN_NAMES if c not in ("history", "extra")]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for r in rows:
            w.writerow(["" if r[c] is None else r[c] for c in cols])
    return path


def write_summary_csv(cells: Mapping[CellKey, Cell], path: str | Path) -> Path:
    """Per cell: mean / std / median / best / worst of f and of the error, mean time, FEs, iterations."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    stat = ("mean", "std", "median", "best", "worst")
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["label", "algorithm", "variant", "function", "dim", "transform", "protocol", "runs",
                    *[f"f_{s}" for s in stat], *[f"error_{s}" for s in stat], "f_star", "time_mean_s",
                    "nfev_mean", "nit_mean"])
        for key in sorted(cells, key=lambda k: (k[0], function_order(k[1]), k[2], k[3], k[4])):
            c = cells[key]
            w.writerow([c.label, c.algorithm, c.variant, c.function, c.dim, c.transform, c.protocol, c.n,
                        *[c.f[s] for s in stat], *[c.error.get(s, "") for s in stat],
                        "" if c.f_star is None else c.f_star, c.time_mean, c.nfev_mean, c.nit_mean])
    return path


# -------------------------------------------------------------------- Markdown
def fmt(v: float | None, kind: str = "e") -> str:
    """``2.58e-06`` style (``kind='e'``), ``0.635`` (``'t'``) or ``1.23`` (``'r'``)."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if kind == "t":
        return f"{v:.3f}"
    if kind == "r":
        return f"{v:.2f}"
    if v == 0:
        return "0"
    return f"{v:.2e}"


def md_text(text: str) -> str:
    """``text`` safe in a Markdown table: a label like ``pcaoa[elitist](rebuild=best)`` is not a link."""
    return str(text).replace("](", "]\\(")


def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]], align_first: str = ":--") -> str:
    lines = ["| " + " | ".join(map(md_text, header)) + " |",
             "|" + "|".join([align_first] + ["--:"] * (len(header) - 1)) + "|"]
    lines += ["| " + " | ".join(map(md_text, r)) + " |" for r in rows]
    return "\n".join(lines)


def _fd_pairs(cells: Mapping[CellKey, Cell], labels: Sequence[str], transform: str, protocol: str | None,
              functions: Sequence[str] | None) -> list[tuple[str, int]]:
    pairs = {(c.function, c.dim) for c in cells.values()
             if c.label in labels and c.transform == transform and (protocol is None or c.protocol == protocol)}
    if functions is not None:
        pairs = {p for p in pairs if p[0] in functions}
    return sorted(pairs, key=lambda p: (function_order(p[0]), p[1]))


def _cell(cells: Mapping[CellKey, Cell], label: str, fn: str, dim: int, transform: str,
          protocol: str | None) -> Cell | None:
    for c in cells.values():
        if (c.label, c.function, c.dim, c.transform) == (label, fn, dim, transform) and (
                protocol is None or c.protocol == protocol):
            return c
    return None


def paper_layout_md(
    cells: Mapping[CellKey, Cell],
    labels: Sequence[str],
    *,
    functions: Sequence[str] | None = None,
    transform: str = "none",
    protocol: str | None = None,
    fields: Sequence[str] = ("ave", "std", "time"),
) -> str:
    """A table like the paper's: per function, each algorithm's Ave / Std / Time (or Rank).

    Ave and Std are the mean and sample standard deviation of the best objective
    value over the runs. Below the functions: mean FEs per run, the Friedman mean
    rank (ranking the algorithms by Ave within each function, ties averaged), and the
    overall rank.
    """
    labels, pairs, ave = _ave_matrix(cells, labels, functions, transform, protocol)
    if not labels or not pairs:
        return "_no runs_\n"
    dims = {d for _, d in pairs}
    names = {fn for fn, _ in pairs}
    show_dim = len(dims) > 1 and len(names) < len(pairs)
    grid: dict[tuple[int, int], Cell] = {}
    for i, (fn, d) in enumerate(pairs):
        for j, lb in enumerate(labels):
            c = _cell(cells, lb, fn, d, transform, protocol)
            if c is not None:
                grid[i, j] = c
    ranks, mean_ranks = friedman_ranks(ave)
    overall = final_ranks(mean_ranks)
    names_of = {"ave": "Ave", "std": "Std", "time": "Time (s)", "rank": "Rank", "median": "Median",
                "best": "Best", "worst": "Worst", "nfev": "FEs"}
    header = ["F"] + [f"{lb} {names_of[f]}" for lb in labels for f in fields]
    body = []
    for i, (fn, d) in enumerate(pairs):
        row = [f"{fn} ({d}-D)" if show_dim else fn]
        for j in range(len(labels)):
            c = grid.get((i, j))
            for f in fields:
                if c is None:
                    row.append("—")
                elif f == "ave":
                    row.append(fmt(c.f["mean"]))
                elif f == "std":
                    row.append(fmt(c.f["std"]))
                elif f == "time":
                    row.append(fmt(c.time_mean, "t"))
                elif f == "rank":
                    row.append(f"{ranks[i, j]:g}")
                elif f == "nfev":
                    row.append(f"{c.nfev_mean:.0f}")
                else:
                    row.append(fmt(c.f[f]))
        body.append(row)
    pad = len(fields) - 1
    fes = [np.mean([grid[i, j].nfev_mean for i in range(len(pairs)) if (i, j) in grid]) for j in range(len(labels))]
    body.append(["Mean FEs per run"] + [x for v in fes for x in [f"{v:.0f}"] + [""] * pad])
    body.append(["Mean rank (Friedman)"] + [x for v in mean_ranks for x in [fmt(float(v), "r")] + [""] * pad])
    body.append(["Rank"] + [x for v in overall for x in [f"{v:g}"] + [""] * pad])
    return _md_table(header, body) + "\n"


def _ave_matrix(cells: Mapping[CellKey, Cell], labels: Sequence[str], functions: Sequence[str] | None,
                transform: str, protocol: str | None) -> tuple[list[str], list[tuple[str, int]], np.ndarray]:
    """Labels that have runs, the (function, dim) rows, and the table of mean f (NaN where missing)."""
    labels = [lb for lb in labels if any(c.label == lb for c in cells.values())]
    pairs = _fd_pairs(cells, labels, transform, protocol, functions)
    ave = np.full((len(pairs), len(labels)), np.nan)
    for i, (fn, d) in enumerate(pairs):
        for j, lb in enumerate(labels):
            c = _cell(cells, lb, fn, d, transform, protocol)
            if c is not None:
                ave[i, j] = c.f["mean"]
    return labels, pairs, ave


def mean_ranks(
    cells: Mapping[CellKey, Cell],
    labels: Sequence[str],
    *,
    functions: Sequence[str] | None = None,
    transform: str = "none",
    protocol: str | None = None,
) -> dict[str, float]:
    """Friedman mean rank of each label over the functions (ranked by Ave; missing cells rank last)."""
    labels, pairs, ave = _ave_matrix(cells, labels, functions, transform, protocol)
    if not labels or not pairs:
        return {}
    _, mr = friedman_ranks(ave)
    return {lb: float(v) for lb, v in zip(labels, mr, strict=True)}


@dataclass
class FriedmanReport:
    """Friedman's test over functions with its post-hoc tests, ready to print or draw."""

    markdown: str
    mean_ranks: dict[str, float]
    cd: float
    groups: list[tuple[str, ...]]
    p: float
    n: int


def friedman_md(
    cells: Mapping[CellKey, Cell],
    labels: Sequence[str],
    *,
    functions: Sequence[str] | None = None,
    transform: str = "none",
    protocol: str | None = None,
    control: str | None = None,
    alpha: float = 0.05,
) -> FriedmanReport | None:
    """Friedman's test on the Ave table, Nemenyi's critical difference and Holm's test against ``control``.

    The problems (blocks) are the (function, dimension) rows; algorithms are ranked
    by Ave within each row (ties averaged, missing cells last). Reported: the
    chi-squared statistic and its p-value, Nemenyi's CD at ``alpha`` with the groups
    of algorithms it cannot tell apart (the bars of the CD diagram), and, against
    the control, the Friedman z-test with Holm's correction. ``None`` with fewer
    than 3 algorithms or 2 problems.
    """
    labels, pairs, ave = _ave_matrix(cells, labels, functions, transform, protocol)
    return friedman_scores_md(labels, ave, control=control, alpha=alpha)


def friedman_scores_md(labels: Sequence[str], scores: np.ndarray, *, control: str | None = None,
                       alpha: float = 0.05) -> FriedmanReport | None:
    """:func:`friedman_md` on any ``(problems, algorithms)`` score table (lower is better)."""
    labels = list(labels)
    if len(labels) < 3 or scores.shape[0] < 2:
        return None
    res = friedman_test(scores)
    ranks = dict(zip(labels, res.mean_ranks, strict=True))
    cd = nemenyi_cd(res.k, res.n, alpha)
    groups = cd_groups(ranks, cd)
    verdict = "the algorithms differ" if res.p < alpha else "no significant difference between the algorithms"
    lines = [f"Friedman test over {res.n} problems and {res.k} algorithms: χ² = {res.statistic:.2f}, "
             f"df = {res.k - 1}, p = {res.p:.3g} ({verdict} at α = {alpha:g}). Nemenyi critical difference "
             f"CD = {cd:.2f} mean ranks at α = {alpha:g}.", ""]
    ctrl = control if control in labels else labels[0]
    c = labels.index(ctrl)
    holm_of = {labels[i]: (p, pa) for i, p, pa in control_holm(res.mean_ranks, res.n, c)}
    pn = nemenyi_pvalues(res.mean_ranks, res.n)
    body = []
    for j, lb in sorted(enumerate(labels), key=lambda t: res.mean_ranks[t[0]]):
        if lb == ctrl:
            body.append([lb, fmt(ranks[lb], "r"), "control", "—"])
            continue
        p, pa = holm_of[lb]
        better = ranks[ctrl] < ranks[lb]
        mark = (MARK_BETTER if better else MARK_WORSE) if pa < alpha else MARK_SAME
        body.append([lb, fmt(ranks[lb], "r"), f"{mark} (p_Holm = {pa:.2g})", f"{pn[c, j]:.2g}"])
    lines.append(_md_table(["algorithm", "mean rank", f"vs {ctrl} (Friedman z, Holm)", f"Nemenyi p vs {ctrl}"],
                           body))
    lines += ["", "Groups that Nemenyi's test cannot separate (mean ranks within CD): "
              + ("; ".join("{" + ", ".join(g) + "}" for g in groups) if groups else "none") + ".", ""]
    return FriedmanReport("\n".join(lines), ranks, cd, groups, res.p, res.n)


def _by_seed(rows: Iterable[Row], label: str, fn: str, dim: int, transform: str,
             protocol: str | None) -> dict[str, float]:
    return {r["seed_keys"]: (math.inf if r["f"] is None else float(r["f"])) for r in rows
            if (r["label"], r["function"], int(r["dim"]), r["transform"]) == (label, fn, dim, transform)
            and (protocol is None or r["protocol"] == protocol)}


def wilcoxon_md(
    rows: Sequence[Row],
    control: str,
    rivals: Sequence[str],
    *,
    functions: Sequence[str] | None = None,
    transform: str = "none",
    protocol: str | None = None,
    alpha: float = 0.05,
) -> str:
    """Wilcoxon signed-rank marks of ``control`` against each rival, Holm-corrected per function.

    Runs are paired by their seed keys (same stream, same transform instance).
    ``+``: the control is significantly better; ``−``: significantly worse; ``=``: no
    significant difference at ``alpha`` after Holm's correction over the rivals.
    """
    rivals = [r for r in rivals if r != control]
    cells = summarize_rows(rows)
    pairs = _fd_pairs(cells, [control, *rivals], transform, protocol, functions)
    if not rivals or not pairs:
        return "_no rivals to compare_\n"
    counts = {r: {MARK_BETTER: 0, MARK_SAME: 0, MARK_WORSE: 0} for r in rivals}
    body = []
    for fn, d in pairs:
        ctrl = _by_seed(rows, control, fn, d, transform, protocol)
        res = wilcoxon_holm(ctrl, {r: _by_seed(rows, r, fn, d, transform, protocol) for r in rivals}, alpha=alpha)
        row = [fn if len({p[1] for p in pairs}) == 1 else f"{fn} ({d}-D)"]
        for w in res:
            counts[w.rival][w.mark] += 1
            row.append(f"{w.mark} (p={w.p_holm:.2g})")
        body.append(row)
    body.append(["+ / = / −"] + [f"{c[MARK_BETTER]} / {c[MARK_SAME]} / {c[MARK_WORSE]}" for c in counts.values()])
    return _md_table(["F"] + [f"{control} vs {r}" for r in rivals], body) + "\n"


def side_by_side_md(
    cells: Mapping[CellKey, Cell],
    table: str,
    labels_for: Mapping[str, Sequence[str]],
    *,
    transform: str = "none",
    protocol: str | None = "paper",
) -> str:
    """The paper's Ave / Std beside ours, one sub-table per paper algorithm.

    Parameters
    ----------
    table
        ``table3``, ``table4`` or ``table5`` (see :mod:`pcaoa.experiments.paper`).
    labels_for
        Paper algorithm name (``pcaoa``) -> our labels to show beside it
        (``["pcaoa", "pcaoa[authors]"]``).

    The verdict column is :func:`pcaoa.experiments.paper.agreement` on the means and
    standard deviations.
    """
    pt = paper_table(table)
    out = []
    for alg, published in pt["algorithms"].items():
        labels = [lb for lb in labels_for.get(alg, []) if any(c.label == lb for c in cells.values())]
        if not labels:
            continue
        header = ["F", "paper Ave", "paper Std"]
        for lb in labels:
            header += [f"{lb} Ave", f"{lb} Std", "verdict"]
        body = []
        tally = {lb: defaultdict(int) for lb in labels}
        for fn in sorted(published, key=function_order):
            p = published[fn]
            row = [fn, fmt(p["ave"]), fmt(p["std"])]
            for lb in labels:
                c = next((c for c in cells.values() if c.label == lb and c.function == fn
                          and c.transform == transform and (protocol is None or c.protocol == protocol)
                          and (pt.get("dim") is None or c.dim == pt["dim"])), None)
                if c is None:
                    row += ["—", "—", "?"]
                    continue
                v = agreement(c.f["mean"], p["ave"], c.f_star, ours_std=c.f["std"], paper_std=p["std"],
                              ours_n=c.n, paper_n=int(pt.get("runs") or 30))
                tally[lb][v] += 1
                row += [fmt(c.f["mean"]), fmt(c.f["std"]), v]
            body.append(row)
        summary = "; ".join(f"{lb}: " + ", ".join(f"{k} {n}" for k, n in sorted(t.items())) for lb, t in tally.items())
        out.append(f"#### {alg.upper()}\n\n" + _md_table(header, body) + f"\n\nVerdicts — {summary}.\n")
    return "\n".join(out) if out else "_nothing to compare_\n"


# ------------------------------------------------------------------ convergence
def convergence_curves(
    rows: Iterable[Row],
    labels: Sequence[str],
    *,
    functions: Sequence[str] | None = None,
    transform: str = "none",
    protocol: str | None = None,
) -> dict[str, dict[str, dict[str, np.ndarray]]]:
    """Mean best-so-far curves: ``{function: {label: {"nit", "nfev", "value"}}}``.

    ``value`` is the mean over runs of the best-so-far error ``f − f*`` floored at
    1e-8 (for the log scale) when ``f*`` is known, else of the raw value. Runs are
    cut to the shortest history of the group.
    """
    groups: dict[tuple[str, str], list[Row]] = defaultdict(list)
    for r in rows:
        if r["label"] in labels and r["transform"] == transform and (protocol is None or r["protocol"] == protocol) \
                and (functions is None or r["function"] in functions):
            groups[(r["function"], r["label"])].append(r)
    out: dict[str, dict[str, dict[str, np.ndarray]]] = {}
    for (fn, lb) in sorted(groups, key=lambda k: (function_order(k[0]), labels.index(k[1]))):
        hs = [json.loads(r["history"]) for r in groups[(fn, lb)]]
        n = min(len(h["nit"]) for h in hs)
        if n == 0:
            continue
        best = np.array([[np.inf if v in (None, "inf") else -np.inf if v == "-inf" else float(v)
                          for v in h["best"][:n]] for h in hs])
        fs = groups[(fn, lb)][0].get("f_star")
        if fs is not None:
            best = np.maximum(best - float(fs), ERROR_FLOOR)
        out.setdefault(fn, {})[lb] = {
            "nit": np.asarray(hs[0]["nit"][:n], dtype=float),
            "nfev": np.mean([h["nfev"][:n] for h in hs], axis=0),
            "value": best.mean(axis=0),
            "is_error": np.array(fs is not None),
        }
    return out


# ------------------------------------------------------------------------- bias
def bias_table(
    rows: Sequence[Row],
    labels: Sequence[str],
    *,
    transform: str = "bias",
    functions: Sequence[str] = BIAS_FUNCTIONS,
) -> dict[str, dict[str, Any]]:
    """Kudela's indicator per algorithm: per-function ratios and their geometric mean."""
    out: dict[str, dict[str, Any]] = {}
    for lb in labels:
        plain: dict[str, list[float]] = defaultdict(list)
        moved: dict[str, list[float]] = defaultdict(list)
        for r in rows:
            if r["label"] != lb or r["error"] is None:
                continue
            if r["transform"] == "none":
                plain[r["function"]].append(float(r["error"]))
            elif r["transform"] == transform:
                moved[r["function"]].append(float(r["error"]))
        if not plain or not moved:
            continue
        ratios = bias_ratios(plain, moved, functions)
        out[lb] = {
            "ratios": ratios,
            "indicator": bias_indicator(ratios),
            "plain": {fn: float(np.mean(np.maximum(v, ERROR_FLOOR))) for fn, v in plain.items()},
            "moved": {fn: float(np.mean(np.maximum(v, ERROR_FLOOR))) for fn, v in moved.items()},
        }
    return out


def bias_md(table: Mapping[str, Mapping[str, Any]], functions: Sequence[str] = BIAS_FUNCTIONS) -> str:
    """The indicator table: one row per algorithm, the per-function ratios, the geometric mean."""
    fns = [fn for fn in functions if any(fn in t["ratios"] for t in table.values())]
    body = []
    for lb, t in sorted(table.items(), key=lambda kv: -kv[1]["indicator"] if np.isfinite(kv[1]["indicator"]) else 0):
        ind = t["indicator"]
        verdict = "centre-biased" if ind > 10 else "not biased" if ind <= 10 else "?"
        body.append([lb] + [fmt(t["ratios"].get(fn)) for fn in fns] + [fmt(ind), verdict])
    return _md_table(["algorithm"] + fns + ["indicator", "verdict"], body) + "\n"


def errors_md(table: Mapping[str, Mapping[str, Any]], functions: Sequence[str] = BIAS_FUNCTIONS) -> str:
    """Mean error on plain and on transformed functions, per algorithm (floored at 1e-8)."""
    fns = [fn for fn in functions if any(fn in t["ratios"] for t in table.values())]
    body = []
    for lb, t in table.items():
        body.append([lb] + [f"{fmt(t['plain'].get(fn))} → {fmt(t['moved'].get(fn))}" for fn in fns])
    return _md_table(["algorithm"] + [f"{fn} plain → moved" for fn in fns], body) + "\n"

