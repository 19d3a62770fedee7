"""``pcaoa list``: the registered algorithms and the benchmark functions."""

from __future__ import annotations

import argparse
import json
from typing import Any


def add_parser(sub: Any) -> None:
    p = sub.add_parser("list", help="list algorithms, planners and benchmark functions",
                       description="List the registered algorithms (with a one-line description and "
                       "reference), the UAV planners and the benchmark functions.")
    p.add_argument("what", nargs="?", choices=("all", "algorithms", "functions", "planners"), default="all")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(run=run)


def _planners() -> list[dict[str, Any]]:
    from ..uav.planner import describe_planners

    return list(describe_planners())


def run(args: argparse.Namespace) -> int:
    from .. import describe_optimizers
    from ..benchmarks import function_info, list_functions

    data: dict[str, Any] = {}
    if args.what in ("all", "algorithms"):
        data["algorithms"] = describe_optimizers()
    if args.what in ("all", "planners"):
        data["planners"] = _planners()
    if args.what in ("all", "functions"):
        data["functions"] = [{"name": n, **function_info(n)} for n in list_functions()]
    if args.json:
        print(json.dumps(data, indent=2, default=str))
        return 0
    if "algorithms" in data:
        print("Algorithms (pcaoa optimize --algorithm NAME, pcaoa plan --algorithm NAME):")
        width = max(len(r["name"]) for r in data["algorithms"])
        for r in data["algorithms"]:
            extra = "  [optional extra]" if r.get("optional") else ""
            print(f"  {r['name']:<{width}}  {r['description']}{extra}")
            print(f"  {'':<{width}}  ref: {r['reference']}")
    if data.get("planners"):
        print("\nPlanners that are not optimizers (pcaoa plan --algorithm NAME):")
        width = max(len(r["name"]) for r in data["planners"])
        for r in data["planners"]:
            print(f"  {r['name']:<{width}}  {r['description']}")
            if r.get("reference"):
                print(f"  {'':<{width}}  ref: {r['reference']}")
    if "functions" in data:
        print("\nBenchmark functions (pcaoa optimize --function NAME):")
        for r in data["functions"]:
            dim = "any dim (default 30)" if r.get("scalable") else f"dim {r.get('dim')}"
            fstar = r.get("f_star")
            fs = f"f* = {fstar:.10g}" if isinstance(fstar, (int, float)) else ""
            print(f"  {r['name']:<8} {r.get('group', ''):<11} {dim:<22} {fs}")
    return 0
