"""The single ask → evaluate → tell loop, with termination, callbacks and timing."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from .errors import BudgetError, ParameterError
from .evaluator import Evaluator, NanPolicy
from .optimizers.base import Optimizer, as_generator
from .problem import Problem, wrap_scalar
from .registry import get_optimizer
from .result import (
    STATUS_BUDGET,
    STATUS_CALLBACK,
    STATUS_ITERATIONS,
    STATUS_MESSAGES,
    STATUS_TIME_LIMIT,
    History,
    Result,
)

__all__ = ["minimize", "make_problem", "split_rng"]

Callback = Callable[[dict[str, Any]], bool | None]


def make_problem(fun_or_problem: Any, bounds: Any = None, *, vectorized: bool = True) -> Problem:
    """Return ``fun_or_problem`` as a :class:`Problem` (wrapping a bare function)."""
    if isinstance(fun_or_problem, Problem):
        if bounds is not None:
            return fun_or_problem.with_objective(fun_or_problem.evaluate, bounds=bounds)
        return fun_or_problem
    if not callable(fun_or_problem):
        raise TypeError("minimize needs a Problem or a callable objective")
    fun = fun_or_problem if vectorized else wrap_scalar(fun_or_problem)
    name = getattr(fun_or_problem, "__name__", "objective")
    return Problem(fun, bounds, name=name)


def _check_budget(name: str, value: Any) -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise BudgetError(f"{name} must be a positive integer, got {value!r}")
    if value < 1:
        raise BudgetError(f"{name} must be a positive integer, got {value}")
    return int(value)


def _check_time_limit(time_limit: Any) -> float | None:
    """A wall-clock limit as a positive finite float (``None``: no limit)."""
    if time_limit is None:
        return None
    if isinstance(time_limit, bool) or not isinstance(time_limit, (int, float, np.integer, np.floating)) \
            or not time_limit > 0 or not np.isfinite(time_limit):
        raise BudgetError(f"time_limit must be a positive number of seconds, got {time_limit!r}")
    return float(time_limit)


def split_rng(
    rng: int | np.random.Generator | np.random.SeedSequence | None,
) -> tuple[np.random.Generator, np.random.Generator, int | None]:
    """Two independent generators (optimizer, objective noise) and a recordable seed.

    An ``int`` or ``None`` becomes a :class:`numpy.random.SeedSequence` whose
    entropy is returned as the seed, so the run can be repeated exactly.
    """
    if isinstance(rng, np.random.Generator):
        return rng, rng.spawn(1)[0], None
    as_generator(rng if not isinstance(rng, np.random.SeedSequence) else None)  # type check
    ss = rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)
    seed = int(ss.entropy) if (isinstance(ss.entropy, int) and not ss.spawn_key) else None
    opt_ss, noise_ss = ss.spawn(2)
    return np.random.default_rng(opt_ss), np.random.default_rng(noise_ss), seed


def minimize(
    fun_or_problem: Problem | Callable[..., Any],
    bounds: Any = None,
    *,
    algorithm: str = "pcaoa",
    max_iter: int | None = None,
    max_evals: int | None = None,
    rng: int | np.random.Generator | np.random.SeedSequence | None = None,
    vectorized: bool = True,
    nan_policy: NanPolicy = "raise",
    callback: Callback | None = None,
    x0: Any = None,
    time_limit: float | None = None,
    **params: Any,
) -> Result:
    """Minimise a batch objective over a box with a registered optimizer.

    Parameters
    ----------
    fun_or_problem
        A :class:`Problem`, or a function mapping an ``(n, d)`` array to ``(n,)``
        values (with ``vectorized=False``: a ``(d,)`` vector to a float).
    bounds
        Sequence of ``(low, high)`` pairs, or a ``(lower, upper)`` pair of arrays.
        Required for a bare function.
    algorithm
        Registered optimizer name (see :func:`pcaoa.list_optimizers`).
    max_iter, max_evals
        Stop after this many iterations or function evaluations, whichever comes
        first; ``max_evals`` is never exceeded. With only ``max_evals``, the number
        of iterations that drives the schedules is derived from it. With neither,
        the optimizer's default (500 iterations) is used.
    rng
        Seed or generator. The same seed gives the same result.
    vectorized
        Whether a bare ``fun`` is a batch function.
    nan_policy
        ``"raise"`` (default) or ``"inf"``; see :class:`~pcaoa.evaluator.Evaluator`.
    callback
        Called after every iteration with a dict (``nit``, ``nfev``, ``best_f``,
        ``best_x``); returning True or raising ``StopIteration`` (scipy's
        convention) stops the run (``status`` 3).
    x0
        A starting point inside the box, shape ``(d,)``. Each optimizer documents
        its use in its ``x0_use`` attribute: the first member of the initial
        population (population methods, evaluated first), the mean of the PV
        and an initial elite (compact methods, evaluated first), the initial
        mean (``cmaes``). For ``cmaes`` the strings ``"random"`` / ``"center"``
        still select its own ``x0`` parameter.
    time_limit
        Wall-clock seconds after which the run stops (checked after every
        evaluated batch; ``status`` 2).
    **params
        Algorithm parameters (unknown names raise :class:`ParameterError`).

    Returns
    -------
    Result
        ``status``: 0 the iterations are done, 1 the FE budget is used up, 2 the
        time limit passed, 3 the callback stopped the run; ``success`` is True for
        0 and 1 (with a finite value).

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum((X - 1) ** 2, axis=1), [(-5, 5)] * 4,
    ...                      algorithm="aoa", max_iter=50, rng=1)
    >>> res.nit, res.nfev
    (50, 2040)
    """
    problem = make_problem(fun_or_problem, bounds, vectorized=vectorized)
    if isinstance(x0, str):  # an optimizer's own "x0" parameter (cmaes: "random" / "center")
        params["x0"], x0 = x0, None
    time_limit = _check_time_limit(time_limit)
    cls: type[Optimizer] = get_optimizer(algorithm)
    p = cls.validate_params(params)
    max_iter = _check_budget("max_iter", max_iter)
    max_evals = _check_budget("max_evals", max_evals)
    if nan_policy not in ("raise", "inf"):
        raise ParameterError(f"nan_policy must be 'raise' or 'inf', got {nan_policy!r}")
    T = max_iter if max_iter is not None else (
        cls.iterations_for_budget(max_evals, problem.dim, p) if max_evals is not None else cls.default_max_iter)
    opt_rng, noise_rng, seed = split_rng(rng)
    kw = dict(p)
    if x0 is not None:  # a point (cmaes's own string "x0" parameter then keeps its default)
        kw["x0"] = x0
    opt = cls(problem, max_iter=T, rng=opt_rng, **kw)
    ev = Evaluator(problem, max_evals, nan_policy=nan_policy, rng=noise_rng)

    nits: list[int] = []
    fes: list[int] = []
    bests: list[float] = []
    status = STATUS_ITERATIONS
    t0 = time.perf_counter()
    while True:
        X = opt.ask()
        y = ev(X)
        event = opt.tell(X, y)
        if event is not None:
            nits.append(opt.t)
            fes.append(ev.nfev)
            bests.append(ev.best_f)
            if event == "iteration" and callback is not None:
                try:
                    stop = callback({"nit": opt.t, "nfev": ev.nfev, "best_f": ev.best_f,
                                     "best_x": ev.best_x.copy()})
                except StopIteration:
                    stop = True
                if stop:
                    status = STATUS_CALLBACK
                    break
        if ev.exhausted:
            status = STATUS_BUDGET
        elif event == "iteration" and opt.t >= T:
            status = STATUS_ITERATIONS
            break
        elif time_limit is not None and time.perf_counter() - t0 >= time_limit:
            status = STATUS_TIME_LIMIT
        else:
            continue
        if event is None:  # stopped inside an iteration: record the partial one
            nits.append(opt.t + 1)
            fes.append(ev.nfev)
            bests.append(ev.best_f)
        break
    elapsed = time.perf_counter() - t0
    history = History(np.asarray(nits, dtype=np.int64), np.asarray(fes, dtype=np.int64),
                      np.asarray(bests, dtype=float))
    return Result(
        x=ev.best_x, fun=ev.best_f, nfev=ev.nfev, nit=opt.t, time_s=elapsed, message=STATUS_MESSAGES[status],
        algorithm=cls.name, params=dict(p), seed=seed, history=history, problem=problem.name, status=status,
    )
