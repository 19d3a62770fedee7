"""BENCHMARKS.md: ``corridor`` on generated scenarios with climb / descent (and turn) limits, with and without a band.

Usage::

    PYTHONPATH=src python benchmarks/corridor_limits.py [out.json]   # about 3 minutes

Scenarios: ``random_scenario(seed)`` for seeds 1-4 in two flavours (10 peaks and clearance 0,
the CLI's default; 6 peaks and clearance 1), a vehicle with ``max_climb_deg = max_descent_deg``
of 35 or 60 degrees, optionally ``min_turn_radius = 15``, without and with ``agl_max = 40``.
Each plan is checked independently of its proof on the curve sampled every 0.01 (steepest
climb and descent, smallest three-point turn radius). The gap is to the cut lower bound
``lb1`` of the same terrain *without* the limits and the band (a valid, looser bound: the
limited feasible set is a subset), computed once per terrain (cached). Last, the real preset
``jacksboro`` (band [30, 120] m) with 20 degree limits, with a 150 m turn radius, and with 10
degrees.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import pcaoa.uav.planners.corridor  # noqa: F401  (registers the corridor planner)
from pcaoa.uav.planner import plan
from pcaoa.uav.planners.reference import compute_reference
from pcaoa.uav.random_scenarios import random_scenario
from pcaoa.uav.safety.limits import sampled_limits
from pcaoa.uav.scenario import load_scenario, scenario_from_dict
from pcaoa.uav.spline import smooth

FLAVOURS = {"p10c0": (10, 0.0), "p6c1": (6, 1.0)}


def _dense(sc, ctrl: np.ndarray) -> tuple[float, float, float]:
    return sampled_limits(smooth(np.asarray(ctrl), sc.start, sc.goal, ds=0.01))


def main(out: str) -> None:
    load0 = os.getloadavg()
    cache = Path(os.environ.get("PCAOA_REF_CACHE", "benchmarks/results/ref-cache"))
    rows = []
    for flavour, (peaks, clearance) in FLAVOURS.items():
        for seed in (1, 2, 3, 4):
            doc = random_scenario(seed, peaks=peaks, clearance=clearance)
            lb1 = compute_reference(scenario_from_dict(doc), cache_dir=cache, n_planes=30, two_planes=False).lb1
            for climb in (35.0, 60.0):
                for radius in (None, 15.0):
                    for agl in (None, 40.0):
                        d = dict(doc, vehicle={"max_climb_deg": climb, "max_descent_deg": climb,
                                               **({"min_turn_radius": radius} if radius else {})})
                        if agl is not None:
                            d["agl_max"] = agl
                        sc = scenario_from_dict(d)
                        t = time.perf_counter()
                        p = plan(sc, "corridor", seed=1)
                        wall = time.perf_counter() - t
                        up, down, r_min = _dense(sc, p.control_points)
                        ok = bool(p.feasible and up <= climb and down <= climb
                                  and (radius is None or r_min >= radius * (1 - 1e-3)))
                        rows.append({"flavour": flavour, "seed": seed, "climb": climb, "radius": radius, "agl_max": agl,
                                     "feasible": bool(p.feasible), "dense_ok": ok, "length": p.length, "lb1": lb1,
                                     "gap": (p.length - lb1) / lb1 if p.feasible else None, "wall_s": wall,
                                     "dense_climb": up, "dense_descent": down, "dense_radius": r_min,
                                     "chosen": p.params.get("chosen"), "reason": None if p.feasible
                                     else p.certification.reason})
                        print(f"{flavour} seed {seed} climb {climb:g} radius {radius} agl {agl}: "
                              f"{'feasible' if p.feasible else 'INFEASIBLE'} {p.length:.2f} "
                              f"(lb1 {lb1:.2f}) {wall:.2f} s dense {up:.1f}/{down:.1f}/{r_min:.3g}", flush=True)
    base = load_scenario("jacksboro").to_dict()  # the real preset, band [30, 120] m above ground
    lb1 = compute_reference(load_scenario("jacksboro"), cache_dir=cache).lb1
    for climb, radius in ((20.0, None), (20.0, 150.0), (10.0, None)):
        sc = scenario_from_dict(dict(base, vehicle={**(base.get("vehicle") or {}), "max_climb_deg": climb,
                                                    "max_descent_deg": climb,
                                                    **({"min_turn_radius": radius} if radius else {})}))
        t = time.perf_counter()
        p = plan(sc, "corridor", seed=1)
        wall = time.perf_counter() - t
        lim = p.certification.limits or {}
        rows.append({"flavour": "jacksboro", "seed": 1, "climb": climb, "radius": radius, "agl_max": sc.agl_max,
                     "feasible": bool(p.feasible), "length": p.length, "lb1": lb1,
                     "gap": (p.length - lb1) / lb1 if p.feasible else None, "wall_s": wall,
                     "proven_climb": lim.get("max_climb_deg"), "proven_radius": lim.get("min_turn_radius"),
                     "reason": None if p.feasible else p.certification.reason})
        print(f"jacksboro climb {climb:g} radius {radius}: {'feasible' if p.feasible else 'INFEASIBLE'} "
              f"{p.length:.1f} (lb1 {lb1:.1f}) {wall:.2f} s proven climb <= {lim.get('max_climb_deg')}", flush=True)
    rows, real = [r for r in rows if r["flavour"] != "jacksboro"], [r for r in rows if r["flavour"] == "jacksboro"]
    feas = [r for r in rows if r["feasible"]]
    summary = {"plans": len(rows), "feasible": len(feas), "dense_ok": sum(r["dense_ok"] for r in rows),
               "median_gap": statistics.median(r["gap"] for r in feas) if feas else None,
               "max_gap": max(r["gap"] for r in feas) if feas else None,
               "median_wall_s": statistics.median(r["wall_s"] for r in rows),
               "max_wall_s": max(r["wall_s"] for r in rows), "load_before": load0, "load_after": os.getloadavg()}
    print(json.dumps(summary))
    Path(out).write_text(json.dumps({"summary": summary, "rows": rows, "jacksboro": real}, indent=1))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "benchmarks/results/corridor_limits.json")
