"""Constraint terms of a sampled path and the dense certification (SPEC §9.3, Eq. 4).

All terms are *violations* (zero when satisfied) in units of length, computed on
samples laid out "planar": ``x, y, z`` arrays of shape ``(S, N)`` (samples down,
candidates across), so one call scores a whole population.

* ``terrain``: ``Σ_k max(0, T(x_k, y_k) + clearance − z_k) Δs_k`` (trapezoidal ``Δs_k``).
* ``box``: the same integral of the distance outside the box.
* ``threat``: the same integral of the penetration depth into no-fly cylinders.
* ``climb``: ``Σ_k max(0, |climb angle_k| − max_climb) · |segment_k|`` (radians × length).
* ``turn``: at each interior vertex of the control polygon (the waypoints), the
  horizontal heading change beyond ``max_turn`` (radians) times the shorter leg.
* ``band``: the integral of the height above the altitude band (``agl_max`` above the
  terrain, ``alt_max``), SPEC §9.8.
* ``radius``: the turn-radius violation of the vehicle's ``min_turn_radius``
  (:func:`pcaoa.uav.vehicle.radius_excess`).

``climb`` uses the stricter of ``limits.max_climb_deg`` and the vehicle's
``max_climb_deg`` (climbs) / ``max_descent_deg`` (descents).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ShapeError
from .vehicle import band_excess, climb_excess, radius_excess

if TYPE_CHECKING:
    from .scenario import Scenario

__all__ = ["Certification", "certify", "path_terms", "turn_term", "resample", "TERMS", "FEAS_TOL"]

#: names of the violation terms, in report order
TERMS = ("terrain", "box", "threat", "climb", "turn", "band", "radius")

#: tolerance of the certification (absolute, in length units)
FEAS_TOL = 1e-9

HeightFn = Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]]


def _integrate(g: NDArray[np.float64], seg: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Σ_k g_k Δs_k`` with trapezoidal weights; ``g`` (S, N), ``seg`` (S-1, N)."""
    return 0.5 * (np.einsum("sn,sn->n", g[:-1], seg) + np.einsum("sn,sn->n", g[1:], seg))


def path_terms(
    x: NDArray[np.float64], y: NDArray[np.float64], z: NDArray[np.float64], scenario: Scenario, *,
    height: HeightFn | None = None, margin: float = 0.0, terms: tuple[str, ...] = TERMS,
) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]], NDArray[np.float64]]:
    """Length (Eq. 3), violation terms and clearances of sampled paths.

    Parameters
    ----------
    x, y, z
        Samples, shape ``(S, N)``.
    scenario
        Supplies the terrain, clearance, box, threats and limits.
    height
        Terrain height function (default: the exact ``scenario.terrain.height``).
    margin
        Extra clearance demanded by the ``terrain`` term (a safety margin for coarse
        sampling).
    terms
        Which terms to compute (``"turn"`` needs the control polygon and is computed by
        :func:`turn_term`, so it is ignored here).

    Returns
    -------
    length : ndarray (N,)
        Sum of segment lengths, Eq. (3).
    viol : dict of ndarray (N,)
        One entry per computed term.
    clearance : ndarray (S, N)
        Height of each sample above the terrain, ``z − T(x, y)``.
    """
    if x.ndim != 2:
        raise ShapeError(f"samples must have shape (S, N), got {x.shape}")
    dx, dy, dz = x[1:] - x[:-1], y[1:] - y[:-1], z[1:] - z[:-1]
    dxy2 = dx * dx
    dxy2 += dy * dy
    seg = dz * dz
    seg += dxy2
    np.sqrt(seg, out=seg)
    length = seg.sum(axis=0)  # Eq. (3)
    h = (height or scenario.terrain.height)(x, y)
    above = z - h
    viol: dict[str, NDArray[np.float64]] = {}
    if "terrain" in terms:
        g = np.subtract(scenario.clearance + margin, above)
        np.maximum(g, 0.0, out=g)  # Eq. (4): at least `clearance` above the terrain
        viol["terrain"] = _integrate(g, seg)
    if "box" in terms:
        b = np.asarray(scenario.bounds, dtype=float)
        out2 = np.zeros_like(x)
        for c, (lo, hi) in zip((x, y, z), b, strict=True):  # Eq. (4): inside the box (3 axes)
            o = np.maximum(lo - c, 0.0) + np.maximum(c - hi, 0.0)
            out2 += o * o
        viol["box"] = _integrate(np.sqrt(out2), seg)
    if "threat" in terms:
        pen = np.zeros_like(x)
        for t in scenario.threats:
            inside = t.radius - np.hypot(x - t.x, y - t.y)
            pen += np.maximum(np.minimum(inside, t.top - z), 0.0)
        viol["threat"] = _integrate(pen, seg)
    if "climb" in terms:
        viol["climb"] = climb_excess(dz, np.sqrt(dxy2), seg, scenario)
    if "band" in terms:
        viol["band"] = _integrate(band_excess(above, z, scenario), seg)
    if "radius" in terms:
        r = getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None)
        viol["radius"] = np.zeros(x.shape[1]) if r is None else radius_excess(dx, dy, float(r))
    return length, viol, above


def turn_term(net: NDArray[np.float64], max_turn_deg: float | None) -> NDArray[np.float64]:
    """Heading-change violation at the control polygon's interior vertices.

    Parameters
    ----------
    net
        Control nets ``(N, m, 3)`` (``S`` first, ``D`` last).
    max_turn_deg
        Largest allowed horizontal heading change per waypoint (``None``: no limit).
    """
    net = np.asarray(net, dtype=float)
    if net.ndim == 2:
        net = net[None]
    if max_turn_deg is None or net.shape[1] < 3:
        return np.zeros(net.shape[0])
    leg = np.diff(net[..., :2], axis=1)  # (N, m-1, 2)
    ln = np.linalg.norm(leg, axis=2)
    a, b = leg[:, :-1], leg[:, 1:]
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = np.einsum("nkc,nkc->nk", a, b)
    ang = np.abs(np.arctan2(cross, dot))  # 0 when a leg has no horizontal extent
    excess = np.maximum(ang - np.radians(max_turn_deg), 0.0)
    return (excess * np.minimum(ln[:, :-1], ln[:, 1:])).sum(axis=1)


def resample(path: ArrayLike, spacing: float) -> NDArray[np.float64]:
    """Insert points on every segment of a polyline so that spacing ``<= spacing``."""
    P = np.asarray(path, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
        raise ShapeError(f"a path must have shape (m, 3) with m >= 2, got {P.shape}")
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    k = np.maximum(np.ceil(seg / spacing).astype(np.int64), 1)  # pieces per segment
    if np.all(k == 1):
        return P
    idx = np.repeat(np.arange(seg.size), k)
    frac = (np.arange(idx.size) - np.repeat(np.cumsum(k) - k, k)) / np.repeat(k, k)
    pts = P[idx] + frac[:, None] * (P[idx + 1] - P[idx])
    return np.vstack([pts, P[-1:]])


@dataclass
class Certification:
    """Outcome of the dense re-check of a path against the exact terrain.

    Attributes
    ----------
    feasible
        Every check passed: all samples inside the box, at least ``clearance`` above
        the terrain, outside every threat, within the limits.
    min_clearance
        Smallest height of the path above the terrain, ``min_k z_k − T(x_k, y_k)``.
    terms
        Per-term violations (see the module docstring), at the dense spacing.
    spacing
        Largest distance between checked points.
    n_checked
        Number of points checked.
    worst
        ``[x, y, z]`` of the point of smallest clearance.
    clearance_lower_bound
        A rigorous lower bound of the clearance of *every* point of the checked
        polyline (not only of the checked points), from the terrain's slope bound
        ``L``: on a segment with horizontal length ``h`` and height change ``v``
        between points of clearance ``c0`` and ``c1``, clearance stays above
        ``(c0 + c1 − L h − v) / 2``. ``None`` if the terrain gives no slope bound.
    agl_upper_bound
        With an ``agl_max`` band: the same bound with the sign reversed, a rigorous
        upper bound ``(c0 + c1 + L h + v) / 2`` of the height above the terrain of every
        point of the polyline (SPEC §9.8); ``None`` without a band or a slope bound.
    """

    feasible: bool
    min_clearance: float
    terms: dict[str, float]
    spacing: float = 0.05
    n_checked: int = 0
    worst: list[float] = field(default_factory=list)
    clearance_lower_bound: float | None = None
    agl_upper_bound: float | None = None

    def to_dict(self) -> dict[str, Any]:
        d = {"feasible": self.feasible, "min_clearance": self.min_clearance, "terms": dict(self.terms),
             "spacing": self.spacing, "n_checked": self.n_checked, "worst": list(self.worst),
             "clearance_lower_bound": self.clearance_lower_bound}
        if self.agl_upper_bound is not None:
            d["agl_upper_bound"] = self.agl_upper_bound
        return d


def certify(scenario: Scenario, path: ArrayLike, spacing: float = 0.05, *,
            control_points: ArrayLike | None = None) -> Certification:
    """Re-check a path densely against the exact terrain (SPEC §9.3).

    Parameters
    ----------
    scenario
        The scenario.
    path
        The path as a polyline ``(m, 3)``; points are inserted so that consecutive
        checked points are at most ``spacing`` apart (pass the curve sampled at
        ``<= spacing`` to certify the curve itself).
    spacing
        Check spacing (SPEC: ``<= 0.05``).
    control_points
        Interior control points, for the ``turn`` limit (checked on the waypoints
        ``S, c_1..c_n, D``); without them the path's own vertices are the waypoints.

    Returns
    -------
    Certification
    """
    pts = resample(path, spacing)
    x, y, z = pts[:, 0:1], pts[:, 1:2], pts[:, 2:3]
    _, viol, above = path_terms(x, y, z, scenario)
    terms = {k: float(v[0]) for k, v in viol.items()}
    if control_points is not None:
        from .spline import control_net

        net = control_net(control_points, scenario.start, scenario.goal)
    else:
        net = np.asarray(path, dtype=float)
    terms["turn"] = float(turn_term(net, scenario.limits.max_turn_deg)[0])
    above = above[:, 0]
    i = int(np.argmin(above))
    min_clear = float(above[i])
    L = getattr(scenario.terrain, "slope_bound", None)
    lower = upper = None
    if L is not None and np.isfinite(L) and pts.shape[0] > 1:
        d = np.diff(pts, axis=0)
        hh, vv = np.hypot(d[:, 0], d[:, 1]), np.abs(d[:, 2])
        seg_lb = 0.5 * (above[:-1] + above[1:] - float(L) * hh - vv)  # Lipschitz bound on each segment
        lower = float(min(seg_lb.min(), min_clear))
        if getattr(scenario, "agl_max", None) is not None:  # the band: the same bound, sign reversed
            upper = float(max((0.5 * (above[:-1] + above[1:] + float(L) * hh + vv)).max(), above.max()))
    ok = min_clear >= scenario.clearance - FEAS_TOL
    ok = ok and all(terms[k] <= FEAS_TOL for k in ("box", "threat", "climb", "turn", "band", "radius"))
    return Certification(feasible=bool(ok), min_clearance=min_clear, terms=terms, spacing=float(spacing),
                         n_checked=int(pts.shape[0]), worst=pts[i].tolist(), clearance_lower_bound=lower,
                         agl_upper_bound=upper)
