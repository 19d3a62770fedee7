"""The paper's path-planning experiments: Table 6 and Figures 6-8 (SPEC §10).

``pcaoa reproduce table6|fig6|fig7|fig8`` calls :func:`run`. The runs go through the
same pipeline as every other experiment (:mod:`pcaoa.experiments`): one
:class:`~pcaoa.experiments.runner.RunSpec` per (algorithm, scenario, run), stored as it
finishes in ``OUT/runs.sqlite`` (a second call with the same folder reuses every stored
run), computed inline or by ``workers`` processes / a Dask cluster, with identical
results at any worker count. Run ``r`` on scenario ``s`` draws its seed from
``SeedSequence(seed, spawn_key=seed_keys(s, d, "none", r))``: every algorithm plans on
the same seeds. The paper's protocol: 500 iterations, population / virtual population
40; ACA: 40 ants. The published Table 6 numbers are read from
``data/paper_tables.json``.

Caveats printed with the results: the paper's terrain constants are unknown (our
``paper`` preset is SPEC §9.1's reading, not the paper's map), and the paper's times
are MATLAB on another machine; only the ranking and the ratios are comparable.
"""

from __future__ import annotations

import csv
import json
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError, PcaoaError
from ..uav.planner import list_planners, plan
from ..uav.scenario import get_preset, list_presets
from .executors import run_experiment
from .paper import paper_table
from .runner import (
    AlgorithmSpec,
    Budget,
    ExperimentError,
    ProblemFactory,
    RunSpec,
    make_budget,
    run_row,
    run_seed,
)
from .store import ResultStore

__all__ = ["run", "TARGETS", "ITERATIONS", "N_CONTROL", "TABLE6_ROWS", "FIG8_ROWS", "ALL_VARIANTS", "paper_table6",
           "execute_plan", "plan_specs", "certified_reference"]

TARGETS = ("table6", "fig6", "fig7", "fig8")
#: the paper's iterations
ITERATIONS = 500
#: interior control points of every plan (d = 3 n for the optimizers)
N_CONTROL = 5
#: the variant entry that stands for the variant(s) chosen with ``variant=``
ALL_VARIANTS = "*"
#: the rows of Table 6 (and the lines of Fig. 6-7), in order: ``(algorithm, variant)``;
#: ``"*"`` = the chosen variant(s) of an algorithm that has variants, ``""`` = none
TABLE6_ROWS: tuple[tuple[str, str], ...] = (
    ("pcaoa", ALL_VARIANTS), ("aoa", ALL_VARIANTS), ("pso", ""), ("aca", ""),
    ("pcaoa", "elitist"),  # beyond the paper (SPEC §5.5)
)
#: the cells of Fig. 8 (PCAOA vs AOA on the four presets)
FIG8_ROWS: tuple[tuple[str, str], ...] = (("pcaoa", ALL_VARIANTS), ("aoa", ALL_VARIANTS))

Reference = Callable[[str], Any]


def paper_table6() -> dict[str, dict[str, float]]:
    """Table 6 of the seed paper, from ``data/paper_tables.json``: ``{algorithm: {"length", "time"}}``."""
    return {a: {k: float(v) for k, v in cell.items()} for a, cell in paper_table("table6")["algorithms"].items()}


def _variants(variant: str | None) -> list[str]:
    if variant in (None, "both"):
        return ["paper", "authors"]
    if variant not in ("paper", "authors"):
        raise ParameterError(f"variant must be 'paper', 'authors' or 'both', got {variant!r}")
    return [variant]


def _variants_of(algo: str) -> tuple[str, ...]:
    from ..registry import get_optimizer

    try:
        spec = get_optimizer(algo).params.get("variant")
    except PcaoaError:  # a planner, not an optimizer
        return ()
    return tuple(c for c in getattr(spec, "choices", ()) if isinstance(c, str))


def _cells(rows: Sequence[tuple[str, str]], variants: list[str]) -> tuple[list[AlgorithmSpec], list[str]]:
    """The algorithms of the declared rows that exist here, and notes on the missing ones."""
    known = set(list_planners())
    cells: list[AlgorithmSpec] = []
    notes: list[str] = []
    for algo, var in rows:
        if algo not in known:
            notes.append(f"`{algo}` is not registered in this installation; its row is left out.")
            continue
        have = _variants_of(algo)
        if var == ALL_VARIANTS:
            wanted = [v for v in variants if v in have] if have else [""]
        elif var and var not in have:
            notes.append(f"`{algo}` has no variant `{var}` in this installation; its row is left out.")
            continue
        else:
            wanted = [var]
        cells += [AlgorithmSpec(algo, v) for v in wanted if AlgorithmSpec(algo, v) not in cells]
    return cells, notes


def plan_specs(scenario: str, cells: Sequence[AlgorithmSpec], runs: int, seed: int, *, iterations: int = ITERATIONS,
               max_evals: int | None = None) -> list[RunSpec]:
    """The runs of ``cells`` on ``scenario``: ``iterations`` each, or ``max_evals`` FEs (optimizers only)."""
    dim = 3 * N_CONTROL
    budget = (make_budget("paper", dim, iterations=iterations) if max_evals is None
              else Budget("equal-fe", None, int(max_evals)))
    return [RunSpec(a, scenario, dim, "none", r, budget, int(seed)) for a in cells for r in range(int(runs))]


def execute_plan(spec: RunSpec, factory: ProblemFactory | None = None) -> dict[str, Any]:
    """Plan one run of ``spec`` (its ``function`` is the scenario) and return its store row.

    The seed is the first 64-bit word of the run's ``SeedSequence``; ``extra`` holds
    the plan's length, feasibility, minimum clearance and (run 0 only) its path.
    """
    from .runner import _thin

    a = spec.algorithm
    s = int(run_seed(spec).generate_state(1, np.uint64)[0])
    params = dict(a.params) | ({"variant": a.variant} if a.variant else {})
    try:
        p = plan(spec.function, a.name, seed=s, max_iter=spec.budget.max_iter, max_evals=spec.budget.max_evals,
                 n_control=N_CONTROL, **params)
    except PcaoaError as exc:
        raise ExperimentError(f"{a.label} on {spec.function} (run {spec.run}): {exc}") from exc
    hist = p.history.to_dict() if p.history is not None else {"nit": [], "nfev": [], "best": []}
    return run_row(
        spec,
        params=json.dumps(p.params, sort_keys=True, default=str),
        x=json.dumps(np.asarray(p.control_points, dtype=float).ravel().tolist()),
        f=float(p.cost), f_star=None, error=None, nfev=int(p.nfev), nit=len(hist["nit"]),
        time_s=float(p.time_s), message=str(p.extra.get("message", "")), history=json.dumps(_thin(hist)),
        extra={"seed": s, "length": float(p.length), "feasible": bool(p.feasible),
               "min_clearance": float(p.min_clearance),
               "path": np.asarray(p.path, dtype=float).tolist() if spec.run == 0 else None},
    )


class _Runner:
    """Runs cells on a scenario through the store; returns the rows the tables read."""

    def __init__(self, store: ResultStore, seed: int, iterations: int, workers: int | None, dask: str | None,
                 quiet: bool) -> None:
        self.store, self.seed, self.iterations = store, seed, iterations
        self.workers, self.dask, self.quiet = workers, dask, quiet

    def __call__(self, scenario: str, cells: Sequence[AlgorithmSpec], runs: int,
                 max_evals: int | None = None) -> dict[tuple[str, str], list[dict[str, Any]]]:
        specs = plan_specs(scenario, cells, runs, self.seed, iterations=self.iterations, max_evals=max_evals)
        run_experiment(specs, self.store, workers=self.workers, dask_scheduler=self.dask, quiet=self.quiet,
                       label=f"{scenario}", execute=execute_plan)
        stored = {r["run_key"]: r for r in self.store.iter_rows(function=scenario)}
        out: dict[tuple[str, str], list[dict[str, Any]]] = {}
        for spec in specs:
            r = stored[spec.key]
            extra = json.loads(r["extra"])
            out.setdefault((spec.algorithm.name, spec.algorithm.variant or "-"), []).append({
                "run": r["run"], "seed": extra["seed"], "length": extra["length"], "feasible": extra["feasible"],
                "min_clearance": extra["min_clearance"], "cost": r["f"], "time_s": r["time_s"], "nfev": r["nfev"],
                "history": json.loads(r["history"]), "path": extra["path"]})
        return out


def _stats(rows: list[dict[str, Any]]) -> dict[str, float]:
    L = np.array([r["length"] for r in rows], dtype=float)
    F = np.array([r["feasible"] for r in rows], dtype=bool)
    Lf = L[F]
    return {
        "runs": len(rows),
        "mean_length": float(L.mean()),
        "std_length": float(L.std(ddof=1)) if len(L) > 1 else 0.0,
        "best_length": float(L.min()),
        "mean_length_feasible": float(Lf.mean()) if Lf.size else float("nan"),
        "feasible_rate": float(F.mean()),
        "mean_time": float(np.mean([r["time_s"] for r in rows])),
        "mean_nfev": float(np.mean([r["nfev"] for r in rows])),
    }


def _label(algo: str, var: str) -> str:
    return algo if var == "-" else f"{algo} ({var})"


def certified_reference(scenario: str) -> Any:
    """The scenario's certified reference (SPEC §9.5; cached after the first call)."""
    from ..uav.planners.reference import compute_reference

    return compute_reference(get_preset(scenario))


def _fmt(v: float, nd: int = 2) -> str:
    return "—" if v is None or not np.isfinite(v) else f"{v:.{nd}f}"


def _table6(out: Path, runner: _Runner, runs: int, variants: list[str], reference: Reference,
            rows_declared: Sequence[tuple[str, str]]) -> list[Path]:
    cells, notes = _cells(rows_declared, variants)
    res = runner("paper", cells, runs)
    # beyond the paper: PCAOA given the FE budget the population algorithms used (500 x 40 + 40)
    pop_fes = [int(np.mean([r["nfev"] for r in rs])) for (a, v), rs in res.items() if a == "aoa"]
    equal: dict[tuple[str, str], list[dict[str, Any]]] = {}
    if pop_fes and ("pcaoa", "paper") in res:
        equal = runner("paper", [AlgorithmSpec("pcaoa", "paper")], runs, max_evals=pop_fes[0])
    from ..uav.planners.reference import gap_table

    ref = reference("paper")
    published = paper_table6()
    ub = float(ref.ub) if np.isfinite(ref.ub) else None
    header = ["algorithm", "variant", "runs", "mean_length", "std_length", "best_length", "feasible_rate",
              "mean_time_s", "mean_nfev", "paper_length", "paper_time_s", "mean_length_feasible",
              "mean_gap_to_ub", "mean_gap_bound"]
    rows = []
    for label, group in (("", res), (", equal FEs", equal)):
        for (algo, var), rs in group.items():
            st = _stats(rs)
            pp = published.get(algo, {}) if not label and var in ("-", "paper", "authors") else {}
            # the gap of a run is (L - ub) / ub over its feasible runs only (infeasible lengths are not paths)
            gaps = gap_table({"x": [r["length"] if r["feasible"] else None for r in rs]}, ref)["x"]
            rows.append([algo, f"{var}{label}", st["runs"], st["mean_length"], st["std_length"], st["best_length"],
                         st["feasible_rate"], st["mean_time"], st["mean_nfev"], pp.get("length"), pp.get("time"),
                         st["mean_length_feasible"], gaps["mean_gap_to_ub"], gaps["mean_gap_bound"]])
    csv_path = out / "table6.csv"
    with csv_path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    lines = [
        "# Table 6 — path length and running time on the `paper` preset",
        "",
        f"{runs} runs per row, {runner.iterations} iterations, {N_CONTROL} control points, run r seeded by "
        f"SeedSequence({runner.seed}, spawn key of (preset, r)) (paired across rows). Lengths are of the "
        "certified smoothed path; *feasible* = the curve is proven clear (SPEC 9.7).",
        "",
        "| algorithm | variant | mean length | std | best | feasible | mean length (feasible runs) "
        "| mean gap to ub | mean time (s) | mean FEs | paper length | paper time (s) |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        gap = "—" if r[12] is None else f"{100 * r[12]:.2f} %"
        lines.append(f"| {r[0]} | {r[1]} | {_fmt(r[3])} | {_fmt(r[4])} | {_fmt(r[5])} | {100 * r[6]:.0f} % "
                     f"| {_fmt(r[11])} | {gap} "
                     f"| {_fmt(r[7])} | {r[8]:.0f} | {_fmt(r[9]) if r[9] else '—'} | {_fmt(r[10]) if r[10] else '—'} |")
    lines += ["", "Notes:", "",
              "- The paper's terrain constants are not published; `paper` is SPEC §9.1's reading (straight line "
              "160.758, shortest feasible curve ≈ 161.8), so lengths compare only in ranking and spread.",
              "- Paper times are MATLAB on the authors' machine; ours are wall-clock seconds of one Python process, "
              "certification included.",
              "- The AOA-family `authors` rows run the faithful ports of the authors' public MATLAB (SPEC §5.4).",
              "- The `elitist` row (not in the paper) is PCAOA with the elitist probability-vector update of "
              "SPEC §5.5.",
              "- At equal iterations PCAOA spends about a third of the FEs of the population algorithms; the "
              "`equal FEs` row (not in the paper) gives it their budget, with its schedules stretched to it."]
    if ub is not None:
        lines.append(f"- Certified reference (SPEC §9.5, `pcaoa reference`): lb1 = {ref.lb1:.3f} <= optimum <= "
                     f"ub = {ub:.3f}. The gap column is the mean over feasible runs of (L - ub) / ub.")
    lines += [f"- {n}" for n in notes]
    md = out / "table6.md"
    md.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return [md, csv_path]


def _fig6_7(name: str, out: Path, runner: _Runner, runs: int, variants: list[str],
            rows_declared: Sequence[tuple[str, str]]) -> list[Path]:
    from ..viz.uav import plot_paths, plot_plan_convergence

    cells, notes = _cells(rows_declared, variants)
    sc = get_preset("paper")
    if name == "fig6":
        res = runner("paper", cells, 1)
        paths = {_label(a, v) + ("" if rs[0]["feasible"] else " (infeasible)"): np.asarray(rs[0]["path"])
                 for (a, v), rs in res.items()}
        f3 = plot_paths([sc], [paths], out / "fig6.png", titles=["paths on the paper preset (run 0)"], view="3d",
                        ncols=1)
        f2 = plot_paths([sc], [paths], out / "fig6_top.png", titles=["paths on the paper preset (run 0), top view"],
                        view="top", ncols=1)
        md = out / "fig6.md"
        md.write_text("# Fig. 6 — planned paths on the `paper` preset\n\n" + "\n".join(
            f"- {_label(a, v)}: length {rs[0]['length']:.2f}, {'feasible' if rs[0]['feasible'] else 'INFEASIBLE'}"
            for (a, v), rs in res.items()) + "\n" + "".join(f"- {n}\n" for n in notes) +
            "\n![3-D](fig6.png)\n![top](fig6_top.png)\n", encoding="utf-8")
        return [md, f3, f2]
    res = runner("paper", cells, runs)
    curves, infeasible = {}, set()
    for (a, v), rs in res.items():
        hs = [r["history"] for r in rs if r["history"]]
        if not hs:
            continue
        n = min(len(h["best"]) for h in hs)
        best = np.array([[np.inf if b in (None, "inf") else float(b) for b in h["best"][:n]] for h in hs])
        ok = sum(bool(r["feasible"]) for r in rs)
        label = f"{_label(a, v)}: {ok}/{len(rs)} feasible"
        infeasible |= {label} if 2 * ok < len(rs) else set()  # the median run is infeasible
        curves[label] = {"nit": hs[0]["nit"][:n], "nfev": hs[0]["nfev"][:n], "best": np.median(best, axis=0).tolist()}
    f1 = plot_plan_convergence(curves, out / "fig7.png", title=f"median best cost over {runs} runs vs iteration",
                               infeasible=infeasible)
    f2 = plot_plan_convergence(curves, out / "fig7_fes.png", xaxis="nfev", infeasible=infeasible,
                               title=f"median best cost over {runs} runs vs function evaluations")
    md = out / "fig7.md"
    md.write_text("# Fig. 7 — convergence on the `paper` preset\n\nMedian over runs of the best cost "
                  "(length + 1000 × violation) after each iteration; the second plot uses FEs on the x axis, "
                  "since the algorithms spend different FEs per iteration.\n\n![iterations](fig7.png)\n"
                  "![FEs](fig7_fes.png)\n" + "".join(f"- {n}\n" for n in notes), encoding="utf-8")
    return [md, f1, f2]


def _fig8(out: Path, runner: _Runner, runs: int, variants: list[str],
          rows_declared: Sequence[tuple[str, str]]) -> list[Path]:
    from ..viz.uav import plot_paths

    cells, notes = _cells(rows_declared, variants)
    presets = list_presets()
    lines = ["# Fig. 8 — PCAOA vs AOA on the four presets", "",
             f"{runs} runs per cell, {runner.iterations} iterations; the figure shows run 0.", "",
             "| preset | algorithm | mean length | feasible | best |", "|---|---|---:|---:|---:|"]
    files: list[Path] = []
    by_variant: dict[str, list[dict[str, Any]]] = {}
    for name in presets:
        res = runner(name, cells, runs)
        for (a, v), rs in res.items():
            st = _stats(rs)
            lines.append(f"| {name} | {_label(a, v)} | {_fmt(st['mean_length'])} | {100 * st['feasible_rate']:.0f} % "
                         f"| {_fmt(st['best_length'])} |")
            by_variant.setdefault(v, [{} for _ in presets])[presets.index(name)][a] = (
                np.asarray(rs[0]["path"]), rs[0]["feasible"])
    for v, panels in by_variant.items():
        scs = [get_preset(n) for n in presets]
        paths = [{f"{a}{'' if ok else ' (infeasible)'}": p for a, (p, ok) in panel.items()} for panel in panels]
        fname = out / (f"fig8_{v}.png" if v != "-" else "fig8.png")
        files.append(plot_paths(scs, paths, fname, titles=[f"{n} ({v})" for n in presets], view="3d", ncols=2))
        lines.append(f"\n![{v}]({fname.name})")
    lines += [f"- {n}" for n in notes]
    md = out / "fig8.md"
    md.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return [md, *files]


def run(
    name: str,
    out_dir: Path,
    *,
    runs: int | None,
    seed: int,
    variant: str | None,
    quiet: bool,
    workers: int | None = None,
    dask_scheduler: str | None = None,
    iterations: int = ITERATIONS,
    reference: Reference | None = None,
    rows: Sequence[tuple[str, str]] | None = None,
) -> list[Path]:
    """Reproduce one UAV target of the paper.

    Parameters
    ----------
    name
        ``"table6"``, ``"fig6"``, ``"fig7"`` or ``"fig8"``.
    out_dir
        Folder for the Markdown, CSV and PNG files (and the ``runs.sqlite`` store).
    runs
        Runs per cell (default 10, the paper's); ``fig6`` plots run 0 only.
    seed
        Master seed.
    variant
        ``"paper"``, ``"authors"``, or ``None`` / ``"both"`` for both AOA-family variants
        (the entries ``"*"`` of ``rows``).
    quiet
        No progress line and no timing on stderr.
    workers, dask_scheduler
        Executors (see :func:`~pcaoa.experiments.executors.run_experiment`); the results
        do not depend on them.
    iterations
        Iterations per run (default 500, the paper's).
    reference
        ``reference(preset) -> object with lb1, ub`` for the gap columns of Table 6
        (default :func:`certified_reference`, about 10 s the first time).
    rows
        ``(algorithm, variant)`` rows (default :data:`TABLE6_ROWS`, or :data:`FIG8_ROWS`
        for ``fig8``).

    Returns
    -------
    list of Path
        The files written.
    """
    if name not in TARGETS:
        raise ParameterError(f"unknown UAV target {name!r}; choose one of {', '.join(TARGETS)}")
    runs = 10 if runs is None else int(runs)
    if runs < 1:
        raise ParameterError(f"runs must be >= 1, got {runs}")
    if int(iterations) < 1:
        raise ParameterError(f"iterations must be >= 1, got {iterations}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    variants = _variants(variant)
    t0 = time.perf_counter()
    with ResultStore(out / "runs.sqlite") as store:
        runner = _Runner(store, int(seed), int(iterations), workers, dask_scheduler, quiet)
        if name == "table6":
            files = _table6(out, runner, runs, variants, reference or certified_reference, rows or TABLE6_ROWS)
        elif name in ("fig6", "fig7"):
            files = _fig6_7(name, out, runner, runs, variants, rows or TABLE6_ROWS)
        else:
            files = _fig8(out, runner, runs, variants, rows or FIG8_ROWS)
    if not quiet:
        print(f"{name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return files
