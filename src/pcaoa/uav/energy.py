"""Energy reserve: the mission's energy, the return's, what is left and the point of no return (SPEC §9.12).

With ``vehicle.battery_wh`` set, a plan is feasible only when

    ``E_out + E_back <= battery_wh × (1 − reserve)``

``E_out`` is the energy of the planned path (:func:`pcaoa.uav.flight.flight_of`, in the wind).
``E_back`` is the energy of what the vehicle does after the goal per ``end`` (the export's end
item), flown on the way the export proves and writes (:mod:`pcaoa.uav.export.home`):

* ``"rtl"``: the export's return to launch (:func:`~pcaoa.uav.export.home.rtl_return`): the
  climb at the goal to the lowest proven return altitude ``R`` (or the goal's or the start's
  height if higher), the straight line home at ``R``, the descent to the ground at home;
* ``"return"``: the export's planned return (:func:`~pcaoa.uav.export.home.planned_return`:
  the default planner from the goal to the start with the plan's seed, as ``pcaoa plan``
  exports it) and the descent to the ground at home; the export flies it as waypoints on that
  path (chords of it, whose energy differs by a few parts in a million on the paper preset);
* ``"land"``: the descent from the goal to the ground under it;
* ``"loiter"``: one lap of the loiter circle (:mod:`pcaoa.uav.loiter`) at its height, then the
  return to launch from there (a loiter is left by the autopilot's return, on a battery
  failsafe at the latest);
* ``"none"``: the return to launch (the vehicle still has to come back: the conservative reading).

The returns are proven at the export's check spacing (the plan's certification spacing, made
coarser for very long paths as the export does), so ``energy_back_wh`` is the energy of the return
``pcaoa export`` / ``pcaoa plan --export`` writes with its default options.

The point of no return is the last point along the path from which the energy used so far
plus the energy of a return to launch from there fits the budget (``None`` when even the start
does not, or there is no battery). The return from a point ``p`` is an RTL from ``p``, straight
home and down to the ground, at ``p``'s own height or higher. With an RTL end (``rtl``,
``loiter``, ``none``) it flies at least at the mission's return altitude (the autopilot's RTL
altitude is set to it). Where the straight line home is not proven at that height it flies at the
lowest altitude proven for the line ``p -> home`` (:func:`~pcaoa.uav.export.return_line.lowest_returns`);
points whose line home cannot be proven are not points of return. (The goal's own return, like
the export's, is also proven on the geodesic home of a georeferenced scenario; the points' returns
are proven on the straight line only.) The search proves the returns
of every :data:`PNR_STRIDE`-th of at most :data:`MAX_PNR_POINTS` points along the path, then of
the points between the last of them that fits and the next.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .flight import Flight, flight_of, segment_energy
from .vehicle import Vehicle
from .wind import wind_reason

if TYPE_CHECKING:
    from .scenario import Scenario

__all__ = ["END_MODES", "return_energy", "energy_report", "flight_reason", "plan_flight", "check_spacing_of",
           "MAX_PNR_POINTS", "PNR_STRIDE", "MAX_CHECK_SAMPLES"]

FloatArray = NDArray[np.float64]

#: what the vehicle does after the goal (the export's end items)
END_MODES = ("rtl", "return", "land", "loiter", "none")
#: largest number of path points the point of no return is searched among
MAX_PNR_POINTS = 400
#: the returns of every this many of those points are proven first (then those after the last that fits)
PNR_STRIDE = 8
#: the export's largest number of check samples along a path (its check spacing is coarsened beyond)
MAX_CHECK_SAMPLES = 2_000_000


def check_spacing_of(curve: ArrayLike, spacing: float) -> float:
    """The export's check spacing of a path: ``spacing``, coarsened for very long paths as ``build_mission`` does.

    :data:`MAX_CHECK_SAMPLES` is :data:`pcaoa.uav.export.mission.MAX_CHECK_SAMPLES` (that module imports
    the planner, which imports this one; a test checks the two are equal).
    """
    P = np.asarray(curve, dtype=float)
    return max(float(spacing), float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum()) / MAX_CHECK_SAMPLES)


def _energy_wh(path: ArrayLike, v: Vehicle) -> tuple[float, float]:
    t, e = segment_energy(path, v)
    return float(e.sum()) / 3600.0, float(t.sum())


def return_energy(scenario: Scenario, points: ArrayLike, z: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Energy (Wh) and time (s) of the RTL from each of ``points`` ``(k, 3)`` at return altitude ``z`` ``(k,)``.

    Each return climbs (or stays) at the point to ``z``, flies straight to above the start, descends
    to the start and on to the ground under it (the legs of :func:`~pcaoa.uav.export.home.rtl_return`).
    """
    P = np.atleast_2d(np.asarray(points, dtype=float))
    Z = np.broadcast_to(np.asarray(z, dtype=float), (P.shape[0],))
    s = np.asarray(scenario.start, dtype=float)
    ground = float(np.asarray(scenario.terrain.height(s[0], s[1])))
    legs = np.empty((P.shape[0], 5, 3))
    legs[:, 0] = P
    legs[:, 1] = np.column_stack([P[:, :2], Z])
    legs[:, 2] = np.column_stack([np.broadcast_to(s[:2], (P.shape[0], 2)), Z])
    legs[:, 3] = s
    legs[:, 4] = [s[0], s[1], min(ground, float(s[2]))]
    # one polyline through every return: each segment's time and energy are its own, the links are dropped
    t, e = segment_energy(legs.reshape(-1, 3), scenario.vehicle)
    keep = (np.arange(t.size) % 5) != 4
    return e[keep].reshape(-1, 4).sum(axis=1) / 3600.0, t[keep].reshape(-1, 4).sum(axis=1)


def _rtl_z(scenario: Scenario, points: FloatArray, h: float, floor: float) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Return altitude of the RTL from each point and whether its straight line home is proven there.

    The highest of ``floor`` (the mission's return altitude, or ``-inf``), the point's and the start's
    heights where the line home is proven at it, else the lowest altitude proven for the line
    (:func:`~pcaoa.uav.export.return_line.lowest_returns`) if higher.
    """
    from .export.return_line import lowest_returns, return_validity
    from .safety.validity import FEAS_TOL

    s = np.asarray(scenario.start, dtype=float)
    z = np.maximum(np.maximum(points[:, 2], s[2]), floor)
    v = return_validity(scenario)
    a, b = np.column_stack([points[:, :2], z]), np.column_stack([np.broadcast_to(s[:2], (z.size, 2)), z])
    low = v.prove_segments(a, b, spacing=2.0 * v.scale).seg_lower  # a decision: coarse pieces, refined by need
    assert low is not None
    proven = low >= -FEAS_TOL
    todo = np.flatnonzero(~proven)
    if todo.size:
        need, ok = lowest_returns(scenario, points[todo], s, spacing=h)
        z[todo] = np.maximum(z[todo], need)
        proven[todo] = ok
    return z, proven


def _back(scenario: Scenario, curve: FloatArray, end: str, loiter: dict[str, Any] | None, h: float,
          seed: int | None, replan: Callable[..., Any] | None) -> tuple[float, float, list[list[float]], float | None]:
    """Energy (Wh), time (s) and path of what follows the goal, and its RTL's return altitude (see the module doc).

    The return altitude (``None`` for ``land`` and ``return``) is that of the mission's RTL, which the
    autopilot flies from anywhere along the path: the floor of the point of no return's RTLs.
    """
    v, goal = scenario.vehicle, curve[-1]
    s = np.asarray(scenario.start, dtype=float)
    home_ground = [s[0], s[1], float(np.asarray(scenario.terrain.height(s[0], s[1])))]
    if end == "land":
        path = np.array([goal, [goal[0], goal[1], float(np.asarray(scenario.terrain.height(goal[0], goal[1])))]])
        e, t = _energy_wh(path, v)
        return e, t, path.tolist(), None
    if end == "return":  # the export's planned_return: the default planner from the goal to the start
        if replan is None:
            from ..errors import ParameterError

            raise ParameterError("end='return' needs the planner of the return: pass replan=pcaoa.uav.planner.plan")
        back = replace(scenario, start=np.asarray(scenario.goal, dtype=float).copy(), goal=s.copy(),
                       name=f"{scenario.name} (return)")
        path = np.vstack([np.asarray(replan(back, seed=seed).path, dtype=float), [home_ground]])
        e, t = _energy_wh(path, v)
        return e, t, path.tolist(), None
    e0 = t0 = 0.0
    p = goal
    if end == "loiter" and loiter is not None:
        ang = np.linspace(0.0, 2.0 * math.pi, 73)
        c, r = loiter["center"], float(loiter["radius"])
        lap = np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang), np.full(ang.size, loiter["z"])])
        e0, t0 = _energy_wh(lap, v)
        p = np.array([goal[0], goal[1], float(loiter["z"])])  # the RTL leaves the circle at its height
    from .export.return_line import rtl_need

    z = max(rtl_need(scenario, p, s, spacing=h), float(p[2]), float(s[2]))  # the export's rtl_return altitude
    (e,), (t,) = return_energy(scenario, p[None], z)
    path = np.array([p, [p[0], p[1], z], [s[0], s[1], z], s, home_ground])
    return e0 + float(e), t0 + float(t), path.tolist(), float(z)


def _no_return(scenario: Scenario, curve: FloatArray, seg_e: FloatArray, budget: float, h: float,
               floor: float | None) -> dict[str, Any] | None:
    """The last of (at most :data:`MAX_PNR_POINTS`) path points from which an RTL fits the budget."""
    idx = np.unique(np.linspace(0, curve.shape[0] - 1, min(MAX_PNR_POINTS, curve.shape[0])).round().astype(int))
    so_far = np.r_[0.0, np.cumsum(seg_e)][idx] / 3600.0
    home_e = np.full(idx.size, np.inf)

    def prove(js: NDArray[np.intp]) -> None:
        z, proven = _rtl_z(scenario, curve[idx[js]], h, -math.inf if floor is None else floor)
        e, _ = return_energy(scenario, curve[idx[js]], z)
        home_e[js] = np.where(proven, e, np.inf)

    coarse = np.unique(np.r_[np.arange(0, idx.size, PNR_STRIDE), idx.size - 1])
    prove(coarse)
    ok = coarse[so_far[coarse] + home_e[coarse] <= budget]
    if ok.size == 0:
        return None
    after = coarse[coarse > ok[-1]]
    between = np.arange(ok[-1] + 1, after[0] if after.size else idx.size)
    if between.size:
        prove(between)
    fits = np.flatnonzero(so_far + home_e <= budget)
    j = int(fits[-1])
    s = float(np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))][idx[j]])
    return {"point": curve[idx[j]].tolist(), "s": s, "index": int(idx[j]), "energy_so_far_wh": float(so_far[j]),
            "energy_home_wh": float(home_e[j]), "at_goal": bool(idx[j] == curve.shape[0] - 1)}


def energy_report(scenario: Scenario, curve: ArrayLike, end: str = "rtl", loiter: dict[str, Any] | None = None,
                  *, spacing: float | None = None, seed: int | None = 1, replan: Callable[..., Any] | None = None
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
    spacing
        The plan's certification spacing (default: the scenario's default proof spacing); the
        returns are proven at the export's check spacing made of it (:func:`check_spacing_of`).
    seed, replan
        ``end="return"``: the seed of the planned return (as the export's) and the planner,
        :func:`pcaoa.uav.planner.plan` (passed in: the planner calls this module).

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
    if spacing is None:
        from .safety.settings import proof_settings

        spacing = proof_settings(scenario).spacing
    h = check_spacing_of(P, spacing)
    e_back, t_back, back, z_rtl = _back(scenario, P, end, loiter, h, seed, replan)
    out: dict[str, Any] = {"end": end, "energy_out_wh": e_out, "energy_back_wh": e_back, "time_back_s": t_back,
                           "return_path": back, "battery_wh": v.battery_wh, "reserve": v.reserve,
                           "budget_wh": None, "reserve_left_wh": None, "fits": None, "point_of_no_return": None}
    if v.battery_wh is not None:
        budget = v.battery_wh * (1.0 - v.reserve)
        fits = bool(e_out + e_back <= budget)
        out.update(budget_wh=budget, reserve_left_wh=v.battery_wh - e_out - e_back, fits=fits)
        if math.isfinite(e_out):
            out["point_of_no_return"] = _no_return(scenario, P, seg_e, budget, h, z_rtl)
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


def plan_flight(scenario: Scenario, curve: ArrayLike, end: str = "rtl", *, spacing: float | None = None,
                seed: int | None = 1, replan: Callable[..., Any] | None = None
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
    spacing, seed, replan
        The plan's certification spacing and seed, and the planner (see :func:`energy_report`).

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
    report = energy_report(scenario, P, end, loiter, spacing=spacing, seed=seed, replan=replan)
    why = flight_reason(scenario, P, report)
    if why is None and loiter is not None and not loiter["proven"]:
        why = loiter["reason"]
    return replace(flight, energy=report), loiter, why
