"""The cut lower bound ``LB1`` of SPEC §9.5.

Every path from ``S`` to ``G`` crosses each vertical plane that separates them, at a feasible point
``p``; the part before the crossing is at least ``|S - p|`` long and the part after at least
``|p - G|``. Hence ``L >= min_p |S - p| + |p - G|`` over the plane's feasible points, and the largest
such value over many planes is a valid lower bound on the length of every feasible path.

The plane's feasible set is ``{z >= F(x, y)}`` inside the box, with ``F`` the floor (terrain +
clearance, raised to a threat's top over its disc and to a no-fly zone's ceiling over its polygon;
a zone with room under it counts only where its floor is at most terrain + clearance). The minimum
over the plane is bracketed by branch and bound over pieces of the plane's ground line: on a piece
of half-width ``w`` around ``s_j`` the floor is at least ``F(s_j) - L w`` (slope bound ``L``), and
the horizontal distances to ``S`` and ``G`` are at least their distances to the piece, which gives
a rigorous lower bound of the piece; pieces whose bound exceeds the best sampled value are dropped,
the others are split.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...safety.validity import validity_of

if TYPE_CHECKING:
    from ...scenario import Scenario

__all__ = ["CutPlane", "cut_lower_bound", "plane_min_estimate", "plane_lower_bound"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class CutPlane:
    """A vertical plane through ``point`` (x, y) with horizontal unit ``direction`` along its ground line."""

    point: tuple[float, float]
    direction: tuple[float, float]

    def to_dict(self) -> dict[str, list[float]]:
        return {"point": list(self.point), "direction": list(self.direction)}


def _line_box(c: FloatArray, v: FloatArray, lo: FloatArray, hi: FloatArray) -> tuple[float, float]:
    """Parameter range ``[s0, s1]`` of the line ``c + s v`` inside the rectangle ``lo..hi``."""
    s0, s1 = -math.inf, math.inf
    for k in range(2):
        if abs(v[k]) < 1e-15:
            if not (lo[k] <= c[k] <= hi[k]):
                return 0.0, -1.0
            continue
        a, b = (lo[k] - c[k]) / v[k], (hi[k] - c[k]) / v[k]
        s0, s1 = max(s0, min(a, b)), min(s1, max(a, b))
    return s0, s1


def _best_z(a: FloatArray, b: FloatArray, sz: float, gz: float, zfloor: FloatArray) -> FloatArray:
    """Value of ``min_{z >= zfloor} hypot(a, z - sz) + hypot(b, z - gz)`` (convex in z)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        zs = np.where(a + b > 0, sz + (gz - sz) * a / (a + b), 0.5 * (sz + gz))
    z = np.maximum(zfloor, zs)
    return np.hypot(a, z - sz) + np.hypot(b, z - gz)


def plane_min_estimate(scenario: Scenario, plane: CutPlane, spacing: float = 0.25) -> float:
    """Sampled (not certified) minimum of ``|S - p| + |p - G|`` over the plane's feasible points."""
    b = np.asarray(scenario.bounds, dtype=float)
    c, v = np.asarray(plane.point, dtype=float), np.asarray(plane.direction, dtype=float)
    s0, s1 = _line_box(c, v, b[:2, 0], b[:2, 1])
    if s1 <= s0:
        return math.inf
    n = max(2, int(math.ceil((s1 - s0) / spacing)) + 1)
    s = np.linspace(s0, s1, n)
    return float(_sample_values(scenario, c, v, s).min())


def _sample_values(scenario: Scenario, c: FloatArray, v: FloatArray, s: FloatArray) -> FloatArray:
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    zmax = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    xy = c + s[:, None] * v
    f = validity_of(scenario).floor(xy[:, 0], xy[:, 1])
    a = np.hypot(xy[:, 0] - S[0], xy[:, 1] - S[1])
    bb = np.hypot(xy[:, 0] - G[0], xy[:, 1] - G[1])
    val = _best_z(a, bb, S[2], G[2], f)
    return np.where(f > zmax, np.inf, val)


def _piece_floor_lb(scenario: Scenario, c: FloatArray, v: FloatArray, centres: FloatArray, w: float) -> FloatArray:
    """A lower bound of the floor over each piece ``c + s v``, ``|s - centre| <= w``.

    Terrain + clearance at the centre less the slope bound times ``w``, raised where a threat's disc
    or a no-fly zone covers the whole piece (:meth:`~pcaoa.uav.safety.validity.Validity.piece_floor`).
    """
    xy = c + centres[:, None] * v
    val = validity_of(scenario)
    L = val.slope_bound(xy[:, 0], xy[:, 1], w)
    lb_floor = val.terrain_floor(xy[:, 0], xy[:, 1]) - L * w  # the floor anywhere on the piece is above this
    e0, e1 = c + (centres - w)[:, None] * v, c + (centres + w)[:, None] * v
    return val.piece_floor(e0, e1, lb_floor)


def _dist_to_piece(p: FloatArray, c: FloatArray, v: FloatArray, s_lo: FloatArray, s_hi: FloatArray) -> FloatArray:
    """Horizontal distance from point ``p`` to the pieces ``c + s v``, ``s in [s_lo, s_hi]``."""
    sp = float((p - c) @ v)
    s = np.clip(sp, s_lo, s_hi)
    q = c + s[:, None] * v
    return np.hypot(q[:, 0] - p[0], q[:, 1] - p[1])


def plane_lower_bound(scenario: Scenario, plane: CutPlane, *, h0: float = 0.1, tol: float = 1e-7,
                      max_levels: int = 14, split: int = 4) -> tuple[float, float]:
    """Certified lower bound (and best sampled value) of the plane minimum.

    Parameters
    ----------
    scenario
        Duck-typed scenario (bounds, start, goal, terrain with ``slope_bound``, clearance, threats).
    plane
        The cut plane; it must separate ``S`` and ``G`` horizontally (not checked here).
    h0
        Initial piece length along the ground line.
    tol
        Stop when the bracket ``upper - lower`` is below ``tol * upper``.
    max_levels, split
        Branch-and-bound depth and branching factor.

    Returns
    -------
    lower, upper : float
        ``lower <= min_p (|S - p| + |p - G|) <= upper``.
    """
    b = np.asarray(scenario.bounds, dtype=float)
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    zmax = float(b[2, 1])
    c, v = np.asarray(plane.point, dtype=float), np.asarray(plane.direction, dtype=float)
    s0, s1 = _line_box(c, v, b[:2, 0], b[:2, 1])
    if s1 <= s0:
        return math.inf, math.inf
    n = max(1, int(math.ceil((s1 - s0) / h0)))
    w = 0.5 * (s1 - s0) / n
    centres = s0 + (2 * np.arange(n) + 1) * w
    upper = float(_sample_values(scenario, c, v, np.linspace(s0, s1, 2 * n + 1)).min())
    dropped = math.inf
    lower = math.inf
    for _level in range(max_levels + 1):
        lb_floor = _piece_floor_lb(scenario, c, v, centres, w)
        a = _dist_to_piece(S[:2], c, v, centres - w, centres + w)
        bb = _dist_to_piece(G[:2], c, v, centres - w, centres + w)
        lb = np.where(lb_floor > zmax, np.inf, _best_z(a, bb, S[2], G[2], lb_floor))
        vals = _sample_values(scenario, c, v, centres)
        upper = min(upper, float(vals.min()))
        lower = min(dropped, float(lb.min()))
        if upper - lower <= tol * upper or _level == max_levels:
            break
        keep = lb < upper
        if np.any(~keep):
            dropped = min(dropped, float(lb[~keep].min()))
        centres = centres[keep]
        if centres.size == 0:
            lower = min(dropped, upper)
            break
        w_new = w / split
        offs = (2 * np.arange(split) + 1 - split) * w_new
        centres = (centres[:, None] + offs[None, :]).ravel()
        w = w_new
        if centres.size > 2_000_000:
            break
    return float(lower), float(upper)


def _plane(scenario: Scenario, t: float, theta: float) -> CutPlane:
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    d = G[:2] - S[:2]
    u = d / np.hypot(*d)
    perp = np.array([-u[1], u[0]])
    ct, st = math.cos(theta), math.sin(theta)
    v = ct * perp + st * u
    c = S[:2] + t * d
    return CutPlane((float(c[0]), float(c[1])), (float(v[0]), float(v[1])))


def cut_lower_bound(scenario: Scenario, *, n_t: int = 120, n_theta: int = 13, max_theta: float = 1.2,
                    n_refine: int = 4, n_certify: int = 3, two_planes: bool = True,
                    n_certify_pairs: int = 1, scale: float = 1.0) -> tuple[float, dict[str, Any]]:
    """``LB1``: the best certified cut bound over vertical planes separating ``S`` and ``G``.

    Planes are parametrised by the fraction ``t`` of ``SG``'s ground projection they cross it at and
    by the angle ``theta`` of their ground line to the perpendicular of ``SG``. A coarse grid of
    sampled plane minima picks candidates, a local search (Nelder-Mead on ``t, theta``) improves the
    best few, and the best ``n_certify`` are certified by :func:`plane_lower_bound`. ``LB0 = |SG|``
    is always a valid bound, so the result is never below it.

    Returns
    -------
    lb1 : float
    info : dict
        ``plane`` (point, direction), ``plane_upper`` (the sampled minimum over that plane) and
        ``n_planes`` evaluated.
    """
    from scipy.optimize import minimize as sp_minimize

    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    lb0 = float(np.linalg.norm(G - S))
    if np.hypot(*(G[:2] - S[:2])) < 1e-9:  # vertical S-G: no separating vertical plane
        return lb0, {"kind": "lb0", "plane": None, "plane_upper": lb0, "n_planes": 0}
    ts = (np.arange(n_t) + 0.5) / n_t
    thetas = np.linspace(-max_theta, max_theta, n_theta)
    grid = np.array([[plane_min_estimate(scenario, _plane(scenario, t, th), 0.5 * scale) for th in thetas]
                     for t in ts])
    n_planes = grid.size
    order = np.argsort(grid.ravel())[::-1]
    starts: list[tuple[float, float]] = []
    for k in order:
        i, j = divmod(int(k), n_theta)
        if all(abs(ts[i] - a) > 2.0 / n_t or abs(thetas[j] - b) > 0.3 for a, b in starts):
            starts.append((float(ts[i]), float(thetas[j])))
        if len(starts) >= n_refine:
            break
    cands: list[tuple[float, float, float]] = []
    eps_t = 1e-3
    for t0, th0 in starts:
        def neg(x: FloatArray) -> float:
            t, th = float(np.clip(x[0], eps_t, 1 - eps_t)), float(np.clip(x[1], -1.45, 1.45))
            return -min(plane_min_estimate(scenario, _plane(scenario, t, th), 0.1 * scale), 1e300)

        res = sp_minimize(neg, np.array([t0, th0]), method="Nelder-Mead",
                          options={"xatol": 1e-4, "fatol": 1e-6, "maxfev": 120,
                                   "initial_simplex": np.array([[t0, th0], [t0 + 0.5 / n_t, th0],
                                                                [t0, th0 + 0.1]])})
        n_planes += int(res.nfev)
        cands.append((float(-res.fun), float(np.clip(res.x[0], eps_t, 1 - eps_t)),
                      float(np.clip(res.x[1], -1.45, 1.45))))
    cands.sort(reverse=True)
    best = (lb0, None, lb0)
    for _, t, th in cands[:n_certify]:
        plane = _plane(scenario, t, th)
        lo, up = plane_lower_bound(scenario, plane, h0=0.1 * scale)
        if lo > best[0]:
            best = (lo, plane, up)
    lb1, plane, up = best
    info: dict[str, Any] = {
        "kind": "one-plane",
        "plane": plane.to_dict() if plane is not None else None,
        "plane_upper": float(up),
        "one_plane_lb": float(max(lb1, lb0)),
        "n_planes": int(n_planes),
    }
    if two_planes and lb1 > lb0 * (1 + 1e-9):
        lb2, planes2, up2, n2 = _pair_search(scenario, grid, ts, thetas, n_certify=n_certify_pairs,
                                            floor_value=float(lb1), scale=scale)
        info["n_planes"] += n2
        info["two_plane_lb"] = float(lb2)
        if lb2 > lb1:
            lb1 = lb2
            info.update({"kind": "two-plane", "plane": planes2[0].to_dict(), "plane2": planes2[1].to_dict(),
                         "plane_upper": float(up2)})
    return float(max(lb1, lb0)), info


def _pair_search(scenario: Scenario, grid: FloatArray, ts: FloatArray, thetas: FloatArray, *, n_certify: int,
                 floor_value: float = -math.inf,
                 scale: float = 1.0) -> tuple[float, tuple[CutPlane, CutPlane], float, int]:
    """Best certified two-plane bound: coarse grid over ordered pairs, Nelder-Mead, certification."""
    from scipy.optimize import minimize as sp_minimize

    j0 = int(np.argmin(np.abs(thetas)))
    # the pair grid uses every other t of the one-plane grid, at the plane angles that did best per t
    sub = np.arange(0, ts.size, max(1, ts.size // 40))
    best_th = thetas[np.argmax(grid[sub], axis=1)]
    pairs: list[tuple[float, float, float, float, float]] = []
    n_eval = 0
    for a in range(sub.size):
        for bidx in range(a + 2, sub.size):
            combos = {(float(thetas[j0]), float(thetas[j0])), (float(best_th[a]), float(best_th[bidx]))}
            for th1, th2 in sorted(combos):
                p1, p2 = _plane(scenario, ts[sub[a]], th1), _plane(scenario, ts[sub[bidx]], th2)
                if not planes_ordered(scenario, p1, p2):
                    continue
                val = min(pair_min_estimate(scenario, p1, p2, 2.0 * scale), 1e300)
                pairs.append((val, ts[sub[a]], th1, ts[sub[bidx]], th2))
                n_eval += 1
    if not pairs:
        return -math.inf, (CutPlane((0, 0), (1, 0)), CutPlane((0, 0), (1, 0))), math.inf, n_eval
    pairs.sort(reverse=True)

    def planes_of(x: FloatArray) -> tuple[CutPlane, CutPlane]:
        t1, t2 = np.clip([x[0], x[2]], 1e-3, 1 - 1e-3)
        return _plane(scenario, float(t1), float(np.clip(x[1], -1.45, 1.45))), \
            _plane(scenario, float(t2), float(np.clip(x[3], -1.45, 1.45)))

    def neg(x: FloatArray) -> float:
        p1, p2 = planes_of(x)
        if not planes_ordered(scenario, p1, p2):
            return 0.0
        return -min(pair_min_estimate(scenario, p1, p2, 1.0 * scale), 1e300)

    refined: list[tuple[float, FloatArray]] = []
    seen: list[FloatArray] = []
    for _val, t1, th1, t2, th2 in pairs:
        x0 = np.array([t1, th1, t2, th2])
        if any(np.max(np.abs(x0 - y)) < 0.08 for y in seen):
            continue
        seen.append(x0)
        res = sp_minimize(neg, x0, method="Nelder-Mead",
                          options={"maxfev": 150, "xatol": 1e-4, "fatol": 1e-6,
                                   "initial_simplex": x0 + np.vstack([np.zeros(4), 0.02 * np.eye(4)])})
        n_eval += int(res.nfev)
        refined.append((float(-res.fun), np.asarray(res.x)))
        if len(seen) >= 4:
            break
    refined.sort(key=lambda r: -r[0])
    best = (-math.inf, planes_of(refined[0][1]), math.inf)
    for val, x in refined[:n_certify]:
        if val <= floor_value * (1 + 1e-5):  # the sampled pair value would not beat the one-plane bound
            continue
        p1, p2 = planes_of(x)
        if not planes_ordered(scenario, p1, p2):
            continue
        lo, up = pair_lower_bound(scenario, p1, p2, h0=0.5 * scale)
        if lo > best[0]:
            best = (lo, (p1, p2), up)
    return best[0], best[1], best[2], n_eval


# ------------------------------------------------------------------------------ two-plane cut
def _two_val(a1: FloatArray, d12: FloatArray, b2: FloatArray, sz: float, gz: float, m1: FloatArray,
             m2: FloatArray) -> FloatArray:
    """``min over z1 >= m1, z2 >= m2`` of ``|S p1| + |p1 p2| + |p2 G|`` given the horizontal distances.

    Unrolled along the horizontal distance, this is the shortest path from ``(0, sz)`` to
    ``(a1 + d12 + b2, gz)`` above two posts of heights ``m1`` and ``m2``: the minimum of a convex
    function over a quadrant, attained at the KKT point of one of the four faces (none, first, second
    or both posts active); the smallest value among the candidates that are feasible is the minimum.
    Nondecreasing in every argument, which makes it a valid bound when distances and posts are lowered.
    """
    def length(z1: FloatArray, z2: FloatArray) -> FloatArray:
        return np.hypot(a1, z1 - sz) + np.hypot(d12, z2 - z1) + np.hypot(b2, gz - z2)

    with np.errstate(invalid="ignore", divide="ignore"):
        total = a1 + d12 + b2
        z1 = sz + (gz - sz) * np.where(total > 0, a1 / total, 0.5)
        z2 = sz + (gz - sz) * np.where(total > 0, (a1 + d12) / total, 0.5)
        best = np.where((z1 >= m1) & (z2 >= m2), length(z1, z2), np.inf)
        z2b = m1 + (gz - m1) * np.where(d12 + b2 > 0, d12 / (d12 + b2), 0.5)
        best = np.where(z2b >= m2, np.minimum(best, length(m1, z2b)), best)
        z1c = sz + (m2 - sz) * np.where(a1 + d12 > 0, a1 / (a1 + d12), 0.5)
        best = np.where(z1c >= m1, np.minimum(best, length(z1c, m2)), best)
        best = np.minimum(best, length(m1, m2))
    return np.where(np.isfinite(m1) & np.isfinite(m2), best, np.inf)


def planes_ordered(scenario: Scenario, first: CutPlane, second: CutPlane) -> bool:
    """True when, inside the box, ``second``'s ground line lies strictly on ``G``'s side of ``first``'s.

    Then every path from ``S`` to ``G`` crosses ``first`` before it first reaches ``second``.
    """
    b = np.asarray(scenario.bounds, dtype=float)
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    c1, v1 = np.asarray(first.point, dtype=float), np.asarray(first.direction, dtype=float)
    c2, v2 = np.asarray(second.point, dtype=float), np.asarray(second.direction, dtype=float)
    n1 = np.array([-v1[1], v1[0]])
    sg = float((G[:2] - c1) @ n1)
    ss = float((S[:2] - c1) @ n1)
    if sg * ss >= 0:
        return False
    s0, s1 = _line_box(c2, v2, b[:2, 0], b[:2, 1])
    if s1 <= s0:
        return False
    ends = [float((c2 + s * v2 - c1) @ n1) for s in (s0, s1)]
    return all(e * sg > 0 for e in ends)


def _line_samples(scenario: Scenario, plane: CutPlane, h: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    b = np.asarray(scenario.bounds, dtype=float)
    c, v = np.asarray(plane.point, dtype=float), np.asarray(plane.direction, dtype=float)
    s0, s1 = _line_box(c, v, b[:2, 0], b[:2, 1])
    n = max(1, int(math.ceil((s1 - s0) / h)))
    s = s0 + (np.arange(n) + 0.5) * (s1 - s0) / n
    xy = c + s[:, None] * v
    return s, xy, validity_of(scenario).floor(xy[:, 0], xy[:, 1])


def pair_min_estimate(scenario: Scenario, first: CutPlane, second: CutPlane, spacing: float = 1.0) -> float:
    """Sampled (not certified) minimum of ``|S p1| + |p1 p2| + |p2 G|`` over feasible crossing points."""
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    zmax = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    _, xy1, f1 = _line_samples(scenario, first, spacing)
    _, xy2, f2 = _line_samples(scenario, second, spacing)
    f1 = np.where(f1 > zmax, np.inf, f1)
    f2 = np.where(f2 > zmax, np.inf, f2)
    a1 = np.hypot(xy1[:, 0] - S[0], xy1[:, 1] - S[1])[:, None]
    b2 = np.hypot(xy2[:, 0] - G[0], xy2[:, 1] - G[1])[None, :]
    d12 = np.hypot(xy1[:, None, 0] - xy2[None, :, 0], xy1[:, None, 1] - xy2[None, :, 1])
    return float(_two_val(a1, d12, b2, S[2], G[2], f1[:, None], f2[None, :]).min())


def pair_lower_bound(scenario: Scenario, first: CutPlane, second: CutPlane, *, h0: float = 0.5, tol: float = 1e-6,
                     max_levels: int = 24, max_pairs: int = 600_000) -> tuple[float, float]:
    """Certified lower bound (and sampled upper value) of the two-plane minimum.

    ``first`` and ``second`` must be ordered (:func:`planes_ordered`). Branch and bound over pairs of
    pieces, both split in two at every level; the bound of a pair lowers the two floors by the local
    slope bound and uses the distances from ``S`` to the first piece, between the pieces (centre
    distance minus both half-widths) and from the second piece to ``G``.

    Returns
    -------
    lower, upper : float
    """
    if not planes_ordered(scenario, first, second):
        raise ValueError("the two cut planes are not ordered from S to G")
    b = np.asarray(scenario.bounds, dtype=float)
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    zmax = float(b[2, 1])
    c1, v1 = np.asarray(first.point, dtype=float), np.asarray(first.direction, dtype=float)
    c2, v2 = np.asarray(second.point, dtype=float), np.asarray(second.direction, dtype=float)
    r1, r2 = _line_box(c1, v1, b[:2, 0], b[:2, 1]), _line_box(c2, v2, b[:2, 0], b[:2, 1])
    n1 = max(1, int(math.ceil((r1[1] - r1[0]) / h0)))
    n2 = max(1, int(math.ceil((r2[1] - r2[0]) / h0)))
    w1, w2 = 0.5 * (r1[1] - r1[0]) / n1, 0.5 * (r2[1] - r2[0]) / n2
    g1, g2 = np.meshgrid(r1[0] + (2 * np.arange(n1) + 1) * w1, r2[0] + (2 * np.arange(n2) + 1) * w2, indexing="ij")
    s1, s2 = g1.ravel(), g2.ravel()
    upper, dropped, lower = math.inf, math.inf, math.inf
    for level in range(max_levels + 1):
        u1, inv1 = np.unique(s1, return_inverse=True)
        u2, inv2 = np.unique(s2, return_inverse=True)
        p1, p2 = c1 + u1[:, None] * v1, c2 + u2[:, None] * v2
        f1 = validity_of(scenario).floor(p1[:, 0], p1[:, 1])
        f2 = validity_of(scenario).floor(p2[:, 0], p2[:, 1])
        m1 = _piece_floor_lb(scenario, c1, v1, u1, w1)
        m2 = _piece_floor_lb(scenario, c2, v2, u2, w2)
        f1, f2 = np.where(f1 > zmax, np.inf, f1), np.where(f2 > zmax, np.inf, f2)
        m1, m2 = np.where(m1 > zmax, np.inf, m1), np.where(m2 > zmax, np.inf, m2)
        a_c = np.hypot(p1[:, 0] - S[0], p1[:, 1] - S[1])
        b_c = np.hypot(p2[:, 0] - G[0], p2[:, 1] - G[1])
        a_lo = _dist_to_piece(S[:2], c1, v1, u1 - w1, u1 + w1)
        b_lo = _dist_to_piece(G[:2], c2, v2, u2 - w2, u2 + w2)
        dc = np.hypot(p1[inv1, 0] - p2[inv2, 0], p1[inv1, 1] - p2[inv2, 1])
        vals = _two_val(a_c[inv1], dc, b_c[inv2], S[2], G[2], f1[inv1], f2[inv2])
        upper = min(upper, float(vals.min()))
        lb = _two_val(a_lo[inv1], np.maximum(dc - w1 - w2, 0.0), b_lo[inv2], S[2], G[2], m1[inv1], m2[inv2])
        lower = min(dropped, float(lb.min()))
        if upper - lower <= tol * upper or level == max_levels:
            break
        keep = lb < upper
        if np.any(~keep):
            dropped = min(dropped, float(lb[~keep].min()))
        s1, s2 = s1[keep], s2[keep]
        if s1.size == 0:
            lower = min(dropped, upper)
            break
        if 4 * s1.size > max_pairs:
            break  # stop refining: the bound of the current pieces is still valid
        w1, w2 = 0.5 * w1, 0.5 * w2
        d1 = np.array([-w1, -w1, w1, w1])
        d2 = np.array([-w2, w2, -w2, w2])
        s1 = (s1[:, None] + d1).ravel()
        s2 = (s2[:, None] + d2).ravel()
    return float(lower), float(upper)
