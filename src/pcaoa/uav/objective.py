"""``--objective time|energy``: polish a planned curve for flight time or energy (SPEC §9.12).

Every planner optimises length (Eq. 3). With another objective, :func:`plan
<pcaoa.uav.planner.plan>` hands the proven curve of the planner to :func:`polish_objective`,
which minimises

    ``J(x) = F(x) + λ · violation(x)``,  ``λ = penalty · F(x₀) / length(x₀)``

over the interior control points ``x`` from the planner's ``x₀``: ``F`` is the flight time or
the energy of :func:`pcaoa.uav.flight.flight_of` (in the wind, at the cost's sample spacing)
and ``violation`` the weighted constraint terms of the length cost (the same penalty,
converted to ``F``'s units). The descent is a projected gradient with forward differences
(evaluated as one batch) and a backtracking line search, for at most ``max_iter`` steps. The
result is proven like any plan (:func:`pcaoa.uav.lift.lift_to_proof`) and kept only when it is
feasible and its ``F`` on the dense curve is lower than the planner's; otherwise the points of
the segment between them are tried (halfway, a quarter), and else the planner's curve stays.
So ``--objective time`` never gives a longer flight time than ``--objective length`` for the
same planner and seed. Where the corridor's route choice is made (which side of a mountain), the
objective does not enter: the polish is local.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from .flight import flight_of
from .lift import LiftResult, lift_to_proof
from .spline import smooth

if TYPE_CHECKING:
    from .problem import UAVProblem

__all__ = ["OBJECTIVES", "objective_value", "polish_objective", "check_objective"]

FloatArray = NDArray[np.float64]

#: what ``--objective`` accepts
OBJECTIVES = ("length", "time", "energy")


def check_objective(objective: str) -> str:
    """``objective`` if it is one of :data:`OBJECTIVES`, else a :class:`~pcaoa.errors.ParameterError`."""
    if objective not in OBJECTIVES:
        raise ParameterError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    return objective


def objective_value(problem: UAVProblem, curve: FloatArray, objective: str) -> float:
    """Length, flight time (s) or energy (Wh) of a sampled curve ``(m, 3)``."""
    if objective == "length":
        return float(np.linalg.norm(np.diff(curve, axis=0), axis=1).sum())
    f = flight_of(curve, problem.scenario.vehicle)
    return f.time_s if objective == "time" else f.energy_wh


def _batch(problem: UAVProblem, X: FloatArray, objective: str, lam: float) -> FloatArray:
    sc = problem.scenario
    viol = problem.details(X)["violation"]
    F = np.array([objective_value(problem, smooth(problem.control_points(x), sc.start, sc.goal, ds=problem.ds,
                                                  kind=problem.kind), objective) for x in X])
    return np.where(np.isfinite(F), F + lam * viol, np.inf)


def _descend(problem: UAVProblem, x0: FloatArray, objective: str, lam: float, max_iter: int) -> FloatArray:
    lo, hi = problem.bounds[:, 0], problem.bounds[:, 1]
    h = 1e-4 * float(np.max(hi - lo))
    x, J = x0.copy(), float(_batch(problem, x0[None], objective, lam)[0])
    step = 0.02 * float(np.max(hi - lo))
    for _ in range(max_iter):
        Xf = np.clip(x[None] + h * np.eye(x.size), lo, hi)
        g = (_batch(problem, Xf, objective, lam) - J) / np.maximum(np.diag(Xf - x[None]), 1e-300)
        if not np.all(np.isfinite(g)) or not np.any(g):
            break
        d = -g / np.linalg.norm(g)
        trial = np.clip(x[None] + (step * 0.5 ** np.arange(8))[:, None] * d[None], lo, hi)
        Jt = _batch(problem, trial, objective, lam)
        k = int(np.argmin(Jt))
        if not Jt[k] < J:
            break
        x, J = trial[k], float(Jt[k])
        step = 2.0 * step * 0.5**k
    return x


def polish_objective(problem: UAVProblem, lifted: LiftResult, objective: str, *, spacing: float,
                     lift_attempts: int = 5, extra: dict[str, Any] | None = None, max_iter: int = 25
                     ) -> LiftResult:
    """The planner's proven curve polished for ``objective`` (see the module doc); ``lifted`` if not better."""
    check_objective(objective)
    sc = problem.scenario
    base = lifted.control_points.reshape(-1, 3)
    info: dict[str, Any] = {"objective": objective, "kept": "planner"}
    if extra is not None:
        extra["objective"] = info
    if objective == "length" or not (lifted.curve.feasible and lifted.polyline.feasible):
        return lifted

    def dense(ctrl: FloatArray) -> FloatArray:
        return smooth(ctrl, sc.start, sc.goal, ds=spacing, kind=problem.kind)

    f0 = objective_value(problem, dense(base), objective)
    info["planner_value"] = f0
    if not np.isfinite(f0):
        return lifted
    x0 = problem.encode(base)
    len0 = objective_value(problem, dense(base), "length")
    lam = problem.cost.penalty * f0 / max(len0, 1e-12)
    x1 = _descend(problem, x0, objective, lam, max_iter)
    for t in (1.0, 0.5, 0.25):
        ctrl = problem.control_points(x0 + t * (x1 - x0))
        cand = lift_to_proof(sc, ctrl, kind=problem.kind, ds=problem.ds, spacing=spacing, attempts=lift_attempts)
        if not (cand.curve.feasible and cand.polyline.feasible):
            continue
        f1 = objective_value(problem, dense(cand.control_points), objective)
        if f1 < f0:
            info.update(kept="polished", step=t, value=f1, gain=(f0 - f1) / f0)
            return cand
    return lifted
