"""The way home after the last waypoint, proven like a leg (SPEC §9.10).

Two ways home are offered (``end`` of :func:`~pcaoa.uav.export.build_mission`):

``"rtl"`` (return to launch, the default)
    The autopilot's RTL flies a straight line from where it is to home at a constant
    altitude: its return altitude (ArduPilot ``RTL_ALT``, PX4 ``RTL_RETURN_ALT``) or the
    current altitude if that is higher. :func:`rtl_return` finds the lowest *return
    altitude* ``R`` (local ``z``) for which the climb at the goal, the straight line home
    at ``R`` and the descent over home are **proven** by the project's prover
    (:meth:`pcaoa.uav.safety.validity.Validity.prove_polyline`) against terrain + clearance +
    vertical error and the threat cylinders::

        R >= max over the line goal -> home of (T(x, y) + clearance + vertical_error)

    (raised to a threat's top where the line crosses its disc). For a georeferenced scenario the
    geodesic home is proven too (:func:`~pcaoa.uav.export.return_line.lines_home`): autopilots
    differ in which of the two they fly. The mission then carries a climb item (a waypoint over
    the goal at ``R``) before the RTL item, and the return
    section states ``R`` above home, the value to set as the autopilot's return altitude.
    The return is *unsafe* when it cannot be proven, and it *breaks the band* when ``R``
    is above ``agl_max`` over some point of the line (or above ``alt_max`` / the box
    ceiling); both are refused by the export unless forced, with ``--end return`` named
    as the fix.

``"return"``
    A return path planned through the band by the default planner from the goal to the
    start (:func:`planned_return`), proven like the outbound (its legs too), flown as
    waypoints and ended by a landing at home.

The result is a :class:`HomeReturn`, a plain data structure (its :meth:`HomeReturn.to_dict`
is ``plan.json``'s ``mission.return`` section) with the return's polyline, length and time
at the vehicle's speeds, so that an energy model can be applied to it later.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..safety.validity import FEAS_TOL, validity_of
from .return_line import GEODESIC_STEP_M, line_proofs, lowest_returns, return_validity, vertical_error_of

__all__ = ["HomeReturn", "rtl_return", "planned_return", "vertical_error_of", "return_validity", "lowest_returns",
           "GEODESIC_STEP_M"]

FloatArray = NDArray[np.float64]


@dataclass
class HomeReturn:
    """The way home after the last waypoint (see the module docstring).

    Attributes
    ----------
    end
        ``"rtl"`` (the autopilot's return at ``return_z``) or ``"return"`` (planned waypoints).
    path
        ``(k, 3)`` local polyline of the return, from the goal to the start (over home);
        for ``"rtl"``: goal, goal at ``return_z``, start at ``return_z``, start.
    proven
        Every point of ``path`` is proven clear of terrain + clearance + vertical error and of
        the threats.
    within_band
        ``path`` also stays within ``agl_max``, ``alt_max`` and the box ceiling (proven).
    return_z
        ``"rtl"``: the return altitude (local ``z``); ``"return"``: the highest vertex.
    required_z
        ``"rtl"``: the lowest proven return altitude (``return_z = max(required_z, z_goal)``).
    climb, horizontal, descent
        Metres climbed at the goal, flown horizontally, and descended to the start (over home).
    length, time_s
        Path length (m) and flight time at the vehicle's cruise speed and climb / descent rates.
    clearance_lower_bound
        Proven lower bound of ``z - T`` along ``path``.
    agl_excess, ceiling_excess
        How far ``path`` rises above ``agl_max`` (sampled) and above ``min(alt_max, box top)``;
        0 when within.
    vertical_error
        The DEM's vertical error added to the clearance (m).
    reason
        Why the return is not safe, or breaks the band, with the fix; ``None`` when it is fine.
    waypoints
        ``"return"``: ``(j, 3)`` local waypoints of the planned return after the goal (the start
        last); ``"rtl"``: the climb point over the goal (empty when no climb is needed).
    legs
        ``"return"``: the per-leg rows of the return's waypoint legs.
    """

    end: str
    path: FloatArray
    proven: bool
    within_band: bool
    return_z: float
    required_z: float
    climb: float
    horizontal: float
    descent: float
    length: float
    time_s: float
    clearance_lower_bound: float
    agl_excess: float = 0.0
    ceiling_excess: float = 0.0
    vertical_error: float = 0.0
    reason: str | None = None
    waypoints: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    legs: list[dict[str, Any]] = field(default_factory=list)

    @property
    def safe(self) -> bool:
        """Proven clear and within the band: the export writes it without ``force``."""
        return self.proven and self.within_band

    def to_dict(self, alt0: float = 0.0, home_amsl: float | None = None) -> dict[str, Any]:
        """The ``plan.json`` ``mission.return`` section (altitudes AMSL = local ``z + alt0``)."""
        out: dict[str, Any] = {
            "end": self.end, "safe": self.safe, "proven": self.proven, "within_band": self.within_band,
            "return_alt_amsl": float(self.return_z + alt0), "required_alt_amsl": float(self.required_z + alt0),
            "climb_m": float(self.climb), "horizontal_m": float(self.horizontal), "descent_m": float(self.descent),
            "length_m": float(self.length), "time_s": float(self.time_s),
            "clearance_lower_bound": float(self.clearance_lower_bound), "agl_excess": float(self.agl_excess),
            "ceiling_excess": float(self.ceiling_excess), "vertical_error": float(self.vertical_error),
            "reason": self.reason, "path": np.round(np.asarray(self.path, dtype=float), 3).tolist(),
        }
        if home_amsl is not None and self.end == "rtl":
            out["rtl_alt_above_home"] = float(self.return_z + alt0 - home_amsl)
        if self.legs:
            out["legs"] = self.legs
        return out


def _ceiling(scenario: Any) -> float:
    top = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    alt = getattr(scenario, "alt_max", None)
    return top if alt is None else min(top, float(alt))


def _band_excess(scenario: Any, path: FloatArray, h: float) -> tuple[float, float]:
    """Sampled excess of ``path`` above ``agl_max`` (less vertical error), and its excess above the ceiling."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    pts = [path[:1]]
    for a, b, ell in zip(path[:-1], path[1:], seg, strict=True):
        k = max(1, math.ceil(ell / h))
        pts.append(a + np.linspace(0.0, 1.0, k + 1)[1:, None] * (b - a))
    P = np.vstack(pts)
    ceiling = max(0.0, float(P[:, 2].max() - _ceiling(scenario)))
    m = validity_of(scenario).term_margins(P)  # its agl margin is the proof's: vertical error, source surface
    return (max(0.0, -float(m["agl"].min())) if "agl" in m else 0.0), ceiling


def _times(scenario: Any, climb: float, horizontal: float, descent: float, ground_drop: float) -> float:
    from ..vehicle import DEFAULT_VEHICLE

    v = getattr(scenario, "vehicle", None) or DEFAULT_VEHICLE

    def rate(name: str) -> float:
        return float(getattr(v, name, None) or getattr(DEFAULT_VEHICLE, name))

    return float(climb / rate("climb_rate") + horizontal / rate("cruise_speed")
                 + (descent + ground_drop) / rate("descent_rate"))


def rtl_return(scenario: Any, goal: Any, start: Any, *, spacing: float, alt0: float = 0.0) -> HomeReturn:
    """The proven return to launch: climb at the goal, straight line home, descent over home.

    Parameters
    ----------
    scenario
        The scenario (terrain, clearance, threats, band, box, vehicle).
    goal, start
        ``(3,)`` the last waypoint and the start (local frame); home is the ground under the start.
    spacing
        Sample spacing of the proof's initial pieces (the export's check spacing).
    alt0
        AMSL of local ``z = 0`` (for the messages).

    Returns
    -------
    HomeReturn
        With ``end = "rtl"``; ``reason`` names the fix when the return breaks the band or is
        not proven.
    """
    g, s = np.asarray(goal, dtype=float), np.asarray(start, dtype=float)
    h = float(spacing)
    v, found = line_proofs(scenario, g, s, spacing=h)
    need = max(z for z, _ in found)
    worst = min(found, key=lambda zp: float(np.min(zp[1].seg_lower)) if zp[1].seg_lower is not None else -math.inf)
    proof = worst[1]
    R = max(need, float(g[2]), float(s[2]))
    path = np.array([g, [g[0], g[1], R], [s[0], s[1], R], s])
    # every margin of ``v`` (terrain, threats, box sides) is non-decreasing in z: the line proven at ``need`` is
    # proven at R >= need, and each vertical piece is as clear as its lower end (the goal, the take-off point)
    proven = all(p.seg_lower is not None and float(np.min(p.seg_lower)) >= -FEAS_TOL for _, p in found)
    agl_x, ceil_x = _band_excess(scenario, path, h)
    horizontal = float(np.hypot(*(s[:2] - g[:2])))
    climb, descent = R - float(g[2]), R - float(s[2])
    ground = float(np.asarray(scenario.terrain.height(s[0], s[1]), dtype=float))
    reason = None
    if not proven:
        reason = (f"the return to launch is not proven clear of terrain + clearance and threats ({proof.reason}); "
                  "use --end return (a return planned through the band), or export anyway with --force")
    elif agl_x > 1e-9 or ceil_x > 1e-9:
        what = []
        if agl_x > 1e-9:
            what.append(f"{agl_x:.1f} m above agl_max over its way home")
        if ceil_x > 1e-9:
            what.append(f"{ceil_x:.1f} m above the ceiling (alt_max / box top)")
        reason = (f"the return to launch needs a return altitude of {R + alt0:.1f} m AMSL ({R - ground:.1f} m above "
                  f"home) to clear the terrain on the straight line home, {' and '.join(what)}; use --end return "
                  "(a return planned through the band), or export anyway with --force")
    return HomeReturn(end="rtl", path=path, proven=proven, within_band=agl_x <= 1e-9 and ceil_x <= 1e-9,
                      return_z=R, required_z=need, climb=climb, horizontal=horizontal, descent=descent,
                      length=float(climb + horizontal + descent + max(0.0, float(s[2]) - ground)),
                      time_s=_times(scenario, climb, horizontal, descent, max(0.0, float(s[2]) - ground)),
                      clearance_lower_bound=min(float(p.lower["terrain"] + v.clearance + R - z) for z, p in found),
                      agl_excess=agl_x, ceiling_excess=ceil_x, vertical_error=vertical_error_of(scenario),
                      reason=reason, waypoints=path[1:2] if climb > 1e-9 else np.zeros((0, 3)))


def planned_return(scenario: Any, *, spacing: float, algorithm: str | None = None, seed: int | None = 1,
                   **plan_kw: Any) -> tuple[HomeReturn, Any]:
    """A return path from the goal to the start planned through the band and proven like the outbound.

    Parameters
    ----------
    scenario
        The scenario of the outbound plan.
    spacing
        Sample spacing of the band check (the export's check spacing).
    algorithm
        Planner (default: :data:`pcaoa.uav.planner.DEFAULT_ALGORITHM`).
    seed
        Seed of the return planner.
    **plan_kw
        Further keywords of :func:`pcaoa.uav.planner.plan`.

    Returns
    -------
    (HomeReturn, Plan)
        The return (``end = "return"``; its ``waypoints`` and ``legs`` are filled in by the
        export) and the return plan itself.
    """
    from ..planner import DEFAULT_ALGORITHM, plan

    back = replace(scenario, start=np.asarray(scenario.goal, dtype=float).copy(),
                   goal=np.asarray(scenario.start, dtype=float).copy(), name=f"{scenario.name} (return)")
    result = plan(back, algorithm or DEFAULT_ALGORITHM, seed=seed, **plan_kw)
    path = np.asarray(result.path, dtype=float)
    agl_x, ceil_x = _band_excess(scenario, path, spacing)
    cert = result.certification
    lower = cert.clearance_lower_bound
    reason = None if result.feasible else (
        f"the planned return (goal to start) is not proven feasible ({result.extra.get('reason') or cert.reason}); "
        "re-plan, or export anyway with --force")
    dz = np.diff(path[:, 2])
    horizontal = float(np.sum(np.hypot(*np.diff(path[:, :2], axis=0).T)))
    s = np.asarray(scenario.start, dtype=float)
    ground = float(np.asarray(scenario.terrain.height(s[0], s[1]), dtype=float))
    climb, descent = float(np.sum(np.maximum(dz, 0))), float(np.sum(np.maximum(-dz, 0)))
    from ..flight import flight_of

    drop = max(0.0, float(s[2]) - ground)
    time_s = flight_of(path, getattr(scenario, "vehicle", None)).time_s + _times(scenario, 0.0, 0.0, 0.0, drop)
    ret = HomeReturn(end="return", path=path, proven=bool(cert.proven and result.feasible),
                     within_band=bool(result.feasible), return_z=float(path[:, 2].max()),
                     required_z=float(path[:, 2].max()), climb=climb, horizontal=horizontal, descent=descent,
                     length=float(result.length) + drop, time_s=float(time_s),
                     clearance_lower_bound=float(lower if lower is not None else result.min_clearance),
                     agl_excess=agl_x, ceiling_excess=ceil_x, vertical_error=vertical_error_of(scenario),
                     reason=reason)
    return ret, result
