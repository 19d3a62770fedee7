"""The elitist PCAOA (SPEC §5.5) on the bias suite, at equal FEs, beside its rivals.

Usage::

    python benchmarks/elitist_bias.py run --runs 30 [--workers 1]   # resumable
    python benchmarks/elitist_bias.py report [--write]              # tables (REPRODUCTION.md with --write)

Grid: F1–F13 at 30-D; transforms ``none``, ``shifted``, ``sign-flipped``, ``rotated``
(F8 is only sign-flipped: a shift or a rotation without clipping creates minima below
its ``f_star``, see :mod:`pcaoa.benchmarks.transforms`); algorithms ``pcaoa`` (``paper``),
``pcaoa[elitist]``, ``pcaoa[elitist](rebuild=best)``, ``pso``, ``de``, ``cmaes``;
every run gets the FEs of a 500-iteration PCAOA run (6,254 at 30-D). Runs are
stored in ``results/elitist-bias/runs.sqlite`` as they finish, run index by run
index, so an interrupted experiment has balanced cells and resumes where it stopped.
The seeds are the experiment package's (same key = same stream and same transform
instance for every algorithm), so the Wilcoxon tests are paired.
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from pcaoa.experiments import run_experiment  # noqa: E402
from pcaoa.experiments.report import bias_table, fmt, md_text  # noqa: E402
from pcaoa.experiments.runner import AlgorithmSpec, build_grid  # noqa: E402
from pcaoa.experiments.stats import ERROR_FLOOR, wilcoxon_holm  # noqa: E402
from pcaoa.experiments.store import ResultStore  # noqa: E402

OUT = ROOT / "results" / "elitist-bias"
FUNCTIONS = [f"F{i}" for i in range(1, 14)]
TRANSFORMS = ["none", "shifted", "sign-flipped", "rotated"]
MOVED = ["shifted", "sign-flipped", "rotated"]
DIM, EVALS = 30, 6254  # the FEs of PCAOA's 500 iterations at 30-D (4 + 500 * 12.5)
CONTROL = AlgorithmSpec("pcaoa", "elitist")
ALGORITHMS = [
    CONTROL,
    AlgorithmSpec("pcaoa", "elitist", (("rebuild", "best"),)),
    AlgorithmSpec("pcaoa", "paper"),
    AlgorithmSpec("pso"),
    AlgorithmSpec("de"),
    AlgorithmSpec("cmaes"),
]


def grid(runs: int) -> list:
    specs = build_grid(ALGORITHMS, FUNCTIONS, [DIM], transforms=TRANSFORMS, runs=runs, protocol="equal-fe",
                       evals=EVALS)
    specs = [s for s in specs if not (s.function == "F8" and s.transform in ("shifted", "rotated"))]
    return sorted(specs, key=lambda s: s.run)  # run by run: partial results stay balanced


def cmd_run(args: argparse.Namespace) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    with ResultStore(OUT / "runs.sqlite") as store:
        run_experiment(grid(args.runs), store, workers=args.workers, quiet=False, label="elitist-bias")


def _errors(rows: list[dict]) -> dict[tuple[str, str, str], dict[str, float]]:
    """(label, function, transform) -> {pairing key: error floored at 1e-8}."""
    out: dict[tuple[str, str, str], dict[str, float]] = defaultdict(dict)
    for r in rows:
        if r["error"] is None:
            continue
        out[(r["label"], r["function"], r["transform"])][str(r["run"])] = max(float(r["error"]), ERROR_FLOOR)
    return out


def complete_runs(rows: list[dict]) -> int:
    """How many run indices 0..n-1 every cell of the grid has (an interrupted run leaves a tail)."""
    have = {(r["label"], r["function"], r["transform"], r["run"]) for r in rows}
    cells = {(s.algorithm.label, s.function, s.transform) for s in grid(1)}
    n = 0
    while all((*c, n) in have for c in cells):
        n += 1
    return n


def render(rows: list[dict]) -> str:
    labels = [a.label for a in ALGORITHMS]
    n_runs = complete_runs(rows)
    rows = [r for r in rows if r["run"] < n_runs]
    errs = _errors(rows)
    parts = [
        f"30-D, equal FEs ({EVALS:,} per run, the FEs of PCAOA's 500 iterations), {n_runs} paired runs per "
        "cell (same seed keys and transform instances for every algorithm). Median error `f - f*` (floored at "
        "1e-8). Marks: Wilcoxon signed-rank of `pcaoa[elitist]` against each rival on that cell, Holm-corrected "
        "over the five rivals, α = 0.05: `+` elitist significantly better, `−` worse, `=` no significant "
        "difference. Command: `python benchmarks/elitist_bias.py run --runs 30 && python "
        "benchmarks/elitist_bias.py report --write`.",
        "",
    ]
    tally: dict[str, dict[str, int]] = {lb: {"+": 0, "=": 0, "\u2212": 0} for lb in labels[1:]}
    for t in MOVED + ["none"]:
        parts += [f"**Transform `{t}`**", "", "| function | " + " | ".join(map(md_text, labels)) + " |",
                  "|---|" + "---:|" * len(labels)]
        for fn in FUNCTIONS:
            if (CONTROL.label, fn, t) not in errs:
                continue
            ctrl = errs[(CONTROL.label, fn, t)]
            rivals = {lb: errs.get((lb, fn, t), {}) for lb in labels[1:]}
            marks = {w.rival: w.mark for w in wilcoxon_holm(ctrl, rivals)}
            cells = [fmt(float(np.median(list(ctrl.values()))))]
            for lb in labels[1:]:
                v = rivals[lb]
                cells.append(f"{fmt(float(np.median(list(v.values()))))} {marks[lb]}" if v else "—")
                if v and t != "none":
                    tally[lb][marks[lb]] += 1
            parts.append(f"| {fn} | " + " | ".join(cells) + " |")
        parts.append("")
    parts += ["Verdicts of `pcaoa[elitist]` over the 37 moved cells (shifted, sign-flipped, rotated; "
              "elitist better / no difference / worse):", "", "| rival | + | = | − |", "|---|---:|---:|---:|"]
    for lb, c in tally.items():
        parts.append(f"| {lb} | {c['+']} | {c['=']} | {c[chr(0x2212)]} |")
    parts += ["", "Kudela's centre-bias indicator (geometric mean over F1, F5, F6, F8, F9, F10, F11, F12, F13 of "
              "mean error moved / mean error plain, errors floored at 1e-8; above 10 = centre-biased; F8 has no "
              "shifted or rotated cell):", "", "| algorithm | " + " | ".join(MOVED) + " |",
              "|---|" + "---:|" * len(MOVED)]
    tables = {t: bias_table(rows, labels, transform=t) for t in MOVED}
    for lb in labels:
        ind = [fmt(tables[t].get(lb, {}).get("indicator")) for t in MOVED]
        parts.append(f"| {md_text(lb)} | " + " | ".join(ind) + " |")
    return "\n".join(parts) + "\n"


def cmd_report(args: argparse.Namespace) -> None:
    with ResultStore(OUT / "runs.sqlite") as store:
        rows = store.rows()
    text = render(rows)
    print(text)
    if args.write:
        path = ROOT / "REPRODUCTION.md"
        begin, end = "<!-- elitist-bias:begin -->", "<!-- elitist-bias:end -->"
        doc = path.read_text(encoding="utf-8")
        if begin not in doc:
            raise SystemExit(f"{path} has no {begin} marker")
        head, rest = doc.split(begin, 1)
        tail = rest.split(end, 1)[1]
        path.write_text(f"{head}{begin}\n{text}{end}{tail}", encoding="utf-8")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--runs", type=int, default=30)
    r.add_argument("--workers", type=int, default=1)
    r.set_defaults(fn=cmd_run)
    w = sub.add_parser("report")
    w.add_argument("--write", action="store_true")
    w.set_defaults(fn=cmd_report)
    args = ap.parse_args()
    args.fn(args)


if __name__ == "__main__":
    main()
