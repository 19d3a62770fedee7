"""``pcaoa view``: write the interactive ``plan.html`` of an existing ``plan.json``."""

from __future__ import annotations

import argparse
from typing import Any

from ._args import add_out, add_quiet


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "view", help="write the interactive plan.html of a plan.json (one offline file)",
        description="Make plan.html from a plan.json written by pcaoa plan: 3-D terrain with the path, threats and "
        "altitude band, a top view, the altitude profile, the convergence curve and a summary; fleet plans get a "
        "time slider. One self-contained file that opens offline. The scenario is rebuilt from plan.json.")
    p.add_argument("plan", help="the plan.json file")
    add_out(p, None, "output file (default: plan.html beside plan.json)", folder=False)
    p.add_argument("--scenario", "-s", default=None,
                   help="preset name or scenario JSON file, if the one recorded in plan.json cannot be rebuilt")
    add_quiet(p, "print nothing but errors")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..viz.plan_html import load_plan_doc
    from ..viz.plan_page import write_plan_html
    from ._outdir import check_run

    src = Path(args.plan)
    doc = load_plan_doc(src)  # the validating reader of pcaoa export (uav/plan_io.py)
    check_run(src, doc)
    target = Path(args.out) if args.out is not None else src.with_name(
        "plan.html" if src.name == "plan.json" else src.stem + ".html")
    if target.resolve() == src.resolve():
        from . import CliError

        raise CliError(f"--out {target} is the plan.json itself; give another file name")
    path = write_plan_html(doc, target, scenario=args.scenario)
    if not args.quiet:
        print(path)
    return 0
