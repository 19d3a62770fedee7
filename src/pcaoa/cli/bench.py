"""``pcaoa bench``: run a grid of algorithms × functions × dimensions × transforms × runs.

``--suite bbob`` runs the 24 noiseless BBOB functions instead (:mod:`pcaoa.experiments.bbob`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..experiments.runner import PROTOCOLS, TRANSFORMS
from ._args import (
    add_algorithm,
    add_evals,
    add_iterations,
    add_json,
    add_out,
    add_param,
    add_quiet,
    add_seed,
    dask_address,
    dimension,
    int_list,
    positive_int,
)


def _names(text: str) -> list[str]:
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise argparse.ArgumentTypeError("expected a comma-separated list of names")
    return items


def _dims(text: str) -> list[int]:
    return int_list(text, dimension)


def _instances(text: str) -> list[int]:
    return int_list(text, positive_int)


def _functions(text: str) -> list[str]:
    out = []
    for t in _names(text):
        if "-" in t and t.upper().startswith("F"):  # F1-F13
            a, b = t.upper().split("-", 1)
            try:
                lo, hi = int(a[1:]), int(b.lstrip("F"))
            except ValueError:
                raise argparse.ArgumentTypeError(f"cannot read the function range {t!r} (use e.g. F1-F13)") from None
            out += [f"F{i}" for i in range(lo, hi + 1)]
        else:
            out.append(t if not t[:1].lower() == "f" or not t[1:].isdigit() else t.upper())
    return out


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "bench", help="run a benchmark grid (algorithms × functions × dims × transforms × runs)",
        description="Run every combination of the given algorithms, functions, dimensions and transforms, "
        "RUNS times each, under a protocol; store each finished run at once in OUT/runs.sqlite (re-running the "
        "same command resumes) and write OUT/runs.csv, OUT/summary.csv, OUT/report.md and convergence plots.")
    p.add_argument("--suite", choices=("classic", "bbob"), default="classic",
                   help="classic: the paper's F1-F23 (default); bbob: the 24 noiseless BBOB functions through "
                   "IOHexperimenter (pip install pcaoa[bbob]), fixed-target ECDF and ERT reports")
    add_algorithm(p, None, many=True, type=_names, dest="algorithms",
                  help="comma-separated registered names; NAME:authors picks the authors' variant "
                  "(required for the classic suite; bbob default: every registered optimizer)")
    p.add_argument("--variant", choices=("paper", "authors", "both"), default=None,
                   help="variant of every algorithm that has one (default paper; the same as -p variant=...)")
    add_param(p)
    p.add_argument("--functions", type=_functions, default=None,
                   help="e.g. F1,F5,F9 or F1-F13 (required for classic; bbob: F1-F24 are its f1-f24, default all)")
    p.add_argument("--dims", type=_dims, default=None,
                   help="comma-separated dimensions of the scalable functions (default 30; bbob: 2,5,10,20); "
                   "fixed-dimension functions (F14-F23) refuse other dimensions")
    p.add_argument("--instances", type=_instances, default=None,
                   help="bbob: comma-separated instances (default 1,2,3,4,5), one run each")
    p.add_argument("--evals-per-dim", type=positive_int, default=None,
                   help="bbob: budget of each run in FEs per dimension (default 1000)")
    p.add_argument("--transform", type=_names, default=["none"],
                   help=f"one or more of {', '.join(TRANSFORMS)} (default none)")
    p.add_argument("--protocol", choices=PROTOCOLS, default="paper",
                   help="paper: 500 iterations, FEs not matched; equal-fe: --evals FEs each (default paper)")
    add_evals(p, "FE budget of equal-fe (default 10000·D)")
    add_iterations(p, "iterations of the paper protocol (500)")
    p.add_argument("--runs", type=positive_int, default=None,
                   help="runs per cell (default 30; bbob: runs per instance, default 1)")
    add_seed(p, 0, "master seed")
    p.add_argument("--workers", type=positive_int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--dask-scheduler", default=None, metavar="ADDR", type=dask_address,
                   help="send runs to a running Dask scheduler tcp://HOST:PORT (pip install pcaoa[distributed])")
    p.add_argument("--control", default=None, help="control algorithm of the Wilcoxon tests (default: the first)")
    add_out(p, None, "output folder (a re-run with the same folder resumes)", required=True)
    p.add_argument("--no-plots", action="store_true", help="skip the convergence plots")
    add_json(p, "print the per-cell summary as JSON instead of the list of files")
    add_quiet(p, "no progress line, no list of files")
    p.set_defaults(run=run)


def _command() -> str:
    from ..experiments.reproduce import command_line

    argv = sys.argv[1:] if sys.argv and sys.argv[0].endswith(("pcaoa", "__main__.py")) else None
    return command_line(argv) if argv else "pcaoa bench"


def _run_bbob(args: argparse.Namespace) -> int:
    import time

    from ..errors import ParameterError
    from ..experiments.bbob import BBOB_DIMS, BBOB_INSTANCES, DEFAULT_EVALS_PER_DIM, bbob_grid, bbob_problem
    from ..experiments.bbob_report import write_bbob_report
    from ..experiments.executors import run_experiment
    from ..experiments.store import ResultStore
    from ..registry import list_optimizers

    if args.transform != ["none"] or args.protocol != "paper" or args.evals is not None or args.iterations:
        raise ParameterError("--suite bbob takes no --transform, --protocol, --evals or --iterations: its "
                             "budget is --evals-per-dim (FEs per dimension)")
    fids = []
    for name in args.functions or [f"F{i}" for i in range(1, 25)]:
        if not (name[:1] in "fF" and name[1:].isdigit() and 1 <= int(name[1:]) <= 24):
            raise ParameterError(f"--suite bbob functions are F1 ... F24, got {name!r}")
        fids.append(int(name[1:]))
    specs = _specs(args, args.algorithms or list_optimizers())
    labels = [s.label for s in specs]
    if args.control is not None and args.control not in labels:
        raise ParameterError(f"--control {args.control!r} is not one of the algorithms run: {', '.join(labels)}")
    evals = args.evals_per_dim or DEFAULT_EVALS_PER_DIM
    grid = bbob_grid(specs, fids=fids, dims=args.dims or BBOB_DIMS, instances=args.instances or BBOB_INSTANCES,
                     repetitions=args.runs or 1, evals_per_dim=evals, master=args.seed)
    out = Path(args.out)
    t0 = time.perf_counter()
    with ResultStore(out / "runs.sqlite") as store:
        n = run_experiment(grid, store, workers=args.workers, dask_scheduler=args.dask_scheduler, quiet=args.quiet,
                           label="bbob", factory=bbob_problem)
        keys = {s.key for s in grid}
        rows = [r for r in store.rows() if r["run_key"] in keys]
    elapsed = time.perf_counter() - t0
    header = ["# pcaoa bench --suite bbob", "", f"Command: `{_command()}`", "",
              f"BBOB noiseless f{', f'.join(map(str, fids))} (IOHexperimenter), dimensions "
              f"{', '.join(map(str, sorted({s.dim for s in grid})))}, instances "
              f"{', '.join(map(str, args.instances or BBOB_INSTANCES))} ({args.runs or 1} run each), "
              f"budget {evals}·D FEs, master seed {args.seed}; {len(rows)} runs, {n} computed by this call "
              f"in {elapsed:.0f} s.", ""]
    files, notes = write_bbob_report(rows, labels, out, header=header, plots=not args.no_plots, control=args.control)
    for note in notes:
        print(f"pcaoa bench: {note}", file=sys.stderr)
    if not args.no_plots:  # the same interactive page as every other results folder
        from .report import write_report_after

        files += filter(None, [write_report_after(out, args.quiet)])
    if not args.quiet:
        for path in files:
            print(path)
    return 0


def run(args: argparse.Namespace) -> int:
    from ..errors import ParameterError

    if args.suite == "bbob":
        return _run_bbob(args)
    if args.algorithms is None or args.functions is None:
        raise ParameterError("the classic suite needs --algorithms NAME[,NAME...] and --functions F1[,F2...]")
    if args.instances is not None or args.evals_per_dim is not None:
        raise ParameterError("--instances and --evals-per-dim apply to --suite bbob only")
    _check_dims(args.functions, args.dims)
    args.dims = args.dims or [30]
    args.runs = args.runs or 30
    from ..experiments.executors import run_experiment
    from ..experiments.report import summarize_rows, write_runs_csv, write_summary_csv
    from ..experiments.runner import build_grid
    from ..experiments.store import ResultStore

    for t in args.transform:
        if t not in TRANSFORMS:
            raise ParameterError(f"unknown transform {t!r}; use one of: {', '.join(TRANSFORMS)}")
    specs = _specs(args, args.algorithms)
    grid = build_grid(specs, args.functions, args.dims, transforms=args.transform, runs=args.runs,
                      protocol=args.protocol, evals=args.evals, iterations=args.iterations, master=args.seed)
    labels = [s.label for s in specs]
    control = args.control or labels[0]
    if control not in labels:
        raise ParameterError(f"--control {control!r} is not one of the algorithms run: {', '.join(labels)}")
    out = Path(args.out)
    with ResultStore(out / "runs.sqlite") as store:
        run_experiment(grid, store, workers=args.workers, dask_scheduler=args.dask_scheduler, quiet=args.quiet,
                       label="bench")
        keys = {s.key for s in grid}
        rows = [r for r in store.rows() if r["run_key"] in keys]
    cells = summarize_rows(rows)
    written = [write_runs_csv(rows, out / "runs.csv"), write_summary_csv(cells, out / "summary.csv")]
    parts = ["# pcaoa bench", "", f"Command: `{_command()}`", "",
             f"Protocol `{args.protocol}`, {args.runs} runs per cell, master seed {args.seed}.", ""]
    written += _transform_sections(args, rows, cells, labels, control, out, parts)
    report = out / "report.md"
    report.write_text("\n".join(parts) + "\n", encoding="utf-8")
    written.append(report)
    if not args.no_plots:  # one interactive page of the whole folder (issue 16)
        from .report import write_report_after

        written += filter(None, [write_report_after(out, args.quiet)])
    if args.json:
        import dataclasses
        import json

        print(json.dumps({"files": [str(p) for p in written],
                          "cells": [dataclasses.asdict(c) for c in cells.values()]}, default=str))
    elif not args.quiet:
        for path in written:
            print(path)
    return 0


def _transform_sections(args: argparse.Namespace, rows: list[Any], cells: Any, labels: list[str], control: str,
                        out: Path, parts: list[str]) -> list[Path]:
    """The report's section of each transform (tables, Friedman, Wilcoxon, convergence plots); appends to
    ``parts`` and returns the files written."""
    from ..errors import MissingDependencyError
    from ..experiments.report import convergence_curves, paper_layout_md, wilcoxon_md
    from ..experiments.reproduce import friedman_section

    written: list[Path] = []
    for t in args.transform:
        parts += [f"## Transform `{t}`", "", paper_layout_md(cells, labels, transform=t,
                                                             fields=("ave", "std", "time", "nfev")), ""]
        text, files = friedman_section(cells, labels, None if args.no_plots else out / f"cd_{t}.png",
                                       transform=t, control=control, title=f"transform {t}:", quiet=args.quiet)
        if text:
            parts += [text, ""]
        written += files
        if len(labels) > 1:
            parts += [f"Wilcoxon signed-rank, {control} vs each rival (paired by seed keys, Holm, α = 0.05):", "",
                      wilcoxon_md(rows, control, labels, transform=t), ""]
        if not args.no_plots:
            try:
                from ..viz.convergence import plot_convergence

                curves = convergence_curves(rows, labels, transform=t)
                for axis, tag in (("nit", "iterations"), ("nfev", "fes")):
                    written.append(plot_convergence(curves, out / f"convergence_{t}_{tag}.png", xaxis=axis,
                                                    title=f"transform {t}"))
            except MissingDependencyError as exc:
                print(f"pcaoa bench: no plots: {exc}", file=sys.stderr)
    return written


def _specs(args: argparse.Namespace, names: list[str]) -> list[Any]:
    """The algorithms with ``--variant`` / ``-p``, every parameter checked before any run."""
    import dataclasses

    from ..errors import ParameterError
    from ..experiments.runner import parse_algorithms
    from ..registry import get_optimizer

    params = dict(args.param)
    variant = params.pop("variant", None)
    if variant is not None and args.variant is not None and variant != args.variant:
        raise ParameterError(f"--variant {args.variant} and -p variant={variant} disagree; give one")
    specs = parse_algorithms(names, str(variant or args.variant or "paper"))
    if params:
        specs = [dataclasses.replace(s, params=tuple(sorted(params.items()))) for s in specs]
    for s in specs:
        get_optimizer(s.name).validate_params(s.optimizer_params())
    return specs


def _check_dims(functions: list[str], dims: list[int] | None) -> None:
    """Refuse an explicit ``--dims`` that a fixed-dimension function cannot run at (as ``optimize`` does)."""
    from ..benchmarks import function_info
    from ..errors import ParameterError, UnknownFunctionError

    if dims is None:
        return
    for name in functions:
        try:
            info = function_info(name)
        except UnknownFunctionError:
            continue  # not a built-in benchmark function: build_grid judges it
        if not info.get("scalable") and info.get("dim") not in dims:
            raise ParameterError(
                f"{name} is a fixed-dimension function (dim {info.get('dim')}), it cannot run at --dims "
                f"{','.join(map(str, dims))}; drop --dims (fixed-dimension functions run at their own dimension) "
                f"or bench {name} separately")
