"""Local stage: polish a corridor's control points with any registered optimizer, in a trust region.

The control points fitted to a corridor are a good start, not an optimum: the fit cuts the
corridor's corners and the lift that clears the terrain adds length. Here any optimizer of
:func:`pcaoa.list_optimizers` (the PCAOA family included) minimises the plan's own cost
(:class:`~pcaoa.uav.problem.UAVProblem`: length plus penalised violation, with a small
margin) over the box ``ctrl ± radius`` (clipped to the scenario box), whose centre is the
start. CMA-ES is started at that centre with a step of a tenth of the trust region
(``x0="center"``, ``sigma0=0.1``) and DE gets 20 members (scipy's ``15 d`` would not finish
its first generation within the budget) unless told otherwise; the population methods
sample the trust region.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ....errors import ParameterError, UnknownAlgorithmError
from ...problem import UAVProblem

__all__ = ["polish", "check_refine"]

FloatArray = NDArray[np.float64]

#: optimizer parameters used by default for a local polish (a user's -p refine_params win)
_LOCAL_DEFAULTS: dict[str, dict[str, Any]] = {"cmaes": {"x0": "center", "sigma0": 0.1},
                                              "de": {"pop_size": 20}}  # scipy's 15 d members exceed the budget


def check_refine(name: str) -> None:
    """Raise :class:`~pcaoa.errors.UnknownAlgorithmError` unless ``name`` is a registered optimizer
    (or ``"none"``)."""
    if name == "none":
        return
    from ....registry import get_optimizer, list_optimizers

    try:
        get_optimizer(name)
    except UnknownAlgorithmError:
        raise UnknownAlgorithmError(
            f"refine={name!r} is not an optimizer; use one of {', '.join(list_optimizers())} or 'none'") from None


def polish(scenario: Any, ctrl: FloatArray, *, refine: str, radius: float, ds: float, margin: float,
           max_evals: int, time_limit: float | None, rng: Any, params: dict[str, Any] | None = None,
           max_iter: int | None = None) -> tuple[FloatArray, dict[str, Any]]:
    """Minimise the plan cost over the trust region ``ctrl ± radius`` with optimizer ``refine``.

    Parameters
    ----------
    scenario
        The scenario.
    ctrl
        Start control points ``(n, 3)`` (the trust region's centre).
    refine
        Registered optimizer name.
    radius
        Half-width of the trust region, per coordinate.
    ds, margin
        Sample spacing and safety margin of the cost.
    max_evals, max_iter, time_limit
        Budget: evaluations, iterations (optional), seconds (optional, checked per iteration).
    rng
        Seed or generator of the optimizer.
    params
        Optimizer parameters (validated by the optimizer).

    Returns
    -------
    ctrl : ndarray (n, 3)
        The best point found, or the start if nothing beat it.
    info : dict
        ``optimizer``, ``cost_start``, ``cost``, ``nfev``, ``time_s``, ``improved``.
    """
    from ....minimize import minimize

    t0 = time.perf_counter()
    ctrl = np.asarray(ctrl, dtype=float)
    n = ctrl.shape[0]
    problem = UAVProblem(scenario, n, ds, margin=margin)
    b = np.asarray(scenario.bounds, dtype=float)
    box_lo, box_hi = np.tile(b[:, 0], n), np.tile(b[:, 1], n)
    x0 = ctrl.ravel()
    lo = np.clip(x0 - radius, box_lo, box_hi)
    hi = np.clip(x0 + radius, box_lo, box_hi)
    flat = hi <= lo  # a coordinate pinned at the box face: give the optimizer a sliver inward
    lo = np.where(flat, np.maximum(hi - 1e-6, box_lo), lo)
    hi = np.where(flat & (hi <= lo), np.minimum(lo + 1e-6, box_hi), hi)
    kw = dict(_LOCAL_DEFAULTS.get(refine, {}))
    kw.update(params or {})
    cost_start = float(problem(x0[None])[0])
    callback = None
    if time_limit is not None:
        if not time_limit > 0:
            raise ParameterError(f"the polish time limit must be > 0 seconds, got {time_limit!r}")
        stop = t0 + float(time_limit)
        callback = lambda info: time.perf_counter() >= stop  # noqa: E731 - a one-line stop rule
    res = minimize(problem, (lo, hi), algorithm=refine, max_evals=int(max_evals), max_iter=max_iter, rng=rng,
                   callback=callback, **kw)
    improved = bool(res.fun < cost_start)
    best = np.asarray(res.x, dtype=float).reshape(n, 3) if improved else ctrl
    return best, {"optimizer": refine, "params": dict(res.params), "cost_start": cost_start,
                  "cost": float(min(res.fun, cost_start)), "nfev": int(res.nfev), "nit": int(res.nit),
                  "time_s": time.perf_counter() - t0, "improved": improved, "radius": float(radius)}
