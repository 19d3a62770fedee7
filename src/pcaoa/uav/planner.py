"""Planning: any registered optimizer or planner → a certified :class:`Plan` (SPEC §9.4).

Every optimizer name of :func:`pcaoa.list_optimizers` is a planner through
:func:`pcaoa.minimize` on a :class:`~pcaoa.uav.problem.UAVProblem`. Other planners
(``"aca"``, ``"reference"``, the OMPL ones, ``"corridor"``) register a function with
:func:`register_planner` (:mod:`pcaoa.uav.planners.registry`, re-exported here).

Whatever produced them, the control points are smoothed and scored by the same cost,
and the curve is proven valid (:mod:`pcaoa.uav.safety.validity`, SPEC §9.7), lifted first if its
proof needs it (:mod:`pcaoa.uav.safety.lift`).
"""

from __future__ import annotations

import inspect
import json
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._progress import report
from ..errors import ParameterError, UnknownAlgorithmError
from ..registries import kind_of
from ..result import History, _jsonable
from .energy import END_MODES, plan_flight
from .flight import Flight
from .objective import check_objective
from .plandoc import PLAN_SCHEMA_VERSION, PlanDocument
from .planners.registry import (
    PLANNER_MODULES,
    PlannerOutput,
    check_planner_params,
    describe_planners,
    get_planner,
    planner_names,
    planner_spec,
    register_planner,
)
from .problem import UAVProblem, check_n_control_cap
from .request import PlanRequest, make_request
from .safety import decide
from .safety.constraints import Certification
from .safety.lift import lift_to_proof
from .safety.validity import scale_of
from .scenario import Scenario, load_scenario
from .spline import SplineKind, fit_control_points, smooth

__all__ = ["Plan", "PlannerOutput", "plan", "register_planner", "list_planners", "get_planner", "describe_planners",
           "scale_of", "PLANNER_MODULES", "DEFAULT_ALGORITHM", "resolve_n_control", "NControl"]

#: what :func:`plan` and ``pcaoa plan`` use when no algorithm is named (issue 12)
DEFAULT_ALGORITHM = "corridor"

#: ``n_control``: a number of interior control points, ``"auto"`` (as the corridor needs), or None
#: (the planner's own default: ``"auto"`` for ``corridor``, 5 for everything else)
NControl = int | str | None


def list_planners() -> list[str]:
    """Every name :func:`plan` accepts: registered optimizers and planners, sorted."""
    from ..registry import list_optimizers

    return sorted({*list_optimizers(), *planner_names()})


@dataclass
class Plan:
    """A certified plan (SPEC §9.4). ``to_dict()`` gives the fields of ``plan.json``.

    Attributes
    ----------
    scenario
        The :class:`~pcaoa.uav.scenario.Scenario` planned in.
    algorithm
        The optimizer or planner name.
    params
        The planner's parameters and diagnostics (``corridor``: every stage's lengths and times).
    seed
        The seed of the run (``None`` when none was given).
    nfev
        Cost evaluations (or collision checks) the planner spent.
    time_s
        Wall time of planning and proof, in seconds.
    length
        Length of the smoothed path.
    feasible
        Whether the path is proven clear of terrain + clearance, threats, the box and the altitude
        band over the whole curve, and within the flight limits (SPEC §9.7).
    min_clearance
        Smallest height above the terrain at the sampled points.
    terms
        Violation of each constraint term (all 0 when feasible).
    control_points
        ``(n, 3)`` interior control points of the spline.
    path
        ``(m, 3)`` dense samples of the smoothed path, start to goal.
    history
        Convergence history of the optimizer, or ``None`` for planners without one.
    cost
        Value of the cost of Eq. (3) at the plan.
    certification
        The :class:`~pcaoa.uav.safety.constraints.Certification` (proof status, proven bound, samples).
    problem
        The path-model options (control points, sample spacing, spline kind, penalty).
    extra
        Anything else worth keeping (a planner's polyline, the reason of infeasibility, lifts).
    flight
        Flight time and energy at the vehicle's cruise speed (:class:`~pcaoa.uav.flight.Flight`).
    """

    scenario: Scenario
    algorithm: str
    params: dict[str, Any]
    seed: int | None
    nfev: int
    time_s: float
    length: float
    feasible: bool
    min_clearance: float
    terms: dict[str, float]
    control_points: NDArray[np.float64]
    path: NDArray[np.float64]
    history: History | None
    cost: float
    certification: Certification
    problem: dict[str, Any] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)
    flight: Flight | None = None  # time and energy at the scenario vehicle's cruise speed (SPEC 9.8)

    def to_dict(self) -> PlanDocument:
        """JSON-friendly dict: the ``plan.json`` document (:class:`~pcaoa.uav.plandoc.PlanDocument`)."""
        d: dict[str, Any] = {
            "schema_version": PLAN_SCHEMA_VERSION,
            "scenario": self.scenario.name,
            "scenario_doc": self.scenario.to_dict(),
            "algorithm": self.algorithm,
            "params": _jsonable(self.params),
            "seed": self.seed,
            "nfev": int(self.nfev),
            "time_s": float(self.time_s),
            "length": float(self.length),
            "feasible": bool(self.feasible),
            "min_clearance": float(self.min_clearance),
            "clearance_lower_bound": _jsonable(self.certification.clearance_lower_bound),
            "terms": {k: float(v) for k, v in self.terms.items()},
            "cost": _jsonable(float(self.cost)),
            "control_points": np.asarray(self.control_points, dtype=float).tolist(),
            "path": np.asarray(self.path, dtype=float).tolist(),
            "history": self.history.to_dict() if self.history is not None else {"nit": [], "nfev": [], "best": []},
            "problem": _jsonable(self.problem),
            "certification": self.certification.to_dict(),
        }
        if self.flight is not None:
            d["flight"] = self.flight.to_dict()
        if self.extra:
            d["extra"] = _jsonable({k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v)
                                    for k, v in self.extra.items()})
        return PlanDocument(d)

    def to_json(self, **kw: Any) -> str:
        return json.dumps(self.to_dict(), **kw)

    def summary(self) -> str:
        """A few human-readable lines."""
        return (f"{self.algorithm} on {self.scenario.name}: length {self.length:.2f}, "
                f"{'proven feasible' if self.feasible else 'INFEASIBLE'}, min clearance {self.min_clearance:.3f} "
                f"(proven >= {self.certification.clearance_lower_bound:.3f}), "
                f"{self.nfev} FEs, {self.time_s:.2f} s"
                + (f", {self.control_points.shape[0]} control points ({self.params['waypoints_per_km']:.3g} per km)"
                   if isinstance(self.params.get("waypoints_per_km"), float) else "")
                + (f"; flight {self.flight.summary()}" if self.flight is not None else ""))


_Run = tuple[int, Any, dict[str, Any], int | None]  # nfev, history, params, recorded seed


def _run_planner(req: PlanRequest, algorithm: str, n_req: int | str | None, n_int: int, kind: SplineKind,
                 params: dict[str, Any], extra: dict[str, Any]) -> tuple[NDArray[np.float64], _Run]:
    """Run a registered planner on the request; its control points (a polyline is fitted) and run record."""
    sc, term = req.scenario, req.termination
    if term.max_evals is not None:
        raise ParameterError(f"max_evals applies to optimizers; planner {algorithm!r} takes max_iter / time_limit")
    fn = planner_spec(algorithm).fn
    params = check_planner_params(algorithm, params)
    if "request" in inspect.signature(fn).parameters:  # a planner that takes the request gets it whole
        params["request"] = req
    out = fn(sc, n_control=n_req, rng=req.rng, max_iter=term.max_iter, time_limit=term.time_limit, **params)
    if out.control_points is None:
        if out.path is None:
            raise ParameterError(f"planner {algorithm!r} returned neither control points nor a path")
        ctrl = fit_control_points(out.path, n_int, sc.start, sc.goal, kind=kind, bounds=sc.bounds)
        extra["polyline"] = np.asarray(out.path, dtype=float)
    else:
        ctrl = np.asarray(out.control_points, dtype=float).reshape(-1, 3)
        if out.path is not None:
            extra["polyline"] = np.asarray(out.path, dtype=float)
    run_params = dict(out.params)
    if run_params.get("reason"):  # the planner knows why there is no feasible path
        extra["reason"] = str(run_params["reason"])
    return ctrl, (int(out.nfev), out.history, run_params, req.seed)


def _run_optimizer(req: PlanRequest, algorithm: str, problem: UAVProblem, params: dict[str, Any],
                   extra: dict[str, Any]) -> tuple[NDArray[np.float64], _Run]:
    """Run a registered optimizer through :func:`pcaoa.minimize` (which owns its seeding and budget)."""
    from ..minimize import minimize
    from ..registry import get_optimizer

    try:
        get_optimizer(algorithm)
    except UnknownAlgorithmError:
        raise UnknownAlgorithmError(
            f"unknown algorithm {algorithm!r}; optimizers and planners are: {', '.join(list_planners())}"
        ) from None
    term = req.termination
    res = minimize(problem, algorithm=algorithm, max_iter=term.max_iter, max_evals=term.max_evals, rng=req.seed,
                   callback=term.callback(), **params)
    extra["message"] = res.message
    return problem.control_points(res.x), (res.nfev, res.history, dict(res.params), res.seed)


def resolve_n_control(scenario: Scenario, n_control: NControl, algorithm: str) -> int | str | None:
    """The ``n_control`` a planner or optimizer gets: an integer (``corridor`` also takes ``"auto"``).

    ``None`` is the algorithm's default (``"auto"`` for ``corridor``, 5 otherwise); ``"auto"`` for
    any other algorithm is the number of control points the corridor planner's global stage and
    adaptive fit choose for this scenario (:func:`pcaoa.uav.planners.corridor.auto_control_points`).

    Raises
    ------
    ParameterError
        If ``n_control`` is neither a positive integer, ``"auto"`` nor None.
    """
    if n_control is None:
        return "auto" if algorithm == "corridor" else 5
    if isinstance(n_control, str):
        if n_control != "auto":
            raise ParameterError(f"n_control must be a positive integer or 'auto', got {n_control!r}")
        if algorithm == "corridor":
            return "auto"
        from .planners.corridor import auto_control_points

        return auto_control_points(scenario)
    if isinstance(n_control, bool) or not isinstance(n_control, (int, np.integer)) or n_control < 1:
        raise ParameterError(f"n_control must be a positive integer or 'auto', got {n_control!r}")
    check_n_control_cap(int(n_control), optimizer=algorithm not in planner_names())
    return int(n_control)


def _with_search(reason: str | None, run_params: dict[str, Any]) -> str | None:
    """An infeasible plan's reason, with what the planner searched (``params["searched"]``: corridor's lattices)."""
    searched = run_params.get("searched")
    return f"{reason} ({searched})" if reason and searched else reason


def plan(
    scenario: Scenario | str,
    algorithm: str = DEFAULT_ALGORITHM,
    *,
    seed: int | None = None,
    max_iter: int | None = None,
    max_evals: int | None = None,
    n_control: NControl = None,
    time_limit: float | None = None,
    ds: float | None = None,
    kind: SplineKind = "bspline",
    penalty: float = 1e3,
    margin: float | None = None,
    weights: Mapping[str, float] | None = None,
    spacing: float | None = None,
    lift_attempts: int = 5,
    end: str = "rtl",
    objective: str = "length",
    **params: Any,
) -> Plan:
    """Plan a path with a registered optimizer or planner and certify it.

    Parameters
    ----------
    scenario
        A :class:`Scenario`, a preset name or a scenario JSON file.
    algorithm
        Any name of :func:`list_planners` (optimizers and planners); default
        :data:`DEFAULT_ALGORITHM` (``"corridor"``).
    seed
        Seed; the same seed repeats the plan.
    max_iter
        Iterations (the algorithm's default if ``None``).
    max_evals
        Evaluation budget, for optimizers only (with ``max_iter=None`` the schedules are
        stretched to the budget, SPEC §1).
    n_control
        Interior control points (``d = 3 n`` for optimizers): an integer, ``"auto"`` (as many
        as the scenario's best corridor needs, see :func:`resolve_n_control`) or ``None``
        (default: ``"auto"`` for ``corridor``, 5 for every other algorithm).
    time_limit
        Stop after this many seconds (checked once per iteration).
    ds
        Cost sample spacing (default ``0.5 × scale_of(scenario)``).
    kind, penalty, margin, weights
        Path model and cost options (see :class:`~pcaoa.uav.problem.UAVProblem`).
    spacing
        Initial sample spacing of the proof (default ``0.05 × scale_of(scenario)``).
    lift_attempts
        When the curve's dense samples pass but its proof does not (it dips between samples, or
        touches the terrain too closely to prove), the interior control points are lifted by the
        unproven amount and the curve proven again, at most this many times
        (:func:`pcaoa.uav.safety.lift.lift_to_proof`); ``0`` only proves.
    end
        What the vehicle does after the goal (``"rtl"``, ``"return"``, ``"land"``, ``"loiter"``, ``"none"``):
        decides the return energy of the reserve check and, for ``"loiter"``, adds a proven loiter
        circle (``extra["loiter"]``; :mod:`pcaoa.uav.energy`, :mod:`pcaoa.uav.loiter`).
    objective
        ``"length"`` (default), ``"time"`` or ``"energy"``: with another than ``"length"``, the
        planned curve is polished for flight time or energy in the wind and kept when it is
        proven and better (:mod:`pcaoa.uav.objective`).
    **params
        Algorithm parameters (validated by the algorithm).

    Returns
    -------
    Plan

    Examples
    --------
    >>> p = plan("paper", "pcaoa", seed=1, max_iter=50)
    >>> p.path.shape[1], p.control_points.shape
    (3, (5, 3))
    """
    from ..optimizers.base import check_seed

    check_seed(seed)
    sc = load_scenario(scenario)
    check_objective(objective)
    if end not in END_MODES:
        raise ParameterError(f"end must be one of {', '.join(END_MODES)}, got {end!r}")
    req = make_request(sc, seed=seed, max_iter=max_iter, max_evals=max_evals, time_limit=time_limit,
                       spacing=spacing, ds=ds, n_control=n_control)
    ds, spacing = req.proof.ds, req.proof.spacing
    t0 = time.perf_counter()
    n_req = resolve_n_control(sc, n_control, algorithm)
    n_int = n_req if isinstance(n_req, int) else 5  # corridor with "auto" picks its own (the problem follows)
    problem = UAVProblem(sc, n_int, ds, kind=kind, penalty=penalty, margin=margin, weights=weights)
    extra: dict[str, Any] = {}
    if n_control == "auto" and algorithm != "corridor":
        extra["n_control_auto"] = n_int
    if kind_of(algorithm) == "planner":  # one name space: a name is an optimizer or a planner, never both
        ctrl, run = _run_planner(req, algorithm, n_req, n_int, kind, params, extra)
    else:
        ctrl, run = _run_optimizer(req, algorithm, problem, params, extra)
    nfev, history, run_params, rec_seed = run
    n_used = ctrl.shape[0]
    if n_used != problem.n_control:  # a planner chose its own number of control points
        problem = UAVProblem(sc, n_used, ds, kind=kind, penalty=penalty, margin=margin, weights=weights)
    report("proof")
    lifted = lift_to_proof(sc, ctrl, kind=kind, ds=ds, spacing=spacing, attempts=lift_attempts)
    if objective != "length":
        from .objective import polish_objective

        lifted = polish_objective(problem, lifted, objective, spacing=spacing, lift_attempts=lift_attempts,
                                  extra=extra, seed=0 if seed is None else seed)
    if lifted.attempts:
        extra["lift"] = lifted.info()
    ctrl, cert, poly = lifted.control_points, lifted.curve, lifted.polyline
    cost = float(problem.details(ctrl.ravel())["cost"][0])
    path = smooth(ctrl, sc.start, sc.goal, ds=ds, kind=kind)
    curve = smooth(ctrl, sc.start, sc.goal, ds=spacing, kind=kind)
    elapsed = time.perf_counter() - t0
    if not poly.feasible and cert.feasible:
        extra["polyline_certification"] = poly.to_dict()
    flight, loiter, why_not = plan_flight(sc, curve, end, spacing=spacing, seed=seed, replan=plan)  # SPEC 9.12
    if loiter is not None:
        extra["loiter"] = loiter
    verdict = decide(cert.feasible, cert.reason, {}, parts=(poly,), refused=extra.get("reason"),
                     lift_reason=lifted.reason, cannot_fly=why_not)  # e.g. refused: lb1 = inf, no path exists
    feasible = verdict.feasible
    if not feasible:
        cert.reason = _with_search(verdict.reason, run_params)
    length = float(np.linalg.norm(np.diff(curve, axis=0), axis=1).sum())  # Eq. (3) on the dense curve
    return Plan(
        scenario=sc, algorithm=algorithm, params=run_params, seed=rec_seed, nfev=nfev, time_s=elapsed,
        length=length, feasible=bool(feasible), min_clearance=min(cert.min_clearance, poly.min_clearance),
        terms=cert.terms, control_points=ctrl, path=path, history=history, cost=cost, certification=cert,
        problem={"n_control": n_used, "ds": ds, "kind": kind, "penalty": penalty,
                 "margin": float(problem.cost.margin or 0.0), "weights": dict(problem.cost.w),
                 "certification_spacing": spacing},
        extra=extra, flight=flight,
    )
