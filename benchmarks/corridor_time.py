"""Wall and CPU time of the default planner alone (``corridor``, planning + proof, no plots).

The planner comparison (``planners.py --corridor``) runs six planners at once on a loaded
machine; this script times ``corridor`` by itself on the same 34 scenarios (the four presets and
the 30 generated ones), ``--repeats`` times each, so that its time can be read at whatever load
the machine has now (printed beside the result). Usage::

    PYTHONPATH=src python benchmarks/corridor_time.py [--repeats 3] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from planners_corridor import generated_spec  # noqa: E402

from pcaoa.uav import random_scenario, scenario_from_dict  # noqa: E402
from pcaoa.uav.planner import plan  # noqa: E402
from pcaoa.uav.scenario import get_preset  # noqa: E402

PRESETS = ("paper", "ridge", "pass", "dense")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--generated", type=int, default=30)
    ap.add_argument("--json", default=None, help="write the per-scenario times here")
    args = ap.parse_args()
    scen = [(n, get_preset(n)) for n in PRESETS]
    scen += [(f"random-{100 + k}", scenario_from_dict(random_scenario(**generated_spec(k))))
             for k in range(args.generated)]
    plan(scen[0][1], "corridor", seed=1)  # warm-up: imports and caches, not counted
    load0 = os.getloadavg()[0]
    rows = []
    for name, sc in scen:
        walls, cpus, ok, length = [], [], True, float("nan")
        for _ in range(args.repeats):
            w0, c0 = time.perf_counter(), time.process_time()
            p = plan(sc, "corridor", seed=1)
            walls.append(time.perf_counter() - w0)
            cpus.append(time.process_time() - c0)
            ok = ok and bool(p.feasible)
            length = float(p.length)
        rows.append({"scenario": name, "wall_s": statistics.median(walls), "cpu_s": statistics.median(cpus),
                     "feasible": ok, "length": length})
        print(f"{name:12s} wall {rows[-1]['wall_s']:.2f} s  cpu {rows[-1]['cpu_s']:.2f} s  proven {ok}", flush=True)
    load1 = os.getloadavg()[0]
    walls = sorted(r["wall_s"] for r in rows)
    summary = {"median_wall_s": statistics.median(walls), "worst_wall_s": walls[-1],
               "median_cpu_s": statistics.median(r["cpu_s"] for r in rows),
               "proven": sum(r["feasible"] for r in rows), "scenarios": len(rows),
               "load_before": load0, "load_after": load1, "repeats": args.repeats}
    print(json.dumps(summary))
    if args.json:
        Path(args.json).write_text(json.dumps({"summary": summary, "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
