"""The mission as flown: per-leg proof and report in the mission's altitude frame (SPEC §9.7, §9.10).

An autopilot flies each leg between two waypoints as a straight line *in the altitude
frame of the mission*:

* ``"amsl"`` and ``"relative"`` (to home): a straight line in 3-D, ``z(t) = z0 + t Δz``. Its
  margins are proven by the project's prover (:meth:`pcaoa.uav.safety.validity.Validity.leg_margins`);
  its gradient is constant.
* ``"terrain"`` (MAV_FRAME_GLOBAL_TERRAIN_ALT): the height *above the terrain* varies
  linearly, ``z(t) = T(p(t)) + a0 + t Δa``, with ``p(t)`` the straight ground track. The
  clearance and ``agl_max`` margins are then linear in ``t`` (exact at the ends); the threat,
  ``alt_max`` and box-ceiling margins, and the gradient, follow the terrain. They are proven
  here with the tent bound of SPEC §9.7 in the horizontal parameter: over a piece of
  horizontal length ``ℓ``, ``|dz/dh| <= L + |Δa|/H`` (``L`` the terrain's slope bound over the
  piece's disc, ``H`` the leg's horizontal length), so a 1-Lipschitz margin of the 3-D point
  is ``max(1, L + |Δa|/H)``-Lipschitz in ``h``. This assumes the autopilot's terrain is the
  DEM's (up to its vertical error): the autopilot uses its own terrain data.

Per leg the report gives the lowest and highest height above the DEM (sampled at the check
spacing, and rigorous bounds from the same tent bound on ``z - T``, refined until the bound is
within :data:`REPORT_TOL` × scale of the samples), and the steepest climb and descent
(sampled, and a rigorous bound: exact for a straight leg).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..safety.validity import FEAS_TOL, LegMargins, Validity, validity_of

__all__ = ["FlownLegs", "flown_legs", "REPORT_TOL"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
#: the AGL bounds are refined until within this many scale units (``scale_of``) of the samples
REPORT_TOL = 1e-3
_MAX_DEPTH = 30
_MAX_EVALS = 2_000_000


@dataclass
class FlownLegs:
    """The legs of a mission as flown in its altitude frame (one entry per leg).

    Attributes
    ----------
    altitude
        The altitude frame (``"amsl"``, ``"relative"``, ``"terrain"``).
    margins
        Sampled and proven margins of the legs (:class:`~pcaoa.uav.safety.validity.LegMargins`:
        terrain + clearance, threats, band, box).
    agl_min_bound, agl_max_bound
        Rigorous lower / upper bounds of ``z - T`` over each leg (``clearance`` and ``top`` of
        ``margins`` are the sampled extremes).
    climb_deg, descent_deg
        Steepest sampled climb / descent angle of each leg (``>= 0``; degrees).
    climb_deg_bound, descent_deg_bound
        Rigorous bounds of the same (equal to the sampled values for a straight leg).
    horizontal, length
        Horizontal and 3-D length of each leg (the terrain-frame length is that of the samples).
    """

    altitude: str
    margins: LegMargins
    agl_min_bound: FloatArray
    agl_max_bound: FloatArray
    climb_deg: FloatArray
    descent_deg: FloatArray
    climb_deg_bound: FloatArray
    descent_deg_bound: FloatArray
    horizontal: FloatArray
    length: FloatArray
    _pending: tuple[Any, Any] | None = field(default=None, repr=False)

    def complete(self) -> FlownLegs:
        """Fill in the AGL bounds left out by ``flown_legs(..., agl_bounds=False)``; returns ``self``."""
        if self._pending is not None and np.isnan(self.agl_min_bound).any():
            L, k = self._pending
            lo, hi = _agl_bounds(L, k, REPORT_TOL * L.v.scale, self.margins.proven)
            self.agl_min_bound, self.agl_max_bound = lo, -hi
        self._pending = None
        return self

    def rows(self, first: int = 0) -> list[dict[str, Any]]:
        """One JSON-friendly dict per leg (``plan.json``'s ``mission.legs``); legs numbered from ``first``."""
        m = self.margins
        out = []
        for i in range(self.length.size):
            out.append({
                "leg": first + i, "horizontal_m": _f(self.horizontal[i]), "length_m": _f(self.length[i]),
                "agl_min": _f(m.clearance[i]), "agl_max": _f(m.top[i]),
                "agl_min_bound": _f(self.agl_min_bound[i]), "agl_max_bound": _f(self.agl_max_bound[i]),
                "climb_deg": _f(self.climb_deg[i]), "descent_deg": _f(self.descent_deg[i]),
                "climb_deg_bound": _f(self.climb_deg_bound[i]), "descent_deg_bound": _f(self.descent_deg_bound[i]),
                "margin_sampled": _f(m.sampled[i]), "margin_proven": _f(m.proven[i]),
                "proven": bool(m.proven[i] >= -FEAS_TOL),
            })
        return out

    def summary(self) -> dict[str, Any]:
        """Mission-wide extremes of :meth:`rows` (for the CLI summary and the report)."""
        m = self.margins
        return {"legs": int(self.length.size), "agl_min": _f(m.clearance.min()), "agl_max": _f(m.top.max()),
                "agl_min_bound": _f(self.agl_min_bound.min()), "agl_max_bound": _f(self.agl_max_bound.max()),
                "climb_deg": _f(self.climb_deg.max()), "descent_deg": _f(self.descent_deg.max()),
                "climb_deg_bound": _f(self.climb_deg_bound.max()),
                "descent_deg_bound": _f(self.descent_deg_bound.max())}


def _f(v: Any) -> float | None:
    x = float(v)
    return x if math.isfinite(x) else None


# ------------------------------------------------------------------ the tent bound, per leg


def _tent_min(fun: Callable[[IntArray, FloatArray], FloatArray], lip: Callable[[IntArray, FloatArray, FloatArray],
              FloatArray], k: IntArray, tol: float, tightness: float | None = None) -> tuple[FloatArray, FloatArray]:
    """Sampled minimum and a rigorous lower bound of a function on each leg ``t in [0, 1]``.

    ``fun(leg, t)`` evaluates it; ``lip(leg, t0, t1)`` bounds ``|df/dt|`` on a piece. Leg ``i``
    starts as ``k[i]`` pieces; a piece is bisected until its tent bound ``(f0 + f1)/2 - K (t1 - t0)/2``
    reaches its target (or :data:`_MAX_DEPTH` halvings, or :data:`_MAX_EVALS` points): within ``tol``
    of the leg's sampled minimum, or with ``tightness`` as in the prover,
    ``max(-tol, tightness × sampled minimum)`` (a proof of ``f >= 0`` that stops once it holds).
    """
    n = k.size
    leg = np.repeat(np.arange(n), k)
    j = np.arange(leg.size) - np.repeat(np.cumsum(k) - k, k)
    t0, t1 = j / np.repeat(k, k), (j + 1) / np.repeat(k, k)
    f0, f1 = fun(leg, t0), fun(leg, t1)
    smin = np.full(n, np.inf)
    np.minimum.at(smin, leg, np.minimum(f0, f1))
    lower = np.full(n, np.inf)
    evals = 0
    for depth in range(_MAX_DEPTH + 1):
        bnd = 0.5 * (f0 + f1) - 0.5 * lip(leg, t0, t1) * (t1 - t0)
        target = smin[leg] - tol if tightness is None else np.maximum(-tol, tightness * smin[leg])
        last = depth == _MAX_DEPTH or evals + leg.size > _MAX_EVALS
        done = (bnd >= target) | last
        np.minimum.at(lower, leg[done], bnd[done])
        keep = ~done
        if not keep.any():
            break
        leg, t0, t1, f0, f1 = leg[keep], t0[keep], t1[keep], f0[keep], f1[keep]
        tm = 0.5 * (t0 + t1)
        fm = fun(leg, tm)
        evals += leg.size
        np.minimum.at(smin, leg, fm)
        leg, t0, t1 = np.concatenate([leg, leg]), np.concatenate([t0, tm]), np.concatenate([tm, t1])
        f0, f1 = np.concatenate([f0, fm]), np.concatenate([fm, f1])
    return smin, np.minimum(lower, smin)


class _Legs:
    """The legs of a polyline ``W`` flown in an altitude frame (see the module docstring)."""

    def __init__(self, v: Validity, W: FloatArray, terrain_frame: bool) -> None:
        self.v, self.A, self.D = v, W[:-1], np.diff(W, axis=0)
        self.H = np.hypot(self.D[:, 0], self.D[:, 1])
        self.terrain_frame = terrain_frame
        ground = v.height(W[:, 0], W[:, 1])
        self.agl0, self.dagl = (W[:, 2] - ground)[:-1], np.diff(W[:, 2] - ground)

    def points(self, leg: IntArray, t: FloatArray) -> FloatArray:
        P = self.A[leg] + t[:, None] * self.D[leg]
        if self.terrain_frame:
            P[:, 2] = self.v.height(P[:, 0], P[:, 1]) + self.agl0[leg] + t * self.dagl[leg]
        return P

    def agl(self, leg: IntArray, t: FloatArray, side: int = 0) -> FloatArray:
        """``z`` above the working surface; with a source envelope ``(lower, upper, source)`` on the
        terrain (SPEC 9.10), ``side`` -1 / +1 gives ``z - upper`` / ``z - lower``, which enclose ``z - source``."""
        P = self.points(leg, t)
        env = getattr(self.v.terrain, "envelope", None)
        if side == 0 or env is None:
            return P[:, 2] - self.v.height(P[:, 0], P[:, 1])
        low, high, _ = env(P[:, 0], P[:, 1])
        return np.asarray(P[:, 2] - (high if side < 0 else low), dtype=float)

    def slope(self, leg: IntArray, t0: FloatArray, t1: FloatArray) -> FloatArray:
        """The terrain's slope bound over each piece's disc (per horizontal unit)."""
        mid = self.A[leg, :2] + (0.5 * (t0 + t1))[:, None] * self.D[leg, :2]
        return np.asarray(self.v.slope_bound(mid[:, 0], mid[:, 1], 0.5 * (t1 - t0) * self.H[leg]), dtype=float)

    def lip_agl(self, leg: IntArray, t0: FloatArray, t1: FloatArray) -> FloatArray:
        if self.terrain_frame:  # z - T is linear; against an envelope surface it differs by two slopes at most
            extra = 2.0 * self.slope(leg, t0, t1) * self.H[leg] if hasattr(self.v.terrain, "envelope") else 0.0
            return np.abs(self.dagl[leg]) + extra
        return np.abs(self.D[leg, 2]) + self.slope(leg, t0, t1) * self.H[leg]

    def lip_point(self, leg: IntArray, t0: FloatArray, t1: FloatArray) -> FloatArray:
        """Lipschitz constant in ``t`` of a 1-Lipschitz function of the (terrain-following) point."""
        return np.maximum(self.H[leg], self.slope(leg, t0, t1) * self.H[leg] + np.abs(self.dagl[leg]))


def _terrain_frame_margins(L: _Legs, k: IntArray, P: FloatArray) -> LegMargins:
    """Sampled and proven margins of terrain-frame legs: linear AGL terms exact, the others by the tent bound."""
    v = L.v
    m = v.term_margins(P)
    offs = np.cumsum(k + 1) - (k + 1)
    lin = m["terrain"] if v.agl_max is None else np.minimum(m["terrain"], m["agl"])
    g = lin.copy()
    # every other term (threats, alt_max, any further constraint of the model) is taken as 1-Lipschitz in the point
    others = [key for key in m if key not in ("terrain", "agl", "above", "box") and np.isfinite(m[key]).any()]
    for key in others:
        g = np.minimum(g, m[key])
    W0, W1 = L.points(np.arange(k.size), np.zeros(k.size)), L.points(np.arange(k.size), np.ones(k.size))
    ends = np.minimum(v.term_margins(W0)["terrain"], v.term_margins(W1)["terrain"])
    if v.agl_max is not None:
        ends = np.minimum(ends, np.minimum(v.term_margins(W0)["agl"], v.term_margins(W1)["agl"]))
    box_xy = np.minimum(np.minimum(W0[:, :2] - v.lo[:2], v.hi[:2] - W0[:, :2]).min(axis=1),
                        np.minimum(W1[:, :2] - v.lo[:2], v.hi[:2] - W1[:, :2]).min(axis=1))
    proven = np.minimum(ends, box_xy)  # linear in t: the minimum is at an end

    def point_margin(leg: IntArray, t: FloatArray) -> FloatArray:
        Q = L.points(leg, t)
        mm = v.term_margins(Q)
        out = np.minimum(Q[:, 2] - v.lo[2], v.hi[2] - Q[:, 2])
        for key in others:
            out = np.minimum(out, mm[key])
        return np.asarray(out, dtype=float)

    _, low = _tent_min(point_margin, L.lip_point, k, FEAS_TOL, tightness=0.5)
    proven = np.minimum(proven, low)
    return LegMargins(sampled=np.minimum.reduceat(g, offs), clearance=np.minimum.reduceat(m["above"], offs),
                      top=np.maximum.reduceat(m["above"], offs), proven=proven)


def _agl_bounds(L: _Legs, k: IntArray, tol: float, proven: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Rigorous lower and upper bounds of ``z - T`` per leg (the upper one as its negative).

    The tent bounds are tightened by the legs' proven margin ``proven`` (a lower bound of every
    term): ``z - T >= proven + clearance`` and ``z - T <= agl_max - proven``.
    """
    _, lo = _tent_min(lambda leg, t: L.agl(leg, t, -1), L.lip_agl, k, tol)
    _, hi = _tent_min(lambda leg, t: -L.agl(leg, t, 1), L.lip_agl, k, tol)
    lo = np.maximum(lo, proven + L.v.clearance)
    if L.v.agl_max is not None:
        hi = np.maximum(hi, proven - L.v.agl_max)
    return lo, hi


def flown_legs(scenario: Any, poly: Any, spacing: float, altitude: str = "amsl", *,
               agl_bounds: bool = True) -> FlownLegs:
    """Prove and measure the legs of the flown polyline ``poly`` ``(m, 3)`` in the frame ``altitude``.

    Parameters
    ----------
    scenario
        The scenario (terrain, clearance, threats, band, box).
    poly
        The flown vertices (local frame): the take-off point, then the waypoints.
    spacing
        Sample spacing along each leg (its initial proof pieces).
    altitude
        ``"amsl"``, ``"relative"`` (straight 3-D legs) or ``"terrain"`` (terrain-following legs).
    agl_bounds
        Compute the proven AGL bounds now; ``False`` leaves them NaN until
        :meth:`FlownLegs.complete` (the waypoint search needs only the margins).

    Returns
    -------
    FlownLegs
    """
    v = validity_of(scenario)
    W = np.asarray(poly, dtype=float)
    terrain_frame = altitude == "terrain"
    L = _Legs(v, W, terrain_frame)
    k = np.maximum(np.ceil(np.maximum(L.H, np.abs(L.D[:, 2])) / spacing).astype(np.int64), 1)
    idx = np.repeat(np.arange(k.size), k + 1)
    frac = (np.arange(idx.size) - np.repeat(np.cumsum(k + 1) - (k + 1), k + 1)) / np.repeat(k, k + 1)
    P = L.points(idx, frac)
    margins = _terrain_frame_margins(L, k, P) if terrain_frame else v.leg_margins(W, spacing)
    lo, hi = _agl_bounds(L, k, REPORT_TOL * v.scale, margins.proven) if agl_bounds else (np.full(k.size, np.nan),) * 2
    offs = np.cumsum(k + 1) - (k + 1)
    dz, dh = np.diff(P[:, 2]), np.hypot(*np.diff(P[:, :2], axis=0).T)
    step = np.ones(idx.size - 1, dtype=bool)
    step[offs[1:] - 1] = False  # differences across two legs are not a gradient
    vertical = np.where(dz > 0, np.inf, np.where(dz < 0, -np.inf, 0.0))  # a vertical piece: 90 degrees
    grad = np.divide(dz, dh, out=vertical, where=dh > 0)
    climb = np.full(k.size, -np.inf)
    np.maximum.at(climb, idx[:-1][step], grad[step])
    descent = np.full(k.size, -np.inf)
    np.maximum.at(descent, idx[:-1][step], -grad[step])
    if terrain_frame:
        leg = np.repeat(np.arange(k.size), k)
        j = np.arange(leg.size) - np.repeat(np.cumsum(k) - k, k)
        Ls = L.slope(leg, j / np.repeat(k, k), (j + 1) / np.repeat(k, k))
        a = np.divide(L.dagl, L.H, out=np.full(k.size, np.inf), where=L.H > 0)[leg]
        cb, db = np.full(k.size, -np.inf), np.full(k.size, -np.inf)
        np.maximum.at(cb, leg, Ls + a)
        np.maximum.at(db, leg, Ls - a)
        length = np.zeros(k.size)
        np.add.at(length, idx[:-1][step], np.linalg.norm(np.diff(P, axis=0), axis=1)[step])
    else:
        cb, db = climb, descent
        length = np.linalg.norm(L.D, axis=1)
    deg = np.degrees(np.arctan(np.array([climb, descent, cb, db])))
    return FlownLegs(altitude=altitude, margins=margins, agl_min_bound=lo, agl_max_bound=-hi, _pending=(L, k),
                     climb_deg=np.maximum(deg[0], 0.0), descent_deg=np.maximum(deg[1], 0.0),
                     climb_deg_bound=np.maximum(deg[2], 0.0), descent_deg_bound=np.maximum(deg[3], 0.0),
                     horizontal=L.H, length=length)
