"""BENCHMARKS.md "Wind and objectives": every planner with a fixed wing, proven or refused by name.

Usage::

    PYTHONPATH=src python benchmarks/fixed_wing_planners.py [out.json]   # about 3 min

The ``paper`` preset flown by a fixed wing at 10 m/s (stall 6 m/s, bank 45°) in a 2 m/s wind
from the east: turn radius ``(10 + 2)² / (g tan 45°) = 14.68``, climb and descent at most 30°.
Every registered planner and two optimizers (60 iterations) plan it with seed 1 (the OMPL ones
with a 20 s time limit); a plan is feasible only when its curve is proven with that turn radius and those angles,
else its reason names the limit it breaks.
"""

from __future__ import annotations

import json
import sys
import time

from pcaoa.uav.planner import plan
from pcaoa.uav.planners.registry import planner_names
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import load_scenario


def main(out: str) -> None:
    doc = preset_doc("paper")
    doc["vehicle"] = {"type": "fixed_wing", "cruise_speed": 10, "stall_speed": 6, "max_bank_deg": 45}
    doc["wind"] = {"speed": 2, "from_deg": 90}
    sc = load_scenario(doc)
    rows = []
    for name in [*sorted(planner_names()), "pcaoa", "pso"]:
        c0 = time.process_time()
        p = plan(sc, name, seed=1, max_iter=60 if name in ("pcaoa", "pso", "aca") else None,
                 time_limit=20 if name.startswith("ompl") else None)
        lim = p.certification.limits or {}
        rows.append({"planner": name, "feasible": p.feasible, "length": p.length, "cpu_s": time.process_time() - c0,
                     "turn_radius_bound": lim.get("min_turn_radius"), "climb_bound_deg": lim.get("max_climb_deg"),
                     "reason": p.certification.reason})
        print(rows[-1], flush=True)
    with open(out, "w", encoding="utf-8") as f:
        json.dump({"turn_radius": sc.vehicle.min_turn_radius, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fixed_wing_planners.json")
