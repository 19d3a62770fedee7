"""``pcaoa plan --scenario FLEET``: plan, deconflict and prove a fleet (SPEC §9.9).

Called by :mod:`pcaoa.cli.plan` when the scenario is a fleet preset or a JSON file with a
``fleet`` list; writes ``plan.json`` (the fleet document), ``fleet3d.png``, ``fleet_topview.png``,
``separation.png`` and, with ``--export``, one mission file per vehicle (``plan-<id>.plan``, ...).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def run(args: argparse.Namespace, doc: dict[str, Any], base_dir: Path) -> int:
    from ..uav.fleet.plan import DEFAULT_ALGORITHM, plan_fleet
    from ..uav.fleet.scenario import fleet_from_dict
    from ._args import parse_params

    fleet = fleet_from_dict(doc, base_dir)
    params = parse_params(args.param)
    if args.iterations is not None:
        params["max_iter"] = args.iterations
    if args.time_limit is not None:
        params["time_limit"] = args.time_limit
    algorithm = args.algorithm or DEFAULT_ALGORITHM
    fp = plan_fleet(fleet, algorithm, method=args.deconfliction or "negotiate", seed=args.seed,
                    n_control=args.control_points, kind=args.spline, **params)
    out = Path(getattr(args, "stage", None) or args.out)  # pcaoa plan's staging folder (cli/_outdir.py)
    out.mkdir(parents=True, exist_ok=True)
    d = fp.to_dict()
    d["run_id"] = getattr(args, "run_id", None)
    files = [out / "plan.json"]
    files[0].write_text(json.dumps(d, indent=1) + "\n", encoding="utf-8")
    if not args.no_plots:
        from ..viz.fleet import write_fleet_figures

        files += write_fleet_figures(fp, out)
        from ..viz.plan_page import write_plan_html  # every vehicle with a time slider (issue 16)

        files.append(write_plan_html(d, out / "plan.html", scenario=fleet.world))
    if args.export:
        from ..uav.export import export_files
        from .export import mission_kwargs

        for v, vd in zip(fp.vehicles, d["fleet"], strict=True):
            sc = fleet.vehicle(v.id).scenario
            one = {"scenario": sc.name, "scenario_doc": sc.to_dict(), "path": v.trajectory.path.tolist(),
                   "feasible": v.proven, "length": vd["length"]}
            files += export_files(one, out, args.export, stem=f"plan-{v.id}", scenario=sc, **mission_kwargs(args))
    if args.json:
        json.dump(d, sys.stdout)
        sys.stdout.write("\n")
    elif not args.quiet:
        print(f"fleet {fleet.name!r}: {len(fp.vehicles)} vehicles, {algorithm} per vehicle, deconfliction "
              f"{fp.method} (seed {args.seed})")
        print(f"  {'id':8s} {'feasible':8s} {'length':>9s} {'flight s':>9s} {'delay s':>8s}  moves")
        for v in d["fleet"]:
            print(f"  {v['id']:8s} {str(v['feasible']):8s} {v['length']:9.2f} {v['flight_time_s']:9.2f} "
                  f"{v['delay_s']:8.2f}  {', '.join(v['moves']) or '-'}")
        lbt = d["lower_bound_total"]
        gap = f"   ({100 * d['gap_to_lower_bound']:.2f} % above lower_bound_total {lbt:.2f})" if lbt else ""
        print(f"  total length   {d['total_length']:.2f}{gap}")
        longest = d["longest_single_flight_s"]
        print(f"  makespan       {d['makespan_s']:.2f} s   (longest single flight {longest:.2f} s)")
        ms = d["min_separation"]
        print(f"  separation     proven >= {ms if ms is None else round(ms, 4)}   (required {d['separation']:g})")
        print(f"  feasible       {d['feasible']}" + (f"   ({d['reason']})" if d["reason"] else ""))
        print(f"  time           {d['timings']['total_s']:.2f} s")
        print("  files          " + ", ".join(str(Path(args.out) / f.name) for f in files))
    return 0
