"""BENCHMARKS.md: corridor on the real preset 'jacksboro' with the band [30, 120] m: wall time and gap to lb1.

Usage::

    PYTHONPATH=src python benchmarks/real_preset_band.py [out.json]   # about 40 s

The reference (lb1, ub) is computed once without the cache, then ``corridor`` runs with seeds
1-7 and ``terrain-follow`` once; every row records the wall time, the length, whether the
curve is proven (band included), the gaps to lb1 and ub, and the flight time and energy.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time

from pcaoa.uav.planner import plan
from pcaoa.uav.planners.reference import compute_reference
from pcaoa.uav.scenario import load_scenario


def main(out: str) -> None:
    sc = load_scenario("jacksboro")
    load = os.getloadavg()
    t = time.perf_counter()
    ref = compute_reference(sc, use_cache=False)
    t_ref = time.perf_counter() - t
    rows = []
    for alg, seeds in (("corridor", range(1, 8)), ("terrain-follow", [1])):
        for seed in seeds:
            t = time.perf_counter()
            p = plan(sc, alg, seed=seed)
            dt = time.perf_counter() - t
            c = p.certification
            rows.append({"alg": alg, "seed": seed, "wall_s": dt, "length": p.length, "proven": c.proven,
                         "agl_lower": c.lower_bounds.get("agl"), "clear_lb": c.clearance_lower_bound,
                         "n_control": p.problem["n_control"], "flight": p.flight.to_dict() if p.flight else None,
                         "gap_lb1": (p.length - ref.lb1) / ref.lb1, "gap_ub": (p.length - ref.ub) / ref.ub})
            print(rows[-1], flush=True)
    cor = [r for r in rows if r["alg"] == "corridor"]
    summary = {"load_before": load, "load_after": os.getloadavg(),
               "ref": {"lb0": ref.lb0, "lb1": ref.lb1, "ub": ref.ub, "time_s": t_ref},
               "corridor_median_wall_s": statistics.median(r["wall_s"] for r in cor),
               "corridor_median_length": statistics.median(r["length"] for r in cor),
               "corridor_median_gap_lb1": statistics.median(r["gap_lb1"] for r in cor),
               "corridor_proven": sum(r["proven"] for r in cor), "runs": len(cor), "rows": rows}
    with open(out, "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps({k: v for k, v in summary.items() if k != "rows"}, indent=1))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "real_preset_band.json")
