"""The ``reference`` planner: the reference's certified ``ub`` path fitted by the spline model (SPEC §9.5).

The ``ub`` polyline of :func:`pcaoa.uav.planners.reference.compute_reference` is fitted by the project's
B-spline with ``n_control`` control points, lifted until the curve is proven
(:func:`pcaoa.uav.safety.lift.prove_curve`), and polished by Nelder-Mead on the plan's own cost.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ....optimizers.params import Bool, Float, Int, Param
from ...problem import UAVProblem
from ...safety.lift import prove_curve
from ...safety.settings import ProofSettings, proof_settings
from ...safety.validity import scale_of, validity_of
from ...spline import fit_control_points, smooth
from ...vehicle import climb_limits
from ..registry import PlannerOutput, register_planner
from .compute import compute_reference

if TYPE_CHECKING:
    from ...scenario import Scenario

__all__ = ["reference_planner", "fit_reference_spline", "REFERENCE_PARAMS"]

FloatArray = NDArray[np.float64]


def _spline_check(scenario: Scenario, ctrl: FloatArray, ds: float, spacing: float) -> tuple[bool, float, float]:
    """``(feasible, length, min clearance)`` of a control net as :func:`pcaoa.uav.planner.plan` proves it."""
    c1, c2, _ = prove_curve(scenario, ctrl, kind="bspline", ds=ds, spacing=spacing)
    curve = smooth(ctrl, scenario.start, scenario.goal, ds=spacing)
    length = float(np.linalg.norm(np.diff(curve, axis=0), axis=1).sum())
    return bool(c1.feasible and c2.feasible), length, float(min(c1.min_clearance, c2.min_clearance))


def _lift_until_feasible(scenario: Scenario, ctrl: FloatArray, ds: float, spacing: float,
                         lifts: tuple[float, ...]) -> tuple[FloatArray, float, float] | None:
    """Raise every control point by the smallest of ``lifts`` that makes the spline certified."""
    zmax = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    for lift in lifts:
        c = ctrl.copy()
        c[:, 2] = np.minimum(c[:, 2] + lift, zmax)
        ok, length, _ = _spline_check(scenario, c, ds, spacing)
        if ok:
            return c, length, lift
    return None


#: the polish's cost sees the vehicle's limits this much stricter (climb and descent angles, turn radius)
LIMIT_SLACK = 0.02


def _polish_scenario(scenario: Scenario, slack: float = LIMIT_SLACK) -> Scenario:
    """The scenario with its climb/descent and turn limits ``slack`` stricter, for the polish's cost.

    The polish converges onto the limits (its penalty is zero there), where the proof's bound of the
    climb angle or the curvature lies just beyond them and no lift closes it (raising every control
    point steepens the climb from the fixed start); a little slack leaves the proof room.
    """
    from dataclasses import replace

    veh = scenario.vehicle
    lim = scenario.limits
    if not slack or (climb_limits(scenario) == (None, None) and getattr(veh, "min_turn_radius", None) is None):
        return scenario  # nothing to tighten: the same scenario (the polish is not run twice)

    def tight(a: float | None) -> float | None:
        return None if a is None else a * (1.0 - slack)

    out = scenario
    if lim is not None and lim.max_climb_deg is not None:
        out = replace(out, limits=replace(lim, max_climb_deg=tight(lim.max_climb_deg)))
    if veh is not None:
        r = veh.min_turn_radius
        out = replace(out, vehicle=replace(veh, max_climb_deg=tight(veh.max_climb_deg),
                                           max_descent_deg=tight(veh.max_descent_deg),
                                           min_turn_radius=None if r is None else r * (1.0 + slack)))
    return out


def _polish(problem: UAVProblem, fit: FloatArray, restarts: int, maxfev: int, deadline: float | None
            ) -> tuple[FloatArray, int]:
    """Nelder-Mead restarts on ``problem``'s cost from ``fit``: the control net found and the evaluations used."""
    from scipy.optimize import minimize as sp_minimize

    n = fit.shape[0]
    b = np.tile(np.asarray(problem.scenario.bounds, dtype=float), (n, 1))

    def cost(x: FloatArray) -> float:
        return float(problem(np.clip(x, b[:, 0], b[:, 1])[None])[0])

    x, nfev = fit.ravel(), 0
    for _ in range(max(0, int(restarts))):
        if deadline is not None and time.perf_counter() >= deadline:
            break
        res = sp_minimize(cost, x, method="Nelder-Mead",
                          options={"maxfev": int(maxfev), "adaptive": True, "xatol": 1e-7, "fatol": 1e-10})
        nfev += int(res.nfev)
        x = np.clip(res.x, b[:, 0], b[:, 1])
    return x.reshape(n, 3), nfev


def _push_until_feasible(scenario: Scenario, ctrl: FloatArray, ds: float, spacing: float,
                         scale: float) -> tuple[FloatArray, float, float] | None:
    """Move the control points out of the constraints that can push points (no-fly zones), then lift.

    Beside a zone without a ceiling no lift helps: the control points go sideways instead, out of
    every zone widened by a margin that doubles (``0.5 * scale`` up to ``8 * scale``) until the
    spline, lifted by the smallest of a few lifts, is certified.
    """
    movers = [c for c in validity_of(scenario).constraints if hasattr(c, "project")]
    zmax = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    for margin in (0.5 * scale * 2.0 ** k for k in range(5) if movers):
        c = ctrl.copy()
        for con in movers:
            c = con.project(c, margin, zmax)
        found = _lift_until_feasible(scenario, c, ds, spacing, (0.0, *(0.25 * scale * 4.0 ** k for k in range(-1, 3))))
        if found is not None:
            return found
    return None


def fit_reference_spline(scenario: Scenario, path: FloatArray, n_control: int, *, restarts: int = 6,
                         maxfev: int = 2000, time_limit: float | None = None, proof: ProofSettings | None = None
                         ) -> tuple[FloatArray, dict[str, Any]]:
    """Control points of the path model that follow the reference path and are certified feasible.

    1. Least-squares fit of the ``n_control`` interior control points to the polyline
       (:func:`pcaoa.uav.spline.fit_control_points`). A few control points cannot follow a path
       that hugs the terrain, so the fit usually dips into it.
    2. Feasible fallback: the fit with every control point raised by the smallest lift in
       ``0.25, 0.5, 1, 2, ...`` that passes the plan's certification (curve at spacing 0.05 and
       output polyline at ``ds``); when no lift does (beside a no-fly zone without a ceiling), the
       control points are first pushed out of the zones by a growing margin
       (:func:`_push_until_feasible`).
    3. Polish: Nelder-Mead (with ``restarts`` restarts of ``maxfev`` evaluations) on the plan's own
       cost (:class:`pcaoa.uav.problem.UAVProblem`) from the least-squares fit; the result, raised by
       the smallest lift in ``0, 0.01, 0.03, ...`` that certifies it, replaces the fallback if shorter.
       When no lift certifies it and the scenario has climb or turn limits, the polish is run again
       with those limits :data:`LIMIT_SLACK` stricter (:func:`_polish_scenario`): a polish onto the
       limits themselves leaves the proof's bound just beyond them, which no lift closes.

    The result is thus the best spline of the model found near the reference path, certified exactly as
    every other plan is.

    Returns
    -------
    ctrl : ndarray (n_control, 3)
    info : dict
        ``fit_length`` (feasible fallback), ``lift``, ``polished_length``, ``polish_slack``, ``nfev``.
    """
    t0 = time.perf_counter()
    scale = scale_of(scenario)
    proof = proof_settings(scenario) if proof is None else proof
    ds, spacing = proof.ds, proof.spacing
    fit = fit_control_points(path, n_control, scenario.start, scenario.goal, bounds=scenario.bounds)
    lifts = tuple(0.25 * scale * 2.0 ** k for k in range(10))
    base = _lift_until_feasible(scenario, fit, ds, spacing, (0.0, *lifts))
    if base is None:  # beside a no-fly zone without a ceiling, say: sideways, not up
        base = _push_until_feasible(scenario, fit, ds, spacing, scale)
    info: dict[str, Any] = {"n_control": int(n_control), "nfev": 0}
    best: tuple[FloatArray, float] | None = None
    if base is not None:
        best = (base[0], base[1])
        info.update({"fit_length": base[1], "fit_lift": base[2]})
    for slack in (0.0, LIMIT_SLACK):  # with slack only when the polish on the limits themselves is not certified
        if slack and (info.get("polished_length") is not None or _polish_scenario(scenario, slack) is scenario):
            break
        x, nfev = _polish(UAVProblem(_polish_scenario(scenario, slack), n_control, ds), fit, restarts, maxfev,
                          None if time_limit is None else t0 + time_limit)
        info["nfev"] += nfev
        if nfev:
            small = (0.0, *(0.01 * scale * 3.0 ** k for k in range(8)))
            polished = _lift_until_feasible(scenario, x, ds, spacing, small)
            if polished is not None:
                info.update({"polished_length": polished[1], "polish_lift": polished[2], "polish_slack": slack})
                if best is None or polished[1] < best[1]:
                    best = (polished[0], polished[1])
    if best is None:  # nothing certified: return the highest lift (the plan will say infeasible)
        c = fit.copy()
        c[:, 2] = np.minimum(c[:, 2] + lifts[-1], float(np.asarray(scenario.bounds)[2, 1]))
        best = (c, math.inf)
    info["length"] = best[1]
    info["time_s"] = time.perf_counter() - t0
    return best[0], info


def reference_planner(scenario: Scenario, *, n_control: int = 5, rng: Any = None, max_iter: int | None = None,
                      time_limit: float | None = None, cache_dir: str | Path | None = None,
                      use_cache: bool = True, polish_restarts: int = 6, polish_fev: int = 2000,
                      request: Any = None, **params: Any) -> PlannerOutput:
    """The ``reference`` planner: the certified ``ub`` path, fitted by the spline model and polished.

    ``max_iter`` (if given) overrides ``polish_restarts``, the number of Nelder-Mead restarts (of
    ``polish_fev`` evaluations each) of the polish; ``time_limit`` bounds the polish; other ``params``
    (``lattice_spacing``, ``maxfev``, ``max_vertices``, ``n_routes``, ...) go to
    :func:`compute_reference`. The ``ub`` polyline itself is returned as ``path`` (kept by the plan
    as ``extra.polyline``). ``rng`` is unused: the computation is deterministic.
    """
    ref = compute_reference(scenario, cache_dir=cache_dir, use_cache=use_cache, **params)
    restarts = polish_restarts if max_iter is None else int(max_iter)
    ctrl, info = fit_reference_spline(scenario, ref.path, n_control, restarts=restarts, maxfev=polish_fev,
                                      time_limit=time_limit, proof=None if request is None else request.proof)
    return PlannerOutput(control_points=ctrl, path=np.asarray(ref.path, dtype=float), nfev=int(info["nfev"]),
                         params={"lb0": ref.lb0, "lb1": ref.lb1, "ub": ref.ub, "reference_cached": ref.cached,
                                 "polish_restarts": restarts, "polish_fev": polish_fev, "fit": info})


#: parameters of the ``reference`` planner (the polish, the cache, and :func:`compute_reference`'s options)
REFERENCE_PARAMS: dict[str, Param] = {
    "polish_restarts": Int(6, "Nelder-Mead restarts of the polish (max_iter overrides it)", low=0),
    "polish_fev": Int(2000, "evaluations per polish restart", low=1),
    "cache_dir": Param(None, "reference cache directory (default: $PCAOA_CACHE_DIR or ~/.cache/pcaoa)"),
    "use_cache": Bool(True, "read and write the reference cache"),
    "lattice_spacing": Float(2.0, "lattice spacing of the initial routes (preset units)", low=0.0, low_open=True),
    "opt_step": Float(0.25, "floor sampling while refining the ground track", low=0.0, low_open=True),
    "final_step": Float(0.02, "floor sampling of the final path", low=0.0, low_open=True),
    "max_vertices": Int(11, "largest number of interior ground-track vertices", low=1),
    "maxfev": Int(3000, "Nelder-Mead budget per ground-track round", low=1),
    "n_routes": Int(3, "distinct lattice routes refined", low=1),
    "n_planes": Int(120, "cut-plane positions of the lower bound's coarse search", low=1),
    "two_planes": Bool(True, "strengthen the lower bound with ordered pairs of planes"),
    "chain": Int(6, "planes added to the pair where the bracket stays above chain_threshold (0: off)", low=0),
    "chain_threshold": Float(0.005, "bracket (ub - lb1) / lb1 above which the chain of planes is grown", low=0.0),
}

register_planner(
    "reference", reference_planner,
    "certified near-optimal path (lattice, shortcut, convex-hull altitude profile), fitted by the spline "
    "model and polished; also gives the lower bound lb1",
    "this project, SPEC 9.5 (cut lower bound and hull-profile refinement)",
    REFERENCE_PARAMS,
)
