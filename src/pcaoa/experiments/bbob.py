"""The 24 noiseless BBOB functions as an experiment (``pcaoa bench --suite bbob``).

The functions come from IOHexperimenter's ``ioh`` package (``pip install
"pcaoa[bbob]"``), the maintained implementation of the COCO/BBOB suite. A run is
the usual :class:`~pcaoa.experiments.runner.RunSpec`: its ``function`` is
``bbob-f<fid>``, its ``run`` index encodes the BBOB instance (``run = instance +
INSTANCE_STRIDE * repetition``, so asking for more instances later reuses the
stored ones), its budget is ``evals_per_dim * dim`` FEs (protocol ``equal-fe``),
and it is stored in the same :class:`~pcaoa.experiments.store.ResultStore` as any
other run, with its exact improvement trace (FE count and precision ``f − f*`` of
each improvement that gains at least 1/20 of a decade) under ``extra["trace"]``.

The analysis (ERT, ECDF of runtimes over targets) and the IOHprofiler export live in
:mod:`pcaoa.experiments.bbob_report`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import MissingDependencyError, ParameterError
from ..problem import Problem
from .runner import AlgorithmSpec, RunSpec, make_budget

__all__ = [
    "BBOB_FIDS", "BBOB_DIMS", "BBOB_INSTANCES", "INSTANCE_STRIDE", "TRACE_STEPS_PER_DECADE", "DEFAULT_EVALS_PER_DIM",
    "BBOBProblem", "bbob_name", "bbob_fid", "bbob_problem", "bbob_grid", "instance_of", "function_names",
]

#: the noiseless functions f1 ... f24
BBOB_FIDS: tuple[int, ...] = tuple(range(1, 25))
#: dimensions run by default
BBOB_DIMS: tuple[int, ...] = (2, 5, 10, 20)
#: instances run by default
BBOB_INSTANCES: tuple[int, ...] = (1, 2, 3, 4, 5)
#: ``run = instance + INSTANCE_STRIDE * repetition``
INSTANCE_STRIDE = 1000
#: an improvement is recorded when the precision gains at least 1/20 decade
TRACE_STEPS_PER_DECADE = 20
#: default budget: FEs per dimension
DEFAULT_EVALS_PER_DIM = 1000


def _ioh() -> Any:
    try:
        import ioh
    except ImportError:
        raise MissingDependencyError('--suite bbob needs IOHexperimenter: pip install "pcaoa[bbob]"') from None
    return ioh


def bbob_name(fid: int) -> str:
    """The store's function name of BBOB function ``fid`` (``bbob-f7``)."""
    return f"bbob-f{int(fid)}"


def bbob_fid(function: str) -> int:
    """The function id of a store name (``bbob-f7`` -> 7).

    Raises
    ------
    ParameterError
        If ``function`` is not ``bbob-f1`` ... ``bbob-f24``.
    """
    m = re.fullmatch(r"bbob-f(\d+)", function)
    if m is None or int(m.group(1)) not in BBOB_FIDS:
        raise ParameterError(f"{function!r} is not a noiseless BBOB function (bbob-f1 ... bbob-f24)")
    return int(m.group(1))


def instance_of(run: int) -> tuple[int, int]:
    """``(instance, repetition)`` of a run index."""
    return int(run) % INSTANCE_STRIDE, int(run) // INSTANCE_STRIDE


class BBOBProblem(Problem):
    """A BBOB problem that records its improvement trace.

    Parameters
    ----------
    fid, instance, dim
        BBOB function id (1–24), instance (≥ 1) and dimension (≥ 2).

    Notes
    -----
    Every evaluated candidate counts, in order; the trace keeps ``(evaluations,
    precision)`` of each candidate that improves the best precision by at least
    1/:data:`TRACE_STEPS_PER_DECADE` decade (the first one always, and the first
    that reaches precision 0), so each BBOB target ``10^(k/5)`` is hit at exactly
    the recorded FE count, plus the run's best candidate.
    """

    def __init__(self, fid: int, instance: int, dim: int) -> None:
        ioh = _ioh()
        if int(fid) not in BBOB_FIDS:
            raise ParameterError(f"BBOB function ids are 1 ... 24, got {fid}")
        if int(instance) < 1:
            raise ParameterError(f"BBOB instances are positive integers, got {instance}")
        if int(dim) < 2:
            raise ParameterError(f"BBOB dimensions are at least 2, got {dim}")
        p = ioh.get_problem(int(fid), instance=int(instance), dimension=int(dim),
                            problem_class=ioh.ProblemClass.BBOB)
        self._ioh_problem = p
        super().__init__(self._evaluate, (np.asarray(p.bounds.lb, float), np.asarray(p.bounds.ub, float)),
                         name=bbob_name(fid), f_star=float(p.optimum.y), x_star=np.asarray(p.optimum.x, float),
                         meta={"suite": "bbob", "fid": int(fid), "instance": int(instance),
                               "function_name": str(p.meta_data.name)})
        self._count = 0
        self._level = math.inf  # best precision level reached, in 1/TRACE_STEPS_PER_DECADE decades
        self._trace_n: list[int] = []
        self._trace_p: list[float] = []
        self._best = (0, math.inf)  # (evaluation, precision) of the best candidate so far

    def _evaluate(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        y = np.asarray(self._ioh_problem(X), dtype=float).reshape(-1)
        self._record(y)
        return y

    def _record(self, y: ArrayLike) -> None:
        assert self.f_star is not None
        prec = np.maximum(np.asarray(y, dtype=float) - self.f_star, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            levels = np.floor(np.log10(prec) * TRACE_STEPS_PER_DECADE)
        levels = np.where(np.isnan(levels), np.inf, levels)
        if prec.size and np.nanmin(prec) < self._best[1]:
            i = int(np.nanargmin(prec))
            self._best = (self._count + i + 1, float(prec[i]))
        for i in np.flatnonzero(levels < self._level):  # few: each lowers the level
            if levels[i] < self._level:
                self._level = float(levels[i])
                self._trace_n.append(self._count + int(i) + 1)
                self._trace_p.append(float(prec[i]))
        self._count += prec.size

    def trace(self) -> dict[str, Any]:
        """``{"evaluations": [...], "precision": [...], "total": n}``: the recorded improvements.

        The last entry is always the best candidate of the run (added if its gain over
        the last recorded improvement was below 1/20 decade).
        """
        n, p = list(self._trace_n), list(self._trace_p)
        if self._best[0] and (not p or self._best[1] < p[-1]):
            n.append(self._best[0])
            p.append(self._best[1])
        return {"evaluations": n, "precision": p, "total": int(self._count)}


def bbob_problem(function: str, dim: int, transform: str, instance: int, master: int) -> BBOBProblem:
    """Problem factory of BBOB runs (see :class:`~pcaoa.experiments.runner.ProblemFactory`).

    ``instance`` is the run index; its BBOB instance is ``run % INSTANCE_STRIDE``.
    ``transform`` must be ``"none"`` (BBOB instances are the suite's own
    transformations); ``master`` is not used (the instance fixes the function).
    """
    if transform != "none":
        raise ParameterError(f"BBOB functions take no extra transform, got {transform!r}")
    iid, _ = instance_of(instance)
    return BBOBProblem(bbob_fid(function), iid, dim)


def function_names(fids: Sequence[int] = BBOB_FIDS) -> dict[int, str]:
    """The suite's names of the functions (``{1: "Sphere", ...}``)."""
    ioh = _ioh()
    return {int(f): str(ioh.get_problem(int(f), instance=1, dimension=2,
                                        problem_class=ioh.ProblemClass.BBOB).meta_data.name) for f in fids}


def bbob_grid(
    algorithms: Sequence[AlgorithmSpec],
    *,
    fids: Sequence[int] = BBOB_FIDS,
    dims: Sequence[int] = BBOB_DIMS,
    instances: Sequence[int] = BBOB_INSTANCES,
    repetitions: int = 1,
    evals_per_dim: int = DEFAULT_EVALS_PER_DIM,
    master: int = 0,
) -> list[RunSpec]:
    """Every run of a BBOB experiment, in a fixed order (dimension, function, algorithm, instance).

    Parameters
    ----------
    algorithms
        What runs (see :func:`~pcaoa.experiments.runner.parse_algorithms`).
    fids, dims, instances
        BBOB function ids (1–24), dimensions (≥ 2) and instances (1 ... 999).
    repetitions
        Runs per instance (1, COCO's convention: the instances are the repetitions).
    evals_per_dim
        Budget of each run in FEs per dimension.
    master
        Master seed of the runs' streams.

    Raises
    ------
    ParameterError
    """
    bad = [f for f in fids if int(f) not in BBOB_FIDS]
    if bad or not fids:
        raise ParameterError(f"BBOB function ids are 1 ... 24, got {list(fids)}")
    if not dims or any(int(d) < 2 for d in dims):
        raise ParameterError(f"BBOB dimensions are integers >= 2, got {list(dims)}")
    if not instances or any(not 1 <= int(i) < INSTANCE_STRIDE for i in instances):
        raise ParameterError(f"BBOB instances are integers in 1 ... {INSTANCE_STRIDE - 1}, got {list(instances)}")
    if int(repetitions) < 1:
        raise ParameterError(f"repetitions must be a positive integer, got {repetitions}")
    if int(evals_per_dim) < 1:
        raise ParameterError(f"the budget per dimension must be a positive integer, got {evals_per_dim}")
    if int(master) < 0:
        raise ParameterError(f"--seed must be a non-negative integer, got {master}")
    specs: list[RunSpec] = []
    for d in dict.fromkeys(int(d) for d in dims):
        budget = make_budget("equal-fe", d, evals=int(evals_per_dim) * d)
        for fid in dict.fromkeys(int(f) for f in fids):
            for alg in algorithms:
                for rep in range(int(repetitions)):
                    for iid in dict.fromkeys(int(i) for i in instances):
                        specs.append(RunSpec(alg, bbob_name(fid), d, "none", iid + INSTANCE_STRIDE * rep,
                                             budget, int(master)))
    return specs
