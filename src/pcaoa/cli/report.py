"""``pcaoa report``: write the interactive ``report.html`` of a reproduce / bench output folder."""

from __future__ import annotations

import argparse
from typing import Any

from ._args import add_out, add_quiet


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "report", help="write the interactive report.html of a pcaoa reproduce / bench folder",
        description="Make report.html from what pcaoa reproduce or pcaoa bench wrote into DIR: the tables beside the "
        "paper's with verdict colours, interactive convergence curves per function, the bias table, Table 6 with "
        "the paths of Fig. 6. One self-contained file that opens offline; nothing is recomputed.")
    p.add_argument("dir", help="the --out folder of pcaoa reproduce or pcaoa bench")
    add_out(p, None, "output file (default: DIR/report.html)", folder=False)
    add_quiet(p, "print nothing but errors")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..viz.report_html import write_report_html

    path = write_report_html(args.dir, args.out)
    if not args.quiet:
        print(path)
    return 0


def write_report_after(folder: Any, quiet: bool = False) -> Any:
    """``report.html`` at the end of ``pcaoa reproduce`` / ``pcaoa bench``; without plotly, a note instead."""
    import sys

    from ..errors import MissingDependencyError
    from ..viz.report_html import write_report_html

    try:
        return write_report_html(folder)
    except MissingDependencyError as exc:
        if not quiet:
            print(f"pcaoa: no report.html: {exc}", file=sys.stderr)
        return None
