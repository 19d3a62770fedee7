"""One command per table or figure of the seed paper, with the paper's settings (SPEC §8, §10).

``table3`` / ``table4`` / ``fig4`` / ``fig5`` share one experiment (AOA, CAOA, PCAOA,
500 iterations, population 40, 30-D or the fixed dimension, 30 runs) stored in one
database, so the figures reuse the tables' runs. ``table5`` is the 100-D comparison;
``bias`` runs Kudela's plain-vs-moved test; ``table6`` / ``fig6`` – ``fig8`` belong to
the UAV planner (:mod:`pcaoa.experiments.uav`).
"""

from __future__ import annotations

import shlex
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ..errors import MissingDependencyError, ParameterError
from .executors import run_experiment
from .paper import paper_table
from .report import (
    bias_md,
    bias_table,
    convergence_curves,
    errors_md,
    friedman_md,
    mean_ranks,
    paper_layout_md,
    side_by_side_md,
    summarize_rows,
    wilcoxon_md,
    write_runs_csv,
    write_summary_csv,
)
from .runner import AlgorithmSpec, build_grid
from .stats import BIAS_FUNCTIONS
from .store import ResultStore

__all__ = ["Target", "TARGETS", "UAV_TARGETS", "ALL_TARGETS", "reproduce", "available_specs", "command_line",
           "friedman_section"]

_F = [f"F{i}" for i in range(1, 24)]


@dataclass(frozen=True)
class Target:
    """What one ``pcaoa reproduce NAME`` runs and writes."""

    name: str
    title: str
    algorithms: tuple[str, ...]
    functions: tuple[str, ...]
    dim: int
    experiment: str  # default output folder; targets sharing it share runs
    paper: str | None = None  # the paper table to put beside ours
    fields: tuple[str, ...] = ("ave", "std", "time")
    control: str = "pcaoa"
    transforms: tuple[str, ...] = ("none",)
    tables: bool = True
    figures: bool = True
    optional: tuple[str, ...] = field(default=())  # run when registered, skipped silently otherwise


_AOA3 = ("aoa", "caoa", "pcaoa")
TARGETS: dict[str, Target] = {
    "table3": Target("table3", "Table 3: AOA, CAOA, PCAOA on F1–F13 (30-D)", _AOA3, tuple(_F[:13]), 30,
                     "aoa-family", paper="table3"),
    "table4": Target("table4", "Table 4: AOA, CAOA, PCAOA on F14–F23 (fixed dimensions)", _AOA3, tuple(_F[13:]), 30,
                     "aoa-family", paper="table4"),
    "fig4": Target("fig4", "Fig. 4: convergence of AOA, CAOA, PCAOA on F1–F15", _AOA3, tuple(_F[:15]), 30,
                   "aoa-family", tables=False),
    "fig5": Target("fig5", "Fig. 5: convergence of AOA, CAOA, PCAOA on F16–F23", _AOA3, tuple(_F[15:]), 30,
                   "aoa-family", tables=False),
    "table5": Target("table5", "Table 5: PCAOA, APAOA, PCSCA, SCA, SSA, MVO on F1–F13 (100-D)",
                     ("pcaoa", "apaoa", "pcsca", "sca", "ssa", "mvo"), tuple(_F[:13]), 100, "table5",
                     paper="table5", fields=("ave", "std", "rank")),
    "bias": Target("bias", "Centre bias: plain vs moved optimum (shifted; F8 sign-flipped), 30-D",
                   ("aoa", "caoa", "pcaoa", "apaoa"), BIAS_FUNCTIONS, 30, "bias", transforms=("none", "bias"),
                   tables=False, figures=False, optional=("pso", "cmaes", "de")),
}
UAV_TARGETS: tuple[str, ...] = ("table6", "fig6", "fig7", "fig8")
ALL_TARGETS: tuple[str, ...] = (*TARGETS, *UAV_TARGETS)


def _note(msg: str, quiet: bool) -> None:
    if not quiet:
        print(f"pcaoa reproduce: {msg}", file=sys.stderr)


def available_specs(names: Sequence[str], variants: Sequence[str], optional: Sequence[str] = ()
                    ) -> tuple[list[AlgorithmSpec], list[str]]:
    """Algorithm specs for ``names`` × ``variants`` that can run here, and what is missing.

    Optimizers without a ``variant`` parameter run once. A name that is not
    registered, or a variant whose implementation cannot be imported, is reported
    as missing (``optional`` names are dropped without a report).
    """
    from ..registry import get_optimizer, list_optimizers

    have = set(list_optimizers())
    specs: list[AlgorithmSpec] = []
    missing: list[str] = []
    for name in [*names, *optional]:
        if name not in have:
            if name not in optional:
                missing.append(f"{name} (not registered)")
            continue
        try:
            cls = get_optimizer(name)
        except MissingDependencyError as exc:
            if name not in optional:
                missing.append(f"{name} ({exc})")
            continue
        choices = getattr(cls.params.get("variant"), "choices", ())
        for v in (variants if choices else ("",)):
            if v and v not in choices:
                missing.append(f"{name}[{v}] (no such variant)")
                continue
            try:
                cls.implementation(v or None)
            except ImportError as exc:
                missing.append(f"{name}[{v}] (cannot import: {exc})")
                continue
            spec = AlgorithmSpec(name, v)
            if spec not in specs:
                specs.append(spec)
    return specs, missing


def _variant_sets(target: Target, specs: Sequence[AlgorithmSpec],
                  variants: Sequence[str]) -> list[tuple[str, list[str]]]:
    """Per variant, the labels that form the paper's line-up with that variant of the AOA family."""
    out = []
    for v in variants:
        labels = []
        for name in target.algorithms:
            pick = next((s for s in specs if s.name == name and s.variant in (v, "")), None)
            if pick is not None:
                labels.append(pick.label)
        if labels:
            out.append((v, labels))
    return out


def reproduce(
    name: str,
    out_dir: str | Path | None = None,
    *,
    runs: int | None = None,
    variant: str = "both",
    seed: int = 0,
    workers: int | None = None,
    dask_scheduler: str | None = None,
    iterations: int | None = None,
    algorithms: Sequence[str] | None = None,
    quiet: bool = False,
    command: str | None = None,
) -> list[Path]:
    """Regenerate one of the paper's tables or figures.

    Parameters
    ----------
    name
        One of :data:`ALL_TARGETS`.
    out_dir
        Output folder (default ``results/<experiment>``; table3, table4, fig4 and
        fig5 share ``results/aoa-family``, the UAV targets ``results/uav``).
    runs
        Independent runs per cell (default: the paper's, 30; the UAV targets: their
        module's default, 10).
    variant
        ``"paper"``, ``"authors"`` or ``"both"`` (default): which implementation of
        the AOA family runs.
    seed
        Master seed.
    workers, dask_scheduler
        Executors (see :func:`~pcaoa.experiments.executors.run_experiment`).
    iterations
        Override the paper's 500 iterations (for quick checks only; the reports say so).
    algorithms
        Run only these of the target's algorithms (for quick checks; the reports list
        the others as not run).
    quiet
        No progress line or notes on stderr.
    command
        The command line to print in the reports.

    Returns
    -------
    list of Path
        The files written.
    """
    if runs is not None and (isinstance(runs, bool) or int(runs) < 1):
        raise ParameterError(f"--runs must be a positive integer, got {runs}")
    if name in UAV_TARGETS:
        return _uav(name, out_dir, runs=None if runs is None else int(runs), seed=seed, variant=variant,
                    quiet=quiet, workers=workers, dask_scheduler=dask_scheduler)
    runs = 30 if runs is None else int(runs)
    if name not in TARGETS:
        raise ParameterError(f"unknown target {name!r}; choose one of: {', '.join(ALL_TARGETS)}")
    if variant not in ("paper", "authors", "both"):
        raise ParameterError(f"--variant must be paper, authors or both, got {variant!r}")
    target = TARGETS[name]
    dropped: list[str] = []
    if algorithms is not None:
        keep = set(algorithms)
        dropped = [f"{a} (left out by request)" for a in target.algorithms if a not in keep]
        target = replace(target, algorithms=tuple(a for a in target.algorithms if a in keep),
                         optional=tuple(a for a in target.optional if a in keep))
    variants = ("paper", "authors") if variant == "both" else (variant,)
    specs, missing = available_specs(target.algorithms, variants, target.optional)
    missing = dropped + missing
    for m in missing:
        _note(f"skipping {m}", quiet)
    if not specs:
        raise ParameterError(f"{name}: none of its algorithms can run here ({'; '.join(missing)})")
    out = Path(out_dir) if out_dir is not None else Path("results") / target.experiment
    out.mkdir(parents=True, exist_ok=True)
    grid = build_grid(specs, target.functions, [target.dim], transforms=target.transforms, runs=runs,
                      protocol="paper", iterations=iterations, master=seed)
    t0 = time.perf_counter()
    with ResultStore(out / "runs.sqlite") as store:
        computed = run_experiment(grid, store, workers=workers, dask_scheduler=dask_scheduler, quiet=quiet,
                                  label=name)
        wall = time.perf_counter() - t0
        keys = {s.key for s in grid}
        rows = [r for r in store.rows() if r["run_key"] in keys]
    _note(f"{name}: {computed} runs computed, {len(grid) - computed} reused, {wall:.1f} s wall", quiet)
    written = [write_runs_csv(rows, out / f"{name}_runs.csv")]
    cells = summarize_rows(rows)
    written.append(write_summary_csv(cells, out / f"{name}_summary.csv"))
    labels = [s.label for s in specs]
    header = _header(target, runs, iterations, seed, command, computed, len(grid), wall, workers, dask_scheduler,
                     missing)
    if target.name == "bias":
        written.append(_bias_report(out, target, rows, labels, header))
        return written
    sets = _variant_sets(target, specs, variants)
    if target.figures:
        written += _figures(out, target, rows, sets, quiet)
    if target.tables:
        diagrams: list[Path] = []
        written.append(_table_report(out, target, rows, cells, specs, sets, header, diagrams))
        written += diagrams
    return written


def _header(target: Target, runs: int, iterations: int | None, seed: int, command: str | None, computed: int,
            total: int, wall: float, workers: int | None, dask: str | None, missing: Sequence[str]) -> str:
    lines = [f"# {target.title}", ""]
    if command:
        lines += [f"Command: `{command}`", ""]
    it = 500 if iterations is None else iterations
    lines.append(f"Protocol `paper`: {it} iterations, population / virtual population 40 (each algorithm's "
                 f"default), {runs} runs per cell, master seed {seed}. FEs are not matched: see the FE row.")
    if iterations is not None and iterations != 500:
        lines.append(f"**Reduced run: {iterations} iterations instead of the paper's 500.**")
    where = f"Dask scheduler {dask}" if dask else f"{workers or 'all'} local worker(s)"
    lines.append(f"This invocation computed {computed} of {total} runs ({total - computed} were already stored) "
                 f"in {wall:.1f} s wall with {where}.")
    if missing:
        lines.append("Not run (missing here): " + "; ".join(missing) + ".")
    lines += ["", "Ave / Std: mean and sample standard deviation of the best objective value over the runs; "
              "Time: mean wall time per run (s, this machine, Python); Rank: Friedman rank by Ave.", ""]
    return "\n".join(lines)


def _table_report(out: Path, target: Target, rows: list[dict[str, Any]], cells: Any,
                  specs: Sequence[AlgorithmSpec], sets: Sequence[tuple[str, list[str]]], header: str,
                  extra_files: list[Path]) -> Path:
    parts = [header]
    for v, labels in sets:
        parts.append(f"## Reproduced, `{v}` variant of the AOA family\n")
        parts.append(paper_layout_md(cells, labels, functions=target.functions, fields=target.fields))
        ctrl = next((lb for lb in labels if lb.split("[")[0] == target.control), None)
        text, files = friedman_section(cells, labels, out / f"{target.name}_{v}_cd.png", functions=target.functions,
                                       control=ctrl, title=f"{target.title} ({v}):")
        if text:
            parts += ["", text]
        extra_files += files
        if ctrl is not None:
            parts.append(f"\nWilcoxon signed-rank test of {ctrl} against each rival (runs paired by seed "
                         "keys, Holm-corrected, α = 0.05): `+` control better, `=` no significant "
                         "difference, `−` control worse.\n")
            parts.append(wilcoxon_md(rows, ctrl, labels, functions=target.functions))
        parts.append("")
    if target.paper:
        by_alg: dict[str, list[str]] = {}
        for s in specs:
            by_alg.setdefault(s.name, []).append(s.label)
        parts.append("## The paper's numbers beside ours\n")
        parts.append("Verdict on the means: `match` = both solve the function (error < 1e-8, or < 0.5 % of |f*|), "
                     "or the errors (mean − f*) are within a factor of 10 and the means differ by at most 3 standard "
                     "errors (Welch) or by the paper's 3-digit rounding; "
                     "`≈` = errors (mean − f*) within a factor of 10; otherwise `better` / `worse` = our mean is "
                     "lower / higher.\n")
        parts.append(side_by_side_md(cells, target.paper, by_alg))
        published = paper_table(target.paper).get("mean_rank")
        if published:
            ranks = {v: mean_ranks(cells, labels, functions=target.functions) for v, labels in sets}
            head = ["algorithm", "paper mean rank"] + [f"ours, `{v}` line-up" for v, _ in sets]
            body = []
            for alg, pr in published.items():
                row = [alg, f"{pr:.2f}"]
                for v, labels in sets:
                    lb = next((x for x in labels if x.split("[")[0] == alg), None)
                    row.append("—" if lb is None or lb not in ranks[v] else f"{ranks[v][lb]:.2f} ({lb})")
                body.append(row)
            parts.append("\n### Friedman mean ranks, paper vs ours\n")
            parts.append("| " + " | ".join(head) + " |\n|" + "|".join([":--"] + ["--:"] * (len(head) - 1)) + "|\n"
                         + "\n".join("| " + " | ".join(r) + " |" for r in body) + "\n")
    path = out / f"{target.name}.md"
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")
    return path


def friedman_section(cells: Any, labels: Sequence[str], png: Path | None, *, functions: Sequence[str] | None = None,
                     transform: str = "none", control: str | None = None, title: str = "",
                     quiet: bool = False) -> tuple[str, list[Path]]:
    """Friedman's test, its post-hoc tests and (with ``png``) the CD diagram of one table.

    Returns the Markdown (empty with fewer than 3 algorithms or 2 functions) and the
    files written.
    """
    rep = friedman_md(cells, labels, functions=functions, transform=transform, control=control)
    if rep is None:
        return "", []
    text, files = rep.markdown, []
    if png is not None:
        try:
            from ..viz.cd import plot_cd_diagram

            files.append(plot_cd_diagram(rep.mean_ranks, rep.cd, rep.groups, png,
                                         title=f"{title} Friedman p = {rep.p:.2g}, Nemenyi CD at α = 0.05".strip()))
            text += f"\n![critical-difference diagram]({png.name})\n"
        except MissingDependencyError as exc:
            _note(f"no CD diagram: {exc}", quiet)
    return text, files


def _figures(out: Path, target: Target, rows: list[dict[str, Any]], sets: Sequence[tuple[str, list[str]]],
             quiet: bool) -> list[Path]:
    try:
        from ..viz.convergence import plot_convergence
        written = []
        for v, labels in sets:
            curves = convergence_curves(rows, labels, functions=target.functions)
            for axis in ("nit", "nfev"):
                name = f"{target.name}_{v}_{'iterations' if axis == 'nit' else 'fes'}.png"
                written.append(plot_convergence(curves, out / name, xaxis=axis,
                                                title=f"{target.title} — {v} variant"))
        return written
    except MissingDependencyError as exc:
        _note(f"no figures: {exc}", quiet)
        return []


def _bias_report(out: Path, target: Target, rows: list[dict[str, Any]], labels: Sequence[str], header: str) -> Path:
    table = bias_table(rows, labels)
    biased = [lb for lb, t in table.items() if t["indicator"] > 10]
    fair = [lb for lb, t in table.items() if t["indicator"] <= 10]
    parts = [header,
             "Kudela's indicator (SPEC §7.3): per function, mean error with the optimum moved off the centre "
             "(shifted uniformly in the inner 80 % of the box; F8 sign-flipped) over mean error on the plain "
             "function, errors floored at 1e-8; the geometric mean over F1, F5, F6, F8–F13. Above 10 means the "
             "algorithm finds optima at the centre / on the diagonal far more easily than elsewhere.\n",
             bias_md(table), "",
             "### What it shows\n",
             (f"Centre-biased (indicator > 10): {', '.join(biased)}." if biased else "No algorithm exceeds 10."),
             (f"Not biased (≤ 10): {', '.join(fair)}." if fair else ""), "",
             "### Mean errors, plain → moved optimum\n", errors_md(table)]
    path = out / "bias.md"
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")
    return path


def _uav(name: str, out_dir: str | Path | None, *, runs: int | None, seed: int, variant: str,
         quiet: bool, workers: int | None = None, dask_scheduler: str | None = None) -> list[Path]:
    from . import uav as uav_reproduce
    out = Path(out_dir) if out_dir is not None else Path("results") / "uav"  # the UAV targets share their runs
    return list(uav_reproduce.run(name, out, runs=runs, seed=seed, variant=variant, quiet=quiet, workers=workers,
                                  dask_scheduler=dask_scheduler))


def command_line(argv: Sequence[str]) -> str:
    """``pcaoa`` plus the arguments, shell-quoted (for the reports)."""
    return " ".join(["pcaoa", *map(shlex.quote, argv)])

