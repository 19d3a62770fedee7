"""``pcaoa plan``: plan a UAV path, write plan.json and four pictures (SPEC §9.4)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ._args import (
    add_algorithm,
    add_evals,
    add_iterations,
    add_json,
    add_out,
    add_param,
    add_quiet,
    add_scenario,
    add_seed,
    parse_params,
    positive_float,
    positive_int,
)
from ._progress import ticker

DEFAULT_OUT = "pcaoa-out"
PLOT_HINT = 'figures and plan.html need the plot extra: pip install "pcaoa[plot]" (plan.json was written)'


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "plan",
        help="plan a UAV path over mountain terrain (default: the 'paper' preset with the corridor planner)",
        description="Plan a smooth path from start to goal above the terrain with any registered optimizer "
        "or planner, certify it densely against the exact terrain, and write plan.json, plan.html (interactive, "
        "offline), plan.png (3-D), topview.png, profile.png and convergence.png. With no arguments: the 'paper' "
        "preset, the corridor planner, seed 1.",
    )
    add_scenario(p)
    add_algorithm(p, None, help="optimizer or planner name (pcaoa list shows them; default: corridor, also "
                  "for every vehicle of a fleet)")
    add_seed(p, 1)
    add_iterations(p, "iterations (default: the algorithm's own, 500 for the AOA family)")
    add_evals(p, "budget in cost evaluations (default: none, the iterations decide)")
    p.add_argument("--control-points", "-c", type=control_points, default=None, metavar="auto|N",
                   help="interior control points: a number, or 'auto' (as many as the scenario's best corridor "
                   "needs); default: auto for corridor, 5 for the others")
    p.add_argument("--time-limit", type=positive_float, default=None, help="stop after this many seconds")
    p.add_argument("--spline", choices=("bspline", "interp"), default="bspline",
                   help="path model: clamped cubic B-spline on the control polygon (default) or an "
                   "interpolating cubic spline through the points")
    add_param(p, "variant=authors")
    add_out(p, DEFAULT_OUT, f"output directory (default: ./{DEFAULT_OUT})")
    p.add_argument("--no-plots", action="store_true", help="write plan.json only (no PNGs, no plan.html)")
    p.add_argument("--reference", action="store_true",
                   help="add the certified reference bounds and the plan's optimality gap (SPEC 9.5; cached; "
                   "10 s to a few minutes the first time per scenario)")
    p.add_argument("--export", default=None, metavar="FORMATS",
                   help="also write mission files: qgc-plan, wpl, geojson, kml (comma-separated) or all; "
                   "analytic scenarios need --origin")
    from .export import add_mission_options

    add_mission_options(p, prefix="export-")  # --altitude, --export-spacing, --origin, --end, --cruise-speed, --force
    p.add_argument("--objective", choices=("length", "time", "energy"), default="length",
                   help="what the plan minimises: length (default), or flight time / energy in the scenario's "
                   "wind (the planner's proven curve polished, kept only when proven and better)")
    p.add_argument("--no-fly", default=None, metavar="FILE.geojson",
                   help="no-fly zones: GeoJSON Polygon/MultiPolygon features (properties name, floor_m, ceiling_m "
                   "AMSL); geographic (DEM) scenarios only")
    p.add_argument("--deconfliction", choices=("negotiate", "prioritized", "none"), default=None,
                   help="fleet scenarios only: how conflicts between vehicles are resolved (default: negotiate)")
    add_json(p, "print the plan JSON to stdout")
    add_quiet(p)
    from .fleet import add_options  # --workers, --dask-scheduler, --force (fleet scenarios)

    add_options(p)
    p.set_defaults(run=run)


def control_points(text: str) -> int | str:
    """``auto`` or a positive integer (``--control-points``)."""
    if text.strip().lower() == "auto":
        return "auto"
    try:
        return positive_int(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"expected a positive integer or 'auto', got {text!r}") from None


def run(args: argparse.Namespace) -> int:
    from ..uav.safety.zones import add_zone_file
    from ..uav.scenario import load_scenario
    from ._outdir import RunFolder

    fleet = _fleet_of(args.scenario)
    if fleet is not None:
        from . import fleet as fleet_cli

        with RunFolder(args.out) as folder:  # a fleet's files go through the same staging folder
            args.stage, args.run_id = folder.stage, folder.run_id
            error = fleet_cli.run(args, *fleet)  # a refused export: raised once plan.json is in --out
            folder.commit()
        if error is not None:
            raise error
        return 0
    _refuse_fleet_only_options(args)
    scenario = add_zone_file(load_scenario(args.scenario), args.no_fly)
    params = parse_params(args.param)
    _preflight(args, scenario)
    result, doc = _plan(args, scenario, params)
    mission, error = _mission(result, scenario, args, doc)
    with RunFolder(args.out) as folder:  # files of one run only, moved into --out at the end
        doc["run_id"] = folder.run_id
        _write(args, result, doc, scenario, folder.stage, None if error is not None else mission)
        files = folder.commit()
    if error is not None:
        kept = "plan.json was" if args.no_plots else "plan.json and the figures of this run were"
        raise type(error)(f"{error} ({kept} written to {args.out}, no mission files)") from None
    _report(args, result, doc, scenario, files, mission)
    return 0


def _refuse_fleet_only_options(args: argparse.Namespace) -> None:
    """Options a one-vehicle plan would ignore are refused, naming what to drop (never silently ignored)."""
    from . import CliError

    for flag, given in (("--deconfliction", args.deconfliction is not None),
                        ("--workers", getattr(args, "workers", None) is not None),
                        ("--dask-scheduler", getattr(args, "dask_scheduler", None) is not None)):
        if given:
            raise CliError(f"{flag} applies to fleet scenarios; {args.scenario!r} has one vehicle: drop {flag}")
    if getattr(args, "force", False) and args.export is None:  # without --export the report is always written
        raise CliError("--force only applies with --export; add --export FORMATS or drop --force")


def _fleet_of(scenario: str) -> Any:
    """The fleet document of ``--scenario`` (``None``: one vehicle); a single-vehicle preset name skips the
    fleet package's import (its names and the fleet presets' are distinct: tests/test_cli_imports.py)."""
    from ..uav.presets import preset_names, real_preset_names

    if scenario in preset_names() or scenario in real_preset_names():
        return None
    from ..uav.fleet.scenario import fleet_doc_of

    return fleet_doc_of(scenario)


def _preflight(args: argparse.Namespace, scenario: Any) -> None:
    from .export import mission_kwargs

    if args.export is not None:  # refuse bad export options before planning
        from ..uav.export import preflight

        preflight(scenario, args.export, **mission_kwargs(args))
    elif args.origin is not None:
        from . import CliError

        raise CliError("--origin only applies with --export; add --export FORMATS or drop --origin")


def _plan(args: argparse.Namespace, scenario: Any, params: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    from ..uav.planner import DEFAULT_ALGORITHM, plan

    algorithm = args.algorithm or DEFAULT_ALGORITHM
    with ticker(f"planning {algorithm} on {scenario.name!r}", quiet=args.quiet):
        result = plan(scenario, algorithm, seed=args.seed, max_iter=args.iterations, max_evals=args.evals,
                      n_control=args.control_points, time_limit=args.time_limit, kind=args.spline, end=args.end,
                      objective=args.objective, **params)
    if algorithm == "corridor" and args.iterations is not None and not params.get("refine") and not args.quiet:
        print("pcaoa: warning: --iterations only bounds corridor's optional polish (-p refine=NAME, e.g. pcaoa); "
              "without it the plan is the same", file=sys.stderr)  # after planning: an error stays one line
    doc = result.to_dict()
    _voids(args, scenario, result, doc)
    if args.reference:
        from ..uav.planners.reference import attach_reference, compute_reference

        with ticker("computing the reference bounds (10 s to a few minutes the first time, cached after)",
                    quiet=args.quiet):
            attach_reference(doc, compute_reference(scenario))
    return result, doc


def _voids(args: argparse.Namespace, scenario: Any, result: Any, doc: dict[str, Any]) -> None:
    """Filled DEM voids: ``certification.voids`` / ``over_voids`` in plan.json, a warning unless exporting.

    An export states it among its own warnings (printed with them).
    """
    from ..uav.world.voids import void_statement, void_warning

    stmt = void_statement(scenario.terrain, result.path)
    if stmt is None:
        return
    cert = doc.setdefault("certification", {})
    cert["voids"] = {k: stmt[k] for k in ("count", "filled", "fill")}
    cert["over_voids"] = stmt["over_voids"]
    if args.export is None:
        print(f"pcaoa: warning: {void_warning(stmt)}", file=sys.stderr)


def _mission(result: Any, scenario: Any, args: argparse.Namespace, doc: dict[str, Any]
             ) -> tuple[Any, Exception | None]:
    """The mission as flown and its way home, into ``doc["mission"]`` (with or without ``--export``).

    Without ``--export`` the mission is only a report (built as if forced; an analytic scenario
    at a stand-in origin). With it, a refused mission is returned, to be raised once plan.json is written.
    """
    from ..uav.export import ExportError, build_mission, mission_section
    from .export import mission_kwargs

    kw = mission_kwargs(args)
    exporting = args.export is not None
    stand_in = not exporting and getattr(scenario, "geo", None) is None
    if not exporting:
        kw.update(force=True, origin=(0.0, 0.0, 0.0) if stand_in else None)
    try:
        mission = build_mission(result, return_kw={"seed": args.seed}, **kw)
    except ExportError as exc:
        doc["mission"] = {"error": str(exc)}
        return None, exc if exporting else None
    doc["mission"] = mission_section(mission, georeferenced=not stand_in)
    return mission, None


def _write(args: argparse.Namespace, result: Any, doc: dict[str, Any], scenario: Any, out: Path, mission: Any
           ) -> None:
    """Write plan.json, the figures and (with ``--export`` and a ``mission``) the mission files into ``out``."""
    from ..errors import MissingDependencyError
    from .export import print_warnings

    (out / "plan.json").write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    if not args.no_plots:
        try:  # the plot extra (matplotlib, plotly); without it plan.json is the result
            from ..viz.uav import write_plan_figures

            write_plan_figures(result, out)
            from ..viz.plan_page import write_plan_html  # one offline page of everything above (issue 16)

            write_plan_html(doc, out / "plan.html", scenario=scenario)
        except MissingDependencyError:
            print(f"pcaoa plan: {PLOT_HINT}", file=sys.stderr)
    if args.export is not None and mission is not None:
        from ..uav.export import write_mission_files

        write_mission_files(mission, out, args.export, stem="plan")
        print_warnings(mission.report)


def _report(args: argparse.Namespace, result: Any, doc: dict[str, Any], scenario: Any, files: list[Path],
            mission: Any = None) -> None:
    if args.json:
        json.dump(doc, sys.stdout)
        sys.stdout.write("\n")
        return
    if args.quiet:
        return
    print(f"{result.algorithm} on scenario {scenario.name!r} (seed {args.seed})")
    print(f"  length         {result.length:.3f}   (straight line {float(_dist(scenario)):.3f})")
    cert = result.certification
    how = (f"proven: z - terrain >= {cert.clearance_lower_bound:.3f} along the whole curve"
           if cert.proven and cert.clearance_lower_bound is not None else f"proof: {cert.status}")
    print(f"  feasible       {result.feasible}   ({how})")
    if cert.limits is not None:  # the vehicle limits' own proof (feasible needs it too)
        lim = cert.limits
        print(f"  limits proven  {cert.limits_proven}   (climb <= {lim['max_climb_deg']:.2f} deg, descent <= "
              f"{lim['max_descent_deg']:.2f} deg, turn radius >= {lim['min_turn_radius']:.4g})")
    reason = result.extra.get("reason") or (None if result.feasible else cert.reason)
    if reason:
        print(f"  reason         {reason}")
    ve = float(getattr(scenario.terrain, "vertical_error", 0.0))  # SPEC 9.10: the proof requires both
    also = f" + DEM vertical error {ve:g}" if ve else ""
    print(f"  min clearance  {result.min_clearance:.3f}   (required {scenario.clearance:g}{also})")
    stages = result.params.get("stages") if result.nfev == 0 else None
    if isinstance(stages, dict) and stages:  # a planner: stage times instead of cost evaluations
        times = ", ".join(f"{k} {v['time_s']:.2f} s" for k, v in stages.items()
                          if isinstance(v, dict) and isinstance(v.get("time_s"), int | float))
        print(f"  stages         {times}   (a planner: no cost evaluations, so no convergence figure)")
    else:
        print(f"  FEs            {result.nfev}")
    print(f"  time           {result.time_s:.2f} s")
    if result.flight is not None:
        print(f"  flight         {result.flight.summary()}   (cruise speed {_cruise(scenario):g} m/s)")
    if "gap_to_ub" in doc and doc["gap_to_ub"] is not None:
        gap, bound = 100 * doc["gap_to_ub"], 100 * doc["gap_bound"]
        print(f"  gap to ub      {gap:.3f} %   (certified gap <= {bound:.3f} %)")
    if mission is not None:  # the legs as flown and the way home (plan.json's mission section)
        from .export import leg_lines

        for line in leg_lines(mission.report, every=False):
            print(f"  {line}")
    print("  files          " + ", ".join(str(f) for f in files))


def _cruise(scenario: Any) -> float:
    from ..uav.vehicle import DEFAULT_VEHICLE

    return float((getattr(scenario, "vehicle", None) or DEFAULT_VEHICLE).cruise_speed)


def _dist(scenario: Any) -> float:
    import numpy as np

    return float(np.linalg.norm(np.asarray(scenario.goal) - np.asarray(scenario.start)))
