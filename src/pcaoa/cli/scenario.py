"""``pcaoa scenario list | show NAME``: the built-in scenarios as editable JSON (SPEC §9.2)."""

from __future__ import annotations

import argparse
import json
from typing import Any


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
    p.set_defaults(run=run_list)


def run_list(args: argparse.Namespace) -> int:
    from ..uav.fleet.presets import FLEET_PRESETS
    from ..uav.presets import PRESETS

    for name, doc in PRESETS.items():
        print(f"{name:8s} {len(doc['terrain']['peaks']):3d} peaks  {doc.get('description', '')}")
    for name, doc in FLEET_PRESETS.items():
        print(f"{name:11s} fleet of {len(doc['fleet'])}  {doc.get('description', '')}")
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
