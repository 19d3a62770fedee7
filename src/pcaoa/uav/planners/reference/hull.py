"""Geometry of the reference computation: altitude hulls over a ground track, the polyline report.

Floors, safe segments and proofs are the validity model's (:mod:`pcaoa.uav.safety.validity`). The
*floor* of a scenario is ``F(x, y) = T(x, y) + clearance``, raised to a threat's ``top`` inside its disc
(a threat is a vertical cylinder from ``-inf`` to ``top``; no point may be strictly inside).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...safety.constraints import certify, resample
from ...safety.validity import validity_of

if TYPE_CHECKING:
    from ...scenario import Scenario

__all__ = [
    "polyline_certificate",
    "upper_hull",
    "track_profile_path",
]

FloatArray = NDArray[np.float64]


def polyline_certificate(scenario: Scenario, path: Any, *, spacing: float = 0.05) -> dict[str, Any]:
    """Prove a polyline valid and report clearance, box, threats and flight limits.

    Returns a dict with ``feasible`` (the one decision of :func:`pcaoa.uav.safety.decide`: the proof
    of :class:`pcaoa.uav.safety.validity.Validity`, every point of every segment valid, and the sampled
    flight limits of :func:`pcaoa.uav.safety.constraints.certify`), ``proven`` (the proof alone),
    ``dense_feasible`` (every sample at spacing ``<= spacing`` valid),
    ``min_clearance`` (smallest sampled ``z - T``), ``clearance_lower_bound`` (proven bound of
    ``z - T``), ``length``, ``max_climb_deg``, ``max_turn_deg``.
    """
    path = np.asarray(path, dtype=float)
    seg = np.diff(path, axis=0)
    lens = np.linalg.norm(seg, axis=1)
    keep = lens > 0
    v = validity_of(scenario)
    full = certify(scenario, path, spacing)
    proof = full.proof
    assert proof is not None
    samples = resample(path, spacing)
    dense_ok = bool(np.all(v.points_ok(samples)))
    horiz = np.hypot(seg[:, 0], seg[:, 1])
    climb = np.degrees(np.arctan2(np.abs(seg[:, 2]), horiz))[keep]
    u = seg[keep] / lens[keep, None]
    cosang = np.clip(np.einsum("ij,ij->i", u[:-1], u[1:]), -1.0, 1.0)
    turn = np.degrees(np.arccos(cosang))
    return {
        "feasible": bool(full.feasible),
        "proven": bool(proof.proven),
        "dense_feasible": bool(dense_ok),
        "status": proof.status,
        "reason": full.reason,
        "spacing": float(spacing),
        "min_clearance": float(proof.min_clearance),
        "clearance_lower_bound": float(v.clearance + proof.lower["terrain"]),
        "length": float(lens.sum()),
        "max_climb_deg": float(climb.max()) if climb.size else 0.0,
        "max_turn_deg": float(turn.max()) if turn.size else 0.0,
        "n_samples": int(len(samples)),
    }


def upper_hull(s: FloatArray, z: FloatArray) -> NDArray[np.intp]:
    """Indices of the upper convex hull of points ``(s[i], z[i])`` (``s`` strictly increasing).

    Andrew's monotone chain, upper part, from the first point to the last. Collinear points are
    dropped.
    """
    s = np.asarray(s, dtype=float)
    z = np.asarray(z, dtype=float)
    n = s.size
    if n <= 2:
        return np.arange(n)
    # points below the chord first..last can never be on the upper chain: drop them (cheap filter)
    chord = z[0] + (z[-1] - z[0]) * (s - s[0]) / (s[-1] - s[0])
    cand = np.flatnonzero(z > chord - 1e-12)
    cand = np.unique(np.concatenate([[0], cand, [n - 1]]))
    hull: list[int] = []
    sl, zl = s.tolist(), z.tolist()
    for i in cand.tolist():
        while len(hull) >= 2:
            i0, i1 = hull[-2], hull[-1]
            cross = (sl[i1] - sl[i0]) * (zl[i] - zl[i0]) - (zl[i1] - zl[i0]) * (sl[i] - sl[i0])
            if cross >= 0:  # i1 is on or below the chord i0 -> i: not on the upper chain
                hull.pop()
            else:
                break
        hull.append(i)
    return np.asarray(hull, dtype=np.intp)


def track_profile_path(scenario: Scenario, track_xy: FloatArray, *, step: float = 0.1, lift: float = 0.0,
                       threat_pad: float | None = None) -> tuple[float, FloatArray]:
    """The shortest path above the floor along a fixed ground track, and its length.

    The ground track ``S_xy, v_1, ..., v_k, G_xy`` is unrolled into its arc length ``σ``; the floor
    is sampled at spacing ``<= step`` (vertices included) and lifted by ``lift``; the shortest curve
    from ``(0, S_z)`` to ``(Σ, G_z)`` above those samples is the upper convex hull of the samples
    and the two ends. It is mapped back to 3-D and the track vertices are inserted, so the result is
    a polyline whose straight pieces lie over straight pieces of the track.

    Returns
    -------
    length : float
        The hull length (``inf`` if the floor is above the box top somewhere).
    path : ndarray, shape (m, 3)
    """
    start, goal = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    track = np.asarray(track_xy, dtype=float).reshape(-1, 2)
    seg = np.diff(track, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    keep = np.concatenate([[True], seg_len > 1e-12])
    track = track[keep]
    seg = np.diff(track, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    if seg_len.size == 0:
        return float(np.linalg.norm(goal - start)), np.vstack([start, goal])
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    n = np.maximum(1, np.ceil(seg_len / step).astype(int))
    rep = np.repeat(np.arange(len(seg)), n)
    frac = (np.arange(rep.size) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
    xy = np.vstack([track[rep] + frac[:, None] * seg[rep], track[-1:]])
    sig = np.concatenate([cum[rep] + frac * seg_len[rep], [cum[-1]]])
    pad = step if threat_pad is None else threat_pad
    f = validity_of(scenario).floor(xy[:, 0], xy[:, 1], threat_pad=pad) + lift
    zmax = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    if np.any(f[1:-1] > zmax):
        return math.inf, np.vstack([start, goal])
    z = f.copy()
    z[0], z[-1] = start[2], goal[2]
    h = upper_hull(sig, z)
    hs, hz = sig[h], z[h]
    length = float(np.sum(np.hypot(np.diff(hs), np.diff(hz))))
    # 3-D polyline: hull vertices and track vertices, altitude interpolated along σ
    s_all = np.unique(np.concatenate([hs, cum]))
    z_all = np.interp(s_all, hs, hz)
    x_all = np.interp(s_all, cum, track[:, 0])
    y_all = np.interp(s_all, cum, track[:, 1])
    path = np.column_stack([x_all, y_all, z_all])
    path[0], path[-1] = start, goal
    return length, path
