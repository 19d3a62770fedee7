"""``pcaoa optimize``: run one algorithm on one benchmark function."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from . import CliError
from ._args import (
    add_algorithm,
    add_evals,
    add_iterations,
    add_json,
    add_out,
    add_param,
    add_quiet,
    add_seed,
    dimension,
)


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "optimize", help="run one algorithm on one benchmark function",
        description="Minimise a benchmark function (F1-F23) with a registered algorithm and print a "
        "summary (or the full result as JSON).",
    )
    add_algorithm(p)
    p.add_argument("--function", "-f", default="F1", help="benchmark function F1..F23, F6_yao, F20_std (default F1)")
    p.add_argument("--dim", "-d", type=dimension, default=None,
                   help="dimension of a scalable function (F1-F13; default 30, at most 10,000)")
    add_iterations(p, "iterations T (default 500 unless --evals is given)", "-i")
    add_evals(p)
    add_seed(p, 1)
    p.add_argument("--variant", choices=("paper", "authors"), default=None,
                   help="AOA-family variant: the paper's text (default) or the authors' public code "
                   "(the same as -p variant=...)")
    p.add_argument("--shifted", action="store_true",
                   help="move the optimum off the diagonal (shift; sign flips for F8) to expose centre bias")
    add_param(p)
    add_out(p, None, "also write the result as OUT/result.json (OUT is a folder)")
    add_json(p)
    add_quiet(p, "print nothing but errors (and --json)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from .. import get_optimizer, minimize
    from ..benchmarks import bias_transform, error, get_function

    problem = get_function(args.function, args.dim)
    if args.shifted:
        problem = bias_transform(problem, args.seed)
    params = dict(args.param)
    cls = get_optimizer(args.algorithm)
    if args.variant is not None:
        if "variant" not in cls.params:
            raise CliError(f"algorithm {args.algorithm!r} has no variants; drop --variant")
        if params.get("variant", args.variant) != args.variant:
            raise CliError(f"--variant {args.variant} and -p variant={params['variant']} disagree; give one")
        params["variant"] = args.variant
    cls.validate_params(params)
    max_iter = args.iterations
    if max_iter is None and args.evals is None:
        max_iter = 500
    res = minimize(problem, algorithm=args.algorithm, max_iter=max_iter, max_evals=args.evals,
                   rng=args.seed, **params)
    out = res.to_dict()
    out["function"] = problem.name
    out["dim"] = problem.dim
    out["transform"] = problem.meta.get("transform")
    out["error"] = float(error(problem, res.fun)) if problem.f_star is not None else None
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "result.json").write_text(json.dumps(out) + "\n", encoding="utf-8")
    if args.json:
        json.dump(out, sys.stdout)
        print()
        return 0
    if args.quiet:
        return 0
    err = ""
    if problem.f_star is not None:
        e = float(error(problem, res.fun))
        raw = float(res.fun) - float(problem.f_star)
        note = f" (f - f* = {raw:.3g} is below 1e-8, counted as 0)" if e == 0 and raw != 0 else ""
        err = f"   error f - f*: {e:.6g}{note}"
    variant = res.params.get("variant")
    label = f"{res.algorithm} ({variant})" if variant else res.algorithm
    print(f"{label} on {problem.name} ({problem.dim}-D{', shifted' if args.shifted else ''}), seed {args.seed}")
    print(f"  best f: {res.fun:.10g}{err}")
    print(f"  iterations: {res.nit}   FEs: {res.nfev}   time: {res.time_s:.3f} s   ({res.message})")
    return 0
