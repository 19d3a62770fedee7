"""``pcaoa plan --scenario FLEET``: plan, deconflict and prove a fleet (SPEC §9.9).

Called by :mod:`pcaoa.cli.plan` when the scenario is a fleet preset or a JSON file with a
``fleet`` list; writes ``plan.json`` (the fleet document), ``fleet3d.png``, ``fleet_topview.png``,
``separation.png`` and, with ``--export``, one mission file per vehicle (``plan-<id>.plan``, ...)
flown as planned (speeds, start times; :mod:`pcaoa.uav.export.fleet`).

Every option is checked before any vehicle is planned: ``--export`` (formats, ``--origin``,
spacing, for every vehicle), ``--origin`` without ``--export`` (refused), ``--evals`` with a
planner that takes none (refused; honoured by optimizers). ``--reference`` makes the vehicles'
lower bounds ``lb1`` of the reference (cached, slow the first time) instead of the fast cut
bound. An unproven fleet is never exported: plan.json is written, then exit code 2 and no
mission file (``--force`` exports it anyway, saying so). Progress lines go to stderr (also when
it is not a terminal) unless ``--quiet`` or ``--json``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ..errors import PcaoaError
from . import CliError


def add_options(p: argparse.ArgumentParser) -> None:
    """The fleet options of ``pcaoa plan``: ``--workers``, ``--dask-scheduler`` and ``--force`` (if absent)."""
    from ._args import dask_address, positive_int

    p.add_argument("--workers", type=positive_int, default=None,
                   help="fleet scenarios: plan the vehicles on this many local processes (default: in this one)")
    p.add_argument("--dask-scheduler", default=None, metavar="ADDR", type=dask_address,
                   help="fleet scenarios: plan the vehicles on a running Dask cluster (tcp://HOST:PORT); same "
                   "results as a local run")
    if "--force" not in p._option_string_actions:  # the single-plan export may define it too
        p.add_argument("--force", action="store_true",
                       help="with --export: write the missions even if the plan (or the fleet's separation) is "
                       "not proven")


def _check(args: argparse.Namespace, fleet: Any, algorithm: str) -> None:
    """Refuse or honour every option before any vehicle is planned."""
    from ..uav.planner import planner_names

    if args.export is not None:
        from ..uav.export import preflight
        from .export import mission_kwargs

        for v in fleet.vehicles:
            preflight(v.scenario, args.export, **mission_kwargs(args))
    elif args.origin is not None:
        raise CliError("--origin only applies with --export; add --export FORMATS or drop --origin")
    if getattr(args, "evals", None) is not None and algorithm in planner_names():
        raise CliError(f"--evals applies to optimizers; planner {algorithm!r} takes --iterations / --time-limit "
                       "(drop --evals, or pick an optimizer with --algorithm)")
    if getattr(args, "force", False) and args.export is None:
        raise CliError("--force only applies with --export; add --export FORMATS or drop --force")


def run(args: argparse.Namespace, doc: dict[str, Any], base_dir: Path) -> PcaoaError | None:
    """Plan the fleet into ``args.stage`` (or ``--out``); returns the refusal of ``--export``, if any.

    The caller moves the staged files into ``--out`` and then raises that error (exit code 2), so
    plan.json and the figures are kept while no mission file is written.
    """
    from ..uav.fleet.plan import DEFAULT_ALGORITHM, plan_fleet
    from ..uav.fleet.scenario import fleet_from_dict
    from ._args import parse_params

    fleet = fleet_from_dict(doc, base_dir)
    algorithm = args.algorithm or DEFAULT_ALGORITHM
    _check(args, fleet, algorithm)
    params = parse_params(args.param)
    if args.iterations is not None:
        params["max_iter"] = args.iterations
    if args.time_limit is not None:
        params["time_limit"] = args.time_limit
    if getattr(args, "evals", None) is not None:
        params["max_evals"] = args.evals
    quiet = args.quiet or args.json

    def say(line: str) -> None:
        if not quiet:
            print(f"pcaoa plan: {line}", file=sys.stderr, flush=True)

    fp = plan_fleet(fleet, algorithm, method=args.deconfliction or "negotiate", seed=args.seed,
                    n_control=args.control_points, kind=args.spline, bounds="reference" if args.reference else "cut",
                    workers=getattr(args, "workers", None), dask_scheduler=getattr(args, "dask_scheduler", None),
                    progress=say, end=getattr(args, "end", None) or "rtl", **params)
    out = Path(getattr(args, "stage", None) or args.out)  # pcaoa plan's staging folder (cli/_outdir.py)
    out.mkdir(parents=True, exist_ok=True)
    d = fp.to_dict()
    d["run_id"] = getattr(args, "run_id", None)
    files = [out / "plan.json"]
    files[0].write_text(json.dumps(d, indent=1) + "\n", encoding="utf-8")  # kept whatever the export does
    if not args.no_plots:
        from ..viz.fleet import write_fleet_figures

        files += write_fleet_figures(fp, out)
        from ..viz.plan_page import write_plan_html  # every vehicle with a time slider (issue 16)

        files.append(write_plan_html(d, out / "plan.html", scenario=fleet.world))
    if args.export:
        try:
            files += _export(args, fp, d, out, say)
        except PcaoaError as exc:
            return exc
        files[0].write_text(json.dumps(d, indent=1) + "\n", encoding="utf-8")  # with the export's report
    if args.json:
        json.dump(d, sys.stdout)
        sys.stdout.write("\n")
    elif not args.quiet:
        _print(fleet, fp, d, algorithm, args.seed, [Path(args.out) / f.name for f in files])
    return None


def _export(args: argparse.Namespace, fp: Any, d: dict[str, Any], out: Path, say: Any) -> list[Path]:
    """The missions as flown (or exit 2 and none): :func:`pcaoa.uav.export.fleet.export_fleet`."""
    from ..uav.export.fleet import export_fleet
    from .export import mission_kwargs

    force = bool(getattr(args, "force", False))
    if not fp.feasible and not force:
        raise CliError(f"the fleet plan is not proven ({fp.reason()}); plan.json was written to {args.out}, no "
                       "mission file: re-plan, or export anyway with --force")
    say(f"exporting {len(fp.vehicles)} missions as flown and proving their separation again")
    kw = {k: v for k, v in mission_kwargs(args).items() if k != "force"}
    ex = export_fleet(fp, out, args.export, force=force, **kw)
    d["export"] = ex.report
    for v in d["fleet"]:
        v["start_time_s"] = ex.report["vehicles"][v["id"]]["start_time_s"]
    if ex.report["forced"]:
        print("pcaoa: warning: --force: the fleet's missions are written although its separation or feasibility "
              "is not proven", file=sys.stderr)
    if ex.missions and next(iter(ex.missions.values())).synthetic:
        print(f"pcaoa: warning: {next(iter(ex.missions.values())).report['warnings'][0]}", file=sys.stderr)
    return ex.files


def _print(fleet: Any, fp: Any, d: dict[str, Any], algorithm: str, seed: Any, files: list[Path]) -> None:
    print(f"fleet {fleet.name!r}: {len(fp.vehicles)} vehicles, {algorithm} per vehicle, deconfliction "
          f"{fp.method} (seed {seed})")
    print(f"  {'id':8s} {'feasible':8s} {'length':>9s} {'flight s':>9s} {'delay s':>8s}  moves")
    for v in d["fleet"]:
        print(f"  {v['id']:8s} {str(v['feasible']):8s} {v['length']:9.2f} {v['flight_time_s']:9.2f} "
              f"{v['delay_s']:8.2f}  {', '.join(v['moves']) or '-'}")
    lbt = d["lower_bound_total"]
    gap = (f"   ({100 * d['gap_to_lower_bound']:.2f} % above lower_bound_total {lbt:.2f}, "
           f"{d['lower_bound_kind']} bounds)" if lbt else "")
    print(f"  total length   {d['total_length']:.2f}{gap}")
    longest = d["longest_single_flight_s"]
    print(f"  makespan       {d['makespan_s']:.2f} s   (longest single flight {longest:.2f} s)")
    ms = d["min_separation"]
    print(f"  separation     proven >= {ms if ms is None else round(ms, 4)}   (required {d['separation']:g})")
    if "export" in d:
        e = d["export"]
        print(f"  as exported    separation proven {e['separation_proven']} >= {e['min_separation']}, timing within "
              f"{e['max_timing_error_s']:.3g} s")
    print(f"  feasible       {d['feasible']}" + (f"   ({d['reason']})" if d["reason"] else ""))
    print(f"  time           {d['timings']['total_s']:.2f} s")
    print("  files          " + ", ".join(str(f) for f in files))
