"""Planners side by side: the paper's algorithms, strong baselines, OMPL and mealpy on one objective.

Usage::

    python benchmarks/planners.py                      # full: every preset, every planner, 10 seeds
    python benchmarks/planners.py --seeds 3            # quicker
    python benchmarks/planners.py my_scenario.json     # the presets plus scenario files
    python benchmarks/planners.py --smoke              # CI: 1 seed, tiny budgets, 1 scenario, < 60 s
    python benchmarks/planners.py --write              # also write the tables into BENCHMARKS.md
    python benchmarks/planners.py --corridor --write   # the default planner vs its peers (planners_corridor.py)

Every plan goes through :func:`pcaoa.uav.planner.plan`: the same B-spline path model
(5 interior control points), the same smoothing and the same dense certification
(spacing 0.05), whatever produced it. OMPL's polylines are fitted to that model
(:func:`pcaoa.uav.planners.ompl.fit_and_lift`). mealpy's ``OriginalAOA`` and
``OriginalPSO`` minimise the project's own :class:`~pcaoa.uav.problem.UAVProblem` in
their own virtual environment (``.bench-venv``: mealpy 3.0.3, numpy 1.26), run by
``benchmarks/mealpy_uav_child.py``; their best vectors are certified here, like every
other plan. Runs go one at a time (timings are not shared between processes).

Per scenario and planner: mean / median / best certified length over the feasible
runs, the feasible fraction, the gap of the median and best to the reference ``ub``
(SPEC §9.5), the median wall time and the mean FEs (objective evaluations for the
optimisers; validity-checker calls, states + segments, for OMPL). Each finished run is
appended to ``benchmarks/results/planners_runs.jsonl`` (``--fresh`` starts over), so an
interrupted run resumes where it stopped.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
VENV_PY = ROOT / ".bench-venv" / "bin" / "python"
CHILD = Path(__file__).resolve().parent / "mealpy_uav_child.py"
RESULTS = Path(__file__).resolve().parent / "results"
BENCH_MD = ROOT / "BENCHMARKS.md"
BEGIN, END = "<!-- planners:begin -->", "<!-- planners:end -->"
N_CONTROL = 5
#: a cheaper reference for the smoke run (a few seconds instead of ~20 s; ub a little looser)
SMOKE_REFERENCE = {"lattice_spacing": 4.0, "maxfev": 300, "n_routes": 1, "max_vertices": 5, "opt_step": 0.5}


@dataclass(frozen=True)
class Entry:
    """One planner configuration of the comparison."""

    label: str
    kind: str  # "plan" (pcaoa.uav.planner.plan), "mealpy" (child process), "ub" (the reference polyline itself)
    algorithm: str
    group: str  # "paper", "baseline", "reference", "ompl", "mealpy"
    params: dict[str, Any] = field(default_factory=dict)
    max_iter: int | None = None
    time_limit: float | None = None
    needs: str | None = None  # optional module this entry needs

    @property
    def budget(self) -> str:
        if self.time_limit is not None and self.max_iter is None:
            return f"{self.time_limit:g} s"
        if self.kind == "mealpy":
            return f"{self.params['epoch']} it x {self.params['pop_size']}"
        if self.group == "reference":
            return "one-off"
        return f"{self.max_iter} it" if self.max_iter is not None else "default"


#: mealpy settings: AOA as ours (mealpy refuses moa_max = 1.0, 0.999 is the closest it takes); PSO with
#: mealpy's defaults (c1 = c2 = 2.05, w = 0.4): it refuses Table 2's w = 1.2 (w must be in (0, 1))
MEALPY = {
    "mealpy-aoa": ("AOA", "OriginalAOA", {"alpha": 5, "miu": 0.499, "moa_min": 0.2, "moa_max": 0.999}),
    "mealpy-pso": ("PSO", "OriginalPSO", {}),
}


NOTES = """How to read these tables:

- **Same model, same check.** OMPL plans polylines; `planners.ompl.fit_and_lift` fits them with the 5 control
  points and raises the control points' altitudes by the smallest total lift (a linear programme) that clears the
  ground, then `plan()` certifies the spline like any other plan. OMPL plans with an extra clearance of 1 % of the
  box height (tapering to 0 at the start and goal) so the fitted spline has room; segments are checked at a spacing
  derived from the terrain's slope bound, so the polyline is safe between checks, not only at them. The certified
  spline's length differs from the polyline's by a few tenths either way (last column: the polyline's own length,
  a different path model). A longer OMPL run gives a shorter polyline but not always a shorter spline: a polyline
  that hugs the ground more closely needs more lift once smoothed (see `pass`).
- **Time.** Wall time of one `plan()` call (planner + fit + certification), runs one at a time on a 2-core machine
  that other jobs shared, so single timings are noisy; medians are reported. OMPL's Python validity checker is the
  bottleneck of the OMPL rows (a few thousand segment checks per second).
- **Paper variants.** `pcaoa (authors)` is the port of the authors' public MATLAB (SPEC §5.4); on this objective
  it almost never ends feasible (see its rows), unlike the `paper` variant; the cause is not investigated here.
- **Reproducibility.** Every row is seeded. The OMPL rows stop on the clock, so they are seeded but not
  reproducible; `plan(..., max_iter=N)` makes an OMPL run repeat exactly (same seed, same iterations, same path).
- **mealpy** runs in its own environment on the project's `UAVProblem` objective, one objective call per solution
  (its design); AOA with our settings (`moa_max` 0.999: mealpy refuses 1.0), PSO with mealpy's defaults (it
  refuses Table 2's `w = 1.2`). Its vectors are certified here exactly like ours."""


def entries(smoke: bool) -> list[Entry]:
    """The planners compared, with their budgets (``smoke``: tiny budgets)."""
    it = 5 if smoke else 500
    aca_it = 3 if smoke else 100
    ompl_times = (0.2,) if smoke else (1.0, 5.0)
    epoch = 3 if smoke else 500
    out = [
        Entry("pcaoa", "plan", "pcaoa", "paper", {"variant": "paper"}, max_iter=it),
        Entry("pcaoa (authors)", "plan", "pcaoa", "paper", {"variant": "authors"}, max_iter=it),
        Entry("aoa", "plan", "aoa", "paper", max_iter=it),
        Entry("pso", "plan", "pso", "paper", max_iter=it),
        Entry("aca", "plan", "aca", "paper", max_iter=aca_it),
        Entry("cmaes", "plan", "cmaes", "baseline", max_iter=it, needs="cma"),
        Entry("de", "plan", "de", "baseline", max_iter=it),
        Entry("reference ub polyline", "ub", "reference", "reference"),
        Entry("reference -> spline", "plan", "reference", "reference"),
    ]
    for name in ("ompl-rrtstar", "ompl-informed-rrtstar", "ompl-bitstar"):
        for t in ompl_times:
            out.append(Entry(f"{name} {t:g}s", "plan", name, "ompl", time_limit=t, needs="ompl"))
    if not smoke:  # a longer Informed RRT* run: does it reach the best own length at all, and when?
        out.append(Entry("ompl-informed-rrtstar 20s", "plan", "ompl-informed-rrtstar", "ompl", time_limit=20.0,
                         needs="ompl"))
    for label, (mod, cls, kw) in MEALPY.items():
        out.append(Entry(label, "mealpy", cls, "mealpy", {"module": mod, "kwargs": kw, "epoch": epoch,
                                                          "pop_size": 40}))
    return out


def available(e: Entry) -> str | None:
    """``None`` if the entry can run here, else why not."""
    if e.needs is not None:
        try:
            __import__(e.needs)
        except ImportError:
            extra = "ompl" if e.needs == "ompl" else "baselines"
            return f"module {e.needs!r} not installed (pip install pcaoa[{extra}])"
    if e.kind == "plan":
        from pcaoa.uav import planner as P

        names = set(P.list_planners()) if hasattr(P, "list_planners") else None
        if names is not None and e.algorithm not in names:
            return f"planner {e.algorithm!r} not registered"
    if e.kind == "mealpy" and not VENV_PY.exists():
        return f"{VENV_PY} missing (python -m venv .bench-venv && .bench-venv/bin/pip install mealpy==3.0.3 " \
               "&& .bench-venv/bin/pip install -e . --no-deps)"
    return None


# ------------------------------------------------------------------------------------------- runs
def run_plan(scenario: Any, e: Entry, seed: int) -> dict[str, Any]:
    from pcaoa.uav.planner import plan

    t0 = time.perf_counter()
    p = plan(scenario, e.algorithm, seed=seed, max_iter=e.max_iter, n_control=N_CONTROL, time_limit=e.time_limit,
             **e.params)
    wall = time.perf_counter() - t0
    rec = {"length": float(p.length), "feasible": bool(p.feasible), "time_s": wall, "nfev": int(p.nfev),
           "plan_time_s": float(getattr(p, "time_s", wall))}
    if "polyline_length" in p.params:  # OMPL: the simplified polyline before the spline fit
        rec["polyline_length"] = float(p.params["polyline_length"])
    return rec


def score_vector(scenario: Any, x: list[float]) -> dict[str, Any]:
    """Length and certification of a decision vector, exactly as plan() scores control points."""
    from pcaoa.uav.problem import UAVProblem
    from pcaoa.uav.safety.constraints import certify
    from pcaoa.uav.spline import smooth

    prob = UAVProblem(scenario, n_control=N_CONTROL)
    ctrl = prob.control_points(np.asarray(x, dtype=float))
    curve = smooth(ctrl, scenario.start, scenario.goal, ds=0.05)
    cert = certify(scenario, curve, control_points=ctrl)
    length = float(np.sum(np.linalg.norm(np.diff(curve, axis=0), axis=1)))
    return {"length": length, "feasible": bool(cert.feasible)}


def run_mealpy(scenario: Any, e: Entry, seeds: list[int]) -> list[dict[str, Any]]:
    job = {"scenario_doc": scenario.to_dict(), "n_control": N_CONTROL, "algorithm": e.algorithm,
           "module": e.params["module"], "kwargs": e.params["kwargs"], "epoch": e.params["epoch"],
           "pop_size": e.params["pop_size"], "seeds": seeds}
    out = subprocess.run([str(VENV_PY), str(CHILD)], input=json.dumps(job), capture_output=True, text=True,
                         check=True, timeout=3600)
    rows = json.loads(out.stdout.strip().splitlines()[-1])
    res = []
    for r in rows:
        t0 = time.perf_counter()
        s = score_vector(scenario, r["x"])
        res.append({**s, "time_s": r["time_s"] + (time.perf_counter() - t0), "nfev": r["nfev"], "seed": r["seed"]})
    return res


# ------------------------------------------------------------------------------------------ store
def digest(scenario: Any) -> str:
    """Short hash of the scenario document: stored runs of an edited scenario are not reused."""
    import hashlib

    return hashlib.sha1(json.dumps(scenario.to_dict(), sort_keys=True).encode()).hexdigest()[:12]


def _key(scen: str, label: str, seed: int, mode: str) -> str:
    return f"{mode}|{scen}|{label}|{seed}"


def load_runs(path: Path) -> dict[str, dict[str, Any]]:
    runs: dict[str, dict[str, Any]] = {}
    if path.exists():
        for line in path.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                runs[r["key"]] = r
    return runs


def append_run(path: Path, rec: dict[str, Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a") as fh:
        fh.write(json.dumps(rec) + "\n")


# ------------------------------------------------------------------------------------------ stats
def summarise(recs: list[dict[str, Any]], ub: float) -> dict[str, Any]:
    ok = [r for r in recs if r.get("feasible") and r.get("length") is not None]
    L = [r["length"] for r in ok]
    out: dict[str, Any] = {"n": len(recs), "n_feasible": len(ok),
                           "feasible_rate": len(ok) / len(recs) if recs else float("nan"),
                           "median_time_s": statistics.median([r["time_s"] for r in recs]) if recs else float("nan"),
                           "mean_nfev": statistics.fmean([r["nfev"] for r in recs]) if recs else float("nan")}
    poly = [r["polyline_length"] for r in recs if r.get("polyline_length") is not None]
    if poly:  # OMPL: the simplified polyline's own length, before the spline fit (runs that recorded it)
        out["median_polyline"] = statistics.median(poly)
    if L:
        out.update(mean=statistics.fmean(L), median=statistics.median(L), best=min(L))
        out["gap_median"] = (out["median"] - ub) / ub if math.isfinite(ub) else float("nan")
        out["gap_best"] = (out["best"] - ub) / ub if math.isfinite(ub) else float("nan")
    return out


def _f(v: Any, fmt: str) -> str:
    return "—" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def _pct(v: float | None) -> str:
    return "—" if v is None or not math.isfinite(v) else f"{100 * v:+.3f} %"


def table(scen: str, ref: dict[str, Any], stats: dict[str, dict[str, Any]], ents: list[Entry]) -> str:
    lines = [f"#### `{scen}`: reference lb1 = {ref['lb1']:.3f}, ub = {ref['ub']:.3f} "
             f"(bracket {100 * (ref['ub'] - ref['lb1']) / ref['lb1']:.3f} %)", "",
             "| planner | budget | feasible | mean L | median L | best L | median gap to ub | best gap to ub "
             "| median time (s) | mean FEs | OMPL polyline L (median) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for e in ents:
        s = stats.get(e.label)
        if s is None:
            continue
        if "skipped" in s:
            lines.append(f"| {e.label} | {e.budget} | skipped: {s['skipped']} | | | | | | | | |")
            continue
        gm = s.get("gap_median")
        gb = s.get("gap_best")
        lines.append(
            f"| {e.label} | {e.budget} | {s['n_feasible']}/{s['n']} | {_f(s.get('mean'), '.3f')} "
            f"| {_f(s.get('median'), '.3f')} | {_f(s.get('best'), '.3f')} "
            f"| {_pct(gm)} | {_pct(gb)} "
            f"| {_f(s['median_time_s'], '.2f')} | {_f(s['mean_nfev'], '.0f')} "
            f"| {_f(s.get('median_polyline'), '.3f')} |")
    return "\n".join(lines)


def goal_check(scen: str, stats: dict[str, dict[str, Any]], ents: list[Entry]) -> str:
    """The issue's goal, measured: best own planner within 0.1 % of ub, faster than Informed RRT*."""
    own = [e for e in ents if e.group in ("paper", "baseline")]
    cands = [(stats[e.label]["median"], e) for e in own if e.label in stats and "median" in stats[e.label]]
    if not cands:
        return f"- `{scen}`: no feasible run of the project's planners."
    meeting = [(L, e) for L, e in cands if stats[e.label]["gap_median"] <= 1e-3]
    if meeting:  # the fastest planner whose median is within 0.1 % of ub
        L, best = min(meeting, key=lambda c: stats[c[1].label]["median_time_s"])
        how = "fastest own planner within 0.1 %"
    else:
        L, best = min(cands, key=lambda c: c[0])
        how = "shortest own planner"
    s = stats[best.label]
    gap = 100 * s["gap_median"]
    verdict = "meets" if gap <= 0.1 else "misses"
    msg = (f"- `{scen}`: {how}: **{best.label}**, median {L:.3f} ({gap:+.3f} % to ub, {verdict} the "
           f"0.1 % goal), median {s['median_time_s']:.2f} s.")
    Ls, shortest = min(cands, key=lambda c: c[0])
    if shortest is not best:
        msg += (f" Shortest: {shortest.label}, median {Ls:.3f} ({100 * stats[shortest.label]['gap_median']:+.3f} %), "
                f"{stats[shortest.label]['median_time_s']:.2f} s.")
    paper = [(stats[e.label]["median"], e) for e in ents if e.group == "paper" and e.label in stats
             and "median" in stats[e.label]]
    if paper and min(paper, key=lambda c: c[0])[1] is not best:
        Lp, bp = min(paper, key=lambda c: c[0])
        msg += (f" Best of the paper's algorithms: {bp.label}, median {Lp:.3f} "
                f"({100 * stats[bp.label]['gap_median']:+.3f} %), {stats[bp.label]['median_time_s']:.2f} s.")
    rrt = [(e, stats[e.label]) for e in ents if e.algorithm == "ompl-informed-rrtstar" and e.label in stats
           and "n" in stats[e.label]]
    reached = False
    for e, r in rrt:
        if "median" not in r:
            msg += f" {e.label}: no feasible run."
        elif r["median"] <= L:
            reached = True
            if s["median_time_s"] >= r["median_time_s"]:
                msg += (f" {e.label} reaches median {r['median']:.3f} (≤ that length) in {r['median_time_s']:.2f} s:"
                        f" **OMPL is faster**.")
            else:
                msg += (f" {e.label} reaches median {r['median']:.3f} (≤ that length) within its "
                        f"{e.time_limit:g} s budget; ours needs less wall time, but OMPL's time to that length "
                        f"below its budget is not measured.")
        else:
            msg += f" {e.label} stops at median {r['median']:.3f} (> {L:.3f}) after {r['median_time_s']:.2f} s."
    budgets = [e.time_limit for e, r in rrt if e.time_limit is not None]
    if rrt and not reached and budgets:
        if s["median_time_s"] < max(budgets):
            msg += f" **Ours is faster**: Informed RRT* does not reach {L:.3f} within {max(budgets):g} s."
        else:
            msg += (f" **Not decided**: Informed RRT* does not reach {L:.3f} within {max(budgets):g} s, but ours "
                    f"needs {s['median_time_s']:.2f} s (longer OMPL runs not measured).")
    return msg


def plot(all_stats: dict[str, dict[str, dict[str, Any]]], ents: list[Entry], path: Path) -> None:
    """Median gap to ub vs median wall time, one panel per scenario, one marker per planner."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scens = list(all_stats)
    ncols = min(2, len(scens))
    nrows = -(-len(scens) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols + 2.6, 3.6 * nrows), squeeze=False)
    markers = "o s ^ v D P X * h < > p d 8 H".split()
    colors = plt.get_cmap("tab20").colors
    style = {e.label: (markers[i % len(markers)], colors[i % len(colors)]) for i, e in enumerate(ents)}
    seen: dict[str, Any] = {}
    for ax, scen in zip(axes.ravel(), scens, strict=False):
        gaps = []
        for e in ents:
            s = all_stats[scen].get(e.label)
            if not s or "median" not in s:
                continue
            m, c = style[e.label]
            g = 100 * s["gap_median"]
            gaps.append(g)
            h = ax.scatter(max(s["median_time_s"], 1e-3), g, marker=m, color=c, s=46, edgecolor="k", linewidth=0.4)
            seen.setdefault(e.label, h)
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=0.01)
        if gaps:
            ax.set_ylim(min(-0.005, min(gaps) * 1.5), max(gaps) * 2.0)
        ax.axhline(0.1, color="grey", lw=0.8, ls="--")
        ax.set_title(f"{scen} (dashed: 0.1 % goal)", fontsize=9)
        ax.set_xlabel("median wall time per plan (s)", fontsize=8)
        ax.set_ylabel("median length gap to ub (%)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes.ravel()[len(scens):]:
        ax.set_visible(False)
    right = 1 - 2.4 / (4.6 * ncols + 2.6)
    fig.tight_layout(rect=(0, 0, right, 1))
    fig.legend(list(seen.values()), list(seen), loc="center left", bbox_to_anchor=(right, 0.5), fontsize=7,
               frameon=False)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)


def write_section(text: str, path: Path = BENCH_MD, *, begin: str = BEGIN, end: str = END) -> None:
    """Replace a marked section of BENCHMARKS.md (markers appended at the end if absent)."""
    doc = path.read_text() if path.exists() else ""
    if begin not in doc or end not in doc:
        doc = doc.rstrip("\n") + ("\n\n" if doc else "") + f"{begin}\n{end}\n"
    head, rest = doc.split(begin, 1)
    _, tail = rest.split(end, 1)
    path.write_text(f"{head}{begin}\n{text.rstrip()}\n{end}{tail}")


# ------------------------------------------------------------------------------------------- main
def load_scenarios(smoke: bool, files: list[str], only: list[str] | None) -> list[tuple[str, Any]]:
    from pcaoa.uav.scenario import get_preset, list_presets, load_scenario

    names = only if only else (["paper"] if smoke else list_presets())
    out = [(n, get_preset(n)) for n in names]
    for f in files:
        sc = load_scenario(Path(f))
        out.append((f"{sc.name} ({Path(f).name})", sc))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="*", help="scenario JSON files, benchmarked after the presets")
    ap.add_argument("--smoke", action="store_true", help="1 seed, tiny budgets, the paper preset only")
    ap.add_argument("--seeds", type=int, default=None, help="number of seeds (default 10; smoke 1)")
    ap.add_argument("--scenarios", nargs="*", default=None, help="presets to run (default: all)")
    ap.add_argument("--planners", nargs="*", default=None, help="labels to run (default: all)")
    ap.add_argument("--runs-file", type=Path, default=None, help="JSON-lines store of finished runs")
    ap.add_argument("--fresh", action="store_true", help="ignore stored runs")
    ap.add_argument("--write", action="store_true", help="write the tables into BENCHMARKS.md")
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: summarise the stored runs among the requested seeds")
    ap.add_argument("--plot", type=Path, default=None, help="PNG path (default benchmarks/results/planners.png)")
    ap.add_argument("--summary", type=Path, default=None,
                    help="JSON summary path (default benchmarks/results/planners.json)")
    ap.add_argument("--corridor", action="store_true",
                    help="issue 12: corridor vs pcaoa, cmaes, de, OMPL at corridor's wall time, on the presets and "
                    "generated scenarios (5 seeds by default; see planners_corridor.py)")
    ap.add_argument("--generated", type=int, default=None, help="with --corridor: generated scenarios (default 30)")
    a = ap.parse_args(argv)
    if a.corridor:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from planners_corridor import main as corridor_main

        return corridor_main(a)

    mode = "smoke" if a.smoke else "full"
    n_seeds = a.seeds if a.seeds is not None else (1 if a.smoke else 10)
    seeds = list(range(n_seeds))
    runs_file = a.runs_file or RESULTS / f"planners_runs{'_smoke' if a.smoke else ''}.jsonl"
    if a.fresh and runs_file.exists():
        runs_file.unlink()
    stored = load_runs(runs_file)
    ents = [e for e in entries(a.smoke) if a.planners is None or e.label in a.planners]
    scens = load_scenarios(a.smoke, a.files, a.scenarios)

    from pcaoa.uav import planner as P
    from pcaoa.uav.planners.reference import compute_reference
    from pcaoa.uav.planners.reference.planner import reference_planner

    if "reference" not in P.list_planners():  # registered by planners/reference/planner.py once it does
        P.register_planner("reference", reference_planner, "certified reference ub polyline (SPEC 9.5)", "SPEC 9.5")
    if not a.report_only:  # first calls pay lazy imports (scipy's LP, OMPL, the spline code): not timed
        for e in ents:
            if e.kind == "plan" and available(e) is None and e.algorithm != "reference":
                P.plan(scens[0][1], e.algorithm, seed=0, max_iter=2, n_control=N_CONTROL, **e.params)

    all_stats: dict[str, dict[str, dict[str, Any]]] = {}
    refs: dict[str, dict[str, Any]] = {}
    t_start = time.perf_counter()
    for scen_name, sc in scens:
        tag = f"{scen_name}@{digest(sc)}"  # key of the stored runs
        ref = compute_reference(sc, **(SMOKE_REFERENCE if a.smoke else {}))
        refs[scen_name] = {"lb0": ref.lb0, "lb1": ref.lb1, "ub": ref.ub, "time_s": ref.time_s}
        print(f"[{scen_name}] reference lb1={ref.lb1:.3f} ub={ref.ub:.3f} ({ref.time_s:.1f} s)", file=sys.stderr)
        stats: dict[str, dict[str, Any]] = {}
        for e in ents:
            why = available(e)
            if why is not None:
                stats[e.label] = {"skipped": why}
                print(f"  {e.label}: skipped ({why})", file=sys.stderr)
                continue
            todo = [] if a.report_only else [s for s in seeds if _key(tag, e.label, s, mode) not in stored]
            if todo:
                try:
                    if e.kind == "mealpy":
                        new = run_mealpy(sc, e, todo)
                    elif e.kind == "ub":  # deterministic: the same record for every seed
                        new = [{"length": float(ref.ub), "feasible": bool(ref.feasible), "time_s": float(ref.time_s),
                                "nfev": 0, "seed": s} for s in todo]
                    else:
                        new = []
                        for s in todo:
                            r = run_plan(sc, e, s)
                            if e.algorithm == "reference":  # cached: report the computation's own time
                                r["time_s"] = float(ref.time_s)
                            new.append({**r, "seed": s})
                except Exception as exc:  # a failing peer is reported, not fatal
                    stats[e.label] = {"skipped": f"failed: {type(exc).__name__}: {exc}"[:200]}
                    print(f"  {e.label}: FAILED {exc!r}", file=sys.stderr)
                    continue
                for r in new:
                    rec = {"key": _key(tag, e.label, r["seed"], mode), "scenario": scen_name,
                           "label": e.label, **r}
                    stored[rec["key"]] = rec
                    append_run(runs_file, rec)
            recs = [stored[k] for k in (_key(tag, e.label, s, mode) for s in seeds) if k in stored]
            if not recs:
                stats[e.label] = {"skipped": "no stored run"}
                continue
            stats[e.label] = summarise(recs, ref.ub)
            s = stats[e.label]
            print(f"  {e.label:28s} feasible {s['n_feasible']}/{s['n']}  median {_f(s.get('median'), '.3f')}  "
                  f"time {s['median_time_s']:.2f} s", file=sys.stderr)
        all_stats[scen_name] = stats

    plot_path = a.plot or RESULTS / f"planners{'_smoke' if a.smoke else ''}.png"
    plot(all_stats, ents, plot_path)
    new_runs = "" if a.report_only else f", {time.perf_counter() - t_start:.0f} s of new runs"
    store = runs_file.relative_to(ROOT).as_posix() if runs_file.is_relative_to(ROOT) else str(runs_file)
    body = [f"### Planners side by side ({'smoke run' if a.smoke else f'{n_seeds} seeds'})", "",
            f"Generated by `python benchmarks/planners.py{' --smoke' if a.smoke else ''}"
            f"{'' if a.smoke or n_seeds == 10 else f' --seeds {n_seeds}'} --write` on "
            f"{platform.machine()} / Python {platform.python_version()} / {time.strftime('%Y-%m-%d')}{new_runs}; "
            f"every run is stored in `{store}`"
            " (the script resumes from it). Full run: `python benchmarks/planners.py --write` (10 seeds, every "
            "preset; about an hour on 2 cores).", "",
            "All plans use the same model (5 interior control points of a clamped cubic B-spline) and the same dense "
            "certification (spacing 0.05); L is the certified length, statistics over the feasible runs. "
            "Budgets: optimisers 500 iterations (the paper's protocol; population 40 for the paper's algorithms, "
            "CMA-ES and scipy's DE at their own defaults, see the FEs), ACA 100 iterations, OMPL "
            "by wall clock, mealpy 500 epochs x 40. FEs: objective evaluations; for OMPL, validity-checker calls "
            "(states + segments). The reference rows: the certified ub polyline itself (not a spline), and that "
            "polyline brought to the spline model by the reference planner through `plan()`; their time is "
            "the reference's one-off computation (then cached).", ""]
    for scen_name in all_stats:
        body.append(table(scen_name, refs[scen_name], all_stats[scen_name], ents))
        body.append("")
    body.append("**Goal check** (best own planner within 0.1 % of ub, and faster than OMPL Informed RRT* at the "
                "same length):")
    body.append("")
    checks = [goal_check(scen_name, all_stats[scen_name], ents) for scen_name in all_stats]
    body.extend(checks)
    body.append("")
    missed = [c.split("`")[1] for c in checks if "misses the 0.1 %" in c or "no feasible run" in c]
    body.append(f"**Verdict:** the 0.1 % goal is met on {len(checks) - len(missed)} of {len(checks)} scenarios"
                + (f"; **missed on {', '.join(missed)}** (numbers above)." if missed else ".")
                + (" On every scenario the planner named above is faster than Informed RRT*, which does not reach "
                   "its length within its largest budget." if all("**Ours is faster**" in c for c in checks)
                   else " Speed against Informed RRT*: see each line."))
    body.append("")
    body.append(NOTES)
    body.append("")
    try:
        rel = plot_path.relative_to(ROOT)
    except ValueError:
        rel = plot_path
    body.append(f"![median gap to ub vs median time, one marker per planner]({rel.as_posix()})")
    text = "\n".join(body)
    print(text)
    summary = a.summary or RESULTS / f"planners{'_smoke' if a.smoke else ''}.json"
    summary.parent.mkdir(parents=True, exist_ok=True)
    summary.write_text(
        json.dumps({"refs": refs, "stats": all_stats}, indent=1, default=float))
    if a.write:
        write_section(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
