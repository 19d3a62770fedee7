"""Grids of independent runs, their seeds, and the executors that run them (SPEC §1, §8).

A *run* is (algorithm, variant, parameters, function, dimension, transform, run
index) under a *protocol* (the budget). Its random stream is
``SeedSequence(master, spawn_key=(crc32(function), dim, crc32(transform), run))``:
the key does **not** contain the algorithm, so every algorithm meets the same
streams on the same cell (and a Wilcoxon test can pair runs by their keys), and
nothing depends on the number of workers or the order in which runs finish. The
transform instance (shift vector, sign flips, rotation) of run ``r`` is drawn from
``instance_rng(function, dim, r, master)`` and is therefore shared by every
algorithm as well.

The executors that run a grid (inline, a process pool, Dask) live in
:mod:`pcaoa.experiments.executors`.
"""

from __future__ import annotations

import json
import time
import zlib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..errors import MissingDependencyError, ParameterError, PcaoaError, UnknownAlgorithmError
from ..problem import Problem

__all__ = [
    "TRANSFORMS", "PROTOCOLS", "PAPER_ITERATIONS", "AlgorithmSpec", "Budget", "RunSpec",
    "ProblemFactory", "benchmark_problem", "parse_algorithms", "make_budget", "build_grid",
    "seed_keys", "execute_run", "ExperimentError", "HISTORY_POINTS", "function_dim", "RunExecutor",
    "run_seed", "run_row",
]

#: transforms of the benchmark functions (SPEC §7.3); ``bias`` = shifted, except sign flips for F8
TRANSFORMS: tuple[str, ...] = ("none", "shifted", "sign-flipped", "rotated", "bias")
#: experiment protocols (SPEC §8)
PROTOCOLS: tuple[str, ...] = ("paper", "equal-fe")
#: the paper's iteration count (population / virtual population 40 are the optimizers' defaults)
PAPER_ITERATIONS = 500
#: a stored convergence history keeps at most this many records (first and last always)
HISTORY_POINTS = 1000


class ExperimentError(PcaoaError, RuntimeError):
    """A run of an experiment failed; the message names the run."""


# ----------------------------------------------------------------- algorithms
@dataclass(frozen=True)
class AlgorithmSpec:
    """An algorithm as an experiment runs it.

    Parameters
    ----------
    name
        Registered optimizer name.
    variant
        ``"paper"`` / ``"authors"`` for optimizers with a ``variant`` parameter,
        ``""`` for the others.
    params
        Extra optimizer parameters, as sorted ``(name, value)`` pairs (hashable).
    """

    name: str
    variant: str = ""
    params: tuple[tuple[str, Any], ...] = ()

    @property
    def label(self) -> str:
        """Name shown in reports: ``pcaoa`` for the paper variant, ``pcaoa[authors]`` else."""
        label = self.name if self.variant in ("", "paper") else f"{self.name}[{self.variant}]"
        if self.params:
            label += "(" + ",".join(f"{k}={v}" for k, v in self.params) + ")"
        return label

    def optimizer_params(self) -> dict[str, Any]:
        p = dict(self.params)
        if self.variant:
            p["variant"] = self.variant
        return p


def _variants_of(name: str) -> tuple[str, ...]:
    from ..registry import get_optimizer

    cls = get_optimizer(name)
    spec = cls.params.get("variant")
    choices = getattr(spec, "choices", ())
    return tuple(c for c in choices if isinstance(c, str))


def parse_algorithms(names: Iterable[str], variant: str = "paper") -> list[AlgorithmSpec]:
    """Turn names into :class:`AlgorithmSpec` objects, checking them against the registry.

    Parameters
    ----------
    names
        Registered names; ``name:variant`` (e.g. ``pcaoa:authors``) fixes the variant
        of one entry.
    variant
        ``"paper"``, ``"authors"`` or ``"both"``: the variant(s) of every optimizer
        that has a ``variant`` parameter and no explicit ``:variant``. Optimizers
        without variants run once whatever this says.

    Raises
    ------
    UnknownAlgorithmError, ParameterError
    """
    if variant not in ("paper", "authors", "both"):
        raise ParameterError(f"variant must be 'paper', 'authors' or 'both', got {variant!r}")
    out: list[AlgorithmSpec] = []
    for raw in names:
        raw = raw.strip()
        if not raw:
            continue
        name, _, explicit = raw.partition(":")
        name = name.strip().lower()
        choices = _variants_of(name)
        if explicit:
            if explicit not in choices:
                have = ", ".join(choices) if choices else "none"
                raise ParameterError(f"{name} has no variant {explicit!r} (its variants: {have})")
            wanted: tuple[str, ...] = (explicit,)
        elif not choices:
            wanted = ("",)
        elif variant == "both":
            wanted = tuple(v for v in ("paper", "authors") if v in choices) or (choices[0],)
        else:
            wanted = (variant,) if variant in choices else (choices[0],)
        for v in wanted:
            spec = AlgorithmSpec(name, v)
            if spec not in out:
                out.append(spec)
    if not out:
        raise UnknownAlgorithmError("no algorithm given: pass --algorithms NAME[,NAME...]")
    return out


# ---------------------------------------------------------------------- budget
@dataclass(frozen=True)
class Budget:
    """A protocol's budget for one run: ``max_iter`` and/or ``max_evals``.

    Attributes
    ----------
    protocol
        ``"paper"`` (iterations matched) or ``"equal-fe"`` (function evaluations matched).
    max_iter
        Iterations of the run (``paper``), else ``None``.
    max_evals
        Function evaluations of the run (``equal-fe``), else ``None``.
    """

    protocol: str
    max_iter: int | None
    max_evals: int | None


def make_budget(protocol: str, dim: int, *, evals: int | None = None, iterations: int | None = None) -> Budget:
    """The budget of ``protocol`` at dimension ``dim`` (SPEC §8).

    ``paper``: ``iterations`` (default 500) iterations, FEs not matched (each
    algorithm spends what it spends; they are recorded). ``equal-fe``: ``evals``
    FEs (default ``10000 * dim``), the schedules' ``T`` derived from it.

    Parameters
    ----------
    protocol
        ``"paper"`` or ``"equal-fe"``.
    dim
        Problem dimension (sets the ``equal-fe`` default).
    evals
        FE budget of ``equal-fe`` (refused with ``paper``).
    iterations
        Iterations of ``paper`` (refused with ``equal-fe``).

    Returns
    -------
    Budget
    """
    if protocol == "paper":
        if evals is not None:
            raise ParameterError("--evals applies to --protocol equal-fe only")
        it = PAPER_ITERATIONS if iterations is None else int(iterations)
        if it < 1:
            raise ParameterError(f"iterations must be a positive integer, got {iterations}")
        return Budget("paper", it, None)
    if protocol == "equal-fe":
        if iterations is not None:
            raise ParameterError("iterations apply to --protocol paper only; use --evals")
        ev = 10000 * int(dim) if evals is None else int(evals)
        if ev < 1:
            raise ParameterError(f"--evals must be a positive integer, got {evals}")
        return Budget("equal-fe", None, ev)
    raise ParameterError(f"unknown protocol {protocol!r}; use one of: {', '.join(PROTOCOLS)}")


# ------------------------------------------------------------------------ runs
def _crc(name: str) -> int:
    return zlib.crc32(name.encode("utf-8")) & 0xFFFFFFFF


def seed_keys(function: str, dim: int, transform: str, run: int) -> tuple[int, int, int, int]:
    """The stable spawn key of a run; independent of the algorithm (SPEC §1).

    Parameters
    ----------
    function, dim, transform, run
        The run's benchmark function, dimension, transform name and run index; the same four
        give the same key, so paired runs of different algorithms share their problem instance.

    Returns
    -------
    tuple of int
        ``(crc32(function), dim, crc32(transform), run)``.
    """
    return (_crc(function), int(dim), _crc(transform), int(run))


@dataclass(frozen=True)
class RunSpec:
    """Everything needed to repeat one run exactly.

    Attributes
    ----------
    algorithm
        The :class:`AlgorithmSpec` (name, variant, parameters).
    function
        Benchmark function name (``"F1"``, ``"bbob-f3"``, ...).
    dim
        Dimension.
    transform
        Bias-control transform (``"none"``, ``"shifted"``, ...).
    run
        Run index within the cell.
    budget
        The run's :class:`Budget`.
    master
        Master seed of the experiment.
    """

    algorithm: AlgorithmSpec
    function: str
    dim: int
    transform: str
    run: int
    budget: Budget
    master: int = 0

    @property
    def seed_keys(self) -> tuple[int, int, int, int]:
        return seed_keys(self.function, self.dim, self.transform, self.run)

    @property
    def key(self) -> str:
        """The run's identity in the store (JSON, stable across Python sessions)."""
        a = self.algorithm
        return json.dumps(
            [a.name, a.variant, [list(p) for p in a.params], self.function, self.dim, self.transform,
             self.run, self.budget.protocol, self.budget.max_iter, self.budget.max_evals, self.master],
            separators=(",", ":"), default=str,
        )


class ProblemFactory(Protocol):
    """``factory(function, dim, transform, instance, master) -> Problem`` (must be picklable)."""

    def __call__(self, function: str, dim: int, transform: str, instance: int, master: int) -> Problem: ...


class RunExecutor(Protocol):
    """``execute(spec, factory) -> row``: computes one run (must be picklable for workers)."""

    def __call__(self, spec: RunSpec, factory: ProblemFactory | None = None) -> dict[str, Any]: ...


def _benchmarks() -> Any:
    try:
        from .. import benchmarks
    except ImportError as exc:  # pragma: no cover - the package ships with benchmarks
        raise MissingDependencyError(f"pcaoa.benchmarks could not be imported ({exc})") from None
    return benchmarks


def benchmark_problem(function: str, dim: int, transform: str, instance: int, master: int) -> Problem:
    """The default problem factory: a classical function, transformed (SPEC §7).

    Parameters
    ----------
    function
        Benchmark name (``F1`` ... ``F23``, ``F6_yao``, ...).
    dim
        Dimension (ignored by fixed-dimension functions' own checks if it matches).
    transform
        One of :data:`TRANSFORMS`.
    instance, master
        Select the transform instance through ``instance_rng``.
    """
    bm = _benchmarks()
    problem = bm.get_function(function, dim)
    if transform == "none":
        return problem
    rng = bm.instance_rng(function, dim, instance, master=master)
    fn = {"shifted": "shifted", "sign-flipped": "sign_flipped", "rotated": "rotated",
          "bias": "bias_transform"}.get(transform)
    if fn is None:
        raise ParameterError(f"unknown transform {transform!r}; use one of: {', '.join(TRANSFORMS)}")
    return getattr(bm, fn)(problem, rng)


def function_dim(function: str, dim: int, factory: ProblemFactory | None = None) -> int:
    """The dimension a function actually has when asked for ``dim`` (fixed-dimension ones keep theirs)."""
    if factory is None:
        info = _benchmarks().function_info(function)
        return int(dim) if info["scalable"] else int(info["dim"])
    return int(factory(function, dim, "none", 0, 0).dim)


def build_grid(
    algorithms: Sequence[AlgorithmSpec],
    functions: Sequence[str],
    dims: Sequence[int],
    *,
    transforms: Sequence[str] = ("none",),
    runs: int = 30,
    protocol: str = "paper",
    evals: int | None = None,
    iterations: int | None = None,
    master: int = 0,
    factory: ProblemFactory | None = None,
) -> list[RunSpec]:
    """Every run of an experiment, in a fixed order.

    Fixed-dimension functions (F14–F23) run once at their own dimension whatever
    ``dims`` says.

    Parameters
    ----------
    algorithms
        The algorithms (see :func:`parse_algorithms`).
    functions
        Benchmark function names.
    dims
        Dimensions of the scalable functions.
    transforms
        Bias-control transforms, one cell per transform.
    runs
        Runs per cell.
    protocol, evals, iterations
        The budget (see :func:`make_budget`).
    master
        Master seed: every run's seed is derived from it and the run's key.
    factory
        Problem factory (default: the benchmark functions).

    Returns
    -------
    list of RunSpec

    Raises
    ------
    ParameterError, UnknownFunctionError
        On bad names or sizes (checked before anything runs).
    """
    if int(runs) < 1:
        raise ParameterError(f"--runs must be a positive integer, got {runs}")
    if int(master) < 0:
        raise ParameterError(f"--seed must be a non-negative integer, got {master}")
    for t in transforms:
        if t not in TRANSFORMS:
            raise ParameterError(f"unknown transform {t!r}; use one of: {', '.join(TRANSFORMS)}")
    if not functions:
        raise ParameterError("no function given: pass --functions F1[,F2...]")
    if not dims:
        raise ParameterError("no dimension given: pass --dims 30[,100...]")
    for d in dims:
        if int(d) < 1:
            raise ParameterError(f"dimensions must be positive integers, got {d}")
    specs: list[RunSpec] = []
    seen: set[str] = set()
    for fn in functions:
        cells = []
        for d in dims:
            real = function_dim(fn, int(d), factory)
            if real not in cells:
                cells.append(real)
        for d in cells:
            budget = make_budget(protocol, d, evals=evals, iterations=iterations)
            for t in transforms:
                for alg in algorithms:
                    for r in range(int(runs)):
                        spec = RunSpec(alg, fn, d, t, r, budget, int(master))
                        if spec.key not in seen:
                            seen.add(spec.key)
                            specs.append(spec)
    return specs


def _thin(history: Mapping[str, list[Any]], points: int = HISTORY_POINTS) -> dict[str, list[Any]]:
    n = len(history["nit"])
    if n <= points:
        return dict(history)
    idx = np.unique(np.round(np.linspace(0, n - 1, points)).astype(int))
    return {k: [v[i] for i in idx] for k, v in history.items()}


def _error(problem: Problem, f: float) -> float | None:
    if problem.f_star is None or not np.isfinite(f):
        return None
    e = float(f) - problem.f_star
    return 0.0 if e < 1e-8 else e  # SPEC §7.2: errors below 1e-8 count as 0


def run_seed(spec: RunSpec) -> np.random.SeedSequence:
    """The run's random stream: ``SeedSequence(master, spawn_key=spec.seed_keys)`` (SPEC §1)."""
    return np.random.SeedSequence(spec.master, spawn_key=spec.seed_keys)


def run_row(spec: RunSpec, **values: Any) -> dict[str, Any]:
    """A store row of ``spec``: its identity columns plus ``values`` (the run's results).

    ``extra`` (a dict) is stored as JSON; ``finished_at`` is set here.
    """
    row: dict[str, Any] = {
        "run_key": spec.key,
        "algorithm": spec.algorithm.name,
        "variant": spec.algorithm.variant,
        "label": spec.algorithm.label,
        "function": spec.function,
        "dim": spec.dim,
        "transform": spec.transform,
        "run": spec.run,
        "protocol": spec.budget.protocol,
        "max_iter": spec.budget.max_iter,
        "max_evals": spec.budget.max_evals,
        "master": spec.master,
        "seed_keys": json.dumps(list(spec.seed_keys)),
    }
    row.update(values)
    row["extra"] = json.dumps(values.get("extra") or {}, sort_keys=True)
    row["finished_at"] = time.time()
    return row


def execute_run(spec: RunSpec, factory: ProblemFactory | None = None) -> dict[str, Any]:
    """Run one :class:`RunSpec` and return its store row (executed in workers).

    A problem with a ``trace()`` method (e.g. a BBOB problem of
    :mod:`pcaoa.experiments.bbob`) has its result stored under ``extra["trace"]``.

    Parameters
    ----------
    spec
        The run.
    factory
        Problem factory (default: the benchmark functions).

    Raises
    ------
    ExperimentError
        If the run fails; the message names the run and the cause.
    """
    from ..minimize import minimize

    make = factory or benchmark_problem
    try:
        problem = make(spec.function, spec.dim, spec.transform, spec.run, spec.master)
        res = minimize(problem, algorithm=spec.algorithm.name, max_iter=spec.budget.max_iter,
                       max_evals=spec.budget.max_evals, rng=run_seed(spec), **spec.algorithm.optimizer_params())
    except PcaoaError as exc:
        raise ExperimentError(f"{spec.algorithm.label} on {spec.function} (D={spec.dim}, {spec.transform}, "
                              f"run {spec.run}): {exc}") from exc
    d = res.to_dict()
    trace = getattr(problem, "trace", None)
    return run_row(
        spec,
        params=json.dumps(d["params"], sort_keys=True),
        x=json.dumps(d["x"]),
        f=float(res.fun),
        f_star=problem.f_star,
        error=_error(problem, float(res.fun)),
        nfev=int(res.nfev),
        nit=int(res.nit),
        time_s=float(res.time_s),
        message=res.message,
        history=json.dumps(_thin(d["history"])),
        extra={"trace": trace()} if callable(trace) else {},
    )
