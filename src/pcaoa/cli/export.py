"""``pcaoa export``: a plan.json as a mission file for QGroundControl / MAVLink autopilots / GIS (SPEC §9.6)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from . import CliError
from ._args import add_json, add_quiet


def add_parser(sub: Any) -> None:
    from ..uav.export import ALTITUDE_MODES, FIRMWARE, FORMATS, VEHICLE

    p = sub.add_parser(
        "export",
        help="write a plan as a QGroundControl .plan, QGC WPL 110, GeoJSON or KML mission",
        description="Turn a plan.json (written by pcaoa plan) into a mission file. Waypoints follow the dense "
        "path at --spacing; every straight leg between waypoints is checked densely against terrain + "
        "clearance, and waypoints are inserted until all legs are clear. DEM scenarios are georeferenced; "
        "analytic ones need --origin LAT,LON,ALT (x east, y north in metres, AMSL = z + ALT).",
    )
    p.add_argument("plan", help="plan.json written by pcaoa plan")
    p.add_argument("--format", "-f", required=True, metavar="FORMAT",
                   help=f"one of {', '.join(FORMATS)}, a comma-separated list, or all")
    p.add_argument("--altitude", choices=ALTITUDE_MODES, default="amsl",
                   help="altitude reference: amsl (frame 0, default), relative to home (frame 3), "
                   "terrain (frame 10)")
    p.add_argument("--spacing", type=float, default=None, metavar="METRES",
                   help="largest distance between waypoints along the path (default: path length / 40)")
    p.add_argument("--origin", default=None, metavar="LAT,LON,ALT",
                   help="geographic anchor of an analytic scenario's (0, 0, 0)")
    p.add_argument("--out", "-o", default=None, metavar="FILE",
                   help="output file (one format), folder (several), or - for standard output "
                   "(default: next to the plan, with the format's extension)")
    p.add_argument("--firmware", default="px4", help=f"qgc-plan firmwareType: {', '.join(FIRMWARE)} (default px4)")
    p.add_argument("--vehicle", default="quadrotor",
                   help=f"qgc-plan vehicleType: {', '.join(VEHICLE)} (default quadrotor)")
    p.add_argument("--force", action="store_true", help="export even if the plan or a leg is not clear")
    add_json(p, "print the export report (waypoints, clearances, files) as JSON")
    add_quiet(p, "print nothing but errors (and --json)")
    p.set_defaults(run=run)


def _read_plan(path: Path) -> dict[str, Any]:
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise CliError(f"{path} is not JSON ({exc}); give a plan.json written by pcaoa plan") from None
    if not isinstance(doc, dict) or "path" not in doc:
        raise CliError(f"{path} is not a plan (no 'path'); give a plan.json written by pcaoa plan")
    return doc


def run(args: argparse.Namespace) -> int:
    from ..uav.export import FIRMWARE, FORMATS, VEHICLE, build_mission, parse_formats, render

    plan_path = Path(args.plan)
    formats = parse_formats(args.format)  # every option checked before the plan is read
    if args.out == "-" and len(formats) != 1:
        raise CliError("--out - (standard output) takes a single --format")
    if args.firmware not in FIRMWARE or args.vehicle not in VEHICLE:
        bad, names = ("--firmware", FIRMWARE) if args.firmware not in FIRMWARE else ("--vehicle", VEHICLE)
        raise CliError(f"{bad} must be one of {', '.join(names)}")
    plan = _read_plan(plan_path)
    mission = build_mission(plan, altitude=args.altitude, spacing=args.spacing, origin=args.origin,
                            force=args.force, base_dir=plan_path.parent)
    opts = {"firmware": args.firmware, "vehicle": args.vehicle}
    rep = mission.report
    summary = (f"{rep['waypoints']} waypoints ({rep['inserted']} inserted for clear legs), min leg clearance "
               f"{rep['min_leg_clearance']:.3f}, altitude {rep['altitude']} (frame {rep['frame']})")
    if args.out == "-":
        sys.stdout.write(render(mission, formats[0], **(opts if formats[0] == "qgc-plan" else {})))
        print(f"pcaoa export: {summary}", file=sys.stderr)
        return 0
    if args.out is None:
        targets = [plan_path.with_suffix(FORMATS[f]) for f in formats]
    elif len(formats) == 1 and not Path(args.out).is_dir():
        targets = [Path(args.out)]
    else:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        targets = [out / (plan_path.stem + FORMATS[f]) for f in formats]
    for f, target in zip(formats, targets, strict=True):
        target.write_text(render(mission, f, **(opts if f == "qgc-plan" else {})), encoding="utf-8")
        if not (args.quiet or args.json):
            print(f"wrote {target} ({f})")
    if args.json:
        print(json.dumps({"files": [str(t) for t in targets], "report": rep}, default=str))
    elif not args.quiet:
        print(summary)
    if not rep["legs_clear"]:
        print("warning: some legs are NOT clear of terrain + clearance (--force)", file=sys.stderr)
    return 0
