"""What the BBOB community reports, from stored BBOB runs: ERT, runtime ECDFs, IOHprofiler files.

All of it reads store rows of :mod:`pcaoa.experiments.bbob` runs (their improvement
trace in ``extra["trace"]``). The fixed-target view follows COCO and IOHanalyzer:

- **runtime** of a run for a target ``t``: the number of FEs after which the best
  precision ``f − f*`` is ``≤ t`` (∞ if never within the budget);
- **ERT** (expected running time, Hansen et al. 2016): the FEs spent by all runs
  until they hit the target or stopped, divided by the number of runs that hit it;
- **ECDF** of runtimes over the 51 targets ``10^2 ... 10^-8``: the fraction of
  (run, target) pairs whose runtime is at most a given budget (FEs / dimension),
  aggregated over functions with every function weighing the same. As in
  IOHanalyzer, the ECDF is of the runs themselves (COCO's bootstrapped simulated
  restarts are not applied).

References
----------
.. [1] N. Hansen, A. Auger, D. Brockhoff, T. Tušar, "Anytime performance assessment in
   blackbox optimization benchmarking", IEEE TEVC 26 (2022) 1293–1305.
.. [2] H. Wang, D. Vermetten, F. Ye, C. Doerr, T. Bäck, "IOHanalyzer: Detailed performance
   analyses for iterative optimization heuristics", ACM TELO 2 (2022) 1–29.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .bbob import bbob_fid, instance_of
from .report import FriedmanReport, _md_table, fmt, friedman_scores_md

__all__ = [
    "TARGETS", "ERT_TARGETS", "runtimes", "ert", "ert_table", "ert_md", "ecdf_curves", "ecdf_auc",
    "write_iohprofiler", "budget_grid", "friedman_by_function", "write_bbob_report",
]

Row = Mapping[str, Any]

#: the 51 targets of COCO's runtime ECDFs: 10^2, 10^1.8, ..., 10^-8
TARGETS: NDArray[np.float64] = 10.0 ** np.round(np.arange(2.0, -8.0 - 1e-9, -0.2), 1)
#: targets of the ERT tables
ERT_TARGETS: tuple[float, ...] = (1e1, 1e-1, 1e-3, 1e-5, 1e-8)


def _trace(row: Row) -> dict[str, Any]:
    extra = json.loads(row.get("extra") or "{}")
    tr = extra.get("trace")
    if tr is None:
        raise KeyError(f"run {row['run_key']} has no BBOB trace (was it run with --suite bbob?)")
    return dict(tr)


def runtimes(row: Row, targets: Sequence[float] | NDArray[np.float64] = TARGETS) -> NDArray[np.float64]:
    """FEs after which the run first reached each target (``inf`` where it never did).

    Examples
    --------
    >>> row = {"extra": '{"trace": {"evaluations": [1, 7, 30], "precision": [50.0, 0.5, 1e-9], "total": 40}}'}
    >>> runtimes(row, [100.0, 1.0, 1e-8, 1e-10]).tolist()
    [1.0, 7.0, 30.0, inf]
    """
    tr = _trace(row)
    n = np.asarray(tr["evaluations"], dtype=float)
    p = np.asarray(tr["precision"], dtype=float)
    t = np.asarray(targets, dtype=float)
    out = np.full(t.shape, np.inf)
    if n.size == 0:
        return out
    best = np.minimum.accumulate(p)
    # first index where best <= target; best is non-increasing
    idx = np.searchsorted(-best, -t, side="left")
    hit = idx < n.size
    out[hit] = n[idx[hit]]
    return out


def _total(row: Row) -> float:
    return float(_trace(row)["total"])


def ert(rows: Sequence[Row], target: float) -> tuple[float, int, int]:
    """Expected running time to ``target`` over ``rows``: ``(ERT, successes, runs)``.

    ERT = (Σ over runs of min(runtime, FEs spent)) / successes; ``inf`` without a success.

    Examples
    --------
    >>> tr = lambda n, p, tot: {"extra": json.dumps({"trace": {"evaluations": n, "precision": p, "total": tot}})}
    >>> ert([tr([1, 10], [5.0, 0.01], 100), tr([1], [5.0], 100)], 0.1)
    (110.0, 1, 2)
    """
    if not rows:
        return float("nan"), 0, 0
    rt = np.array([runtimes(r, [target])[0] for r in rows])
    tot = np.array([_total(r) for r in rows])
    succ = int(np.isfinite(rt).sum())
    spent = float(np.where(np.isfinite(rt), rt, tot).sum())
    return (spent / succ if succ else float("inf")), succ, len(rows)


def _groups(rows: Iterable[Row]) -> dict[tuple[str, int, str], list[Row]]:
    g: dict[tuple[str, int, str], list[Row]] = defaultdict(list)
    for r in rows:
        g[(r["label"], int(r["dim"]), r["function"])].append(r)
    return g


def ert_table(rows: Iterable[Row], targets: Sequence[float] = ERT_TARGETS) -> list[dict[str, Any]]:
    """One record per (label, dim, function, target): ERT, successes, runs, median final precision."""
    out = []
    for (label, dim, fn), rs in sorted(_groups(rows).items(), key=lambda kv: (kv[0][1], bbob_fid(kv[0][2]), kv[0][0])):
        final = float(np.median([max(float(r["f"]) - float(r["f_star"]), 0.0) for r in rs]))
        for t in targets:
            e, s, n = ert(rs, t)
            out.append({"label": label, "dim": dim, "function": fn, "target": t, "ert": e, "successes": s,
                        "runs": n, "median_final_precision": final})
    return out


def ert_md(rows: Sequence[Row], labels: Sequence[str], dim: int, target: float) -> str:
    """Markdown table: per function, each algorithm's ERT / D to ``target`` and its success count.

    A cell without a success shows ``∞`` and the median final precision, so the
    unsolved functions still compare.
    """
    g = _groups(r for r in rows if int(r["dim"]) == dim)
    fns = sorted({fn for (_, _, fn) in g}, key=bbob_fid)
    labels = [lb for lb in labels if any(k[0] == lb for k in g)]
    if not fns or not labels:
        return "_no runs_\n"
    body = []
    solved = dict.fromkeys(labels, 0)
    for fn in fns:
        row = [f"f{bbob_fid(fn)}"]
        for lb in labels:
            rs = g.get((lb, dim, fn), [])
            if not rs:
                row.append("—")
                continue
            e, s, n = ert(rs, target)
            if s:
                solved[lb] += 1
                row.append(f"{e / dim:.3g} ({s}/{n})")
            else:
                med = float(np.median([max(float(r["f"]) - float(r["f_star"]), 0.0) for r in rs]))
                row.append(f"∞ ({fmt(med)})")
        body.append(row)
    body.append(["functions solved"] + [str(solved[lb]) for lb in labels])
    return _md_table(["f"] + list(labels), body) + "\n"


def budget_grid(max_evals_per_dim: float, points_per_decade: int = 20) -> NDArray[np.float64]:
    """Budgets (FEs / dimension) from 1 to ``max_evals_per_dim``, log-spaced."""
    top = np.log10(max(float(max_evals_per_dim), 1.0))
    n = max(int(np.ceil(top * points_per_decade)) + 1, 2)
    return 10.0 ** np.linspace(0.0, top, n)


def ecdf_curves(
    rows: Iterable[Row],
    labels: Sequence[str],
    dims: Sequence[int],
    *,
    functions: Sequence[str] | None = None,
    targets: Sequence[float] | NDArray[np.float64] = TARGETS,
    budgets: NDArray[np.float64] | None = None,
) -> dict[int, dict[str, dict[str, NDArray[np.float64]]]]:
    """Aggregated runtime ECDFs: ``{dim: {label: {"budget": x, "fraction": y}}}``.

    ``y(x)`` is the mean over functions of the fraction of (run, target) pairs of
    that function reached within ``x · dim`` FEs.
    """
    rows = [r for r in rows if functions is None or r["function"] in functions]
    g = _groups(rows)
    out: dict[int, dict[str, dict[str, NDArray[np.float64]]]] = {}
    for d in dims:
        per_label: dict[str, dict[str, NDArray[np.float64]]] = {}
        for lb in labels:
            cells = [rs for (lab, dim, _), rs in g.items() if lab == lb and dim == d]
            if not cells:
                continue
            top = max(float(r["max_evals"] or r["nfev"]) for rs in cells for r in rs) / d
            x = budget_grid(top) if budgets is None else np.asarray(budgets, dtype=float)
            fracs = []
            for rs in cells:
                rt = np.concatenate([runtimes(r, targets) for r in rs]) / d
                rt.sort()
                fracs.append(np.searchsorted(rt, x, side="right") / rt.size)
            per_label[lb] = {"budget": x, "fraction": np.mean(fracs, axis=0)}
        if per_label:
            out[int(d)] = per_label
    return out


def friedman_by_function(rows: Sequence[Row], labels: Sequence[str], dim: int, *,
                         control: str | None = None) -> FriedmanReport | None:
    """Friedman's test and post-hoc tests over the functions at ``dim``, scored by ECDF area.

    Each function's score of an algorithm is the area under its runtime ECDF (over
    the 51 targets and the runs of that function; higher is better).
    """
    at = [r for r in rows if int(r["dim"]) == dim]
    fns = sorted({r["function"] for r in at}, key=bbob_fid)
    labels = [lb for lb in labels if any(r["label"] == lb for r in at)]
    scores = np.full((len(fns), len(labels)), np.nan)
    for i, fn in enumerate(fns):
        curves = ecdf_curves(at, labels, [dim], functions=[fn]).get(dim, {})
        for j, lb in enumerate(labels):
            if lb in curves:
                scores[i, j] = -ecdf_auc(curves[lb])
    return friedman_scores_md(labels, scores, control=control)


def ecdf_auc(curve: Mapping[str, NDArray[np.float64]]) -> float:
    """Area under an ECDF on the log10-budget axis, normalised to [0, 1] (higher is better)."""
    x = np.log10(np.asarray(curve["budget"], dtype=float))
    y = np.asarray(curve["fraction"], dtype=float)
    if x.size < 2 or x[-1] == x[0]:
        return float(y[-1]) if y.size else float("nan")
    return float(np.sum(np.diff(x) * (y[1:] + y[:-1]) / 2.0) / (x[-1] - x[0]))


def write_iohprofiler(rows: Iterable[Row], folder: str | Path, names: Mapping[int, str] | None = None) -> list[Path]:
    """Write runs in the IOHprofiler format that IOHanalyzer (and ``iohinspector``) read.

    One folder per algorithm label; in it one ``IOHprofiler_f<fid>_<Name>.json`` per
    function (meta data, one scenario per dimension, one entry per run) and
    ``data_f<fid>_<Name>/IOHprofiler_f<fid>_DIM<d>.dat`` with, per run, a header line
    ``evaluations raw_y`` and one line per recorded improvement, ``raw_y`` being the
    precision ``f − f*`` (as IOHexperimenter's ``Analyzer`` writes for BBOB), then the
    last evaluation.

    Parameters
    ----------
    names
        ``{fid: "Sphere", ...}`` (default: looked up in ``ioh``).

    Returns
    -------
    list of Path
        The folders written, one per label.
    """
    from .bbob import function_names

    by: dict[str, dict[int, dict[int, list[Row]]]] = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    for r in rows:
        by[r["label"]][bbob_fid(r["function"])][int(r["dim"])].append(r)
    fids = sorted({f for per in by.values() for f in per})
    names = dict(names) if names is not None else function_names(fids)
    root = Path(folder)
    written = []
    for label, per_fid in sorted(by.items()):
        alg_dir = root / _safe(label)
        alg_dir.mkdir(parents=True, exist_ok=True)
        for fid, per_dim in sorted(per_fid.items()):
            name = names.get(fid, f"f{fid}")
            data_dir = alg_dir / f"data_f{fid}_{name}"
            data_dir.mkdir(exist_ok=True)
            scenarios = []
            for dim, rs in sorted(per_dim.items()):
                rs = sorted(rs, key=lambda r: int(r["run"]))
                dat = data_dir / f"IOHprofiler_f{fid}_DIM{dim}.dat"
                lines, runs = [], []
                for r in rs:
                    tr = _trace(r)
                    ev, pr = list(tr["evaluations"]), list(tr["precision"])
                    lines.append("evaluations raw_y")
                    lines += [f"{n} {p:.10e}" for n, p in zip(ev, pr, strict=True)]
                    if not ev or ev[-1] != tr["total"]:
                        lines.append(f"{tr['total']} {(pr[-1] if pr else float('inf')):.10e}")
                    best_i = int(np.argmin(pr)) if pr else 0
                    iid, _ = instance_of(int(r["run"]))
                    runs.append({"instance": iid, "evals": int(tr["total"]),
                                 "best": {"evals": int(ev[best_i]) if ev else 0,
                                          "y": float(pr[best_i]) if pr else None,
                                          "x": json.loads(r["x"])}})
                dat.write_text("\n".join(lines) + "\n", encoding="utf-8")
                scenarios.append({"dimension": dim, "path": f"{data_dir.name}/{dat.name}", "runs": runs})
            meta = {"version": "pcaoa", "suite": "BBOB", "function_id": fid, "function_name": name,
                    "maximization": False, "algorithm": {"name": label, "info": f"pcaoa {label}"},
                    "attributes": ["evaluations", "raw_y"], "scenarios": scenarios}
            (alg_dir / f"IOHprofiler_f{fid}_{name}.json").write_text(json.dumps(meta, indent=1), encoding="utf-8")
        written.append(alg_dir)
    return written


def _safe(label: str) -> str:
    """A folder name for a label: runs of other characters become one ``-`` (``pcaoa (elitist)`` ->
    ``pcaoa-elitist``), none at the ends."""
    out = "".join(c if c.isalnum() or c in "-_." else "-" for c in label)
    while "--" in out:
        out = out.replace("--", "-")
    return out.strip("-_.") or "algorithm"


def fid_text(fids: Sequence[int]) -> str:
    """``f1–f6`` for a contiguous run of function ids, else ``f1, f3, f5`` (the functions actually run)."""
    if not fids:
        return "(no functions)"
    if len(fids) > 2 and list(fids) == list(range(fids[0], fids[-1] + 1)):
        return f"f{fids[0]}–f{fids[-1]}"
    return ", ".join(f"f{i}" for i in fids)


def _write_tables(rows: Sequence[Row], curves: dict[int, dict[str, Any]], out: Path) -> list[Path]:
    """Write ``ert.csv`` (the ERT table over the standard targets) and ``ecdf.csv`` (the ECDF curves)."""
    import csv

    records = ert_table(rows, ERT_TARGETS)
    ert_csv, ecdf_csv = out / "ert.csv", out / "ecdf.csv"
    with ert_csv.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(records[0]) if records else ["label"])
        w.writeheader()
        w.writerows(records)
    with ecdf_csv.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["dim", "label", "evals_per_dim", "fraction"])
        for d, per in curves.items():
            for lb, c in per.items():
                w.writerows([d, lb, f"{x:.6g}", f"{y:.6g}"] for x, y in zip(c["budget"], c["fraction"], strict=True))
    return [ert_csv, ecdf_csv]


def write_bbob_report(
    rows: Sequence[Row],
    labels: Sequence[str],
    out: str | Path,
    *,
    header: Sequence[str] = (),
    targets: Sequence[float] = (1e1, 1e-1, 1e-8),
    plots: bool = True,
    iohprofiler: bool = True,
    control: str | None = None,
) -> tuple[list[Path], list[str]]:
    """Write ``ert.csv``, ``ecdf.csv``, ``report.md``, ``ecdf.png`` and ``iohprofiler/`` for BBOB rows.

    Returns
    -------
    files : list of Path
        Everything written.
    notes : list of str
        Why something was not written (e.g. no matplotlib).
    """
    from ..errors import MissingDependencyError

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    notes: list[str] = []
    dims = sorted({int(r["dim"]) for r in rows})
    curves = ecdf_curves(rows, labels, dims)
    files += _write_tables(rows, curves, out)
    parts = list(header)
    parts += ["## Aggregated runtime ECDF", "",
              "Fraction of (run, target) pairs reached, over the 51 targets 10^2 … 10^-8 of f − f* and all "
              "functions (each function weighs the same), at the full budget and as the area under the curve "
              "on the log-budget axis (1 = every target at the first evaluation).", ""]
    body = []
    for lb in labels:
        cells = [curves[d][lb] for d in dims if lb in curves.get(d, {})]
        if not cells:
            continue
        row = [lb]
        for d in dims:
            c = curves.get(d, {}).get(lb)
            row.append("—" if c is None else f"{c['fraction'][-1]:.3f} / {ecdf_auc(c):.3f}")
        body.append(row)
    parts += [_md_table(["algorithm"] + [f"{d}-D final / area" for d in dims], body), ""]
    if plots:
        try:
            from ..viz.ecdf import plot_ecdf

            fids = sorted({bbob_fid(r["function"]) for r in rows})
            files.append(plot_ecdf(curves, out / "ecdf.png",
                                   title=f"BBOB {fid_text(fids)}: runtime ECDF over 51 targets"))
            parts += ["![ECDF](ecdf.png)", ""]
        except MissingDependencyError as exc:
            notes.append(f"no ECDF plot: {exc}")
    for d in dims:
        rep = friedman_by_function(rows, labels, d, control=control)
        if rep is not None:
            parts += [f"## Friedman test over the functions, {d}-D (score: ECDF area per function)", "",
                      rep.markdown]
            if plots:
                try:
                    from ..viz.cd import plot_cd_diagram

                    files.append(plot_cd_diagram(rep.mean_ranks, rep.cd, rep.groups, out / f"cd_{d}d.png",
                                                 title=f"BBOB {d}-D, ECDF area per function: Friedman p = "
                                                 f"{rep.p:.2g}"))
                    parts += [f"![critical-difference diagram, {d}-D](cd_{d}d.png)", ""]
                except MissingDependencyError as exc:
                    notes.append(f"no CD diagram: {exc}")
        for t in targets:
            parts += [f"## ERT / D to f − f* ≤ {t:g}, {d}-D", "",
                      "ERT (Σ FEs of all runs until success or budget / successes) divided by D, with "
                      "successes/runs; ∞ with the median final precision when no run reached the target.", "",
                      ert_md(rows, labels, d, t), ""]
    report = out / "report.md"
    report.write_text("\n".join(parts) + "\n", encoding="utf-8")
    files.append(report)
    if iohprofiler:
        files += write_iohprofiler(rows, out / "iohprofiler")
    return files, notes
