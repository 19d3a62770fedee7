"""The paper's path-planning experiments: Table 6 and Figures 6-8 (SPEC §10).

``pcaoa reproduce table6|fig6|fig7|fig8`` calls :func:`run`. Every algorithm plans on
the same seeds (run ``r`` uses seed ``1000 * seed + r``), with 500 iterations (the
paper's protocol; population / virtual population 40; ACA: 40 ants). Runs are stored
in ``OUT/uav_runs.json`` as they finish, so a second call with the same output folder
reuses them.

Caveats printed with the results: the paper's terrain constants are unknown (our
``paper`` preset is SPEC §9.1's reading, not the paper's map), and the paper's times
are MATLAB on another machine; only the ranking and the ratios are comparable.
"""

from __future__ import annotations

import csv
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError
from .planner import list_planners, plan
from .scenario import get_preset, list_presets

__all__ = ["run", "PAPER_TABLE6", "TARGETS", "ITERATIONS"]

#: Table 6 of the seed paper: mean length and mean time (s) over 10 runs
PAPER_TABLE6: dict[str, dict[str, float]] = {
    "pcaoa": {"length": 162.14, "time": 15.3},
    "aoa": {"length": 176.44, "time": 43.92},
    "pso": {"length": 167.63, "time": 37.25},
    "aca": {"length": 200.2, "time": 146.66},
}
TARGETS = ("table6", "fig6", "fig7", "fig8")
ITERATIONS = 500
TABLE6_ALGOS = ("pcaoa", "aoa", "pso", "aca")
FIG8_ALGOS = ("pcaoa", "aoa")


def _variants(variant: str | None) -> list[str]:
    if variant in (None, "both"):
        return ["paper", "authors"]
    if variant not in ("paper", "authors"):
        raise ParameterError(f"variant must be 'paper', 'authors' or 'both', got {variant!r}")
    return [variant]


def _has_variant(algo: str) -> bool:
    from ..registry import get_optimizer

    try:
        return "variant" in get_optimizer(algo).params
    except Exception:  # a planner, not an optimizer
        return False


def _cells(algos: tuple[str, ...], variants: list[str]) -> tuple[list[tuple[str, str]], list[str]]:
    """(algorithm, variant) cells that exist here, and notes on the missing ones."""
    known = set(list_planners())
    cells, notes = [], []
    for a in algos:
        if a not in known:
            notes.append(f"`{a}` is not registered in this installation; its row is left out.")
            continue
        if _has_variant(a):
            cells += [(a, v) for v in variants]
        else:
            cells.append((a, "-"))
    return cells, notes


class _Store:
    """Run results in ``uav_runs.json``, written after every run."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.data: dict[str, Any] = {}
        if path.is_file():
            try:
                self.data = json.loads(path.read_text(encoding="utf-8"))
            except json.JSONDecodeError:
                self.data = {}

    def get(self, key: str) -> dict[str, Any] | None:
        return self.data.get(key)

    def put(self, key: str, value: dict[str, Any]) -> None:
        self.data[key] = value
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(json.dumps(self.data), encoding="utf-8")
        tmp.replace(self.path)


def _runs(store: _Store, scenario: str, cells: list[tuple[str, str]], runs: int, seed: int, quiet: bool,
          keep_path_runs: int = 1, max_evals: int | None = None) -> dict[tuple[str, str], list[dict[str, Any]]]:
    out: dict[tuple[str, str], list[dict[str, Any]]] = {}
    total, done = len(cells) * runs, 0
    budget = f"{ITERATIONS}" if max_evals is None else f"fe{max_evals}"
    for algo, var in cells:
        rows = []
        for r in range(runs):
            s = 1000 * seed + r
            key = f"{scenario}|{algo}|{var}|{s}|{budget}"
            row = store.get(key)
            if row is None:
                params = {} if var == "-" else {"variant": var}
                if max_evals is None:
                    p = plan(scenario, algo, seed=s, max_iter=ITERATIONS, **params)
                else:
                    p = plan(scenario, algo, seed=s, max_evals=max_evals, **params)
                row = {"scenario": scenario, "algorithm": algo, "variant": var, "run": r, "seed": s,
                       "length": p.length, "feasible": p.feasible, "min_clearance": p.min_clearance,
                       "cost": p.cost, "time_s": p.time_s, "nfev": p.nfev,
                       "history": p.history.to_dict() if p.history is not None else None,
                       "path": p.path.tolist() if r < keep_path_runs else None}
                store.put(key, row)
            done += 1
            if not quiet:
                print(f"[{done}/{total}] {scenario} {algo} ({var}) run {r}: length {row['length']:.2f}, "
                      f"{'feasible' if row['feasible'] else 'infeasible'}, {row['time_s']:.1f} s",
                      file=sys.stderr, flush=True)
            rows.append(row)
        out[(algo, var)] = rows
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


def _reference(scenario: str) -> Any:
    """The scenario's certified reference (SPEC §9.5; cached after the first call)."""
    from .reference import compute_reference

    return compute_reference(get_preset(scenario))


def _fmt(v: float, nd: int = 2) -> str:
    return "—" if v is None or not np.isfinite(v) else f"{v:.{nd}f}"


def _table6(out: Path, store: _Store, runs: int, seed: int, variants: list[str], quiet: bool) -> list[Path]:
    cells, notes = _cells(TABLE6_ALGOS, variants)
    res = _runs(store, "paper", cells, runs, seed, quiet)
    # beyond the paper: PCAOA given the FE budget the population algorithms used (500 x 40 + 40)
    pop_fes = [int(np.mean([r["nfev"] for r in rs])) for (a, v), rs in res.items() if a == "aoa"]
    equal: dict[tuple[str, str], list[dict[str, Any]]] = {}
    if pop_fes and ("pcaoa", "paper") in res:
        equal = _runs(store, "paper", [("pcaoa", "paper")], runs, seed, quiet, max_evals=pop_fes[0])
    from .reference import gap_table

    ref = _reference("paper")
    ub = float(ref.ub) if np.isfinite(ref.ub) else None
    header = ["algorithm", "variant", "runs", "mean_length", "std_length", "best_length", "feasible_rate",
              "mean_time_s", "mean_nfev", "paper_length", "paper_time_s", "mean_length_feasible",
              "mean_gap_to_ub", "mean_gap_bound"]
    rows = []
    for label, group in (("", res), (", equal FEs", equal)):
        for (algo, var), rs in group.items():
            st = _stats(rs)
            pp = PAPER_TABLE6.get(algo, {}) if not label else {}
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
        f"{runs} runs per row, {ITERATIONS} iterations, 5 control points, seeds 1000·{seed} + r (paired across "
        "rows). Lengths are of the certified smoothed path; *feasible* = the dense check (spacing 0.05) passed.",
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
              "- At equal iterations PCAOA spends about a third of the FEs of the population algorithms; the "
              "`equal FEs` row (not in the paper) gives it their budget, with its schedules stretched to it."]
    if ub is not None:
        lines.append(f"- Certified reference (SPEC §9.5, `pcaoa reference`): lb1 = {ref.lb1:.3f} <= optimum <= "
                     f"ub = {ub:.3f}. The gap column is the mean over feasible runs of (L - ub) / ub.")
    lines += [f"- {n}" for n in notes]
    md = out / "table6.md"
    md.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return [md, csv_path]


def _fig6_7(name: str, out: Path, store: _Store, runs: int, seed: int, variants: list[str], quiet: bool
            ) -> list[Path]:
    from ..viz.uav import plot_paths, plot_plan_convergence

    cells, notes = _cells(TABLE6_ALGOS, variants)
    sc = get_preset("paper")
    if name == "fig6":
        res = _runs(store, "paper", cells, 1, seed, quiet)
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
    res = _runs(store, "paper", cells, runs, seed, quiet)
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


def _fig8(out: Path, store: _Store, runs: int, seed: int, variants: list[str], quiet: bool) -> list[Path]:
    from ..viz.uav import plot_paths

    cells, notes = _cells(FIG8_ALGOS, variants)
    presets = list_presets()
    lines = ["# Fig. 8 — PCAOA vs AOA on the four presets", "",
             f"{runs} runs per cell, {ITERATIONS} iterations; the figure shows run 0.", "",
             "| preset | algorithm | mean length | feasible | best |", "|---|---|---:|---:|---:|"]
    files: list[Path] = []
    by_variant: dict[str, list[dict[str, Any]]] = {}
    for name in presets:
        res = _runs(store, name, cells, runs, seed, quiet)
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


def run(name: str, out_dir: Path, *, runs: int | None, seed: int, variant: str | None, quiet: bool) -> list[Path]:
    """Reproduce one UAV target of the paper.

    Parameters
    ----------
    name
        ``"table6"``, ``"fig6"``, ``"fig7"`` or ``"fig8"``.
    out_dir
        Folder for the Markdown, CSV and PNG files (and the ``uav_runs.json`` cache).
    runs
        Runs per cell (default 10, the paper's); ``fig6`` plots run 0 only.
    seed
        Master seed.
    variant
        ``"paper"``, ``"authors"``, or ``None`` / ``"both"`` for both AOA-family variants.
    quiet
        No progress lines on stderr.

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
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    store = _Store(out / "uav_runs.json")
    variants = _variants(variant)
    t0 = time.perf_counter()
    if name == "table6":
        files = _table6(out, store, runs, seed, variants, quiet)
    elif name in ("fig6", "fig7"):
        files = _fig6_7(name, out, store, runs, seed, variants, quiet)
    else:
        files = _fig8(out, store, runs, seed, variants, quiet)
    if not quiet:
        print(f"{name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return files
