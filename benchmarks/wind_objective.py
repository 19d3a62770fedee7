"""BENCHMARKS.md "Wind and objectives": flight time with ``--objective time`` against ``--objective length``.

Usage::

    PYTHONPATH=src python benchmarks/wind_objective.py [out.json] [n_seeds]   # about 4 min for 10 seeds, unloaded

Generated scenarios (:func:`pcaoa.uav.random_scenarios.random_scenario`, seeds 0..n-1, a 1000 m
box, 10 peaks, clearance 10 m) are flown by a multirotor at 15 m/s airspeed in a wind of 0, 3,
6, 9 or 12 m/s from a direction drawn per case (seeded), growing with height (layers: a quarter
of it in the lowest quarter of the box, all of it in the top quarter), so that the time
objective can trade height and heading for ground speed. The vertical rate limits are set to
the airspeed so that they never bind (time is then length over ground speed, leg by leg).
Both objectives plan with ``corridor`` (seed 1), in one run: ``objective="time"`` polishes the
planner's proven curve, which is the ``objective="length"`` plan (same seed, same curve), and
records its flight time first; every row records both flight times, whether the plan is proven
feasible, the polished plan's length and energy, and the CPU time.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time

import numpy as np

from pcaoa.uav.planner import plan
from pcaoa.uav.random_scenarios import random_scenario
from pcaoa.uav.scenario import load_scenario

WINDS = (0.0, 3.0, 6.0, 9.0, 12.0)
SIZE = 1000.0


def _doc(seed: int, speed: float, rng: np.random.Generator) -> dict:
    doc = random_scenario(seed, size=SIZE, clearance=10.0)
    doc["vehicle"] = {"cruise_speed": 15.0, "climb_rate": 15.0, "descent_rate": 15.0}
    from_deg = float(rng.uniform(0.0, 360.0))
    # the wind grows with height (a quarter of its speed in the lowest quarter of the box, all of it in the top one)
    doc["wind"] = {"layers": [{"alt": q * SIZE, "speed": speed * (q + 0.25), "from_deg": from_deg}
                              for q in (0.0, 0.25, 0.5, 0.75)]}
    return doc


def _run(sc) -> tuple[dict, dict]:
    """Both objectives from one run: ``objective="time"`` records the planner's own (length-optimised) curve's
    flight time before its polish (the same seed gives the same curve as ``objective="length"``)."""
    c0 = time.process_time()
    p = plan(sc, "corridor", seed=1, objective="time")
    cpu = time.process_time() - c0
    info = p.extra.get("objective") or {}
    b = {"time_s": p.flight.time_s, "length": p.length, "energy_wh": p.flight.energy_wh, "feasible": p.feasible,
         "cpu_s": cpu, "objective": info}
    polished = info.get("kept") == "polished"
    a = {"time_s": info.get("planner_value", p.flight.time_s), "feasible": p.feasible,
         "length": info.get("planner_length", p.length) if polished else p.length}
    return a, b


def main(out: str, n_seeds: int) -> None:
    load = os.getloadavg()
    rows = []
    for seed in range(n_seeds):
        rng = np.random.default_rng(1000 + seed)
        for speed in WINDS:
            doc = _doc(seed, speed, rng)
            sc = load_scenario(doc)
            a, b = _run(sc)
            if seed == 0:  # the claim of _run, checked: a separate objective="length" plan flies the same time
                a["separate_length_plan_time_s"] = plan(sc, "corridor", seed=1).flight.time_s
            rows.append({"seed": seed, "wind": speed, "from_deg": doc["wind"]["layers"][0]["from_deg"], "length": a,
                         "time": b,
                         "gain": (a["time_s"] - b["time_s"]) / a["time_s"]})
            print(seed, speed, f"{a['time_s']:.3f} -> {b['time_s']:.3f} s ({100 * rows[-1]['gain']:.3f} %)",
                  a["feasible"], b["feasible"], flush=True)
    both = [r for r in rows if r["length"]["feasible"] and r["time"]["feasible"]]
    gains = [r["gain"] for r in both]
    per_wind = {str(w): {"median_gain": statistics.median([r["gain"] for r in both if r["wind"] == w] or [0.0]),
                         "max_gain": max([r["gain"] for r in both if r["wind"] == w] or [0.0]),
                         "shorter": sum(r["gain"] > 1e-9 for r in both if r["wind"] == w),
                         "cases": sum(r["wind"] == w for r in both)} for w in WINDS}
    summary = {"load_before": load, "load_after": os.getloadavg(), "cases": len(rows), "both_feasible": len(both),
               "never_longer": all(g >= -1e-12 for g in gains), "shorter": sum(g > 1e-9 for g in gains),
               "median_gain": statistics.median(gains), "max_gain": max(gains), "per_wind": per_wind,
               "median_cpu_time_s": statistics.median(r["time"]["cpu_s"] for r in rows), "rows": rows}
    with open(out, "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps({k: v for k, v in summary.items() if k != "rows"}, indent=1))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "wind_objective.json", int(sys.argv[2]) if len(sys.argv) > 2 else 10)
