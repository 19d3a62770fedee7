"""Waypoints along a plan's path whose legs, as flown, pass every check; the way home (see :mod:`pcaoa.uav.export`).

:func:`_select_waypoints` places waypoints at a uniform arc spacing and inserts dense-path
vertices into every leg that fails (:func:`_bad_legs`: the flown legs' proof, the climb and
turn limits), :func:`refuse_legs` refuses what is left (unless forced), and
:func:`_home_return` proves the way home (:mod:`pcaoa.uav.export.home`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..safety.turns import vertex_turns
from ..vehicle import climb_limits
from ._common import _TOL, EXTRA_ITEMS, MAX_MISSION_ITEMS, ExportError
from .home import HomeReturn

__all__ = ["refuse_legs"]


def _turns(poly: NDArray[np.float64]) -> NDArray[np.float64]:
    """Horizontal heading change (degrees) at each interior vertex; 0 where a leg has no horizontal extent."""
    return np.degrees(vertex_turns(poly))


def _fillet_room(poly: NDArray[np.float64], radius: float) -> NDArray[np.float64]:
    """At each interior vertex: half the shorter adjacent leg (horizontal) minus the
    tangent length ``R tan(θ/2)`` a turn of radius ``R`` through heading change ``θ`` needs (>= 0: it fits)."""
    if poly.shape[0] < 3:
        return np.zeros(0)
    theta = np.radians(_turns(poly))  # vertices 1..m-2 (the take-off point has no heading before it)
    h = np.hypot(*np.diff(poly[:, :2], axis=0).T)
    half = 0.5 * np.minimum(h[:-1], h[1:])
    return np.asarray(half - radius * np.tan(np.minimum(theta, np.radians(179.0)) / 2.0), dtype=float)


def _bad_legs(scenario: Any, poly: NDArray[np.float64], h: float, altitude: str = "amsl"
              ) -> tuple[set[int], dict[str, Any]]:
    """Legs that are not clear, too steep, or end in a turn sharper than the limit, and the worst values.

    The legs are those flown in the ``altitude`` frame (:func:`~pcaoa.uav.export.legs.flown_legs`).
    A terrain-frame leg steeper than the climb limit is counted in ``steep_legs``, not returned as
    bad: its gradient is the terrain's, which more waypoints do not change.
    """
    from .legs import flown_legs

    flown = flown_legs(scenario, poly, h, altitude, agl_bounds=False)  # sampled and proven, per leg (SPEC 9.7)
    legs = flown.margins
    leg_g = np.minimum(legs.sampled, legs.proven)
    bad = set(np.flatnonzero(leg_g < -_TOL).tolist())
    up, down = climb_limits(scenario)
    steep = np.zeros(flown.climb_deg.size, dtype=bool)
    if up is not None:
        steep |= flown.climb_deg > up + 1e-9
    if down is not None:
        steep |= flown.descent_deg > down + 1e-9
    if altitude != "terrain":
        bad |= set(np.flatnonzero(steep).tolist())
    turn = _turns(poly) if poly.shape[0] > 2 else np.zeros(0)  # vertices 1..m-2
    max_turn = getattr(getattr(scenario, "limits", None), "max_turn_deg", None)
    if max_turn is not None:
        for v in np.flatnonzero(turn > max_turn + 1e-9) + 1:  # vertex index in poly
            bad |= {int(v) - 1, int(v)}
    radius = getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None)
    fillet = _fillet_room(poly, float(radius)) if radius is not None else np.zeros(0)
    # a turn of that radius must fit in half of each adjacent leg (more waypoints do not help: checked, not fixed)
    worst = {"leg_g": leg_g, "flown": flown, "min_leg_proven": float(np.min(legs.proven)),
             "min_fillet_room": float(fillet.min()) if fillet.size else None,
             "tight_turns": int(np.sum(fillet < -1e-9)),
             "steep_legs": int(np.sum(steep)) if altitude == "terrain" else 0,
             "min_leg_clearance": float(np.min(legs.clearance)), "max_leg_agl": float(np.max(legs.top)),
             "max_climb_deg": float(flown.climb_deg.max()), "max_descent_deg": float(flown.descent_deg.max()),
             "max_turn_deg": float(turn.max()) if turn.size else 0.0}
    return bad, worst


def _select_waypoints(scenario: Any, path: NDArray[np.float64], spacing: float, h: float, altitude: str, *,
                      takeoff: bool) -> tuple[NDArray[np.float64], NDArray[np.float64], set[int], dict[str, Any], int]:
    """Waypoints along ``path`` at arc spacing ``<= spacing``, with dense-path vertices inserted into failing legs.

    Returns the waypoints, the flown polyline (with ``takeoff``: the first vertex raised to the
    take-off height ``max(z_0, z_1)``), the legs still failing, the worst values and the count inserted.
    """
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    length = float(s[-1])
    n = max(1, math.ceil(length / spacing - 1e-9))
    sw = list(np.linspace(0.0, length, n + 1))  # waypoints: arc positions of a uniform split or dense vertices
    inserted = 0
    stuck: set[int] = set()
    while True:
        wp = np.column_stack([np.interp(np.asarray(sw), s, path[:, j]) for j in range(3)])
        poly = wp.copy()
        if takeoff:
            poly[0, 2] = max(wp[0, 2], wp[1, 2])  # take off straight up to the first waypoint's height
        bad, worst = _bad_legs(scenario, poly, h, altitude)
        todo = sorted(bad - stuck, reverse=True)
        if not todo:
            worst["flown"].complete()  # the report's AGL bounds, for the final legs only
            return wp, poly, bad, worst, inserted
        for k in todo:
            a, b = sw[k], sw[k + 1]
            inner = np.flatnonzero((s > a + 1e-12) & (s < b - 1e-12))
            if inner.size == 0:  # the leg is one dense-path segment: the path itself is at fault
                stuck.add(k)
                continue
            j = inner[np.argmin(np.abs(s[inner] - 0.5 * (a + b)))]
            sw.insert(k + 1, float(s[j]))
            inserted += 1
            stuck = {q + 1 if q > k else q for q in stuck}
        if len(sw) + EXTRA_ITEMS > MAX_MISSION_ITEMS:
            raise ExportError(f"more than {MAX_MISSION_ITEMS} mission items would be needed to keep every leg "
                              "clear; the plan's path is too tight for a waypoint mission")


def refuse_legs(scenario: Any, bad: set[int], worst: dict[str, Any], leg_g: NDArray[np.float64], force: bool
                 ) -> None:
    """Refuse (without ``force``) legs with turns too tight, terrain-frame legs too steep, or legs not clear."""
    if force:
        return
    if worst["tight_turns"]:
        raise ExportError(
            f"{worst['tight_turns']} waypoint turn(s) are tighter than the vehicle's min_turn_radius "
            f"{scenario.vehicle.min_turn_radius:g} (short by {-worst['min_fillet_room']:.3g} of the legs' half "
            "length); re-plan, use a larger --spacing, or export anyway with --force")
    if worst["steep_legs"]:
        raise ExportError(
            f"{worst['steep_legs']} terrain-frame leg(s) follow terrain steeper than the climb/descent limit "
            f"(steepest climb {worst['max_climb_deg']:.3g} deg, descent {worst['max_descent_deg']:.3g} deg); use "
            "--altitude amsl or relative, or export anyway with --force")
    if bad:
        raise ExportError(
            f"{len(bad)} leg(s) of the dense path break a limit (worst margin {float(np.min(leg_g)):.3g}: terrain + "
            f"clearance, threats, altitude band; steepest climb {worst['max_climb_deg']:.3g} deg, descent "
            f"{worst['max_descent_deg']:.3g} deg, sharpest turn {worst['max_turn_deg']:.3g} deg); the plan's path "
            "is not feasible at the check spacing; re-plan, or export anyway with --force"
        )


def _home_return(scenario: Any, end: str, wp: NDArray[np.float64], poly: NDArray[np.float64], spacing: float,
                 h: float, altitude: str, force: bool, alt0: float, plan_kw: Mapping[str, Any] | None = None
                 ) -> HomeReturn:
    """The proven way home (SPEC 9.10); refused (without ``force``) when it is unsafe or breaks the band."""
    from .home import planned_return, rtl_return
    from .legs import flown_legs

    if end == "rtl":
        ret = rtl_return(scenario, poly[-1], wp[0], spacing=h, alt0=alt0)
        ret.legs = flown_legs(scenario, ret.path, h, "amsl").rows(first=poly.shape[0] - 1)
    else:
        ret, back = planned_return(scenario, spacing=h, **dict(plan_kw or {}))
        rwp, rpoly, bad, worst, _ = _select_waypoints(scenario, np.asarray(back.path, dtype=float), spacing, h,
                                                      altitude, takeoff=False)
        leg_g, flown = worst.pop("leg_g"), worst.pop("flown")
        ret.waypoints, ret.path = rwp[1:], rpoly  # the flown return: the goal, then its waypoints
        ret.legs = flown.rows(first=poly.shape[0] - 1)
        if ret.proven and (bad or worst["tight_turns"] or worst["steep_legs"]):
            ret.proven = ret.within_band = False
            ret.reason = (f"{len(bad) + worst['steep_legs'] + worst['tight_turns']} leg(s) of the planned return "
                          f"break a limit (worst margin {float(np.min(leg_g)):.3g}); re-plan, or export anyway "
                          "with --force")
    if not ret.safe and not force:
        raise ExportError(ret.reason or "the way home is not proven safe; export anyway with --force")
    return ret
