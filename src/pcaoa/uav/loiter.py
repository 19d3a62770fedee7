"""A proven loiter circle at the goal (``--end loiter``, SPEC §9.12).

The path ends tangent to the circle: its centre is at distance ``r`` from the goal, to the left
(flown counter-clockwise) or to the right (clockwise) of the final ground heading, so the
vehicle enters it without a turn. ``r`` is at least the vehicle's turn radius (a fixed wing's
``v² / (g tan φ)`` with ``v = v_a + |w|``, which holds in any heading in the wind); candidates
``r × (1, 1.25, 1.5, 2, 3)`` on both sides are tried in order and the first proven one is kept.

Where the circle at the goal's height leaves the band (the ground under it falls or rises), the
loiter moves to the height inside the band over the whole circle closest to the goal's: the
vehicle climbs or descends there on the same circle at its climb or descent angle limit (45°
without one; a helix of ``laps_to_alt`` laps, itself proven like a path) and loiters there
(``z``, ``entry_z``; exported as ``LOITER_TO_ALT`` then ``LOITER_UNLIM``). The proof of that
helix holds for a climb at the limit angle: the autopilot's loiter climb must not be slower.

The circle at the goal's height is proven like a path (SPEC §9.7, the engine of
:class:`~pcaoa.uav.safety.validity.Validity`): it is cut into arcs, each of arc length ``ℓ = r Δθ``
(exact), and every margin (terrain + clearance, threats, zones, the box, the band) is bounded
on each arc by the tent bound, arcs bisected until proven, violated or at the depth limit.
A vehicle without a turn radius (a multirotor) hovers at the goal: the "circle" has radius 0
and is the goal itself, a point of the proven path.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .safety.validity import validity_of
from .vehicle import climb_limits

if TYPE_CHECKING:
    from .scenario import Scenario

__all__ = ["find_loiter", "prove_circle", "RADIUS_FACTORS"]

FloatArray = NDArray[np.float64]

#: loiter radii tried, as multiples of the turn radius
RADIUS_FACTORS = (1.0, 1.25, 1.5, 2.0, 3.0)


class _Circle:
    """A helix ``centre + r (cos θ, sin θ)``, ``θ = θ0 + 2π s L t``, ``z = z0 + (z1 − z0) t``, ``t in [0, 1]``.

    ``L`` laps (a fraction too); ``z1 = z0`` is a flat circle. Its speed is constant, so a piece's arc length is
    exactly the speed times its parameter width.
    """

    def __init__(self, centre: FloatArray, radius: float, z: float, theta0: float, sign: float,
                 z_end: float | None = None, laps: float = 1.0) -> None:
        self.c, self.r, self.z, self.th0, self.sign = centre, radius, z, theta0, sign
        self.dz, self.laps = (0.0 if z_end is None else z_end - z), laps

    def points(self, seg: NDArray[np.intp], t: FloatArray) -> FloatArray:
        th = self.th0 + self.sign * 2.0 * math.pi * self.laps * t
        return np.column_stack([self.c[0] + self.r * np.cos(th), self.c[1] + self.r * np.sin(th),
                                self.z + self.dz * t])

    def speeds(self, seg: NDArray[np.intp], t: FloatArray) -> FloatArray:
        return np.full(np.shape(t), math.hypot(2.0 * math.pi * self.r * self.laps, self.dz))

    def curvature(self, seg: NDArray[np.intp], t0: FloatArray) -> FloatArray:
        return np.zeros(np.shape(t0))  # constant speed: the arc length of a piece is exactly speed × width


def prove_circle(scenario: Scenario, centre: ArrayLike, radius: float, z: float, *, theta0: float = 0.0,
                 clockwise: bool = False, spacing: float | None = None, z_end: float | None = None,
                 laps: float = 1.0) -> dict[str, Any]:
    """Prove the horizontal circle of ``radius`` around ``centre`` at height ``z`` valid (module doc).

    With ``z_end``, the helix of ``laps`` laps from ``z`` to ``z_end`` instead (the way to another
    loiter height).

    Parameters
    ----------
    scenario
        The scenario (its validity model: terrain, threats, box, band).
    centre
        ``(x, y)`` of the centre.
    radius
        The radius.
    z
        The height (the helix's first).
    theta0
        Angle of the first point (radians from ``+x``).
    clockwise
        The direction flown.
    spacing
        Initial arc length of the pieces (default ``0.05 × scale_of``).
    z_end
        The helix's last height (``None``: a flat circle).
    laps
        Laps of the helix (a fraction allowed).

    Returns
    -------
    dict
        ``proven``, ``status``, ``reason``, ``lower_bounds`` (per margin), ``clearance_lower_bound``
        (of ``z − T``) and ``min_clearance`` (sampled).
    """
    val = validity_of(scenario)
    model = _Circle(np.asarray(centre, dtype=float)[:2], float(radius), float(z), theta0, -1.0 if clockwise else 1.0,
                    z_end, laps)
    h = 0.05 * val.scale if spacing is None else float(spacing)
    k = max(int(math.ceil(float(model.speeds(np.zeros(1, dtype=np.intp), np.zeros(1))[0]) / h)), 8)
    t = np.linspace(0.0, 1.0, k + 1)
    proof = val._prove(model, np.zeros(k, dtype=np.intp), t[:-1], t[1:], n_seg=1, offset=0.0, with_box=True,
                       max_depth=24, max_evals=200_000, tightness=0.0)
    low = proof.lower.get("terrain", math.inf)
    return {"proven": proof.proven, "status": proof.status, "reason": proof.reason,
            "lower_bounds": {k_: (float(v) if math.isfinite(v) else None) for k_, v in proof.lower.items()},
            "clearance_lower_bound": float(low + val.clearance) if math.isfinite(low) else None,
            "min_clearance": float(proof.min_clearance)}


def _band_height(scenario: Scenario, centre: FloatArray, radius: float, z_goal: float) -> float | None:
    """The height in the band over the whole circle closest to ``z_goal`` (sampled, with a margin), or ``None``."""
    val = validity_of(scenario)
    th = np.linspace(0.0, 2.0 * math.pi, 721)
    x, y = centre[0] + radius * np.cos(th), centre[1] + radius * np.sin(th)
    ground = val.height(x, y)
    pad = float(val.slope_bound(x, y, np.full(th.size, radius * math.pi / 720)).max()) * radius * math.pi / 720
    lo = float(ground.max()) + val.clearance + pad + 1e-6 * val.scale
    hi = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    if val.agl_max is not None:
        hi = min(hi, float(ground.min()) + val.agl_max - pad)
    if val.alt_max is not None:
        hi = min(hi, val.alt_max)
    return None if lo > hi else float(min(max(z_goal, lo), hi))


def _candidate(scenario: Scenario, centre: FloatArray, r: float, goal: FloatArray, th0: float, cw: bool
               ) -> dict[str, Any]:
    """Prove the loiter at the goal's height, else the helix to a height inside the band and the circle there."""
    res = prove_circle(scenario, centre, r, float(goal[2]), theta0=th0, clockwise=cw)
    if res["proven"]:
        return {**res, "z": float(goal[2])}
    z = _band_height(scenario, centre, r, float(goal[2]))
    if z is None or abs(z - goal[2]) < 1e-9:
        return {**res, "z": float(goal[2])}
    up, down = climb_limits(scenario)
    lim = (up if z > goal[2] else down) or 45.0
    laps = abs(z - goal[2]) / (2.0 * math.pi * r * math.tan(math.radians(min(lim, 89.0))))  # at the limit angle
    way = prove_circle(scenario, centre, r, float(goal[2]), theta0=th0, clockwise=cw, z_end=z, laps=laps)
    if not way["proven"]:
        return {**way, "z": z, "entry_z": float(goal[2]), "laps_to_alt": laps}
    there = prove_circle(scenario, centre, r, z, theta0=th0, clockwise=cw)
    return {**there, "z": z, "entry_z": float(goal[2]), "laps_to_alt": laps,
            "way_lower_bounds": way["lower_bounds"]}


def _final_heading(curve: FloatArray) -> FloatArray:
    d = curve[-1, :2] - curve[:-1, :2]
    n = np.hypot(d[:, 0], d[:, 1])
    j = np.flatnonzero(n > 1e-9)
    if j.size == 0:
        return np.array([1.0, 0.0])
    v = d[j[-1]]  # the last path point off the goal's vertical
    return v / np.hypot(*v)


def find_loiter(scenario: Scenario, curve: ArrayLike, radius: float | None = None) -> dict[str, Any]:
    """A proven loiter circle at the end of ``curve`` ``(m, 3)`` (see the module doc).

    Parameters
    ----------
    scenario
        The scenario (its vehicle's ``min_turn_radius`` is the smallest radius).
    curve
        The planned path, start to goal.
    radius
        Smallest loiter radius (default: the vehicle's turn radius, 0 without one).

    Returns
    -------
    dict
        ``center`` ``[x, y]``, ``z``, ``radius``, ``clockwise``, ``turn_radius``, ``proven`` and the
        proof fields of :func:`prove_circle` of the first proven candidate (or of the last tried,
        with ``proven`` false and a ``reason``).
    """
    P = np.asarray(curve, dtype=float)
    goal = P[-1]
    turn = getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None) or 0.0
    r0 = max(float(radius if radius is not None else 0.0), float(turn))
    if r0 <= 0.0:
        return {"center": goal[:2].tolist(), "z": float(goal[2]), "radius": 0.0, "clockwise": False,
                "turn_radius": 0.0, "proven": True, "status": "proven", "reason": None, "hover": True}
    h = _final_heading(P)
    left = np.array([-h[1], h[0]])
    last: dict[str, Any] = {}
    for f in RADIUS_FACTORS:
        r = r0 * f
        for cw in (False, True):
            centre = goal[:2] + (-r if cw else r) * left
            th0 = math.atan2(goal[1] - centre[1], goal[0] - centre[0])
            res = _candidate(scenario, centre, r, goal, th0, cw)
            last = {"center": centre.tolist(), "radius": r, "clockwise": cw, "turn_radius": float(turn), **res}
            if res["proven"]:
                return last
    last["reason"] = (f"loiter: no proven loiter circle of radius {r0:.4g} to {r0 * RADIUS_FACTORS[-1]:.4g} "
                      f"tangent to the path at the goal ({last.get('reason')}); move the goal to open ground or "
                      "raise it in the band")
    return last
