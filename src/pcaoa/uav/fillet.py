"""Rounded corners: a polyline's ground track filleted to honour a turn radius and a turn angle (SPEC §9.8).

At an interior vertex where the horizontal heading turns by ``θ``, a circular fillet of
radius ``R`` touches the two legs at distance ``t = R tan(θ / 2)`` from the vertex and
replaces the corner by an arc of length ``R θ``. The arc is sampled with steps of at most
``step`` (and with heading changes of at most ``max_turn_deg`` per vertex), so the sampled
turn-radius term :func:`pcaoa.uav.vehicle.radius_excess` of the result is zero: a vertex of
the sampled arc turns by ``h / R`` between chords of length ``h``.

When two neighbouring tangent lengths do not fit on their common leg, the two corners are
first merged into one (:func:`_merge_corners`: the track moves, so the caller re-proves it);
only near-U-turns that still do not fit are shrunk (the radius there falls below ``R``), and
:func:`fillet_track` reports the smallest radius it gave. Heights are carried along: a point
at horizontal station ``σ`` of the new track gets the height of the original polyline at the
station of the point it replaces (linear between the two tangent points across an arc).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ShapeError
from .safety.turns import heading_change

__all__ = ["fillet_track", "track_turn_radius", "ground_vertices"]

FloatArray = NDArray[np.float64]


def _turns(P: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Horizontal leg lengths, unit directions and signed turning angles at the interior vertices."""
    leg = np.diff(P[:, :2], axis=0)
    ln = np.hypot(leg[:, 0], leg[:, 1])
    u = leg / np.where(ln > 0, ln, 1.0)[:, None]
    a, b = u[:-1], u[1:]
    theta = heading_change(a[:, 0], a[:, 1], b[:, 0], b[:, 1])
    return ln, u, theta


def _merge_corners(P: FloatArray, radius: float) -> FloatArray:
    """Merge corners whose fillets of ``radius`` do not fit on their legs, one leg at a time.

    Two corners turning the same way that crowd their common leg become one at the
    intersection of their outer legs (the turn angles add up); an S-bend, or a crowded end leg,
    becomes one vertex at the middle (the end's neighbour is dropped). Each step removes a vertex.
    """
    P = P.copy()
    while P.shape[0] >= 3:
        ln, u, theta = _turns(P)
        t = radius * np.tan(0.5 * np.minimum(np.abs(theta), math.pi - 1e-6))
        need = np.r_[0.0, t] + np.r_[t, 0.0]
        ratio = need / np.maximum(ln, 1e-300)
        j = int(np.argmax(ratio))
        if ratio[j] <= 1.0:
            return P
        if j == 0 or j == ln.size - 1:  # an end leg: drop the vertex next to the end
            P = np.delete(P, 1 if j == 0 else P.shape[0] - 2, axis=0)
            continue
        a, b = j, j + 1  # the crowded leg joins vertices a and b (both interior)
        merged = 0.5 * (P[a] + P[b])
        if theta[a - 1] * theta[b - 1] > 0:  # same way: meet where the outer legs cross
            d1, d2 = u[a - 1], u[b]
            den = d1[0] * d2[1] - d1[1] * d2[0]
            if abs(den) > 1e-9:
                w = P[b + 1, :2] - P[a - 1, :2]
                s = (w[0] * d2[1] - w[1] * d2[0]) / den
                if s > 0:
                    merged = np.r_[P[a - 1, :2] + s * d1, merged[2]]
        P = np.vstack([P[:a], merged[None], P[b + 1:]])
    return P


def fillet_track(path: ArrayLike, radius: float, *, step: float, max_turn_deg: float | None = None
                 ) -> tuple[FloatArray, float]:
    """Round the horizontal corners of a 3-D polyline with arcs of radius ``radius``.

    Parameters
    ----------
    path
        Polyline ``(m, 3)``; zero-length legs are dropped first.
    radius
        Fillet radius (``> 0``).
    step
        Largest chord of the sampled arcs.
    max_turn_deg
        Largest heading change per vertex of the result (``None``: only ``step`` decides).

    Returns
    -------
    track : ndarray (k, 3)
        The rounded polyline (same end points).
    smallest_radius : float
        Smallest fillet radius used (``radius`` unless legs were too short; ``inf`` without corners).
    """
    P = np.asarray(path, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
        raise ShapeError(f"a path must have shape (m, 3) with m >= 2, got {P.shape}")
    keep = np.r_[True, np.hypot(*np.diff(P[:, :2], axis=0).T) > 1e-12]
    keep[-1] = True
    P = P[keep]
    if P.shape[0] < 3:
        return P.copy(), math.inf
    P = _merge_corners(P, radius)
    if P.shape[0] < 3:
        return P.copy(), math.inf
    ln, u, theta = _turns(P)
    t = radius * np.tan(0.5 * np.abs(theta))  # tangent lengths
    # shrink tangent lengths so that they fit on their legs: the end legs hold one, inner legs two
    for _ in range(3):
        need = np.r_[0.0, t] + np.r_[t, 0.0]
        over = np.where(need > ln, ln / np.where(need > 0, need, 1.0), 1.0)
        t = t * np.minimum(over[:-1], over[1:])
    sta = np.r_[0.0, np.cumsum(ln)]  # horizontal stations of the vertices
    out: list[FloatArray] = [P[:1]]
    smallest = math.inf
    max_turn = math.radians(max_turn_deg) if max_turn_deg is not None else math.pi
    for i in range(1, P.shape[0] - 1):
        th, ti = float(theta[i - 1]), float(t[i - 1])
        if abs(th) < 1e-12 or ti <= 0:
            out.append(P[i:i + 1])
            continue
        r = ti / math.tan(0.5 * abs(th))
        smallest = min(smallest, r)
        a = u[i - 1]
        t1 = P[i, :2] - ti * a
        z1 = np.interp(sta[i] - ti, sta, P[:, 2])
        z2 = np.interp(sta[i] + ti, sta, P[:, 2])
        sgn = 1.0 if th > 0 else -1.0
        normal = sgn * np.array([-a[1], a[0]])  # towards the centre
        centre = t1 + r * normal
        k = max(int(math.ceil(r * abs(th) / step)), int(math.ceil(abs(th) / max_turn)), 1)
        alpha = np.linspace(0.0, th, k + 1)
        start = -normal  # from the centre to t1
        c, s = np.cos(alpha), np.sin(alpha)
        xy = centre + r * np.column_stack([c * start[0] - s * start[1], s * start[0] + c * start[1]])
        z = z1 + (z2 - z1) * np.linspace(0.0, 1.0, k + 1)
        out.append(np.column_stack([xy, z]))
    out.append(P[-1:])
    track = np.vstack(out)
    d = np.hypot(*np.diff(track[:, :2], axis=0).T)
    track = track[np.r_[True, d > 1e-9]]
    track[-1] = P[-1]
    return track, smallest


def ground_vertices(path: ArrayLike) -> FloatArray:
    """The polyline without the vertices where its ground track does not turn (vertical bends, inserted samples).

    A turn measured at a vertex between two legs (:func:`track_turn_radius`,
    :func:`pcaoa.uav.vehicle.radius_excess`) needs the whole legs: a sample inserted on a leg
    would make it look shorter.
    """
    P = np.asarray(path, dtype=float)
    d = np.hypot(*np.diff(P[:, :2], axis=0).T)
    P = P[np.r_[True, d > 1e-12]]
    if P.shape[0] < 3:
        return P
    _, _, theta = _turns(P)
    return P[np.r_[True, np.abs(theta) > 1e-9, True]]


def track_turn_radius(path: ArrayLike) -> tuple[float, float]:
    """Smallest discrete turn radius and largest heading change (degrees) of a polyline's ground track.

    Horizontally collinear pieces are merged first (vertical bends and inserted samples do not
    turn the track); at each remaining vertex turning by ``θ`` between legs of horizontal lengths
    ``a`` and ``b`` the radius is ``(a + b) / (2 θ)``, exact for the vertices of a sampled arc.
    """
    P = ground_vertices(path)
    if P.shape[0] < 3:
        return math.inf, 0.0
    ln, _, theta = _turns(P)
    th = np.abs(theta)
    radius = 0.5 * (ln[:-1] + ln[1:]) / th
    return float(radius.min()), float(np.degrees(th.max()))
