"""Speed and outcome of the proof of feasibility (SPEC §9.7) and of the indexed threat term.

Usage::

    python benchmarks/proof_speed.py            # 7 repeats per proof
    python benchmarks/proof_speed.py --write    # also update BENCHMARKS.md (section "proof")

For each preset: the default plan (PCAOA, seed 1), then the median time of the proof of its curve
(:meth:`~pcaoa.uav.safety.validity.Validity.prove_spline`) and of its output polyline
(:meth:`~pcaoa.uav.safety.validity.Validity.prove_polyline`), the proven bound of ``z - T`` beside the
sampled minimum, and the bound the former global-slope formula gave on the same curve (the
segment bound ``(c0 + c1 - L h - |dz|) / 2`` with the terrain's global ``L``, the pre-§9.7
``clearance_lower_bound``). Last, one cost evaluation with 10,000 threat cylinders.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from speed import write_section  # noqa: E402  (same folder)


def _median_time(fn, repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def proofs(repeats: int) -> list[str]:
    from pcaoa.uav.planner import plan
    from pcaoa.uav.safety.validity import Validity, scale_of
    from pcaoa.uav.scenario import list_presets
    from pcaoa.uav.spline import smooth

    rows = ["| preset | plan proven | lifted | sampled min z - T | proven bound | former global bound | "
            "curve proof (s) | polyline proof (s) |", "|---|---|---|---:|---:|---:|---:|---:|"]
    for name in list_presets():
        p = plan(name, "pcaoa", seed=1)
        sc, v = p.scenario, Validity(p.scenario)
        sp = 0.05 * scale_of(sc)
        curve = smooth(p.control_points, sc.start, sc.goal, ds=sp)
        above = curve[:, 2] - sc.terrain.height(curve[:, 0], curve[:, 1])
        d = np.diff(curve, axis=0)
        old = float(min((0.5 * (above[:-1] + above[1:] - sc.terrain.slope_bound * np.hypot(d[:, 0], d[:, 1])
                                - np.abs(d[:, 2]))).min(), above.min()))
        t_c = _median_time(lambda: v.prove_spline(p.control_points, spacing=sp), repeats)  # noqa: B023
        t_p = _median_time(lambda: v.prove_polyline(p.path, spacing=sp), repeats)  # noqa: B023
        c = p.certification
        rows.append(f"| {name} | {c.proven} | {'lift' in p.extra} | {c.min_clearance:.3f} | "
                    f"{c.clearance_lower_bound:.3f} | {old:.3f} | {t_c:.4f} | {t_p:.4f} |")
    return rows


def threats(repeats: int) -> str:
    from pcaoa.uav.problem import UAVProblem
    from pcaoa.uav.scenario import Scenario, Threat, get_preset

    base = get_preset("paper")
    rng = np.random.default_rng(0)
    thr = tuple(Threat(float(x), float(y), 0.3, 200.0) for x, y in rng.uniform(0, 100, (10_000, 2)))
    sc = Scenario(name="thr", bounds=base.bounds, start=base.start, goal=base.goal, terrain=base.terrain, threats=thr)
    prob = UAVProblem(sc)
    X = np.tile(np.linspace([20, 20, 60], [80, 80, 70], 5).ravel(), (30, 1)) + rng.normal(0, 2, (30, 15))
    prob(X)
    one = _median_time(lambda: prob(X[:1]), repeats)
    pop = _median_time(lambda: prob(X), repeats)
    return (f"10,000 threat cylinders on `paper`: one candidate's cost {one * 1e3:.2f} ms, a population of 30 "
            f"{pop * 1e3:.1f} ms (median of {repeats}).")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--write", action="store_true", help="update BENCHMARKS.md")
    a = ap.parse_args()
    load = os.getloadavg()[0]
    text = "\n".join([f"Default plan of each preset (PCAOA, seed 1); proof times are medians of {a.repeats} "
                      f"(load average {load:.1f} on 2 cores):", "", *proofs(a.repeats), "", threats(a.repeats)])
    print(text)
    if a.write:
        write_section(text, "proof")


if __name__ == "__main__":
    main()
