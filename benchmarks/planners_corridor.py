"""The default planner against its peers at the same wall time (issue 12): ``planners.py --corridor``.

Usage::

    python benchmarks/planners.py --corridor                 # 4 presets + 30 generated scenarios, 5 seeds
    python benchmarks/planners.py --corridor --generated 10  # fewer generated scenarios
    python benchmarks/planners.py --corridor --write         # also write the section into BENCHMARKS.md

For each scenario the certified lower bound ``lb1`` (SPEC §9.5, ``compute_reference``, cached) is
computed once; ``corridor`` runs first (5 seeds) and its median wall time ``T`` becomes the budget of
the others: ``pcaoa``, ``cmaes``, ``de`` (``time_limit=T``, iterations unbounded, their default 5
control points) and OMPL Informed RRT* / BIT* (``time_limit=T`` for the solve). Wall time is one
``plan()`` call: planning plus certification (no plots). A run counts as proven feasible when the
plan is feasible and, where the certification reports it, ``proven``. Runs are stored in
``benchmarks/results/planners_runs.jsonl`` (the same resumable store as the other sections, keys
prefixed ``corridor|``), so an interrupted run resumes where it stopped.
"""

from __future__ import annotations

import math
import os
import platform
import statistics
import sys
import time
from typing import Any

from planners import RESULTS, append_run, digest, load_runs, write_section

PLANNERS = ("corridor", "pcaoa", "cmaes", "de", "ompl-informed-rrtstar", "ompl-bitstar")
BEGIN, END = "<!-- corridor:begin -->", "<!-- corridor:end -->"
N_GENERATED = 30


def generated_spec(k: int) -> dict[str, Any]:
    """Options of the ``k``-th generated scenario (fixed: seeds 100..129, 6-14 peaks, 0-2 threats)."""
    return {"seed": 100 + k, "peaks": 6 + 2 * (k % 5), "threats": k % 3, "clearance": 0.0 if k % 2 == 0 else 1.0}


def scenarios(n_generated: int) -> list[Any]:
    from pcaoa.uav import random_scenario, scenario_from_dict
    from pcaoa.uav.scenario import get_preset, list_presets

    out = [get_preset(n) for n in list_presets()]
    out += [scenario_from_dict(random_scenario(**generated_spec(k))) for k in range(n_generated)]
    return out


def available(name: str) -> str | None:
    need = {"cmaes": "cma", "ompl-informed-rrtstar": "ompl", "ompl-bitstar": "ompl"}.get(name)
    if need is None:
        return None
    try:
        __import__(need)
    except ImportError:
        return f"{need} not installed"
    return None


def run_one(sc: Any, name: str, seed: int, budget: float | None) -> dict[str, Any]:
    from pcaoa.uav.planner import plan

    kw: dict[str, Any] = {}
    if name != "corridor":
        kw["time_limit"] = budget
        if not name.startswith("ompl"):
            kw["max_iter"] = 10**7  # the clock decides
    t0, c0 = time.perf_counter(), time.process_time()
    p = plan(sc, name, seed=seed, **kw)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    proven = getattr(p.certification, "proven", None)
    return {"length": float(p.length), "feasible": bool(p.feasible), "proven": None if proven is None else bool(proven),
            "time_s": wall, "cpu_s": cpu, "budget_s": budget, "n_control": int(p.control_points.shape[0]),
            "clearance_lower_bound": p.certification.clearance_lower_bound}


def ok(r: dict[str, Any]) -> bool:
    """Proven feasible (where the certification reports a proof), else feasible."""
    return bool(r["feasible"]) and r.get("proven") is not False


def _pct(v: float | None) -> str:
    return "—" if v is None or not math.isfinite(v) else f"{100 * v:.3f} %"


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    gaps = [r["gap"] for r in rows if ok(r)]
    return {"n": len(rows), "n_ok": sum(ok(r) for r in rows),
            "median_gap": statistics.median(gaps) if gaps else math.nan,
            "worst_gap": max(gaps) if gaps else math.nan,
            "median_time": statistics.median([r["time_s"] for r in rows]) if rows else math.nan,
            "median_cpu": statistics.median([r.get("cpu_s", math.nan) for r in rows]) if rows else math.nan}


def main(a: Any) -> int:
    from pcaoa.uav.planner import plan
    from pcaoa.uav.planners.reference import compute_reference

    n_seeds = a.seeds if a.seeds is not None else 5
    seeds = list(range(n_seeds))
    runs_file = a.runs_file or RESULTS / "planners_runs.jsonl"
    stored = load_runs(runs_file)
    names = [n for n in PLANNERS if a.planners is None or n in a.planners]
    scs = scenarios(a.generated if a.generated is not None else N_GENERATED)
    if a.scenarios:
        scs = [s for s in scs if s.name in a.scenarios]
    if not a.report_only:  # lazy imports and caches are paid here, not in the first timed run
        for n in names:
            if available(n) is None:
                plan(scs[0], n, seed=0, **({} if n == "corridor" else {"time_limit": 0.2}))
    per: dict[str, dict[str, list[dict[str, Any]]]] = {}
    refs: dict[str, Any] = {}
    t_start = time.perf_counter()
    for sc in scs:
        tag = f"corridor|{sc.name}@{digest(sc)}"
        ref = compute_reference(sc)
        refs[sc.name] = ref
        print(f"[{sc.name}] lb1={ref.lb1:.3f} ub={ref.ub:.3f} ({'cached' if ref.cached else f'{ref.time_s:.1f} s'})",
              file=sys.stderr, flush=True)
        per[sc.name] = {}
        budget: float | None = None
        for n in names:
            why = available(n)
            if why is not None:
                print(f"  {n}: skipped ({why})", file=sys.stderr)
                continue
            rows = []
            for s in seeds:
                key = f"{tag}|{n}|{s}"
                if key not in stored and not a.report_only:
                    rec = {"key": key, "scenario": sc.name, "label": n, "seed": s, **run_one(sc, n, s, budget)}
                    stored[key] = rec
                    append_run(runs_file, rec)
                if key in stored:
                    r = dict(stored[key])
                    r["gap"] = (r["length"] - ref.lb1) / ref.lb1 if math.isfinite(ref.lb1) else math.nan
                    r["gap_ub"] = (r["length"] - ref.ub) / ref.ub if math.isfinite(ref.ub) else math.nan
                    rows.append(r)
            if n == "corridor":
                if not rows:
                    break  # the others' budget is corridor's time
                budget = statistics.median([r["time_s"] for r in rows])
            per[sc.name][n] = rows
            s_ = summary(rows)
            print(f"  {n:22s} ok {s_['n_ok']}/{s_['n']}  median gap {_pct(s_['median_gap'])}  "
                  f"worst {_pct(s_['worst_gap'])}  time {s_['median_time']:.2f} s", file=sys.stderr, flush=True)
    text = report(per, refs, names, n_seeds, time.perf_counter() - t_start, a.report_only)
    print(text)
    if a.write:
        write_section(text, begin=BEGIN, end=END)
    return 0


def report(per: dict[str, dict[str, list[dict[str, Any]]]], refs: dict[str, Any], names: list[str], n_seeds: int,
           elapsed: float, report_only: bool) -> str:
    done = [s for s in per if per[s].get("corridor")]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    lines = ["### The default planner against its peers at the same wall time (issue 12)", "",
             f"Generated by `python benchmarks/planners.py --corridor --write` on {platform.machine()} / Python "
             f"{platform.python_version()} / {time.strftime('%Y-%m-%d')}"
             f"{'' if report_only else f', {elapsed:.0f} s of new runs'}, load average {load:.1f} at the end "
             "(a shared 2-core machine: times are inflated by other jobs); runs stored in "
             "`benchmarks/results/planners_runs.jsonl` (keys `corridor|...`, resumable).", "",
             f"Scenarios: the four presets and generated ones (`pcaoa scenario random`, seeds 100..129, 6-14 peaks, "
             f"0-2 threats, clearance 0 or 1; `benchmarks/planners_corridor.py: generated_spec`); {n_seeds} seeds "
             f"each. Finished: {len(done)} scenarios. Budget: corridor at its defaults; the others get corridor's "
             "median wall time on that scenario as `time_limit` (the optimizers with unbounded iterations and "
             "5 control points, OMPL for its solve, then the fit). Gap: `(L - lb1) / lb1` to the certified lower "
             "bound, over the proven-feasible runs. Time: one `plan()` call, planning + certification, no plots.",
             "CPU: the process's CPU time of that call (less sensitive to the machine's load than the wall time; "
             "BLAS may add threads).",
             "", "| planner | proven feasible | median gap to lb1 | worst gap to lb1 | median wall (s) "
             "| median CPU (s) |",
             "|---|---|---|---|---|---|"]
    overall: dict[str, dict[str, Any]] = {}
    for n in names:
        rows = [r for s in done for r in per[s].get(n, [])]
        if not rows:
            continue
        s_ = summary(rows)
        overall[n] = s_
        lines.append(f"| {n} | {s_['n_ok']}/{s_['n']} ({100 * s_['n_ok'] / s_['n']:.0f} %) | "
                     f"{_pct(s_['median_gap'])} | {_pct(s_['worst_gap'])} | {s_['median_time']:.2f} "
                     f"| {s_['median_cpu']:.2f} |")
    lines.append("")
    c = overall.get("corridor")
    if c:
        checks = [("proven feasible in 100 % of runs", c["n_ok"] == c["n"], f"{c['n_ok']}/{c['n']}"),
                  ("median gap <= 0.5 %", c["median_gap"] <= 0.005, _pct(c["median_gap"])),
                  ("worst gap <= 1.5 %", c["worst_gap"] <= 0.015, _pct(c["worst_gap"])),
                  ("median wall <= 1.5 s", c["median_time"] <= 1.5,
                   f"{c['median_time']:.2f} s (CPU {c['median_cpu']:.2f} s)")]
        for o in ("ompl-informed-rrtstar", "ompl-bitstar"):
            if o in overall and math.isfinite(overall[o]["median_gap"]) and c["median_gap"] > 0:
                ratio = overall[o]["median_gap"] / c["median_gap"]
                checks.append((f"median gap >= 3x smaller than {o}'s", ratio >= 3, f"{ratio:.1f}x"))
        lines.append("Goals of issue 12 for `corridor`: " + "; ".join(
            f"{what}: {val} ({'met' if met else '**not met**'})" for what, met, val in checks) + ".")
        lines.append("")
    lines += ["Per scenario (median gap to lb1 / median wall s; bracket = the reference's own `(ub - lb1) / lb1`):",
              "", "| scenario | bracket | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for s in done:
        ref = refs[s]
        cells = []
        for n in names:
            rows = per[s].get(n)
            if not rows:
                cells.append("—")
                continue
            s_ = summary(rows)
            bad = "" if s_["n_ok"] == s_["n"] else f" ({s_['n'] - s_['n_ok']} infeasible)"
            cells.append(f"{_pct(s_['median_gap'])} / {s_['median_time']:.2f}{bad}")
        lines.append(f"| `{s}` | {_pct(ref.bracket)} | " + " | ".join(cells) + " |")
    missing = [s for s in per if s not in done]
    if missing:
        lines += ["", f"Not finished: {', '.join(missing)}; rerun the command above to complete them (it resumes)."]
    return "\n".join(lines)
