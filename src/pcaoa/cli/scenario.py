"""``pcaoa scenario list | show NAME | random``: scenarios as editable JSON (SPEC §9.2)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from . import CliError
from ._args import nonnegative_int, positive_float, positive_int


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "scenario",
        help="list the scenario presets or print one as JSON",
        description="Scenarios are JSON documents (version 1). 'show' prints a preset (or validates and "
        "re-prints a file) so you can copy, edit and pass it to 'pcaoa plan --scenario FILE'.",
    )
    action = p.add_subparsers(dest="action", metavar="ACTION")
    ls = action.add_parser("list", help="list the presets")
    ls.set_defaults(run=run_list)
    show = action.add_parser("show", help="print a preset (or a validated scenario file) as JSON")
    show.add_argument("name", help="preset name or scenario JSON file")
    show.set_defaults(run=run_show)
    rnd = action.add_parser("random", help="print a random scenario (random peaks, off-diagonal start and goal)")
    rnd.add_argument("--seed", type=nonnegative_int, required=True, help="random seed")
    rnd.add_argument("--peaks", type=positive_int, default=10, help="number of random peaks, 1-500 (default: 10)")
    rnd.add_argument("--clearance", type=float, default=0.0, help="required height above the terrain (default: 0)")
    rnd.add_argument("--threats", type=nonnegative_int, default=0,
                     help="number of no-fly cylinders, 0-100 (default: 0)")
    rnd.add_argument("--size", type=float, default=100.0,
                     help="box side, x, y, z in [0, SIZE], from 1 to 1e9 (default: 100)")
    rnd.add_argument("--wall", action="store_true",
                     help="add a ridge above the box top between start and goal (no feasible path)")
    rnd.add_argument("--fleet", type=positive_int, default=None, metavar="N",
                     help="a fleet scenario of N vehicles (2-10,000) with random starts and goals in that world, "
                     "stretched sqrt(N/20) times for more than 20 (SPEC 9.9); plan it with 'pcaoa plan --scenario "
                     "FILE'")
    rnd.add_argument("--separation", type=positive_float, default=None,
                     help="with --fleet: required separation, > 0 (default: 3)")
    rnd.set_defaults(run=run_random)
    p.set_defaults(run=run_list)


def run_list(args: argparse.Namespace) -> int:
    from ..uav.fleet.presets import DEPOT_SIZES, FLEET_PRESETS
    from ..uav.presets import PRESETS, REAL_PRESETS

    for name, doc in PRESETS.items():
        print(f"{name:8s} {len(doc['terrain']['peaks']):3d} peaks  {doc.get('description', '')}")
    for name, doc in REAL_PRESETS.items():
        print(f"{name:11s} real DEM  {doc.get('description', '')}")
    for name, doc in FLEET_PRESETS.items():
        print(f"{name:11s} fleet of {len(doc['fleet'])}  {doc.get('description', '')}")
    for n in DEPOT_SIZES:  # made on first use
        print(f"{'depot-' + str(n):11s} fleet of {n}  {n} vehicles leaving 3 depots together for scattered goals")
    return 0


def run_show(args: argparse.Namespace) -> int:
    from ..uav.fleet.scenario import fleet_doc_of, fleet_from_dict
    from ..uav.scenario import load_scenario

    fleet = fleet_doc_of(args.name)
    if fleet is not None:
        print(json.dumps(fleet_from_dict(*fleet).to_dict(), indent=2))
        return 0
    print(json.dumps(load_scenario(args.name).to_dict(), indent=2))
    return 0


def run_random(args: argparse.Namespace) -> int:
    from ..uav.random_scenarios import random_scenario

    if args.separation is not None and args.fleet is None:
        raise CliError("--separation applies to a fleet scenario: add --fleet N, or drop --separation")

    doc = random_scenario(args.seed, peaks=args.peaks, clearance=args.clearance, threats=args.threats,
                          size=args.size, wall=args.wall)
    if args.fleet is not None:
        from ..uav.fleet.presets import random_fleet_scenario

        doc = random_fleet_scenario(args.seed, args.fleet, world=doc,
                                    separation=3.0 if args.separation is None else args.separation)
        from ..uav.fleet.scenario import fleet_from_dict

        fleet_from_dict(doc)  # print only what the reader accepts (e.g. a separation too small to prove)
    else:
        from ..uav.scenario import scenario_from_dict

        scenario_from_dict(doc)
    print(json.dumps(doc, indent=2))
    return 0
