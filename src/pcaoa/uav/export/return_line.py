"""The straight line home of a return to launch, proven (SPEC §9.10), for the export and the energy reserve.

:func:`return_validity` is the scenario's validity model a way home is proven against (terrain +
clearance + the DEM's vertical error, the threats; not the band or the ceiling, which
:mod:`pcaoa.uav.export.home` checks apart), and :func:`lowest_returns` the lowest altitude at
which the straight line home from a point is proven. The export's return to launch
(:func:`pcaoa.uav.export.home.rtl_return`) and the energy reserve's returns
(:mod:`pcaoa.uav.energy`) use them; this module imports no planner, so both can.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..safety.validity import FEAS_TOL, Validity, validity_of

__all__ = ["vertical_error_of", "return_validity", "lowest_returns", "lowest_return", "lines_home", "line_proofs",
           "rtl_need", "RAISES", "GEODESIC_STEP_M"]

FloatArray = NDArray[np.float64]
#: how many times the return altitude is raised by the proof's deficit before giving up
RAISES = 8


def vertical_error_of(scenario: Any) -> float:
    """The DEM's vertical error (m) of a scenario: ``terrain.vertical_error`` (0 when not given)."""
    for owner in (getattr(scenario, "terrain", None), scenario):
        v = getattr(owner, "vertical_error", None)
        if isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) and v > 0:
            return float(v)
    return 0.0


def return_validity(scenario: Any) -> Validity:
    """The scenario's validity model without the band and the box ceiling, vertical error in the clearance.

    A way home is first of all clear of the ground and of the threats; the band and the
    ceiling are checked apart (:attr:`pcaoa.uav.export.home.HomeReturn.within_band`) so that the report can say by
    how much they are broken. When the validity model already applies the vertical error
    (an attribute ``vertical_error`` on it), it is not added twice.
    """
    base = validity_of(scenario)
    v = copy.copy(base)
    v.agl_max = None
    v.alt_max = None
    v.hi = np.array(base.hi, dtype=float)
    v.hi[2] = math.inf  # the box's sides stay (prove_segments checks them at the ends), not its top
    # the copy's constraint list is rebuilt from these edited attributes (Validity.constraints)
    if not hasattr(base, "vertical_error"):
        v.clearance = base.clearance + vertical_error_of(scenario)
    return v


def _segment_samples(a: FloatArray, b: FloatArray, h: float) -> tuple[NDArray[np.int64], FloatArray]:
    """Points every ``<= h`` along the segments ``a[i] -> b[i]`` (``(k, 2)`` each), ends included, and the
    segment each point belongs to."""
    k = np.maximum(np.ceil(np.hypot(*(b - a).T) / h).astype(np.int64), 1)
    row = np.repeat(np.arange(k.size), k + 1)
    t = (np.arange(row.size) - np.repeat(np.cumsum(k + 1) - (k + 1), k + 1)) / np.repeat(k, k + 1)
    return row, a[row] + t[:, None] * (b[row] - a[row])


def lowest_returns(scenario: Any, points: Any, start: Any, *, spacing: float) -> tuple[FloatArray, NDArray[np.bool_]]:
    """The lowest proven return altitude of the straight line home from each of ``points`` ``(k, 3)``.

    For every point ``p`` this is :func:`~pcaoa.uav.export.home.rtl_return`'s ``required_z`` with ``p`` as the goal
    (the sampled floor of the line ``p -> start`` raised by the proof's deficit, at most
    :data:`RAISES` times), computed for all points at once: the way home an RTL flies from ``p``
    (the point of no return, :mod:`pcaoa.uav.energy`). Returns ``(z, proven)``, each ``(k,)``.
    """
    P = np.atleast_2d(np.asarray(points, dtype=float))
    s = np.asarray(start, dtype=float)
    v = return_validity(scenario)
    h = float(spacing)
    pad = max(1e-6, 1e-4 * v.scale)
    row, xy = _segment_samples(P[:, :2], np.broadcast_to(s[:2], (P.shape[0], 2)), h)
    z = np.full(P.shape[0], -np.inf)
    np.maximum.at(z, row, v.floor(xy[:, 0], xy[:, 1]))
    z += pad  # Eq. SPEC 9.10, as the export's return to launch
    proven = np.zeros(P.shape[0], dtype=bool)
    for _ in range(RAISES):
        todo = np.flatnonzero(~proven)
        if todo.size == 0:
            break
        a = np.column_stack([P[todo, :2], z[todo]])
        b = np.column_stack([np.broadcast_to(s[:2], (todo.size, 2)), z[todo]])
        low = v.prove_segments(a, b, spacing=h).seg_lower
        assert low is not None
        ok = low >= -FEAS_TOL
        proven[todo[ok]] = True
        z[todo[~ok]] += -low[~ok] + pad
    return z, proven


def lowest_return(v: Validity, line: FloatArray, h: float, pad: float) -> tuple[float, Any]:
    """The lowest altitude at which the horizontal polyline ``line`` ``(m, 2)`` home is proven (sampled floor,
    raised by the proof's deficits)."""
    a2, b2 = line[:-1], line[1:]
    _, xy = _segment_samples(a2, b2, h)
    z = float(np.max(v.floor(xy[:, 0], xy[:, 1]))) + pad  # Eq. SPEC 9.10: max(terrain + clearance + error)
    proof = None
    for _ in range(RAISES):
        zz = np.full((a2.shape[0], 1), z)
        proof = v.prove_segments(np.hstack([a2, zz]), np.hstack([b2, zz]), spacing=h)
        assert proof.seg_lower is not None
        low = float(np.min(proof.seg_lower))
        if low >= -FEAS_TOL:
            return z, proof
        z += -low + pad
    return z, proof


#: vertex spacing (m) of the geodesic home as a polyline: its chords stay within about 1 mm of it
GEODESIC_STEP_M = 200.0
_EARTH_RADIUS_M = 6_371_000.0


def lines_home(scenario: Any, g: FloatArray, s: FloatArray) -> tuple[list[FloatArray], float]:
    """The horizontal lines an autopilot may fly home, and the altitude pad covering their polyline chords.

    The straight line of the local frame (ArduPilot's north-east offsets, a lon/lat-linear line on a
    geographic DEM) and, for a georeferenced scenario, the geodesic (PX4 navigates in an azimuthal
    projection about home, whose straight lines through home are great circles). They part by about
    ``L² tan(lat) / (8 R)``: 13 m over 30 km and 585 m over 200 km at 37°, so both are proven. The
    geodesic is a polyline with a vertex every :data:`GEODESIC_STEP_M`; the pad is ten times the
    chords' largest distance to it (terrain slopes up to 84° inside that distance).
    """
    lines = [np.array([g[:2], s[:2]])]
    geo = getattr(scenario, "geo", None)
    dist = float(np.hypot(*(s[:2] - g[:2])))
    if geo is None or not hasattr(geo, "to_lonlat") or dist <= GEODESIC_STEP_M:
        return lines, 0.0
    from ..world.geo import require_pyproj

    lon, lat = geo.to_lonlat(np.array([g[0], s[0]]), np.array([g[1], s[1]]))
    n = math.ceil(dist / GEODESIC_STEP_M) - 1
    mid = require_pyproj().Geod(ellps="WGS84").npts(float(lon[0]), float(lat[0]), float(lon[1]), float(lat[1]), n)
    mlon, mlat = np.array([p[0] for p in mid]), np.array([p[1] for p in mid])
    mx, my = geo.from_lonlat(mlon, mlat)
    lines.append(np.vstack([g[:2], np.column_stack([mx, my]), s[:2]]))
    tan = max(1.0, float(np.max(np.abs(np.tan(np.radians(np.concatenate([lat, mlat])))))))
    return lines, 10.0 * GEODESIC_STEP_M**2 * tan / (8.0 * _EARTH_RADIUS_M)


def line_proofs(scenario: Any, goal: Any, start: Any, *, spacing: float) -> tuple[Validity, list[tuple[float, Any]]]:
    """Every line home an autopilot may fly (:func:`lines_home`) with its lowest proven altitude and proof,
    and the validity model they are proven against."""
    g, s = np.asarray(goal, dtype=float), np.asarray(start, dtype=float)
    v = return_validity(scenario)
    pad = max(1e-6, 1e-4 * v.scale)
    lines, chord_pad = lines_home(scenario, g, s)
    return v, [lowest_return(v, line, float(spacing), pad + (chord_pad if i else 0.0)) for i, line in enumerate(lines)]


def rtl_need(scenario: Any, goal: Any, start: Any, *, spacing: float) -> float:
    """:func:`~pcaoa.uav.export.home.rtl_return`'s ``required_z``: the lowest altitude at which every line home
    an autopilot may fly (:func:`lines_home`) is proven, without the rest of the return."""
    return max(z for z, _ in line_proofs(scenario, goal, start, spacing=spacing)[1])
