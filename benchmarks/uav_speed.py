"""UAV planning speed: batched path evaluation, the default plan, and the reference.

Usage::

    python benchmarks/uav_speed.py            # full: 7 repeats, 10 plan seeds
    python benchmarks/uav_speed.py --quick    # fewer repeats
    python benchmarks/uav_speed.py --write    # also update BENCHMARKS.md

Measures, on the ``paper`` preset with 5 control points and ``ds = 0.5``:

1. candidate paths scored per second by ``UAVProblem`` in batches of 40 and 400, for
   uniformly random control points (long, wiggly paths: many samples each) and for
   control points near a good path (the paths an optimizer evaluates late in a run);
2. ``plan()`` with the default PCAOA (500 iterations) over several seeds: median wall
   time, mean length and feasibility rate;
3. ``compute_reference`` on the preset without its cache: wall time and the bracket
   ``(ub - lb1) / lb1``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from speed import write_section  # noqa: E402  (same folder)


def paths_per_second(repeats: int) -> list[tuple[str, int, float]]:
    from pcaoa.uav.planner import plan
    from pcaoa.uav.problem import UAVProblem

    prob = UAVProblem("paper", n_control=5)
    good = plan("paper", "pcaoa", seed=1).control_points.reshape(-1)
    rng = np.random.default_rng(0)
    rows = []
    for label, make in (
        ("uniform random control points", lambda n: rng.uniform(prob.lower, prob.upper, (n, prob.dim))),
        ("near a good path (sigma 2)", lambda n: np.clip(good + rng.normal(0, 2, (n, prob.dim)),
                                                         prob.lower, prob.upper)),
    ):
        for batch in (40, 400):
            X = make(batch)
            prob.evaluate(X)  # warm caches (basis matrices)
            rates = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                prob.evaluate(X)
                rates.append(batch / (time.perf_counter() - t0))
            rows.append((label, batch, statistics.median(rates)))
    return rows


def default_plan(seeds: int) -> dict[str, float]:
    from pcaoa.uav.planner import plan

    times, lengths, feas = [], [], []
    for s in range(1, seeds + 1):
        t0 = time.perf_counter()
        p = plan("paper", "pcaoa", seed=s)
        times.append(time.perf_counter() - t0)
        lengths.append(p.length)
        feas.append(p.feasible)
    return {"median_s": statistics.median(times), "mean_length": float(np.mean(lengths)),
            "feasible": float(np.mean(feas)), "seeds": seeds}


def reference_time() -> dict[str, float]:
    from pcaoa.uav.planners.reference import compute_reference
    from pcaoa.uav.scenario import get_preset

    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        ref = compute_reference(get_preset("paper"), cache_dir=cache)
        wall = time.perf_counter() - t0
    return {"time_s": wall, "lb0": ref.lb0, "lb1": ref.lb1, "ub": ref.ub,
            "bracket": (ref.ub - ref.lb1) / ref.lb1}


def render(pps: list, pl: dict, ref: dict, repeats: int) -> str:
    lines = [f"`paper` preset, 5 control points, ds = 0.5 (median of {repeats} repeats):", "",
             "| candidates | batch | paths / s |", "|---|---:|---:|"]
    lines += [f"| {label} | {batch} | {rate:,.0f} |" for label, batch, rate in pps]
    lines += ["", f"Default `plan()` (PCAOA, 500 iterations, 6,254 FEs), {pl['seeds']} seeds: median wall time "
              f"**{pl['median_s']:.2f} s** (planning + dense certification, no plots), mean length "
              f"{pl['mean_length']:.3f}, feasible {100 * pl['feasible']:.0f} %.", "",
              f"`compute_reference` on `paper` (no cache): **{ref['time_s']:.1f} s**; lb0 = {ref['lb0']:.3f}, "
              f"lb1 = {ref['lb1']:.3f}, ub = {ref['ub']:.3f}, bracket (ub - lb1) / lb1 = "
              f"{100 * ref['bracket']:.4f} %."]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--write", action="store_true", help="update BENCHMARKS.md")
    args = ap.parse_args()
    repeats, seeds = (3, 3) if args.quick else (7, 10)
    text = render(paths_per_second(repeats), default_plan(seeds), reference_time(), repeats)
    print(text)
    if args.write:
        write_section(text, tag="uav-speed")


if __name__ == "__main__":
    main()
