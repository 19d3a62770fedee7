"""Energy reserve: the mission's energy, the return's, what is left and the point of no return (SPEC §9.12).

With ``vehicle.battery_wh`` set, a plan is feasible only when

    ``E_out + E_back <= battery_wh × (1 − reserve)``

``E_out`` is the energy of the planned path (:func:`pcaoa.uav.flight.flight_of`, in the wind).
``E_back`` depends on what the vehicle does after the goal (``end``, the export's end item):

* ``"land"``: the descent from the goal to the ground under it;
* ``"rtl"``, ``"return"`` and ``"none"``: the return home, :func:`return_path` from the goal
  (with ``"none"`` the vehicle still has to come back: the conservative reading);
* ``"loiter"``: one lap of the loiter circle (:mod:`pcaoa.uav.loiter`) and then the return home
  (a loiter is left by the autopilot's return, on a battery failsafe at the latest).

The return home from a point ``p`` (:func:`return_path`) climbs vertically to the return height
``z_r``, flies straight to above the start, and descends to the ground there. ``z_r`` is the
largest of ``p``'s and the start's heights and of the lowest allowed height (terrain +
clearance, raised over threats) sampled along the straight line, plus the slope bound times
half the sample spacing (so the terrain cannot rise above it between samples). The return
is an estimate for the energy budget; the export proves its own return leg.

The point of no return is the last point along the path from which the energy used so far
plus the energy of the return home from there fits the budget (``None`` when even the start
does not, or there is no battery).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .flight import Flight, flight_of, segment_energy
from .validity import validity_of
from .vehicle import Vehicle
from .wind import wind_reason

if TYPE_CHECKING:
    from .scenario import Scenario

__all__ = ["END_MODES", "return_path", "return_heights", "energy_report", "flight_reason", "plan_flight",
           "MAX_PNR_POINTS"]

FloatArray = NDArray[np.float64]

#: what the vehicle does after the goal (the export's end items; "return", a planned way home, counts as "rtl")
END_MODES = ("rtl", "return", "land", "loiter", "none")
#: largest number of path points the point of no return is searched among
MAX_PNR_POINTS = 400
_RETURN_SAMPLES = 200


def return_heights(scenario: Scenario, points: ArrayLike) -> FloatArray:
    """Return height ``z_r`` of the straight return home from each point ``(k, 3)`` (see the module doc)."""
    P = np.atleast_2d(np.asarray(points, dtype=float))
    home = np.asarray(scenario.start, dtype=float)
    val = validity_of(scenario)
    s = np.linspace(0.0, 1.0, _RETURN_SAMPLES)
    xy = P[:, None, :2] + s[None, :, None] * (home[:2] - P[:, None, :2])  # (k, S, 2)
    floor = val.floor(xy[..., 0].ravel(), xy[..., 1].ravel()).reshape(xy.shape[:2])
    half = 0.5 * np.hypot(*(home[:2] - P[:, :2]).T) / (_RETURN_SAMPLES - 1)
    slope = val.slope_bound(xy[..., 0].ravel(), xy[..., 1].ravel(), np.repeat(half, _RETURN_SAMPLES))
    bound = (floor + slope.reshape(floor.shape) * half[:, None]).max(axis=1)
    return np.maximum.reduce([P[:, 2], np.full(P.shape[0], home[2]), bound])


def return_path(scenario: Scenario, point: ArrayLike, z_r: float | None = None) -> FloatArray:
    """The return home from ``point``: up to ``z_r``, straight to above the start, down to the ground there."""
    p = np.asarray(point, dtype=float).reshape(3)
    home = np.asarray(scenario.start, dtype=float)
    zr = float(return_heights(scenario, p[None])[0]) if z_r is None else float(z_r)
    ground = float(np.asarray(scenario.terrain.height(home[0], home[1])))
    return np.array([p, [p[0], p[1], zr], [home[0], home[1], zr], [home[0], home[1], ground]])


def _energy_wh(path: ArrayLike, v: Vehicle) -> tuple[float, float]:
    t, e = segment_energy(path, v)
    return float(e.sum()) / 3600.0, float(t.sum())


def _back(scenario: Scenario, curve: FloatArray, end: str, loiter: dict[str, Any] | None
          ) -> tuple[float, float, list[list[float]]]:
    """Energy (Wh), time (s) and path of what follows the goal (see the module doc)."""
    v, goal = scenario.vehicle, curve[-1]
    if end == "land":
        ground = float(np.asarray(scenario.terrain.height(goal[0], goal[1])))
        path = np.array([goal, [goal[0], goal[1], ground]])
        e, t = _energy_wh(path, v)
        return e, t, path.tolist()
    path = return_path(scenario, goal)
    e, t = _energy_wh(path, v)
    if end == "loiter" and loiter is not None:
        ang = np.linspace(0.0, 2.0 * math.pi, 73)
        c, r = loiter["center"], float(loiter["radius"])
        lap = np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang), np.full(ang.size, loiter["z"])])
        el, tl = _energy_wh(lap, v)
        e, t = e + el, t + tl
    return e, t, path.tolist()


def _no_return(scenario: Scenario, curve: FloatArray, seg_e: FloatArray, budget: float) -> dict[str, Any] | None:
    """The last of (at most :data:`MAX_PNR_POINTS`) path points from which the return home fits the budget."""
    idx = np.unique(np.linspace(0, curve.shape[0] - 1, min(MAX_PNR_POINTS, curve.shape[0])).round().astype(int))
    so_far = np.r_[0.0, np.cumsum(seg_e)][idx] / 3600.0
    zr = return_heights(scenario, curve[idx])
    home_e = np.array([_energy_wh(return_path(scenario, curve[i], z), scenario.vehicle)[0]
                       for i, z in zip(idx, zr, strict=True)])
    ok = np.flatnonzero(so_far + home_e <= budget)
    if ok.size == 0:
        return None
    j = int(ok[-1])
    s = float(np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))][idx[j]])
    return {"point": curve[idx[j]].tolist(), "s": s, "index": int(idx[j]), "energy_so_far_wh": float(so_far[j]),
            "energy_home_wh": float(home_e[j]), "at_goal": bool(idx[j] == curve.shape[0] - 1)}


def energy_report(scenario: Scenario, curve: ArrayLike, end: str = "rtl", loiter: dict[str, Any] | None = None
                  ) -> dict[str, Any]:
    """The energy reserve of a path ``curve`` ``(m, 3)`` flown by the scenario's vehicle (see the module doc).

    Parameters
    ----------
    scenario
        The scenario (its vehicle, wind, terrain and start).
    curve
        The planned path ``(m, 3)``, start to goal.
    end
        What follows the goal, one of :data:`END_MODES`.
    loiter
        The loiter circle of :func:`pcaoa.uav.loiter.find_loiter` (``end="loiter"``).

    Returns
    -------
    dict
        ``end``, ``energy_out_wh``, ``energy_back_wh``, ``time_back_s``, ``return_path``,
        ``battery_wh``, ``reserve``, ``budget_wh`` (``battery_wh × (1 − reserve)``),
        ``reserve_left_wh`` (``battery_wh − E_out − E_back``), ``fits`` and
        ``point_of_no_return``; the battery fields are ``None`` without ``battery_wh``.
    """
    if end not in END_MODES:
        from ..errors import ParameterError

        raise ParameterError(f"end must be one of {', '.join(END_MODES)}, got {end!r}")
    P = np.asarray(curve, dtype=float)
    v = scenario.vehicle
    _, seg_e = segment_energy(P, v)
    e_out = float(seg_e.sum()) / 3600.0
    e_back, t_back, back = _back(scenario, P, end, loiter)
    out: dict[str, Any] = {"end": end, "energy_out_wh": e_out, "energy_back_wh": e_back, "time_back_s": t_back,
                           "return_path": back, "battery_wh": v.battery_wh, "reserve": v.reserve,
                           "budget_wh": None, "reserve_left_wh": None, "fits": None, "point_of_no_return": None}
    if v.battery_wh is not None:
        budget = v.battery_wh * (1.0 - v.reserve)
        fits = bool(e_out + e_back <= budget)
        out.update(budget_wh=budget, reserve_left_wh=v.battery_wh - e_out - e_back, fits=fits)
        if math.isfinite(e_out):
            out["point_of_no_return"] = _no_return(scenario, P, seg_e, budget)
    return out


def flight_reason(scenario: Scenario, curve: ArrayLike, report: dict[str, Any] | None) -> str | None:
    """Why the vehicle cannot fly the path: a leg against the wind, or the energy (``None`` if it can)."""
    v = scenario.vehicle
    why = wind_reason(curve, v.cruise_speed, v.wind)
    if why is not None:
        return why
    if report is None or report.get("fits") is not False:
        return None
    out, back, budget = report["energy_out_wh"], report["energy_back_wh"], report["budget_wh"]
    return (f"energy: the mission needs {out:.4g} Wh out + {back:.4g} Wh back ({report['end']}) = "
            f"{out + back:.4g} Wh > {budget:.4g} Wh usable (battery_wh {v.battery_wh:g} less the "
            f"{100 * v.reserve:g} % reserve); use a larger battery, a shorter mission or another end")


def plan_flight(scenario: Scenario, curve: ArrayLike, end: str = "rtl"
                ) -> tuple[Flight, dict[str, Any] | None, str | None]:
    """The flight of a planned curve, its loiter (``end="loiter"``) and why the vehicle cannot fly it.

    The energy report (:func:`energy_report`) is attached to the :class:`~pcaoa.uav.flight.Flight`
    when there is something to report: a battery, a wind, a fixed wing or a loiter; a plain
    multirotor plan in calm air without a battery keeps its flight numbers only.

    Parameters
    ----------
    scenario
        The scenario.
    curve
        The planned dense curve ``(m, 3)``.
    end
        What follows the goal, one of :data:`END_MODES`.

    Returns
    -------
    flight, loiter, reason
        The flight; the loiter circle of :func:`pcaoa.uav.loiter.find_loiter` (or ``None``); and
        the first reason the plan cannot be flown: a leg against the wind, the energy, an
        unproven loiter (``None`` when it can).
    """
    from .loiter import find_loiter

    P = np.asarray(curve, dtype=float)
    v = scenario.vehicle
    flight = flight_of(P, v)
    loiter = find_loiter(scenario, P) if end == "loiter" else None
    if v.battery_wh is None and v.wind is None and not v.fixed_wing and loiter is None:
        return flight, None, None
    report = energy_report(scenario, P, end, loiter)
    why = flight_reason(scenario, P, report)
    if why is None and loiter is not None and not loiter["proven"]:
        why = loiter["reason"]
    return replace(flight, energy=report), loiter, why
