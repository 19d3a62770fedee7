"""The ``corridor`` planner: global corridors, adaptive spline, local polish, proof.

Stages (each one's time and length are recorded in the plan's ``params["stages"]``):

1. **global**: distinct corridors from the coarse-to-fine lattice, shortcut and pulled taut
   (:func:`~.search.find_corridors`); with turn limits their corners are rounded
   (:func:`~.rounding.round_corridors`), and with a band or vehicle limits their ground tracks
   (and the straight one) are re-profiled (:func:`~.reprofile.band_corridors`): the taut string
   inside the band, with climb / descent limits the shortest profile within them
   (:func:`~pcaoa.uav.planners.band_path.slope_envelope`). Without a band or limits, a corridor whose
   ground track has a profile above the floor clearly shorter than the corridor (a narrow saddle,
   where the elastic band climbs the walls) gets that profile as one more track
   (:func:`~.reprofile.profiled_tracks`);
2. **fit**: each corridor fitted by the B-spline with as many control points as it needs to
   stay within ``fit_tol`` (:func:`~.fit.fit_adaptive`), then lifted to clear the terrain
   (:func:`~.fit.lift_control_points`); with climb / descent limits instead reshaped so that
   the limit proof holds, with the floor and the ceiling kept (:func:`~.climb.shape_profile`;
   more control points when that fails);
3. **polish** (off by default, ``-p refine=NAME``): the best fitted corridor's control points
   polished by the optimizer ``refine`` in a trust region (:func:`~.polish.polish`), and
   lifted again;
4. **proof**: the candidates are proven shortest first (:func:`~.proof.prove`, the plan's own
   proof of SPEC §9.7) and the first that passes is returned; one that fails is lifted by twice
   the margin and proven again; where no smooth fit proved close to the tightest track, the
   tracks' polylines are proven as exact curves (:func:`~.proof.prove_candidates`).

When the lattice finds no route, the cut lower bound ``lb1`` of SPEC §9.5 decides: ``lb1 =
inf`` proves that no feasible path exists, and the plan says so (``params["reason"]``); else the
reason names the lattices searched, the finest last. When no ground track it tried has a profile
within the climb / descent limits, ``reason`` says so and where the slope-limited tube closes
(not a proof that no path exists: the corridors are searched without those limits), naming the
slope-limited lattice that was searched too.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...._progress import report
from ....errors import ParameterError
from ...problem import scale_of
from ...safety.settings import proof_settings
from ...safety.validity import validity_of
from ...spline import smooth
from ...vehicle import climb_limits, turn_limits
from ..band_path import band_control_points, has_band, without_band
from .band import polyline_length
from .climb import has_climb_limits, shape_profile
from .fit import fit_adaptive, lift_control_points
from .polish import check_refine, polish
from .proof import POLYLINE_GAP, prove, prove_candidates
from .reprofile import band_corridors, lattice_corridors, profiled_tracks, refit_shaped, rounded_corridors
from .rounding import FILLET_FACTOR, round_corridors
from .search import LATTICES, Corridor, find_corridors

__all__ = ["corridor_planner", "prove", "auto_control_points", "round_corridors", "band_corridors", "FILLET_FACTOR",
           "DEFAULT_REFINE", "CORRIDOR_PARAMS", "POLYLINE_GAP"]

FloatArray = NDArray[np.float64]

#: the default polish optimizer: none. Measured (issue 12 report, BENCHMARKS.md): ``de``, ``pcaoa`` and
#: ``cmaes`` at 800 evaluations left the median gap of the presets and 8 generated scenarios unchanged
#: (0.225 %) and cost 0.5-15 s per plan; ``-p refine=NAME`` turns the polish on
DEFAULT_REFINE = "none"

#: the corridor planner's parameters and their defaults (``-p KEY=VALUE``)
CORRIDOR_PARAMS: dict[str, Any] = {
    "refine": DEFAULT_REFINE,      # polish optimizer, or "none"
    "refine_evals": 800,           # polish budget (objective evaluations) per polished corridor
    "refine_params": None,         # dict of optimizer parameters
    "refine_radius": 0.5,          # trust-region half-width (times the scale)
    "refine_corridors": 1,         # how many of the best fitted corridors are polished
    "fit_tol": 0.15,               # largest deviation of the fitted curve from its corridor (times the scale)
    "normal_margin": 1.0,          # distance the corridor keeps from the terrain along its normal, x fit_tol
    "max_control": None,           # cap on the number of control points (None: as many as the track needs)
    "margin": 0.02,                # clearance kept above the terrain by the lift (times the scale)
    "routes": 3,                   # lattice routes considered
    "corridors": 3,                # corridors fitted
}


#: largest lift margin and largest floor margin of the re-profiled tracks, as fractions of the band's width
#: ``agl_max - clearance``: on a long mission the box's scale (hence ``margin x scale``) grows with the
#: mission while the band stays 90 m wide, and a floor margin of 36 m closed a 20-degree slope tube that
#: a 5 m one leaves open (a 30 km mission on the jacksboro DEM)
MARGIN_OF_BAND = 0.05
#: samples per side of the grid the headroom of a box without a band is measured on (:func:`_band_room`)
HEADROOM_GRID = 129
FLOOR_MARGIN_OF_BAND = 0.2


def _band_room(scenario: Any) -> float:
    """The room above the floor: the band's width ``agl_max - clearance``, or without a band the headroom
    between the highest floor in the box and its ceiling (the box top or ``alt_max``).

    The margins are lengths of the box's scale; on a long real mission (200 km: 245 m of floor
    margin) they would otherwise exceed the whole headroom and close an open sky (QA). Infinite
    when the floor reaches the ceiling somewhere (no room to scale by).
    """
    agl_max = getattr(scenario, "agl_max", None)
    if agl_max is not None:
        return max(float(agl_max) - float(scenario.clearance), 0.0)
    b = np.asarray(scenario.bounds, dtype=float)
    top = float(b[2, 1]) if getattr(scenario, "alt_max", None) is None else min(float(b[2, 1]),
                                                                                float(scenario.alt_max))
    gx, gy = np.meshgrid(np.linspace(b[0, 0], b[0, 1], HEADROOM_GRID), np.linspace(b[1, 0], b[1, 1], HEADROOM_GRID))
    room = top - float(np.max(validity_of(scenario).terrain_floor(gx.ravel(), gy.ravel())))
    return room if room > 0.0 else math.inf


def _options(params: dict[str, Any]) -> dict[str, Any]:
    unknown = sorted(set(params) - set(CORRIDOR_PARAMS))
    if unknown:
        raise ParameterError(f"unknown corridor parameter(s) {unknown}; allowed: {', '.join(CORRIDOR_PARAMS)}")
    p = {**CORRIDOR_PARAMS, **params}
    if not isinstance(p["refine"], str):
        raise ParameterError(f"refine must be an optimizer name or 'none', got {p['refine']!r}")
    check_refine(p["refine"])
    for k in ("refine_evals", "refine_corridors", "max_control", "routes", "corridors"):
        v = p[k]
        if k == "max_control" and v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < (0 if k == "refine_corridors" else 1):
            raise ParameterError(f"corridor parameter {k!r} must be a positive integer, got {v!r}")
    for k in ("refine_radius", "fit_tol", "margin", "normal_margin"):
        v = p[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ParameterError(f"corridor parameter {k!r} must be a number > 0, got {v!r}")
    if p["refine_params"] is not None and not isinstance(p["refine_params"], dict):
        raise ParameterError(f"refine_params must be a JSON object of optimizer parameters, got {p['refine_params']!r}")
    return p


def _infeasible(scenario: Any, scale: float, stages: dict[str, Any], t0: float) -> tuple[str, float]:
    """Why no corridor exists: the cut lower bound ``lb1`` (SPEC §9.5) decides."""
    from ..reference.bound import cut_lower_bound

    t = time.perf_counter()
    lb1, _ = cut_lower_bound(scenario, n_t=40, n_theta=13, two_planes=False, scale=scale)
    stages["lower_bound"] = {"time_s": time.perf_counter() - t, "lb1": lb1}
    if math.isinf(lb1):
        return ("lb1 = inf: some vertical plane between start and goal has no feasible point (the terrain or a "
                "threat there is above the box top), so no feasible path exists"), lb1
    tried = ", ".join(f"{sp * scale:.3g}" for sp, _ in stages.get("global", {}).get("lattice_spacings", [])) or "?"
    return (f"no corridor found on the lattices of horizontal spacing {tried} (the finest last), but lb1 = "
            f"{lb1:.6g} is finite: a path may exist through a passage narrower than the finest spacing"), lb1


def _spacings(scenario: Any, request: Any) -> tuple[float, float]:
    """The proof's and the cost's spacings: the request's (``plan()``'s own), else the defaults."""
    proof = proof_settings(scenario) if request is None else request.proof
    return proof.spacing, proof.ds


@dataclass
class _Run:
    """One corridor plan's settings and record (shared by its stages)."""

    scenario: Any
    p: dict[str, Any]
    fixed_n: int | None
    scale: float
    spacing: float
    ds: float
    margin: float
    floor_margin: float
    banded: bool
    sloped: bool
    rounded: bool
    deadline: float
    t0: float
    time_limit: float | None
    cut: list[str] = field(default_factory=list)
    stages: dict[str, Any] = field(default_factory=dict)
    shortcuts: list[FloatArray] = field(default_factory=list)  # the lattice routes' shortcuts (free floor only)

    def repair(self, ctrl: FloatArray, tol: float) -> FloatArray | None:
        """Clear the samples by ``tol``: the smallest lift, or with climb limits the smallest reshaping."""
        if self.sloped:
            return shape_profile(self.scenario, ctrl, tol=tol, ds=self.spacing)[0]
        return lift_control_points(self.scenario, ctrl, tol=tol, ds=self.spacing)

    def params(self) -> dict[str, Any]:
        """The plan's ``params``: the options, the control-point mode, the time limit and what it cut."""
        return {**self.p, "n_control": "auto" if self.fixed_n is None else self.fixed_n,
                "time_limit": self.time_limit, "time_limit_cut": self.cut}


def corridor_planner(scenario: Any, *, n_control: int | str | None = None, rng: Any = None,
                     max_iter: int | None = None, time_limit: float | None = None, request: Any = None,
                     **params: Any) -> Any:
    """The ``corridor`` planner (see the module docstring).

    Parameters
    ----------
    scenario
        The scenario.
    n_control
        ``None`` or ``"auto"``: as many control points as each corridor needs (capped by
        ``max_control``); an integer: exactly that many.
    rng
        Generator of the polish.
    max_iter
        Iterations of the polish (default: its evaluation budget decides).
    time_limit
        Seconds for the whole plan, where it can be kept: the global stage and the first
        fitted corridor always run, and the proof always proves at least one candidate; once
        the limit has passed, the remaining corridors are not fitted, the polish is skipped
        (or gets only the time left) and the proof returns the first proven candidate. The
        stages the limit cut are listed in ``params["time_limit_cut"]``.
    request
        The :class:`~pcaoa.uav.request.PlanRequest` of :func:`~pcaoa.uav.planner.plan`: its proof
        settings are the ones the candidates are proven with.
    **params
        See :data:`CORRIDOR_PARAMS`.

    Returns
    -------
    pcaoa.uav.planner.PlannerOutput
    """
    run = _start(scenario, n_control, time_limit, request, params)
    report("corridor: global search")
    corridors, early = _global_stage(run)
    if early is not None:
        return early
    report("corridor: fit")
    cands, polys, taut = _fit_stage(run, corridors)
    nfev = _polish_stage(run, cands, rng=rng, max_iter=max_iter)
    report("corridor: proof")
    return _proof_stage(run, corridors, cands, polys, taut, nfev)


def _start(scenario: Any, n_control: int | str | None, time_limit: float | None, request: Any,
           params: dict[str, Any]) -> _Run:
    """The checked options and the settings every stage uses."""
    p = _options(params)
    if time_limit is not None and not (isinstance(time_limit, (int, float)) and time_limit > 0):
        raise ParameterError(f"time_limit must be a number of seconds > 0, got {time_limit!r}")
    fixed_n = None if n_control in (None, "auto") else int(n_control)  # type: ignore[arg-type]
    t0 = time.perf_counter()
    scale = scale_of(scenario)
    spacing, ds = _spacings(scenario, request)  # prove as plan() will
    room = _band_room(scenario)  # the margins are lengths of the box's scale, kept small beside a narrow band
    turn = turn_limits(scenario)
    return _Run(scenario=scenario, p=p, fixed_n=fixed_n, scale=scale, spacing=spacing, ds=ds,
                margin=min(float(p["margin"]) * scale, MARGIN_OF_BAND * room),
                floor_margin=min((float(p["margin"]) + float(p["normal_margin"]) * float(p["fit_tol"])) * scale,
                                 FLOOR_MARGIN_OF_BAND * room),
                banded=has_band(scenario),  # SPEC 9.8: search the floor only, then re-profile inside the band
                sloped=has_climb_limits(scenario),  # SPEC 9.8: the profiles and the fits keep the climb limits
                rounded=turn[0] is not None or turn[1] is not None,
                deadline=math.inf if time_limit is None else t0 + float(time_limit), t0=t0, time_limit=time_limit)


def _global_stage(run: _Run) -> tuple[list[Corridor], Any]:
    """The corridors (rounded, re-profiled where the scenario asks), or the plan when there are none."""
    p, sc, scale, margin = run.p, run.scenario, run.scale, run.margin
    corridors, ginfo = find_corridors(without_band(sc) if run.banded else sc, scale=scale,
                                      n_routes=int(p["routes"]), max_corridors=int(p["corridors"]), margin=margin,
                                      threat_margin=margin + 1.5 * float(p["fit_tol"]) * scale,
                                      normal_margin=float(p["normal_margin"]) * float(p["fit_tol"]) * scale)
    if run.rounded:  # SPEC 9.8: corners rounded for the turn limits
        corridors = rounded_corridors(sc, corridors, p, scale=scale, margin=margin)
    dropped: list[str] = []
    if run.banded or run.sloped or run.rounded:  # the rounded tracks moved sideways: their profiles are made again
        found = len(corridors)
        slopes = climb_limits(sc) if run.sloped else None
        corridors, dropped = band_corridors(sc, corridors, slopes=slopes, floor_margin=run.floor_margin,
                                            limited=run.sloped or run.rounded)
        if found and not corridors and run.sloped:  # no track keeps the climb limits: a lattice whose edges do
            corridors = lattice_corridors(sc, p, scale=scale, margin=margin, floor_margin=run.floor_margin,
                                          rounded=run.rounded, dropped=dropped, info=ginfo)
        if found and not corridors and run.sloped:
            run.stages["global"] = {"time_s": time.perf_counter() - run.t0, **ginfo, "dropped": dropped}
            return [], _no_profile(run, dropped)
    run.shortcuts = [] if run.banded or run.sloped or run.rounded else ginfo.pop("shortcuts", [])
    ginfo.pop("shortcuts", None)  # polylines: not for plan.json
    run.stages["global"] = {"time_s": time.perf_counter() - run.t0, **ginfo,
                            "lengths": [c.length for c in corridors], **({"dropped": dropped} if dropped else {}),
                            "lattice_spacings": [*LATTICES, *ginfo["lattice"][1:]]}
    if not corridors:
        return [], _no_corridor(run)
    return corridors, None


def _no_corridor(run: _Run) -> Any:
    """The plan when the lattices found no route: ``lb1`` decides (:func:`_infeasible`)."""
    from ..registry import PlannerOutput

    reason, lb1 = _infeasible(run.scenario, run.scale, run.stages, run.t0)
    S, G = np.asarray(run.scenario.start, dtype=float), np.asarray(run.scenario.goal, dtype=float)
    n = run.fixed_n or 5
    ctrl = S + np.linspace(0.0, 1.0, n + 2)[1:-1, None] * (G - S)
    out = {**run.params(), "stages": run.stages, "reason": reason, "lb1": lb1,
           "time_s": time.perf_counter() - run.t0}
    return PlannerOutput(control_points=ctrl, path=None, nfev=0, params=out)


def _fit_stage(run: _Run, corridors: list[Corridor]
               ) -> tuple[list[tuple[str, FloatArray, int]], list[tuple[str, FloatArray, int]], float]:
    """Every track fitted (adaptive control points) and lifted or shaped: the candidates, shortest first.

    Returns the candidates ``(label, control points, corridor)``, the polylines the proof may prove as
    exact curves and the length of the tightest track (corridor or re-profiled one).
    """
    p, sc = run.p, run.scenario
    t1 = time.perf_counter()
    # each corridor, and where the tightening inserted vertices to make its pieces valid, also the polyline
    # before (shorter; its fit is lifted and proven like the others, and only the proof decides)
    tracks = [(k, f"fit{k}", c.path) for k, c in enumerate(corridors)]
    tracks += [(k, f"fit{k}u", c.info["unrepaired"]) for k, c in enumerate(corridors) if "unrepaired" in c.info]
    polys = [(f"poly{k}", c.path, k) for k, c in enumerate(corridors)]
    polys += [(f"poly{k}s", c.info["shortcut"], k) for k, c in enumerate(corridors) if "shortcut" in c.info]
    # every lattice route's shortcut (a wall of threats misleads the ranking by tightened length), as corridor 0's
    polys += [(f"route{r}s", P, 0) for r, P in enumerate(run.shortcuts)]
    taut = min(c.length for c in corridors)
    if not (run.banded or run.sloped or run.rounded):  # the free floor: the tracks' own shortest profiles too
        profiled = profiled_tracks(sc, corridors, scale=run.scale, lift=run.margin,
                                   threat_margin=run.margin + 1.5 * float(p["fit_tol"]) * run.scale)
        tracks += [(k, f"fit{k}p", P) for k, P, _ in profiled]
        polys += [(f"poly{k}p", P, k) for k, P, _ in profiled]
        taut = min([taut, *(L for _, _, L in profiled)])
    fitted: list[tuple[float, FloatArray, int, dict[str, Any]]] = []
    for k, label, track in tracks:
        if fitted and time.perf_counter() > run.deadline:
            run.cut.append("fit")
            break
        ctrl, finfo = fit_adaptive(sc, track, tol=float(p["fit_tol"]) * run.scale,
                                   max_control=p["max_control"], n_control=run.fixed_n)
        finfo["candidate"] = label
        lifted = run.repair(ctrl, run.margin)
        if lifted is None and run.sloped and run.fixed_n is None:  # more control points follow the profile closer
            lifted, finfo["refit"] = refit_shaped(sc, track, finfo["n_control"], p["max_control"],
                                                  tol=run.margin, ds=run.spacing)
        if lifted is None:
            finfo["lift"] = "failed"
            continue
        finfo["length"] = polyline_length(smooth(lifted, sc.start, sc.goal, ds=run.spacing))
        fitted.append((finfo["length"], lifted, k, finfo))
    fitted.sort(key=lambda r: r[0])
    run.stages["fit"] = {"time_s": time.perf_counter() - t1, "corridors": [f[3] for f in fitted]}
    cands: list[tuple[str, FloatArray, int]] = [(f[3]["candidate"], f[1], f[2]) for f in fitted]
    if run.banded and run.fixed_n is None:  # the band's taut strings, a control point per terrain cell, beside
        for k, c in enumerate(corridors):
            bc = band_control_points(sc, c.path)
            bc = run.repair(bc, run.margin) if run.sloped else bc
            if bc is not None:
                cands.append((f"band{k}", bc, k))
    return cands, polys, taut


def _polish_stage(run: _Run, cands: list[tuple[str, FloatArray, int]], *, rng: Any, max_iter: int | None) -> int:
    """The best fitted candidates polished by ``refine`` (off by default); the polished ones go first."""
    p, sc = run.p, run.scenario
    t2 = time.perf_counter()
    nfev = 0
    pol: list[dict[str, Any]] = []
    fitted = [c for c in cands if not c[0].startswith("band")]
    if p["refine"] != "none":
        for _label, ctrl, k in fitted[:int(p["refine_corridors"])]:
            left = run.deadline - time.perf_counter()
            if left <= 0:
                run.cut.append("polish")
                break
            best, pinfo = polish(sc, ctrl, refine=p["refine"], radius=float(p["refine_radius"]) * run.scale,
                                 ds=0.25 * run.scale, margin=run.margin, max_evals=int(p["refine_evals"]),
                                 time_limit=None if math.isinf(left) else left, rng=rng,
                                 params=p["refine_params"], max_iter=max_iter)
            nfev += pinfo["nfev"]
            if pinfo["improved"]:
                lifted = run.repair(best, run.margin)
                if lifted is not None:
                    pinfo["length"] = polyline_length(smooth(lifted, sc.start, sc.goal, ds=run.spacing))
                    cands.insert(0, (f"polish{k}", lifted, k))
            pol.append(pinfo)
    run.stages["polish"] = {"time_s": time.perf_counter() - t2, "runs": pol}
    return nfev


def _proof_stage(run: _Run, corridors: list[Corridor], cands: list[tuple[str, FloatArray, int]],
                 polys: list[tuple[str, FloatArray, int]], taut: float, nfev: int) -> Any:
    """The shortest candidate that passes the proof, as the planner's output."""
    from ..registry import PlannerOutput

    t3 = time.perf_counter()
    checked: list[dict[str, Any]] = []
    best_out = prove_candidates(run.scenario, cands, polys, checked, run.repair, taut=taut, spacing=run.spacing,
                                ds=run.ds, margin=run.margin, deadline=run.deadline, cut=run.cut,
                                polylines=run.fixed_n is None)
    run.stages["proof"] = {"time_s": time.perf_counter() - t3, "checked": checked}
    out = {**run.params(), "stages": run.stages}
    if best_out is None:
        ctrl = (cands[0][1] if cands else
                fit_adaptive(run.scenario, corridors[0].path, tol=1.0, n_control=run.fixed_n)[0])
        out.update(warning="no candidate passed the proof (plan() lifts and proves it again)",
                   searched=_searched(run), time_s=time.perf_counter() - run.t0)
        return PlannerOutput(control_points=ctrl, path=corridors[0].path, nfev=nfev, params=out)
    length, ctrl, label, k = best_out
    out.update(chosen=label, length=length, n_control_used=int(ctrl.shape[0]), time_s=time.perf_counter() - run.t0)
    if getattr(run.scenario, "geo", None) is not None and length > 0:  # a metric frame: control points per km
        out["waypoints_per_km"] = float(ctrl.shape[0]) / (length / 1000.0)
    return PlannerOutput(control_points=ctrl, path=corridors[k].path, nfev=nfev, params=out)


def auto_control_points(scenario: Any, *, max_control: int = 40) -> int:
    """The number of control points ``n_control="auto"`` gives an optimizer: as the best corridor needs."""
    scale = scale_of(scenario)
    margin = float(CORRIDOR_PARAMS["margin"]) * scale
    corridors, _ = find_corridors(scenario, scale=scale, max_corridors=1, margin=margin,
                                  threat_margin=margin + 1.5 * float(CORRIDOR_PARAMS["fit_tol"]) * scale)
    if not corridors:
        return 5
    _, info = fit_adaptive(scenario, corridors[0].path, tol=float(CORRIDOR_PARAMS["fit_tol"]) * scale,
                           max_control=max_control)
    return int(info["n_control"])


def _searched(run: _Run) -> str:
    """What the global stage searched, for the reason of a plan that no candidate made feasible."""
    g = run.stages.get("global", {})
    tried = ", ".join(f"{sp * run.scale:.3g}" for sp, _ in g.get("lattice_spacings", []))
    steep = g.get("slope_lattice")
    more = (f" and a slope-limited lattice (spacing {steep[0]:.3g}, vertical {steep[1]:.3g})" if steep else "")
    return (f"corridor searched the lattices of horizontal spacing {tried} (the finest last){more}; none of its "
            "candidates passed the proof")


def _no_profile(run: _Run, dropped: list[str]) -> Any:
    """The plan when no corridor's ground track has an altitude profile within the climb limits.

    The reason names the first track's failure and the slope-limited lattice that was searched as well.
    """
    from ..registry import PlannerOutput

    S, G = np.asarray(run.scenario.start, dtype=float), np.asarray(run.scenario.goal, dtype=float)
    n = run.fixed_n or 5
    ctrl = S + np.linspace(0.0, 1.0, n + 2)[1:-1, None] * (G - S)
    steep = [d for d in dropped[1:] if d.startswith("slope-limited lattice")]
    reason = (f"no altitude profile within the climb / descent limits fits on any of the {len(dropped)} ground "
              "tracks tried (the corridors, the straight track and a slope-limited lattice route), so corridor "
              f"found no path; {'; '.join([dropped[0], *steep[:1]])}")
    params = {**run.params(), "stages": run.stages, "reason": reason, "time_s": time.perf_counter() - run.t0}
    return PlannerOutput(control_points=ctrl, path=None, nfev=0, params=params)
