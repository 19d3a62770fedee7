"""OMPL's asymptotically optimal sampling planners as pcaoa planners (optional ``ompl`` extra).

Three planners of the Open Motion Planning Library [1]_ are registered:

* ``ompl-rrtstar``: RRT* (Karaman & Frazzoli 2011) [2]_;
* ``ompl-informed-rrtstar``: Informed RRT* (Gammell et al. 2014) [3]_;
* ``ompl-bitstar``: Batch Informed Trees, BIT* (Gammell et al. 2015) [4]_.

Each plans in a 3-D :class:`RealVectorStateSpace` bounded by the scenario box with
OMPL's path-length objective. A state is valid when it lies inside the box, at least
``clearance + margin`` above the terrain and at least ``margin`` outside every threat
cylinder (``margin`` is the ``extra_clearance`` parameter, default 1 % of the box height,
tapering linearly to 0 within ``10 * margin`` of the start and the goal, which may sit
just ``clearance`` above the ground). Motions (straight segments) are checked by a
motion validator that calls the project's validity model (:mod:`pcaoa.uav.safety.validity`): a
segment is valid when it is *proven* (adaptive bisection with local terrain slope bounds, not
samples) to keep half of its smallest tapered margin everywhere. The margin is there because the
returned polyline is then fitted by the project's B-spline model (SPEC §9.3), which
cuts corners; :func:`pcaoa.uav.planner.plan` certifies the fitted spline like every
other plan. Climb and turn limits are not planned for (they show in the certificate).

After the solve, OMPL's ``PathSimplifier.simplifyMax`` shortens the path
(deterministic: it uses its own seeded generator, no clock), and the vertices are
densified to spacing ``<= 0.5``.

Budget and reproducibility
--------------------------
The solve stops after ``time_limit`` seconds (default 1 s) or, if ``max_iter`` is
given, after that many planner iterations, whichever comes first. OMPL seeds every
random generator it creates from one process-wide seed generator; this module calls
``ompl.util.RNG.setSeed(seed)`` (``seed`` drawn from ``rng``) right before it builds
the space, the planner and the simplifier of each solve, so every generator the solve
uses is derived from that seed. With the ``ompl`` 2.0.1 wheels this reseeds the
generator even after earlier solves in the same process (OMPL logs an error message
about it, which this module silences), so the same seed and the same *iteration*
budget give the same path, in-process or in a fresh process (tested). A solve
stopped by the clock is seeded but not reproducible: how far it gets depends on the
machine's speed. Give ``max_iter`` (with a generous ``time_limit``) for reproducible
runs. Anything else in the process that creates OMPL generators between
``setSeed`` and the solve (another thread using OMPL) breaks this guarantee.

References
----------
.. [1] I. A. Şucan, M. Moll, L. E. Kavraki, "The Open Motion Planning Library", IEEE
   Robotics & Automation Magazine 19(4):72-82, 2012, doi:10.1109/MRA.2012.2205651.
.. [2] S. Karaman, E. Frazzoli, "Sampling-based algorithms for optimal motion
   planning", Int. J. Robotics Research 30(7):846-894, 2011, doi:10.1177/0278364911406761.
.. [3] J. D. Gammell, S. S. Srinivasa, T. D. Barfoot, "Informed RRT*: Optimal
   sampling-based path planning focused via direct sampling of an admissible ellipsoidal
   heuristic", IROS 2014, doi:10.1109/IROS.2014.6942976.
.. [4] J. D. Gammell, S. S. Srinivasa, T. D. Barfoot, "Batch Informed Trees (BIT*):
   Sampling-based optimal planning via the heuristically guided search of implicit
   random geometric graphs", ICRA 2015, doi:10.1109/ICRA.2015.7139620.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...errors import BudgetError, MissingDependencyError, ParameterError
from ...optimizers.params import Bool, Float, Int, Param
from ..safety.settings import ProofSettings, proof_settings
from ..safety.validity import validity_of
from .registry import PlannerOutput, register_planner

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["OMPL_PLANNERS", "OmplSolution", "ompl_available", "solve_ompl", "fit_and_lift", "ompl_planner"]

#: pcaoa planner name -> (OMPL geometric class, description, reference)
OMPL_PLANNERS: dict[str, tuple[str, str, str]] = {
    "ompl-rrtstar": (
        "RRTstar", "OMPL RRT*: asymptotically optimal rapidly-exploring random tree (time-budgeted)",
        "Karaman & Frazzoli 2011, IJRR 30(7), doi:10.1177/0278364911406761; OMPL (Sucan et al. 2012)"),
    "ompl-informed-rrtstar": (
        "InformedRRTstar", "OMPL Informed RRT*: RRT* sampling the ellipsoid that can still improve the path",
        "Gammell et al. 2014, IROS, doi:10.1109/IROS.2014.6942976; OMPL (Sucan et al. 2012)"),
    "ompl-bitstar": (
        "BITstar", "OMPL BIT*: batch informed trees, heuristic search of random geometric graphs",
        "Gammell et al. 2015, ICRA, doi:10.1109/ICRA.2015.7139620; OMPL (Sucan et al. 2012)"),
}

#: planner-specific parameters -> OMPL setter
_SPECIFIC: dict[str, dict[str, str]] = {
    "RRTstar": {"range": "setRange", "goal_bias": "setGoalBias", "rewire_factor": "setRewireFactor"},
    "InformedRRTstar": {"range": "setRange", "goal_bias": "setGoalBias", "rewire_factor": "setRewireFactor"},
    "BITstar": {"samples_per_batch": "setSamplesPerBatch", "rewire_factor": "setRewireFactor"},
}

DEFAULT_TIME_LIMIT = 1.0
_INSTALL = "pip install pcaoa[ompl]"


def _import_ompl() -> tuple[Any, Any, Any]:
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError as exc:  # pragma: no cover - exercised only without the extra
        raise MissingDependencyError(
            f"the OMPL planners need the 'ompl' package (OMPL 2.x Python wheels): {_INSTALL} ({exc})"
        ) from exc
    return ob, og, ou


def ompl_available() -> bool:
    """Whether the ``ompl`` package can be imported."""
    try:
        _import_ompl()
    except MissingDependencyError:
        return False
    return True


@dataclass
class OmplSolution:
    """What one OMPL solve produced.

    Attributes
    ----------
    path
        ``(m, 3)`` polyline from start to goal (densified), or the straight segment when
        nothing was found.
    vertices
        The simplified path's vertices.
    exact
        OMPL found an exact (goal-reaching, valid) solution.
    raw_length, length
        Length before and after simplification.
    iterations
        Planner iterations done.
    state_checks, motion_checks
        Calls of the state validity checker and of the motion validator.
    solve_time, simplify_time
        Seconds spent in ``solve`` and in the simplifier.
    seed
        The OMPL seed used.
    """

    path: NDArray[np.float64]
    vertices: NDArray[np.float64]
    exact: bool
    raw_length: float
    length: float
    iterations: int
    state_checks: int
    motion_checks: int
    solve_time: float
    simplify_time: float
    seed: int
    params: dict[str, Any] = field(default_factory=dict)


class _Validity:
    """OMPL's state and motion checks: :class:`pcaoa.uav.safety.validity.Validity` with the planning margin.

    A state needs ``margin`` (tapering to 0 within ``10 * margin`` of the start and the goal) above
    the clearance and outside every threat and no-fly zone, and to satisfy the other constraints
    of :mod:`pcaoa.uav.safety` (box, band); a motion (straight segment) is *proven* to keep half
    the smallest tapered margin of the segment everywhere (the validity model's continuous
    segment proof, not samples).
    """

    def __init__(self, scenario: Scenario, margin: float, check_spacing: float | None = None) -> None:
        self.validity = validity_of(scenario)
        self.margin = margin
        self.taper = 10.0 * margin
        self.ends = np.vstack([np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)])
        # the resolution OMPL's own interpolation helpers use (the motion validator proves, it does not sample)
        L = float(scenario.terrain.slope_bound)
        self.h = margin / math.hypot(1.0, L) if check_spacing is None else float(check_spacing)
        self.state_checks = 0
        self.motion_checks = 0

    def _tapered(self, dist: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.margin * np.minimum(1.0, dist / self.taper)

    def points_ok(self, P: NDArray[np.float64]) -> bool:
        """All rows of ``P`` (k, 3) are valid with the tapered margin."""
        d = np.sqrt(np.minimum(((P - self.ends[0]) ** 2).sum(axis=1), ((P - self.ends[1]) ** 2).sum(axis=1)))
        g = self.validity.term_margins(P)
        m = self._tapered(d)  # on the terms that take a planner's offset (terrain, threats, zones); 0 on the others
        return all(bool(np.all(g[c.name] >= (m if c.offset else 0.0))) for c in self.validity.constraints)

    def state(self, s: Any) -> bool:
        self.state_checks += 1
        return self.points_ok(np.array([[s[0], s[1], s[2]]]))

    def _end_distance(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
        """Smallest distance from the segment ``a -> b`` to the start or the goal."""
        d = b - a
        dd = float(d @ d)
        best = math.inf
        for e in self.ends:
            t = 0.0 if dd == 0.0 else min(1.0, max(0.0, float((e - a) @ d) / dd))
            best = min(best, float(np.linalg.norm(a + t * d - e)))
        return best

    def motion(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
        """Segment ``a -> b`` is proven to keep half its smallest tapered margin everywhere."""
        self.motion_checks += 1
        m = 0.5 * float(self._tapered(np.array(self._end_distance(a, b))))
        return self.validity.segment_ok(a, b, margin=m)


def _densify(V: NDArray[np.float64], spacing: float) -> NDArray[np.float64]:
    out = [V[:1]]
    for a, b in zip(V[:-1], V[1:], strict=True):
        n = max(1, int(math.ceil(float(np.linalg.norm(b - a)) / spacing)))
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out, axis=0)


def _seed_from(rng: Any) -> int:
    g = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    return int(g.integers(1, 2**31 - 1))


_POSITIVE = {"low": 0.0, "low_open": True}
#: parameter specs: those of every OMPL planner, then each class's own (the setter is in _SPECIFIC)
_COMMON_PARAMS: dict[str, Param] = {
    "extra_clearance": Param(None, "clearance planned for on top of the scenario's (default 1 % of the box height)"),
    "check_spacing": Param(None, "state-checking resolution of OMPL's helpers (default extra_clearance / hypot(1, L))"),
    "simplify": Bool(True, "shorten the solution with OMPL's PathSimplifier"),
    "densify": Float(0.5, "output spacing of the polyline", **_POSITIVE),
    "lift": Bool(True, "fit the polyline with the spline model and lift it until proven"),
}
_OWN_PARAMS: dict[str, Param] = {
    "range": Float(None, "longest motion added to the tree (OMPL's default if None)", **_POSITIVE),
    "goal_bias": Float(None, "probability of sampling the goal", low=0.0, high=1.0),
    "rewire_factor": Float(None, "rewiring radius factor", **_POSITIVE),
    "samples_per_batch": Int(None, "samples per batch", low=1),
}
_OPTIONAL_POSITIVE = ("extra_clearance", "check_spacing")


def ompl_params(cls_name: str) -> dict[str, Param]:
    """The parameter specs of one OMPL planner class."""
    return {**_COMMON_PARAMS, **{k: _OWN_PARAMS[k] for k in _SPECIFIC[cls_name]}}


def _check_params(cls_name: str, params: dict[str, Any]) -> dict[str, Any]:
    specs = ompl_params(cls_name)
    unknown = sorted(set(params) - set(specs))
    if unknown:
        raise ParameterError(f"unknown parameter(s) {unknown} for OMPL {cls_name}; allowed: {sorted(specs)}")
    out = {k: p.default for k, p in _COMMON_PARAMS.items()}
    for k, v in params.items():
        if v is None:
            out[k] = None
        elif k in _OPTIONAL_POSITIVE:
            out[k] = Float(None, low=0.0, low_open=True).check(k, v)
        else:
            out[k] = specs[k].check(k, v)
    return out


def solve_ompl(scenario: Scenario, planner: str = "InformedRRTstar", *, seed: int = 1, time_limit: float | None = None,
               max_iter: int | None = None, **params: Any) -> OmplSolution:
    """Solve one scenario with one OMPL planner.

    Parameters
    ----------
    scenario
        A :class:`~pcaoa.uav.scenario.Scenario`.
    planner
        OMPL class name: ``"RRTstar"``, ``"InformedRRTstar"`` or ``"BITstar"``.
    seed
        OMPL seed (``1 <= seed < 2**32``), set with ``ompl.util.RNG.setSeed`` before
        anything random is created.
    time_limit
        Seconds of planning (default 1 s, or 60 s when only ``max_iter`` is given).
    max_iter
        Stop after this many planner iterations (reproducible budget).
    **params
        ``extra_clearance`` (clearance planned for on top of the scenario's, tapering to 0 near
        the start and goal; default 1 % of the box height), ``check_spacing`` (the
        state-checking resolution OMPL's own helpers use; default ``extra_clearance / sqrt(1 + L**2)``), ``lift``
        (fit and lift onto the spline model, default True; planner functions only),
        ``simplify`` (default True), ``densify`` (output spacing, default 0.5) and the
        planner's own ``range``, ``goal_bias``, ``rewire_factor`` (RRT*, Informed RRT*)
        or ``samples_per_batch``, ``rewire_factor`` (BIT*).

    Returns
    -------
    OmplSolution
    """
    ob, og, ou = _import_ompl()
    if planner not in _SPECIFIC:
        raise ParameterError(f"unknown OMPL planner {planner!r}; choose one of {sorted(_SPECIFIC)}")
    p = _check_params(planner, params)
    time_limit, seed = _check_budget(max_iter, time_limit, seed)
    b = np.asarray(scenario.bounds, dtype=float)
    margin = p["extra_clearance"] if p["extra_clearance"] is not None else 0.01 * float(b[2, 1] - b[2, 0])
    val = _Validity(scenario, margin, p["check_spacing"])
    start = np.asarray(scenario.start, dtype=float)
    goal = np.asarray(scenario.goal, dtype=float)

    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)  # silences the "generation already started" notice and planner chatter
    try:
        ou.RNG.setSeed(seed)  # before the space, sampler, planner and simplifier create their generators
        run = _solve_and_simplify(ob, og, val, b, start, goal, planner, p, time_limit=time_limit, max_iter=max_iter)
    finally:
        ou.setLogLevel(level)
    vertices = run["vertices"]
    if not np.allclose(vertices[0], start):
        vertices = np.vstack([start, vertices])
    if not np.allclose(vertices[-1], goal):
        vertices = np.vstack([vertices, goal])
    vertices[0], vertices[-1] = start, goal
    dense = _densify(vertices, p["densify"])
    return OmplSolution(path=dense, vertices=vertices, exact=run["exact"], raw_length=run["raw_length"],
                        length=run["length"], iterations=run["iterations"], state_checks=val.state_checks,
                        motion_checks=val.motion_checks, solve_time=run["solve_time"],
                        simplify_time=run["simplify_time"], seed=seed,
                        params={**p, "extra_clearance": margin, "check_spacing": val.h})


def _check_budget(max_iter: int | None, time_limit: float | None, seed: int) -> tuple[float, int]:
    """The validated clock budget (default 1 s, or 60 s when only ``max_iter`` is given) and OMPL seed."""
    if max_iter is not None and (isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer))
                                 or max_iter < 1):
        raise BudgetError(f"max_iter must be a positive integer, got {max_iter!r}")
    if time_limit is None:
        time_limit = DEFAULT_TIME_LIMIT if max_iter is None else 60.0
    if not (isinstance(time_limit, (int, float, np.integer, np.floating)) and time_limit > 0):
        raise BudgetError(f"time_limit must be a positive number of seconds, got {time_limit!r}")
    seed = int(seed)
    if not 1 <= seed < 2**32:
        raise ParameterError(f"OMPL seeds must be in [1, 2**32), got {seed}")
    return float(time_limit), seed


def _space_information(ob: Any, val: _Validity, b: NDArray[np.float64]) -> tuple[Any, Any, Any]:
    """OMPL's state space over the box, and its ``SpaceInformation`` checking states and motions with ``val``."""
    space = ob.RealVectorStateSpace(3)
    rb = ob.RealVectorBounds(3)
    for i in range(3):
        rb.setLow(i, float(b[i, 0]))
        rb.setHigh(i, float(b[i, 1]))
    space.setBounds(rb)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(val.state)

    class _Motion(ob.MotionValidator):  # a vectorised segment check instead of state-by-state
        def checkMotion(self, s1: Any, s2: Any) -> bool:  # noqa: N802 - OMPL's name
            return val.motion(np.array([s1[0], s1[1], s1[2]]), np.array([s2[0], s2[1], s2[2]]))

    motion = _Motion(si)
    si.setMotionValidator(motion)
    # the motion validator does the segment checks; this resolution is what OMPL's own helpers
    # (e.g. PathGeometric.interpolate/check) use: the same spacing h as a fraction of the extent
    si.setStateValidityCheckingResolution(min(0.5, val.h / space.getMaximumExtent()))
    si.setup()
    return space, si, motion


def _solve_and_simplify(ob: Any, og: Any, val: _Validity, b: NDArray[np.float64], start: NDArray[np.float64],
                 goal: NDArray[np.float64], planner: str, p: dict[str, Any], *, time_limit: float,
                 max_iter: int | None) -> dict[str, Any]:
    """Build the problem, solve it within the budget and simplify the solution (OMPL seeded by the caller)."""
    space, si, motion = _space_information(ob, val, b)
    s_state, g_state = space.allocState(), space.allocState()
    for i in range(3):
        s_state[i] = float(start[i])
        g_state[i] = float(goal[i])
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(s_state, g_state)
    obj = ob.PathLengthOptimizationObjective(si)
    pdef.setOptimizationObjective(obj)
    pl = getattr(og, planner)(si)
    for k, setter in _SPECIFIC[planner].items():
        if p.get(k) is not None:
            getattr(pl, setter)(p[k])
    pl.setProblemDefinition(pdef)
    pl.setup()
    simplifier = og.PathSimplifier(si, pdef.getGoal(), obj)

    # the clock budget covers solve + simplification: the simplifier gets the last 10 % (at most 0.25 s)
    reserve = min(0.1 * time_limit, 0.25) if p["simplify"] else 0.0
    deadline = time.perf_counter() + time_limit - reserve
    if max_iter is None:
        ptc = ob.timedPlannerTerminationCondition(time_limit - reserve)
    else:
        n_iter = int(max_iter)
        ptc = ob.PlannerTerminationCondition(
            lambda pl=pl: pl.numIterations() >= n_iter or time.perf_counter() >= deadline)
    t0 = time.perf_counter()
    pl.solve(ptc)
    t1 = time.perf_counter()
    exact = bool(pdef.hasExactSolution())
    raw_length = length = float("nan")
    vertices = np.vstack([start, goal])
    if pdef.hasSolution():
        path = pdef.getSolutionPath()
        raw_length = float(path.length())
        if exact and p["simplify"]:
            if max_iter is None:  # clock-bounded run: bounded simplification
                simplifier.simplify(path, max(1e-3, reserve))
            else:  # iteration-bounded run: simplify to convergence, reproducibly
                simplifier.simplifyMax(path)
        length = float(path.length())
        vertices = np.array([[path.getState(i)[j] for j in range(3)] for i in range(path.getStateCount())])
    t2 = time.perf_counter()
    iterations = int(pl.numIterations())
    # break the Python <-> C++ reference cycle (checker closures held by C++ objects)
    del ptc, pl, simplifier, pdef, obj, motion, si, space
    return {"vertices": vertices, "exact": exact, "raw_length": raw_length, "length": length,
            "iterations": iterations, "solve_time": t1 - t0, "simplify_time": t2 - t1}


def _plan_feasible(scenario: Scenario, ctrl: NDArray[np.float64], proof: ProofSettings | None = None) -> bool:
    """The check :func:`pcaoa.uav.planner.plan` applies: the curve and its ``ds`` polyline, proven."""
    from ..safety.lift import prove_curve

    proof = proof_settings(scenario) if proof is None else proof
    cert, poly, _ = prove_curve(scenario, ctrl, kind="bspline", ds=proof.ds, spacing=proof.spacing)
    return bool(cert.feasible and poly.feasible)


def fit_and_lift(scenario: Scenario, path: NDArray[np.float64], n_control: int, *, tol: float = 0.01,
                 ds: float = 0.02, attempts: int = 4, proof: ProofSettings | None = None
                 ) -> tuple[NDArray[np.float64], bool]:
    """Control points of the B-spline model following ``path``, lifted until the curve clears the ground.

    The least-squares fit (:func:`pcaoa.uav.spline.fit_control_points`) of a polyline that
    hugs the terrain cuts its corners and dips below the ground. Raising the control
    points' altitudes by ``delta >= 0`` leaves the curve's ground track unchanged and raises
    each sample by ``B(u_k) @ delta`` (the basis is non-negative), so the smallest total
    lift that puts every sample at least ``clearance + tol`` above the terrain and above
    the top of every threat it flies over is a linear programme
    (:func:`pcaoa.uav.planners.corridor.fit.lift_control_points`, scipy's HiGHS). Samples are taken
    at arc spacing ``<= ds``; the result is re-checked as :func:`pcaoa.uav.planner.plan` will
    check it (the curve, and the polyline of its samples
    at the cost spacing, both densely certified), and the lift is repeated with a doubled
    tolerance if that check fails (up to ``attempts`` times).

    Parameters
    ----------
    scenario
        The scenario.
    path
        ``(m, 3)`` polyline from start to goal.
    n_control
        Number of interior control points.
    tol
        Extra clearance asked of the samples, covering the terrain between them.
    ds
        Arc spacing of the constrained samples.
    attempts
        Lifts tried before giving up.
    proof
        The plan's proof settings (default: :func:`~pcaoa.uav.safety.settings.proof_settings`).

    Returns
    -------
    ctrl : ndarray of shape (n_control, 3)
        The lifted control points (the plain fit if no lift made the curve feasible).
    certified : bool
        The returned curve passed the dense certification.
    """
    from ..spline import fit_control_points
    from .corridor.fit import lift_control_points  # the LP lift, shared with the corridor planner

    b = np.asarray(scenario.bounds, dtype=float)
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    ctrl0 = fit_control_points(path, n_control, S, G, bounds=b)
    ctrl = ctrl0.copy()
    for attempt in range(attempts):
        if _plan_feasible(scenario, ctrl, proof):
            return ctrl, True
        lifted = lift_control_points(scenario, ctrl0, tol=tol * 2**attempt, ds=ds)
        if lifted is None:  # no lift within the box clears the ground (e.g. a dip right at an end point)
            return ctrl0, False
        ctrl = lifted
    return ctrl, _plan_feasible(scenario, ctrl, proof)


def ompl_planner(name: str) -> Any:
    """The planner function registered under ``name`` (see :data:`OMPL_PLANNERS`)."""
    cls_name = OMPL_PLANNERS[name][0]

    def fn(scenario: Scenario, *, n_control: int = 5, rng: Any = None, max_iter: int | None = None,
           time_limit: float | None = None, request: Any = None, **params: Any) -> Any:
        sol = solve_ompl(scenario, cls_name, seed=_seed_from(rng), time_limit=time_limit, max_iter=max_iter,
                         **params)
        info = {"ompl_planner": cls_name, "ompl_seed": sol.seed, "exact": sol.exact, "iterations": sol.iterations,
                "raw_length": sol.raw_length, "polyline_length": sol.length, "solve_time": sol.solve_time,
                "simplify_time": sol.simplify_time, "state_checks": sol.state_checks,
                "motion_checks": sol.motion_checks, "time_limit": time_limit, "max_iter": max_iter, **sol.params}
        ctrl = None
        if sol.exact and sol.params["lift"]:
            t0 = time.perf_counter()
            ctrl, info["lift_certified"] = fit_and_lift(scenario, sol.path, n_control,
                                                        proof=None if request is None else request.proof)
            info["lift_time"] = time.perf_counter() - t0
        return PlannerOutput(control_points=ctrl, path=sol.path, nfev=sol.state_checks + sol.motion_checks,
                             params=info)

    fn.__name__ = name.replace("-", "_")
    fn.__doc__ = f"{OMPL_PLANNERS[name][1]}. See :func:`solve_ompl`."
    return fn


for _name, (_cls, _desc, _ref) in OMPL_PLANNERS.items():
    register_planner(_name, ompl_planner(_name), _desc, _ref, ompl_params(_cls))
