"""``pcaoa reproduce``: regenerate one of the paper's tables or figures with its settings."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..experiments.reproduce import ALL_TARGETS, TARGETS, UAV_TARGETS, command_line, reproduce
from ._args import add_out, add_quiet, add_seed, dask_address, positive_int


def add_parser(sub: Any) -> None:
    lines = [f"  {n:<7} {t.title}" for n, t in TARGETS.items()]
    lines += [f"  {n:<7} UAV path planning (pcaoa.uav)" for n in UAV_TARGETS]
    p = sub.add_parser(
        "reproduce", help="regenerate a table or figure of the paper with its exact settings",
        description="Regenerate a table or figure of the seed paper with its settings (500 iterations, "
        "population 40, 30 runs; Table 6: 10 runs). Results are stored as each run finishes in OUT/runs.sqlite; "
        "running the same command again resumes. table3, table4, fig4 and fig5 share results/aoa-family; "
        "the UAV targets share results/uav.",
        epilog="targets:\n" + "\n".join(lines), formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("target", choices=ALL_TARGETS, metavar="TARGET", help="what to regenerate (see below)")
    p.add_argument("--runs", type=positive_int, default=None, help="runs per cell (default: the paper's, 30 or 10)")
    p.add_argument("--variant", choices=("authors", "paper", "both"), default="both",
                   help="which implementation of the AOA family runs (default: both, side by side)")
    add_out(p, None, "output folder (default: results/<experiment>; a re-run with the same folder resumes)")
    add_seed(p, 0, "master seed")
    p.add_argument("--workers", type=positive_int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--dask-scheduler", default=None, metavar="ADDR", type=dask_address,
                   help="send runs to a running Dask scheduler tcp://HOST:PORT (pip install pcaoa[distributed])")
    add_quiet(p, "no progress line")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    argv = sys.argv[1:] if sys.argv and sys.argv[0].endswith(("pcaoa", "__main__.py")) else None
    cmd = command_line(argv) if argv else f"pcaoa reproduce {args.target}"
    paths = reproduce(args.target, args.out, runs=args.runs, variant=args.variant, seed=args.seed,
                      workers=args.workers, dask_scheduler=args.dask_scheduler, quiet=args.quiet, command=cmd)
    if paths:  # one interactive page of the whole folder (issue 16)
        from .report import write_report_after

        paths = [*paths, *filter(None, [write_report_after(paths[0].parent, args.quiet)])]
    for path in paths:
        print(path)
    return 0
