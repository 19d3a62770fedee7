"""``--objective time|energy``: polish a planned curve for flight time or energy (SPEC §9.12).

Every planner optimises length (Eq. 3). With another objective, :func:`plan
<pcaoa.uav.planner.plan>` hands the proven curve of the planner to :func:`polish_objective`,
which minimises

    ``J(x) = F(x) + λ · violation(x)``,  ``λ = penalty · F(x₀) / length(x₀)``

over the interior control points ``x`` from the planner's ``x₀``: ``F`` is the flight time or
the energy of :func:`pcaoa.uav.flight.flight_of` (in the wind, at the cost's sample spacing)
and ``violation`` the weighted constraint terms of the length cost without its safety margin,
sampled four times finer (the same penalty, converted to ``F``'s units; the proof afterwards is
what decides). The search (:func:`_descend`) takes at most ``max_iter`` steps of a gradient step
and random moves evaluated as one batch (seeded: the same seed gives the same polish). The
result is proven like any plan (:func:`pcaoa.uav.safety.lift.lift_to_proof`) and kept only when it is
feasible and its ``F`` on the dense curve is lower than the planner's; otherwise earlier iterates
are tried (the one halfway along the descent, a quarter, ...; each raised by twice its dip first
where its dense samples dip below the terrain), and else the planner's curve stays.
So ``--objective time`` never gives a longer flight time than ``--objective length`` for the
same planner and seed. Where the corridor's route choice is made (which side of a mountain), the
objective does not enter: the polish is local.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from .flight import flight_of
from .problem import UAVProblem
from .safety.lift import LiftResult, lift_to_proof
from .spline import smooth

__all__ = ["OBJECTIVES", "objective_value", "polish_objective", "check_objective"]

FloatArray = NDArray[np.float64]

#: what ``--objective`` accepts
OBJECTIVES = ("length", "time", "energy")
#: random moves per step of the local search
BATCH = 16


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


def _descend(problem: UAVProblem, x0: FloatArray, objective: str, lam: float, max_iter: int,
             rng: np.random.Generator) -> list[FloatArray]:
    """The improving iterates of a local search from ``x0`` (``x0`` first).

    Each step evaluates, as one batch, the forward-difference gradient step at a few lengths and
    :data:`BATCH` random moves of scale ``σ`` (one random control point, or all of them); the best
    candidate is taken when it lowers ``J``. ``σ`` doubles after a random move wins and halves after
    a failed step: the penalty has kinks where the curve touches the terrain, where a gradient alone
    stalls.
    """
    lo, hi = problem.bounds[:, 0], problem.bounds[:, 1]
    span = float(np.max(hi - lo))
    h, sigma = 1e-4 * span, 0.005 * span
    x, J = x0.copy(), float(_batch(problem, x0[None], objective, lam)[0])
    iterates = [x]
    n = x.size // 3
    for _ in range(max_iter):
        if sigma < 1e-6 * span:
            break
        Xf = np.clip(x[None] + h * np.eye(x.size), lo, hi)
        g = (_batch(problem, Xf, objective, lam) - J) / np.maximum(np.diag(Xf - x[None]), 1e-300)
        cands = []
        if np.all(np.isfinite(g)) and np.any(g):
            cands.append(x[None] - (sigma * 2.0 ** np.arange(-2, 3))[:, None] * (g / np.linalg.norm(g))[None])
        moves = rng.normal(scale=sigma, size=(BATCH, x.size))
        one = rng.integers(0, n, size=BATCH // 2)
        mask = np.zeros((BATCH // 2, n, 3))
        mask[np.arange(BATCH // 2), one] = 1.0
        moves[:BATCH // 2] *= 4.0 * mask.reshape(BATCH // 2, -1)  # a single point moved further
        cands.append(x[None] + moves)
        C = np.clip(np.vstack(cands), lo, hi)
        Jc = _batch(problem, C, objective, lam)
        k = int(np.argmin(Jc))
        if Jc[k] < J:
            x, J = C[k], float(Jc[k])
            iterates.append(x)
            sigma *= 2.0 if k >= C.shape[0] - BATCH else 1.0
        else:
            sigma *= 0.5
    return iterates


def _proven(problem: UAVProblem, ctrl: FloatArray, spacing: float, lift_attempts: int) -> LiftResult:
    """Prove (and lift) ``ctrl``; where its dense samples dip below the terrain, raise it by twice the dip first."""
    sc, kw = problem.scenario, {"kind": problem.kind, "ds": problem.ds, "spacing": spacing, "attempts": lift_attempts}
    cand = lift_to_proof(sc, ctrl, **kw)
    if cand.curve.feasible and cand.polyline.feasible:
        return cand
    dip = -min(cand.curve.sampled_margins.get("terrain", 0.0), cand.polyline.sampled_margins.get("terrain", 0.0))
    if not dip > 0:
        return cand
    raised = ctrl.copy()
    raised[:, 2] = np.minimum(raised[:, 2] + 2.0 * dip, float(np.asarray(sc.bounds)[2, 1]))
    return lift_to_proof(sc, raised, **kw)


def polish_objective(problem: UAVProblem, lifted: LiftResult, objective: str, *, spacing: float,
                     lift_attempts: int = 5, extra: dict[str, Any] | None = None, max_iter: int = 60,
                     seed: int | np.random.Generator | None = 0) -> LiftResult:
    """The planner's proven curve polished for ``objective`` (see the module doc); ``lifted`` if not better.

    Parameters
    ----------
    problem
        The plan's :class:`~pcaoa.uav.problem.UAVProblem` (scenario, control points, sample spacing).
    lifted
        The planner's proven (possibly lifted) curve.
    objective
        ``"time"`` or ``"energy"`` (``"length"`` returns ``lifted``).
    spacing
        The proof's initial spacing.
    lift_attempts
        Lifts tried per candidate proof.
    extra
        The plan's ``extra``: receives ``objective`` (what was kept, the values, the gain).
    max_iter
        Steps of the local search.
    seed
        Seed of its random moves.

    Returns
    -------
    LiftResult
        The polished curve when proven and better, else ``lifted``.
    """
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
    # the penalty without the cost's safety margin: the planner's proven curve may sit closer to the terrain
    # than that margin, and pushing it away would only cost time
    flat = UAVProblem(sc, problem.n_control, problem.ds / 4.0, kind=problem.kind, penalty=problem.cost.penalty,
                      margin=0.0, weights=problem.cost.w)
    x0 = flat.encode(base)
    len0 = objective_value(flat, dense(base), "length")
    info["planner_length"] = len0
    lam = flat.cost.penalty * f0 / max(len0, 1e-12)
    its = _descend(flat, x0, objective, lam, max_iter, np.random.default_rng(seed))
    k = len(its) - 1
    tried: set[int] = set()
    while k >= 1 and k not in tried:  # the last iterate, else back along the descent by halves
        tried.add(k)
        cand = _proven(problem, problem.control_points(its[k]), spacing, lift_attempts)
        if cand.curve.feasible and cand.polyline.feasible:
            f1 = objective_value(problem, dense(cand.control_points), objective)
            if f1 < f0:
                info.update(kept="polished", iterations=k, value=f1, gain=(f0 - f1) / f0)
                return cand
        k //= 2
    return lifted
