"""``pcaoa export``: a plan.json as a mission file for QGroundControl / MAVLink autopilots / GIS (SPEC §9.6)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from . import CliError
from ._args import add_json, add_quiet


def add_mission_options(p: argparse.ArgumentParser, *, prefix: str = "") -> None:
    """The mission options shared by ``pcaoa export`` and ``pcaoa plan --export``.

    ``prefix`` names the spacing flag (``--spacing`` here, ``--export-spacing`` for ``plan``).
    """
    from ..uav.export import ALTITUDE_MODES, END_ITEMS

    p.add_argument("--altitude", choices=ALTITUDE_MODES, default="amsl",
                   help="altitude reference: amsl (frame 0, default), relative to home (frame 3), "
                   "terrain (frame 10)")
    p.add_argument(f"--{prefix}spacing", dest="spacing", type=float, default=None, metavar="METRES",
                   help="largest distance between waypoints along the path (default: path length / 40; at most "
                   "65,535 mission items)")
    p.add_argument("--origin", default=None, metavar="LAT,LON,ALT",
                   help="geographic anchor of an analytic scenario's (0, 0, 0) (x east, y north, metres)")
    p.add_argument("--end", choices=END_ITEMS, default="rtl",
                   help="after the last waypoint: rtl (default: climb to a return altitude proven clear on the "
                   "straight line home, then return to launch), return (a return path planned through the band, "
                   "flown as waypoints, then land at home), land or loiter at the goal, none")
    p.add_argument("--force", action="store_true",
                   help="write the mission even if the plan, a leg or the way home is not proven safe (warns); "
                   "pcaoa export: also overwrite an existing --out file (never the input plan or a results database)")
    p.add_argument("--cruise-speed", type=float, default=None, metavar="M/S",
                   help="speed written into the mission (default: the scenario vehicle's, else 10 m/s)")


def mission_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """:func:`pcaoa.uav.export.build_mission` keywords from the options of :func:`add_mission_options`."""
    return {"altitude": args.altitude, "spacing": args.spacing, "origin": args.origin, "end": args.end,
            "cruise_speed": args.cruise_speed, "force": args.force}


def add_parser(sub: Any) -> None:
    from ..uav.export import FIRMWARE, FORMATS, VEHICLE_TYPES

    p = sub.add_parser(
        "export",
        help="write a plan as a QGroundControl .plan, QGC WPL 110, GeoJSON or KML mission",
        description="Turn a plan.json (written by pcaoa plan) into a mission file: take-off to the first "
        "waypoint's height, waypoints along the dense path at --spacing, the way home (--end), and in .plan a "
        "geofence. Every leg, as flown in the --altitude frame, is proven against terrain + clearance, threats, "
        "the altitude band and the climb and turn limits (waypoints are inserted until all legs pass), and the "
        "table of legs gives each leg's lowest and highest height above ground and steepest climb and descent. "
        "The way home is proven too; an unsafe one is refused unless --force. DEM scenarios are "
        "georeferenced; analytic ones need --origin LAT,LON,ALT (x east, y north in metres, AMSL = z + ALT).",
    )
    p.add_argument("plan", help="plan.json written by pcaoa plan")
    p.add_argument("--format", "-f", required=True, metavar="FORMAT",
                   help=f"one of {', '.join(FORMATS)}, a comma-separated list, or all")
    add_mission_options(p)
    p.add_argument("--out", "-o", default=None, metavar="FILE",
                   help="output file (one format), folder (several), or - for standard output "
                   "(default: next to the plan, with the format's extension)")
    p.add_argument("--firmware", default="px4", help=f"qgc-plan firmwareType: {', '.join(FIRMWARE)} (default px4)")
    p.add_argument("--vehicle", default="quadrotor",
                   help=f"qgc-plan vehicleType: {', '.join(VEHICLE_TYPES)} (default quadrotor)")
    add_json(p, "print the export report (waypoints, clearances, files) as JSON")
    add_quiet(p, "print nothing but errors (and --json)")
    p.set_defaults(run=run)


#: smallest clearance (m above the terrain) not warned about on export: below it GPS and barometric altitude
#: errors (several metres), DEM errors (SRTM: about 5-10 m) and trees or buildings eat the whole margin
MIN_FLIGHT_CLEARANCE = 10.0

#: how the summary names each altitude reference
FRAME_WORDS = {"amsl": "m AMSL", "relative": "m above home", "terrain": "m above ground"}


def print_warnings(report: dict[str, Any]) -> None:
    """The mission's warnings (synthetic terrain, low clearance, legs not clear under --force), one line each."""
    for w in report.get("warnings", []):
        print(f"pcaoa: warning: {w}", file=sys.stderr)
    clearance = report.get("clearance")
    if isinstance(clearance, int | float) and clearance < MIN_FLIGHT_CLEARANCE:
        print(f"pcaoa: warning: the scenario's clearance is {clearance:g} m, below the {MIN_FLIGHT_CLEARANCE:g} m "
              "that altitude and DEM errors need in real flight; set \"clearance\" to at least "
              f"{MIN_FLIGHT_CLEARANCE:g} in the scenario and re-plan before flying it", file=sys.stderr)
    if not report.get("legs_clear", True):
        print("pcaoa: warning: some legs break a limit (terrain + clearance, threats, band, climb or turn; --force)",
              file=sys.stderr)
    ret = report.get("return")
    if ret and not ret.get("safe", True) and not any(w.startswith("unsafe return") for w in report.get("warnings", [])):
        print(f"pcaoa: warning: unsafe return: {ret.get('reason')}", file=sys.stderr)


def summary(report: dict[str, Any]) -> str:
    return (f"{report['waypoints']} waypoints ({report['inserted']} inserted for clear legs), min leg clearance "
            f"{report['min_leg_clearance']:.3f}, altitude {report['altitude']} (frame {report['frame']}), "
            f"take-off to {_takeoff(report)}, end {report['end']}, geofence "
            f"{report['fence']['circles']} circle(s)")


#: legs printed one per line by ``pcaoa export`` (beyond it, the extremes only)
MAX_LEG_LINES = 60


def _n(v: Any, fmt: str = ".1f") -> str:
    return "-" if v is None else format(v, fmt)


def leg_lines(report: dict[str, Any], *, every: bool = True) -> list[str]:
    """The legs as flown (AGL lowest / highest, sampled and proven; steepest climb / descent) and the way home.

    ``every``: one line per leg (``pcaoa export``); else the extremes only (``pcaoa plan``).
    """
    lines = []
    ext = report.get("leg_extremes")
    if ext:
        lines.append(f"legs ({ext['legs']}, {report['altitude']} frame): AGL {_n(ext['agl_min'])}..{_n(ext['agl_max'])}"
                     f" (proven {_n(ext['agl_min_bound'])}..{_n(ext['agl_max_bound'])}), steepest climb "
                     f"{_n(ext['climb_deg'])} deg, descent {_n(ext['descent_deg'])} deg (proven <= "
                     f"{_n(ext['climb_deg_bound'])} / {_n(ext['descent_deg_bound'])})")
    legs = report.get("legs") or []
    if every and legs:
        shown = legs
        if len(legs) > MAX_LEG_LINES:  # the lowest and the highest above ground, and any leg not proven
            keep = {id(r) for r in sorted(legs, key=lambda r: r["agl_min"])[:MAX_LEG_LINES // 2]}
            keep |= {id(r) for r in sorted(legs, key=lambda r: -r["agl_max"])[:MAX_LEG_LINES // 4]}
            keep |= {id(r) for r in legs if not r["proven"]}
            shown = [r for r in legs if id(r) in keep]
            lines.append(f"  ({len(shown)} of {len(legs)} legs: the lowest and highest above ground and any not "
                         "proven; every leg is in --json and plan.json's mission.legs)")
        lines.append("  leg  length_m  agl_min  agl_max  (proven min..max)  climb_deg  descent_deg  proven")
        for r in shown:
            lines.append(f"  {r['leg']:>3}  {_n(r['length_m']):>8}  {_n(r['agl_min']):>7}  {_n(r['agl_max']):>7}  "
                         f"({_n(r['agl_min_bound'])}..{_n(r['agl_max_bound'])})  {_n(r['climb_deg']):>9}  "
                         f"{_n(r['descent_deg']):>11}  {'yes' if r['proven'] else 'NO'}")
    ret = report.get("return")
    if ret:
        how = (f"climb to {ret['return_alt_amsl']:.1f} m AMSL ({_n(ret.get('rtl_alt_above_home'))} m above home: "
               "set the autopilot's RTL altitude to this), then RTL" if ret["end"] == "rtl"
               else "planned return through the band, then land at home")
        state = "proven safe" if ret["safe"] else "NOT SAFE"
        lines.append(f"return ({ret['end']}): {how}; {state}, {_return_clearance(ret)}, "
                     f"{ret['length_m']:.0f} m, {ret['time_s']:.0f} s")
        if ret.get("reason"):
            lines.append(f"  {ret['reason']}")
    return lines


def check_targets(targets: list[Path], plan_path: Path, *, explicit: bool, force: bool) -> None:
    """Refuse to overwrite the input plan.json or a results database; other files of ``--out`` only with --force.

    Files named by default (beside the plan, with the format's extension) are this plan's own missions and are
    replaced.
    """
    src = plan_path.resolve()
    for t in targets:
        if t.resolve() == src:
            raise CliError(f"--out {t} is the input plan itself; give another file name")
        if not t.is_file():
            continue
        with t.open("rb") as fh:
            head = fh.read(16)
        if head == b"SQLite format 3\x00" or t.suffix in (".sqlite", ".sqlite3", ".db"):
            raise CliError(f"--out {t} is a results database; give another file name")
        if head.lstrip()[:1] == b"{" and b'"path"' in t.read_bytes()[:4096]:
            raise CliError(f"--out {t} looks like a plan.json; give another file name")
        if explicit and not force:
            raise CliError(f"--out {t} exists; give a new file name, or add --force to overwrite it")


def _targets(args: argparse.Namespace, plan_path: Path, formats: list[str]) -> list[Path]:
    from ..uav.export import FORMATS

    if args.out is None:
        return [plan_path.with_suffix(FORMATS[f].extension) for f in formats]
    out = Path(args.out)
    if len(formats) == 1 and not out.is_dir():
        return [out]
    if out.exists() and not out.is_dir():
        raise CliError(f"--out {out} is a file; several formats need a folder")
    return [out / (plan_path.stem + FORMATS[f].extension) for f in formats]


def _takeoff(report: dict[str, Any]) -> str:
    alt = report.get("takeoff_alt")
    if alt is None:  # a report without the frame's value: the local height
        return f"z {report['takeoff_z']:.2f}"
    return f"{alt:.2f} {FRAME_WORDS.get(report['altitude'], 'm')} (local z {report['takeoff_z']:.2f})"


def run(args: argparse.Namespace) -> int:
    from ..uav.export import FIRMWARE, FORMATS, VEHICLE_TYPES, build_mission, parse_formats, read_plan, render

    plan_path = Path(args.plan)
    formats = parse_formats(args.format)  # every option checked before the plan is read
    if args.out == "-" and len(formats) != 1:
        raise CliError("--out - (standard output) takes a single --format")
    for flag, value, names in (("--firmware", args.firmware, FIRMWARE), ("--vehicle", args.vehicle, VEHICLE_TYPES)):
        if value not in names:
            raise CliError(f"{flag} {value!r} unknown: use one of {', '.join(names)}")
    targets = [] if args.out == "-" else _targets(args, plan_path, formats)
    check_targets(targets, plan_path, explicit=args.out is not None, force=args.force)
    plan = read_plan(plan_path)
    from ._outdir import check_run

    check_run(plan_path, plan)
    mission = build_mission(plan, base_dir=plan_path.parent, return_kw={"seed": plan.get("seed")},
                            **mission_kwargs(args))
    opts = {"firmware": args.firmware, "vehicle": args.vehicle}
    texts = [(f, render(mission, f, **{k: v for k, v in opts.items() if k in FORMATS[f].options}))
             for f in formats]
    rep = dict(mission.report, takeoff_alt=mission.takeoff_alt)
    print_warnings(rep)
    if args.out == "-":
        sys.stdout.write(texts[0][1])
        print(f"pcaoa export: {summary(rep)}", file=sys.stderr)
        return 0
    for (f, text), target in zip(texts, targets, strict=True):
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text, encoding="utf-8")
        if not (args.quiet or args.json):
            print(f"wrote {target} ({f})")
    if args.json:
        print(json.dumps({"files": [str(t) for t in targets], "report": rep}, default=str))
    elif not args.quiet:
        print(summary(rep))
        print("\n".join(leg_lines(rep)))
    return 0


def _return_clearance(ret: dict[str, Any]) -> str:
    """The way home's proven height above ground: of its flown legs when it has waypoints (the legs, not
    the planned curve they approximate, are what the autopilot flies), else of the straight line home."""
    legs = [r.get("agl_min_bound") for r in ret.get("legs") or [] if isinstance(r, dict)]
    legs = [x for x in legs if isinstance(x, int | float)]
    if legs:
        return f"legs above ground >= {_n(min(legs))} m (planned curve {_n(ret['clearance_lower_bound'])} m)"
    return f"clearance >= {_n(ret['clearance_lower_bound'])} m"
