"""Fleet deconfliction methods side by side on the crossing presets (SPEC §9.9, issue 15).

Usage::

    python benchmarks/fleet_deconfliction.py run [--sizes 4 8 16] [--seeds 10]   # resumable
    python benchmarks/fleet_deconfliction.py report                                # Markdown tables

Instances: the ``crossing`` preset with ``n`` vehicles (``crossing_doc(n)``: everyone leaves at
t = 0 from equal distances to the one gap), as ``seed 0``, and seeds 1..S, the same preset with each
vehicle's departure drawn uniformly in [0, 0.5] s (``numpy.random.default_rng(seed)``). The single
plans do not depend on the departures, so for one size they are made once per seed and given to
both methods (``plan_fleet(..., singles=...)``); the time of each row is that planning time plus
the method's own deconfliction and proofs, so both methods are charged the same planning.
Rows go to ``benchmarks/results/fleet_runs.jsonl`` as they finish; ``run`` skips rows already there.
Each row records ``uptime``'s 1-minute load.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from pcaoa.uav.fleet.plan import plan_fleet  # noqa: E402
from pcaoa.uav.fleet.presets import crossing_doc  # noqa: E402
from pcaoa.uav.fleet.scenario import fleet_from_dict  # noqa: E402

OUT = ROOT / "benchmarks" / "results"
LOG = OUT / "fleet_runs.jsonl"
METHODS = ("prioritized", "negotiate")


def instance(n: int, seed: int) -> dict[str, Any]:
    doc = crossing_doc(n)
    if seed:
        rng = np.random.default_rng(seed)
        for v in doc["fleet"]:
            v["departure_s"] = round(float(rng.uniform(0.0, 0.5)), 3)
        doc["name"] += f"-jitter{seed}"
    return doc


def _row(fp: Any, n: int, seed: int, plan_s: float) -> dict[str, Any]:
    d = fp.to_dict()
    t = d["timings"]
    return {"n": n, "seed": seed, "method": d["method"], "feasible": d["feasible"],
            "separation_proven": d["separation_proven"], "all_own_proven": all(v["feasible"] for v in d["fleet"]),
            "min_separation": d["min_separation"], "separation": d["separation"],
            "total_length": d["total_length"], "lower_bound_total": d["lower_bound_total"],
            "gap_pct": 100 * d["gap_to_lower_bound"], "makespan_s": d["makespan_s"],
            "longest_single_flight_s": d["longest_single_flight_s"],
            "makespan_ratio": d["makespan_s"] / d["longest_single_flight_s"], "total_delay_s": d["total_delay_s"],
            "plan_s": plan_s, "deconfliction_s": t["deconfliction_s"], "proofs_s": t["proofs_s"],
            "time_s": plan_s + t["deconfliction_s"] + t["proofs_s"], "load": os.getloadavg()[0]}


def run(sizes: list[int], seeds: int) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    log = LOG
    done = set()
    if log.is_file():
        for line in log.read_text().splitlines():
            r = json.loads(line)
            done.add((r["n"], r["seed"], r["method"]))
    for n in sizes:
        for seed in range(seeds + 1):
            todo = [m for m in METHODS if (n, seed, m) not in done]
            if not todo:
                continue
            fleet = fleet_from_dict(instance(n, seed))
            # the planner and bounds of the "Fleets" section (the fleet defaults are now corridor and cut bounds)
            first = plan_fleet(fleet, "reference", method="none", seed=seed, bounds="reference")  # caches lb1
            plan_s = first.timings["single_plans_s"]
            for m in todo:
                fp = plan_fleet(fleet, "reference", method=m, seed=seed, singles=first.singles, bounds="reference")
                row = _row(fp, n, seed, plan_s)
                with log.open("a") as fh:
                    fh.write(json.dumps(row) + "\n")
                print(f"n={n} seed={seed} {m}: feasible {row['feasible']}, gap {row['gap_pct']:.2f} %, makespan x"
                      f"{row['makespan_ratio']:.3f}, {row['time_s']:.2f} s (load {row['load']:.1f})", flush=True)


def _med(rows: list[dict[str, Any]], key: str) -> float:
    return statistics.median(r[key] for r in rows)


def report() -> str:
    rows = [json.loads(line) for line in LOG.read_text().splitlines()]
    out = ["| vehicles | method | instances | feasible | min sep. (proven) | gap to lower_bound_total % "
           "(median / worst) | makespan / longest single (median / worst) | total delay s (median) | "
           "time s (median / worst) | of which planning s | load |",
           "|---:|---|---:|---:|---:|---|---|---:|---|---:|---:|"]
    for n in sorted({r["n"] for r in rows}):
        for m in METHODS:
            rs = [r for r in rows if r["n"] == n and r["method"] == m]
            if not rs:
                continue
            ok = sum(r["feasible"] for r in rs)
            out.append(
                f"| {n} | {m} | {len(rs)} | {ok}/{len(rs)} | {min(r['min_separation'] or 0 for r in rs):.3f} "
                f"(req. {rs[0]['separation']:g}) | {_med(rs, 'gap_pct'):.2f} / {max(r['gap_pct'] for r in rs):.2f} | "
                f"{_med(rs, 'makespan_ratio'):.3f} / {max(r['makespan_ratio'] for r in rs):.3f} | "
                f"{_med(rs, 'total_delay_s'):.2f} | {_med(rs, 'time_s'):.2f} / {max(r['time_s'] for r in rs):.2f} | "
                f"{_med(rs, 'plan_s'):.2f} | {_med(rs, 'load'):.1f} |")
    out.append("")
    out.append("Preset itself (seed 0, all departures at t = 0):")
    out.append("")
    out.append("| vehicles | method | feasible | min sep. | gap % | makespan / longest single | delay s | time s |")
    out.append("|---:|---|---:|---:|---:|---:|---:|---:|")
    for r in sorted((r for r in rows if r["seed"] == 0), key=lambda r: (r["n"], r["method"])):
        out.append(f"| {r['n']} | {r['method']} | {r['feasible']} | {r['min_separation']:.3f} | {r['gap_pct']:.2f} | "
                   f"{r['makespan_ratio']:.3f} | {r['total_delay_s']:.2f} | {r['time_s']:.2f} |")
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--sizes", type=int, nargs="+", default=[4, 8, 16])
    r.add_argument("--seeds", type=int, default=10)
    sub.add_parser("report")
    args = ap.parse_args()
    if args.cmd == "run":
        run(args.sizes, args.seeds)
    else:
        print(report())


if __name__ == "__main__":
    main()
