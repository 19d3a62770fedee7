"""Corridors re-profiled: new altitude profiles over the corridors' ground tracks.

* :func:`band_corridors` (SPEC 9.8): inside the altitude band, and with climb / descent limits
  the shortest profile within them (:func:`~pcaoa.uav.planners.band_path.band_profile`), for corridors
  found without the band or the limits; :func:`lattice_corridors` the slope-limited lattice
  route (:mod:`~.steep`) when no corridor's track has such a profile.
* :func:`profiled_tracks` (no band, no vehicle limits): the exact shortest path above the floor
  along a corridor's ground track (:func:`~pcaoa.uav.planners.reference.hull.track_profile_path`, the
  reference's own profile). In a narrow passage with steep walls (a saddle 3 units wide) the
  elastic band of :func:`~.band.tighten` pulls its vertices onto the walls and ends far above
  the taut string; the profile over the same ground track does not.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ....errors import ParameterError
from ...vehicle import climb_limits
from ..band_path import SlopeError, band_profile, has_band
from ..reference.hull import track_profile_path
from ..reference.path import refine_track
from .band import polyline_length, tighten
from .climb import shape_profile
from .fit import control_ladder, fit_adaptive
from .rounding import round_corridors
from .search import Corridor
from .steep import pull_track, slope_route

__all__ = ["band_corridors", "lattice_corridors", "rounded_corridors", "refit_shaped", "profiled_tracks",
           "simplify_track", "PROFILE_GAP", "PROFILE_STEP", "REFINE_STEP", "REFINE_EVALS", "REFINE_VERTICES",
           "SIMPLIFY_TOL", "SCREEN_STEP", "SCREEN_SLACK"]

FloatArray = NDArray[np.float64]

#: a corridor's re-profiled ground track becomes a candidate track when it is shorter than the corridor by
#: more than this fraction (on the presets and the 30 generated benchmarks the profiles are at most 0.47 %
#: shorter, except one second corridor at 0.77 %; on a narrow saddle 33 %)
PROFILE_GAP = 0.005
#: floor sampling of the profile along the track (times the scale): the reference's final step
PROFILE_STEP = 0.02
#: the first look at a corridor's profiles samples the floor every SCREEN_STEP (times the scale): fewer samples,
#: a profile no longer than the fine one (but for where the samples fall: SCREEN_SLACK of room); a corridor
#: whose rough profiles are not shorter enough is left as it is (0.003-0.005 s a preset instead of 0.02-0.04)
SCREEN_STEP = 0.1
SCREEN_SLACK = 0.002
#: the ground-track search of a re-profiled shortcut: floor sampling while searching (times the scale, the
#: reference's) and evaluations (the reference spends 3000 a round; 300 brought a 3-wide saddle from 0.53 %
#: above the reference's ub to 0.02 %, in 0.4 s)
REFINE_STEP = 0.25
REFINE_EVALS = 300
#: at most this many corners are searched (the reference's own cap is 11)
REFINE_VERTICES = 12
#: largest distance of a track from its simplification before the ground-track search (times the scale)
SIMPLIFY_TOL = 0.2


def profiled_tracks(scenario: Any, corridors: list[Corridor], *, scale: float, lift: float,
                    threat_margin: float) -> list[tuple[int, FloatArray, float]]:
    """For each corridor, its ground tracks re-profiled: the shortest profile above the floor along each.

    The tracks are the corridor's own (tightened, before the repair, the lattice shortcut); each keeps its
    ``(x, y)`` and gets the shortest altitude profile ``lift`` above the floor (the proof's clearance,
    threat tops) along it, sampled every ``PROFILE_STEP x scale``. Where one is shorter than the corridor
    by more than :data:`PROFILE_GAP`, the corridor's normal margin (room for the fit on a steep flank)
    has lifted it off a narrow pass, whose height changes by metres with its lateral position; two more
    ground tracks are then re-profiled: the corridor pulled taut again without that margin at spacings 2
    and 1 (:func:`~.band.tighten`, ``threat_margin`` from the threats), and the best track so far
    simplified to its corners (:func:`simplify_track`), whose corners are moved to shorten the profile
    (:func:`~pcaoa.uav.planners.reference.path.refine_track`, the reference's ground-track search, with
    :data:`REFINE_EVALS` evaluations).

    Returns ``(k, path, length)`` for corridor ``k``'s shortest profile when it is shorter than the
    corridor by more than :data:`PROFILE_GAP`, shortest first.
    """
    out = []
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    for k, c in enumerate(corridors):
        own = (c.path, c.info.get("unrepaired"), c.info.get("shortcut"))
        rough = _shortest_profile(scenario, own, scale, lift, step=SCREEN_STEP)  # fewer floor samples: shorter
        if rough is None or not rough[0] < (1.0 - PROFILE_GAP) * (1.0 + SCREEN_SLACK) * c.length:
            continue
        best = _shortest_profile(scenario, own, scale, lift)
        if best is None or not best[0] < (1.0 - PROFILE_GAP) * c.length:
            continue
        sharp, _ = tighten(scenario, c.path, margin=lift, levels=(2.0, 1.0), iterations=100, scale=scale,
                           threat_margin=threat_margin, normal_margin=0.0, check_spacing=None)
        again = _shortest_profile(scenario, (sharp,), scale, lift)
        best = again if again is not None and again[0] < best[0] else best
        inner = simplify_track(best[1][:, :2], SIMPLIFY_TOL * scale)[1:-1]
        if 0 < inner.shape[0] <= REFINE_VERTICES:  # the best track's few corners moved to shorten its profile
            _, moved = refine_track(scenario, inner, step=REFINE_STEP * scale, max_vertices=inner.shape[0],
                                    maxfev=REFINE_EVALS)
            again = _shortest_profile(scenario, (np.vstack([S[:2], moved, G[:2]]),), scale, lift)
            best = again if again is not None and again[0] < best[0] else best
        out.append((k, best[1], best[0]))
    out.sort(key=lambda r: r[2])
    return out


def _shortest_profile(scenario: Any, tracks: tuple[FloatArray | None, ...], scale: float, lift: float,
                      step: float = PROFILE_STEP) -> tuple[float, FloatArray] | None:
    """The shortest finite re-profiled track of ``tracks`` (:func:`profiled_tracks`), with its length.

    The floor is sampled every ``step x scale``, the threat discs widened by ``PROFILE_STEP x scale``
    whatever the step (so a coarser step only drops floor samples, and its profiles are no longer).
    """
    best: tuple[float, FloatArray] | None = None
    for track in tracks:
        if track is None or np.asarray(track).shape[0] < 2:
            continue
        hull, path = track_profile_path(scenario, np.asarray(track)[:, :2], step=step * scale, lift=lift,
                                        threat_pad=PROFILE_STEP * scale)
        length = polyline_length(path)
        if math.isfinite(hull) and (best is None or length < best[0]):
            best = (length, path)
    return best


def simplify_track(track: FloatArray, tol: float) -> FloatArray:
    """The vertices of a ground track ``(m, 2)`` that keep it within ``tol`` of itself (Douglas-Peucker).

    The ends are kept; a vertex is kept when it is the farthest one from the chord of the kept
    vertices around it and farther than ``tol`` from it.
    """
    P = np.asarray(track, dtype=float)
    keep = np.zeros(P.shape[0], dtype=bool)
    keep[[0, -1]] = True
    todo = [(0, P.shape[0] - 1)]
    while todo:
        i, j = todo.pop()
        if j <= i + 1:
            continue
        d = P[j] - P[i]
        w = P[i + 1:j] - P[i]
        dist = np.abs(w[:, 0] * d[1] - w[:, 1] * d[0]) / max(float(np.hypot(d[0], d[1])), 1e-300)
        m = int(np.argmax(dist))
        if dist[m] > tol:
            keep[i + 1 + m] = True
            todo += [(i, i + 1 + m), (i + 1 + m, j)]
    return P[keep]


def band_corridors(scenario: Any, corridors: list[Corridor], *,
                   slopes: tuple[float | None, float | None] | None = None,
                   floor_margin: float | None = None, limited: bool = False, straight: bool = True
                   ) -> tuple[list[Corridor], list[str]]:
    """Corridors (found without the band) re-profiled inside the band, plus the straight track's (SPEC 9.8).

    With ``slopes`` (climb, descent limits in degrees) the profile is the shortest one within
    them (:func:`~pcaoa.uav.planners.band_path.band_profile`), inside the band shrunk by ``floor_margin``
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


def _profile_shrinking(scenario: Any, track: FloatArray, *, margin: float | None,
                       slopes: tuple[float | None, float | None] | None, threats: bool) -> FloatArray:
    """:func:`~pcaoa.uav.planners.band_path.band_profile`; when its slope-limited tube closes, again with the margin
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


def rounded_corridors(scenario: Any, corridors: list[Corridor], p: dict[str, Any], *, scale: float,
                      margin: float) -> list[Corridor]:
    """:func:`~.rounding.round_corridors` with the tightening margins of the corridor search."""
    fit_tol = float(p["fit_tol"]) * scale
    return round_corridors(scenario, corridors, scale=scale, margin=margin, threat_margin=margin + 1.5 * fit_tol,
                           normal_margin=float(p["normal_margin"]) * fit_tol)


def lattice_corridors(scenario: Any, p: dict[str, Any], *, scale: float, margin: float, floor_margin: float,
                      rounded: bool, dropped: list[str], info: dict[str, Any]) -> list[Corridor]:
    """The slope-limited lattice route (:mod:`~.steep`) as a corridor, rounded and re-profiled (or none).

    Why it fails is appended to ``dropped``; its time goes into ``info["slope_lattice_s"]``, its spacings
    into ``info["slope_lattice"]``.
    """
    t = time.perf_counter()
    agl_max = getattr(scenario, "agl_max", None)  # a few levels inside the band, however wide the box
    hz = min(2.0 * scale, 0.25 * (float(agl_max) - float(scenario.clearance))) if agl_max else 2.0 * scale
    route = slope_route(scenario, spacing=4.0 * scale, z_spacing=hz, margin=min(0.5 * scale, 0.5 * hz))
    if route is not None:
        route = pull_track(scenario, route, margin=floor_margin)
    info["slope_lattice_s"] = time.perf_counter() - t
    info["slope_lattice"] = [4.0 * scale, hz]  # horizontal and vertical spacing searched
    if route is None:
        dropped.append(f"slope-limited lattice (spacing {4.0 * scale:.3g}, vertical {hz:.3g}): no route from start "
                       "to goal")
        return []
    length = polyline_length(route)
    steep = [Corridor(path=route, lattice_length=length, shortcut_length=length, length=length, route=len(dropped),
                      info={"slope_lattice": True})]
    if rounded:
        steep = rounded_corridors(scenario, steep, p, scale=scale, margin=margin)
    out, more = band_corridors(scenario, steep, slopes=climb_limits(scenario), floor_margin=floor_margin,
                               limited=True, straight=False)
    dropped += [f"slope-limited lattice route: {m.split(': ', 1)[1]}" for m in more]
    return out


def refit_shaped(scenario: Any, track: FloatArray, n_fit: int, max_control: int | None, *, tol: float, ds: float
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
