"""The ``corridor`` planner: global corridors, adaptive spline, local polish, proof.

Stages (each one's time and length are recorded in the plan's ``params["stages"]``):

1. **global**: distinct corridors from the coarse-to-fine lattice, shortcut and pulled taut
   (:func:`~.search.find_corridors`); with turn limits their corners are rounded
   (:func:`~.rounding.round_corridors`), and with a band or vehicle limits their ground tracks
   (and the straight one) are re-profiled (:func:`band_corridors`): the taut string inside the
   band, with climb / descent limits the shortest profile within them
   (:func:`~pcaoa.uav.band_path.slope_envelope`);
2. **fit**: each corridor fitted by the B-spline with as many control points as it needs to
   stay within ``fit_tol`` (:func:`~.fit.fit_adaptive`), then lifted to clear the terrain
   (:func:`~.fit.lift_control_points`); with climb / descent limits instead reshaped so that
   the limit proof holds, with the floor and the ceiling kept (:func:`~.climb.shape_profile`;
   more control points when that fails);
3. **polish** (off by default, ``-p refine=NAME``): the best fitted corridor's control points
   polished by the optimizer ``refine`` in a trust region (:func:`~.polish.polish`), and
   lifted again;
4. **proof**: the candidates are proven shortest first (:func:`prove`, the plan's own proof of
   SPEC §9.7) and the first that passes is returned; one that fails is lifted by twice the
   margin and proven again.

When the lattice finds no route, the cut lower bound ``lb1`` of SPEC §9.5 decides: ``lb1 =
inf`` proves that no feasible path exists, and the plan says so (``params["reason"]``). When
no ground track it tried has a profile within the climb / descent limits, ``reason`` says so
and where the slope-limited tube closes (not a proof that no path exists: the corridors are
searched without those limits).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._progress import report
from ...errors import ParameterError
from ..band_path import SlopeError, band_control_points, band_profile, has_band, without_band
from ..lift import prove_curve
from ..problem import scale_of
from ..safety.settings import proof_settings
from ..spline import smooth
from ..vehicle import climb_limits, turn_limits
from .band import polyline_length
from .climb import has_climb_limits, shape_profile
from .fit import control_ladder, fit_adaptive, lift_control_points, polyline_control_points
from .polish import check_refine, polish
from .rounding import FILLET_FACTOR, round_corridors
from .search import LATTICES, Corridor, find_corridors
from .steep import pull_track, slope_route

__all__ = ["corridor_planner", "prove", "auto_control_points", "round_corridors", "FILLET_FACTOR", "DEFAULT_REFINE",
           "CORRIDOR_PARAMS"]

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
#: when the shortest proven smooth fit is longer than the tightest corridor by more than this fraction, the
#: corridors' polylines are proven as exact curves too (a narrow saddle: fits 5-10 % above the reference)
POLYLINE_GAP = 0.005
FLOOR_MARGIN_OF_BAND = 0.2


def _band_room(scenario: Any) -> float:
    """The width of the altitude band above the floor (``agl_max - clearance``; infinite without one)."""
    agl_max = getattr(scenario, "agl_max", None)
    return math.inf if agl_max is None else max(float(agl_max) - float(scenario.clearance), 0.0)


def prove(scenario: Any, ctrl: FloatArray, *, spacing: float, ds: float) -> tuple[bool, float, dict[str, Any]]:
    """Prove a control net as the plan will: the curve itself and its ``ds`` polyline (SPEC §9.7).

    Uses :func:`pcaoa.uav.lift.prove_curve` (the proof of :func:`pcaoa.uav.constraints.certify`).

    Returns
    -------
    ok : bool
        Both proven (and within the flight limits).
    length : float
        Length of the curve sampled at ``spacing`` (Eq. 3).
    info : dict
        ``min_clearance`` (sampled), ``clearance_lower_bound`` (proven, of ``z - T``) and ``reason``.
    """
    cert, poly, _ = prove_curve(scenario, ctrl, kind="bspline", ds=ds, spacing=spacing)
    length = polyline_length(smooth(ctrl, scenario.start, scenario.goal, ds=spacing))
    ok = bool(cert.feasible and poly.feasible)
    lbs = [c.clearance_lower_bound for c in (cert, poly) if c.clearance_lower_bound is not None]
    return ok, length, {"min_clearance": float(min(cert.min_clearance, poly.min_clearance)),
                        "clearance_lower_bound": float(min(lbs)) if lbs else None,
                        "reason": cert.reason or poly.reason}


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
    from ..planners.registry import PlannerOutput

    p = _options(params)
    if time_limit is not None and not (isinstance(time_limit, (int, float)) and time_limit > 0):
        raise ParameterError(f"time_limit must be a number of seconds > 0, got {time_limit!r}")
    fixed_n = None if n_control in (None, "auto") else int(n_control)  # type: ignore[arg-type]
    t0 = time.perf_counter()
    deadline = math.inf if time_limit is None else t0 + float(time_limit)
    cut: list[str] = []
    scale = scale_of(scenario)
    spacing, ds = _spacings(scenario, request)  # prove as plan() will
    stages: dict[str, Any] = {}
    banded = has_band(scenario)
    room = _band_room(scenario)  # the margins are lengths of the box's scale, kept small beside a narrow band
    margin = min(float(p["margin"]) * scale, MARGIN_OF_BAND * room)  # SPEC 9.8: search the floor only, then re-profile the tracks inside the band
    sloped = has_climb_limits(scenario)  # SPEC 9.8: the profiles, then the fitted curves, keep the climb limits
    report("corridor: global search")
    corridors, ginfo = find_corridors(without_band(scenario) if banded else scenario, scale=scale,
                                      n_routes=int(p["routes"]), max_corridors=int(p["corridors"]), margin=margin,
                                      threat_margin=margin + 1.5 * float(p["fit_tol"]) * scale,
                                      normal_margin=float(p["normal_margin"]) * float(p["fit_tol"]) * scale)
    turn = turn_limits(scenario)
    rounded = turn[0] is not None or turn[1] is not None
    if rounded:  # SPEC 9.8: corners rounded for the turn limits
        corridors = _rounded(scenario, corridors, p, scale=scale, margin=margin)
    dropped: list[str] = []
    floor_margin = min((float(p["margin"]) + float(p["normal_margin"]) * float(p["fit_tol"])) * scale,
                       FLOOR_MARGIN_OF_BAND * room)
    slopes = climb_limits(scenario) if sloped else None
    if banded or sloped or rounded:  # the rounded tracks moved sideways: their profiles are made again too
        found = len(corridors)
        corridors, dropped = band_corridors(scenario, corridors, slopes=slopes, floor_margin=floor_margin,
                                            limited=sloped or rounded)
        if found and not corridors and sloped:  # no track keeps the climb limits: a lattice whose edges do
            corridors = _lattice_corridors(scenario, p, scale=scale, margin=margin, floor_margin=floor_margin,
                                           rounded=rounded, dropped=dropped, info=ginfo)
        if found and not corridors and sloped:
            stages["global"] = {"time_s": time.perf_counter() - t0, **ginfo, "dropped": dropped}
            return _no_profile(scenario, dropped, stages, p, fixed_n, time_limit, cut, t0)
    stages["global"] = {"time_s": time.perf_counter() - t0, **ginfo,
                        "lengths": [c.length for c in corridors], **({"dropped": dropped} if dropped else {}),
                        "lattice_spacings": [*LATTICES, *ginfo["lattice"][1:]]}
    out_params: dict[str, Any] = {k: v for k, v in p.items()}
    out_params["n_control"] = "auto" if fixed_n is None else fixed_n
    out_params["time_limit"] = time_limit
    out_params["time_limit_cut"] = cut
    if not corridors:
        reason, lb1 = _infeasible(scenario, scale, stages, t0)
        S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
        n = fixed_n or 5
        ctrl = S + np.linspace(0.0, 1.0, n + 2)[1:-1, None] * (G - S)
        out_params.update(stages=stages, reason=reason, lb1=lb1, time_s=time.perf_counter() - t0)
        return PlannerOutput(control_points=ctrl, path=None, nfev=0, params=out_params)
    # ---- fit: adaptive control points, lifted (with climb limits: shaped to keep them, refitted finer if need be)
    report("corridor: fit")
    t1 = time.perf_counter()

    def repair(ctrl: FloatArray, tol: float) -> FloatArray | None:
        """Clear the samples by ``tol``: the smallest lift, or with climb limits the smallest reshaping."""
        if sloped:
            return shape_profile(scenario, ctrl, tol=tol, ds=spacing)[0]
        return lift_control_points(scenario, ctrl, tol=tol, ds=spacing)

    fitted: list[tuple[float, FloatArray, int, dict[str, Any]]] = []
    # each corridor, and where the tightening inserted vertices to make its pieces valid, also the polyline
    # before (shorter; its fit is lifted and proven like the others, and only the proof decides)
    tracks = [(k, f"fit{k}", c.path) for k, c in enumerate(corridors)]
    tracks += [(k, f"fit{k}u", c.info["unrepaired"]) for k, c in enumerate(corridors) if "unrepaired" in c.info]
    for k, label, track in tracks:
        if fitted and time.perf_counter() > deadline:
            cut.append("fit")
            break
        ctrl, finfo = fit_adaptive(scenario, track, tol=float(p["fit_tol"]) * scale,
                                   max_control=p["max_control"], n_control=fixed_n)
        finfo["candidate"] = label
        lifted = repair(ctrl, margin)
        if lifted is None and sloped and fixed_n is None:  # more control points follow the profile closer
            lifted, finfo["refit"] = _refit_shaped(scenario, track, finfo["n_control"], p["max_control"],
                                                   tol=margin, ds=spacing)
        if lifted is None:
            finfo["lift"] = "failed"
            continue
        length = polyline_length(smooth(lifted, scenario.start, scenario.goal, ds=spacing))
        finfo["length"] = length
        fitted.append((length, lifted, k, finfo))
    fitted.sort(key=lambda r: r[0])
    stages["fit"] = {"time_s": time.perf_counter() - t1, "corridors": [f[3] for f in fitted]}
    # ---- polish the best ones
    t2 = time.perf_counter()
    cands: list[tuple[str, FloatArray, int]] = [(f[3]["candidate"], f[1], f[2]) for f in fitted]
    if banded and fixed_n is None:  # the band's taut strings, a control point per terrain cell, beside the fits
        for k, c in enumerate(corridors):
            bc = band_control_points(scenario, c.path)
            bc = repair(bc, margin) if sloped else bc
            if bc is not None:
                cands.append((f"band{k}", bc, k))
    nfev = 0
    pol: list[dict[str, Any]] = []
    if p["refine"] != "none":
        for _length, ctrl, k, _ in fitted[:int(p["refine_corridors"])]:
            left = deadline - time.perf_counter()
            if left <= 0:
                cut.append("polish")
                break
            best, pinfo = polish(scenario, ctrl, refine=p["refine"], radius=float(p["refine_radius"]) * scale,
                                 ds=0.25 * scale, margin=margin, max_evals=int(p["refine_evals"]),
                                 time_limit=None if math.isinf(left) else left, rng=rng,
                                 params=p["refine_params"], max_iter=max_iter)
            nfev += pinfo["nfev"]
            if pinfo["improved"]:
                lifted = repair(best, margin)
                if lifted is not None:
                    pinfo["length"] = polyline_length(smooth(lifted, scenario.start, scenario.goal, ds=spacing))
                    cands.insert(0, (f"polish{k}", lifted, k))
            pol.append(pinfo)
    stages["polish"] = {"time_s": time.perf_counter() - t2, "runs": pol}
    # ---- proof: the shortest candidate that passes
    report("corridor: proof")
    t3 = time.perf_counter()
    checked: list[dict[str, Any]] = []
    best_out: tuple[float, FloatArray, str, int] | None = None
    order = sorted(cands, key=lambda c: polyline_length(smooth(c[1], scenario.start, scenario.goal, ds=spacing)))
    for label, ctrl, k in order:  # shortest first: stop once the rest cannot beat a proven one
        if best_out is not None and polyline_length(
                smooth(ctrl, scenario.start, scenario.goal, ds=spacing)) >= best_out[0]:
            break
        if best_out is not None and time.perf_counter() > deadline:
            cut.append("proof")
            break
        c = ctrl
        for attempt in range(4):
            ok, length, cinfo = prove(scenario, c, spacing=spacing, ds=ds)
            checked.append({"candidate": label, "attempt": attempt, "proven": ok, "length": length, **cinfo})
            if ok:
                if best_out is None or length < best_out[0]:
                    best_out = (length, c, label, k)
                break
            lifted = repair(ctrl, margin * 2.0 ** (attempt + 1))
            if lifted is None:
                break
            c = lifted
    taut = min(c.length for c in corridors)
    if fixed_n is None and (best_out is None or best_out[0] > (1.0 + POLYLINE_GAP) * taut):
        # narrow passages: no smooth fit proven close to the corridor; the corridor polylines, as exact curves
        poly = _prove_polylines(scenario, corridors, checked, spacing=spacing, ds=ds,
                                shorter_than=math.inf if best_out is None else best_out[0])
        best_out = poly or best_out
    stages["proof"] = {"time_s": time.perf_counter() - t3, "checked": checked}
    if best_out is None:
        ctrl = cands[0][1] if cands else fit_adaptive(scenario, corridors[0].path, tol=1.0, n_control=fixed_n)[0]
        out_params.update(stages=stages, warning="no candidate passed the proof (plan() lifts and proves it again)",
                          time_s=time.perf_counter() - t0)
        return PlannerOutput(control_points=ctrl, path=corridors[0].path, nfev=nfev, params=out_params)
    length, ctrl, label, k = best_out
    out_params.update(stages=stages, chosen=label, length=length, n_control_used=int(ctrl.shape[0]),
                      time_s=time.perf_counter() - t0)
    if getattr(scenario, "geo", None) is not None and length > 0:  # a metric frame: control points per km
        out_params["waypoints_per_km"] = float(ctrl.shape[0]) / (length / 1000.0)
    return PlannerOutput(control_points=ctrl, path=corridors[k].path, nfev=nfev, params=out_params)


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


def band_corridors(scenario: Any, corridors: list[Corridor], *,
                   slopes: tuple[float | None, float | None] | None = None,
                   floor_margin: float | None = None, limited: bool = False, straight: bool = True
                   ) -> tuple[list[Corridor], list[str]]:
    """Corridors (found without the band) re-profiled inside the band, plus the straight track's (SPEC 9.8).

    With ``slopes`` (climb, descent limits in degrees) the profile is the shortest one within
    them (:func:`~pcaoa.uav.band_path.band_profile`), inside the band shrunk by ``floor_margin``
    only, and without a band it is re-profiled above the floor (``floor_margin`` above
    ``terrain + clearance``, under the box top). Returns the corridors and why the others were
    dropped. ``limited`` (vehicle limits set): the floor also rises over the threat cylinders
    a track crosses, and the band is shrunk by ``floor_margin`` only (see below). ``straight``:
    add the straight ground track from start to goal.
    """
    out, dropped = [], []
    tracks = [(c.path, c) for c in corridors]
    ends = np.asarray([scenario.start, scenario.goal], dtype=float)
    if straight:
        tracks.append((ends, None))
    # band_profile's default margin (a fifth of the band's width, at most 20) is room for the fit; with vehicle
    # limits the shaping (or the lift and the proof's retries) keep the floor and the ceiling at the curve's
    # samples, so the tube is only shrunk by floor_margin (a wider one would lengthen the string, and with climb
    # limits shorten the slope-limited tube)
    margin = floor_margin if limited or not has_band(scenario) else None
    for k, (track, c) in enumerate(tracks):
        try:
            poly = _profile_shrinking(scenario, track, margin=margin, slopes=slopes, threats=limited)
        except ParameterError as e:  # the band (or the slope-limited tube) is empty somewhere on this track
            dropped.append(f"{'corridor ' + str(k) if c is not None else 'straight track'}: {e}")
            continue
        length = polyline_length(poly)
        out.append(Corridor(path=poly, lattice_length=c.lattice_length if c else length,
                            shortcut_length=c.shortcut_length if c else length, length=length,
                            route=c.route if c else k,
                            info={"band": True, **({k2: v for k2, v in c.info.items() if k2 != "unrepaired"}
                                                   if c else {})}))
    out.sort(key=lambda c: c.length)
    return out, dropped


def _prove_polylines(scenario: Any, corridors: list[Corridor], checked: list[dict[str, Any]], *, spacing: float,
                     ds: float, shorter_than: float = math.inf) -> tuple[float, FloatArray, str, int] | None:
    """The shortest proven of the corridors' polylines (tightened, then the lattice shortcut) as exact curves.

    Tried when no fitted curve passed the proof: in a passage narrower than the fit's deviation (a gap
    in a wall of threat cylinders) the polyline of the continuous segment check is valid where no
    smooth fit is (:func:`~.fit.polyline_control_points`).
    """
    polys = [(f"poly{k}", c.path, k) for k, c in enumerate(corridors)]
    polys += [(f"poly{k}s", c.info["shortcut"], k) for k, c in enumerate(corridors) if "shortcut" in c.info]
    polys.sort(key=lambda r: polyline_length(r[1]))
    for label, path, k in polys:
        if polyline_length(path) >= shorter_than:
            break
        ctrl = polyline_control_points(path)
        ok, length, cinfo = prove(scenario, ctrl, spacing=spacing, ds=ds)
        checked.append({"candidate": label, "attempt": 0, "proven": ok, "length": length, **cinfo})
        if ok:
            return length, ctrl, label, k
    return None


def _profile_shrinking(scenario: Any, track: FloatArray, *, margin: float | None,
                       slopes: tuple[float | None, float | None] | None, threats: bool) -> FloatArray:
    """:func:`~pcaoa.uav.band_path.band_profile`; when its slope-limited tube closes, again with the margin
    halved (three times at most): a floor margin that is room for the fit must not close a tube that is
    open (the fit is then shaped and proven with the smaller room). The first error is raised."""
    try:
        return band_profile(scenario, track, margin=margin, slopes=slopes, threats=threats)
    except SlopeError as first:
        if margin is None or not margin > 0:
            raise
        for shrink in (0.5, 0.25, 0.125):
            try:
                return band_profile(scenario, track, margin=margin * shrink, slopes=slopes, threats=threats)
            except SlopeError:
                continue
        raise first from None


def _rounded(scenario: Any, corridors: list[Corridor], p: dict[str, Any], *, scale: float, margin: float
             ) -> list[Corridor]:
    """:func:`~.rounding.round_corridors` with the tightening margins of the corridor search."""
    fit_tol = float(p["fit_tol"]) * scale
    return round_corridors(scenario, corridors, scale=scale, margin=margin, threat_margin=margin + 1.5 * fit_tol,
                           normal_margin=float(p["normal_margin"]) * fit_tol)


def _lattice_corridors(scenario: Any, p: dict[str, Any], *, scale: float, margin: float, floor_margin: float,
                       rounded: bool, dropped: list[str], info: dict[str, Any]) -> list[Corridor]:
    """The slope-limited lattice route (:mod:`~.steep`) as a corridor, rounded and re-profiled (or none).

    Why it fails is appended to ``dropped``; its time goes into ``info["slope_lattice_s"]``.
    """
    t = time.perf_counter()
    agl_max = getattr(scenario, "agl_max", None)  # a few levels inside the band, however wide the box
    hz = min(2.0 * scale, 0.25 * (float(agl_max) - float(scenario.clearance))) if agl_max else 2.0 * scale
    route = slope_route(scenario, spacing=4.0 * scale, z_spacing=hz, margin=min(0.5 * scale, 0.5 * hz))
    if route is not None:
        route = pull_track(scenario, route, margin=floor_margin)
    info["slope_lattice_s"] = time.perf_counter() - t
    if route is None:
        dropped.append(f"slope-limited lattice (spacing {4.0 * scale:.3g}, vertical {hz:.3g}): no route from start "
                       "to goal")
        return []
    length = polyline_length(route)
    steep = [Corridor(path=route, lattice_length=length, shortcut_length=length, length=length, route=len(dropped),
                      info={"slope_lattice": True})]
    if rounded:
        steep = _rounded(scenario, steep, p, scale=scale, margin=margin)
    out, more = band_corridors(scenario, steep, slopes=climb_limits(scenario), floor_margin=floor_margin,
                               limited=True, straight=False)
    dropped += [f"slope-limited lattice route: {m.split(': ', 1)[1]}" for m in more]
    return out


def _refit_shaped(scenario: Any, track: FloatArray, n_fit: int, max_control: int | None, *, tol: float, ds: float
                  ) -> tuple[FloatArray | None, list[int]]:
    """Fit ``track`` with the next numbers of control points of the ladder until :func:`shape_profile` succeeds."""
    tried: list[int] = []
    for n in [m for m in control_ladder(max_control, track.shape[0]) if n_fit < m][:3]:
        ctrl, _ = fit_adaptive(scenario, track, tol=0.0, n_control=n)
        tried.append(n)
        shaped, _ = shape_profile(scenario, ctrl, tol=tol, ds=ds)
        if shaped is not None:
            return shaped, tried
    return None, tried


def _no_profile(scenario: Any, dropped: list[str], stages: dict[str, Any], p: dict[str, Any], fixed_n: int | None,
                time_limit: float | None, cut: list[str], t0: float) -> Any:
    """The plan when no corridor's ground track has an altitude profile within the climb limits."""
    from ..planners.registry import PlannerOutput

    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    n = fixed_n or 5
    ctrl = S + np.linspace(0.0, 1.0, n + 2)[1:-1, None] * (G - S)
    reason = (f"no altitude profile within the climb / descent limits fits on any of the {len(dropped)} ground "
              "tracks tried (the corridors, the straight track and a slope-limited lattice route), so corridor "
              f"found no path; {dropped[0]}")
    params = {**p, "n_control": "auto" if fixed_n is None else fixed_n, "time_limit": time_limit,
              "time_limit_cut": cut, "stages": stages, "reason": reason, "time_s": time.perf_counter() - t0}
    return PlannerOutput(control_points=ctrl, path=None, nfev=0, params=params)
