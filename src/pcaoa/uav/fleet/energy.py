"""Energy of a fleet vehicle on the trajectory it flies, checked like a single plan's (SPEC §9.12).

A fleet vehicle's trajectory (:class:`~pcaoa.uav.fleet.trajectory.Trajectory`) flies each leg
at its own ground speed ``u`` (slowed by the deconfliction, or the leg's ground speed in the
wind), so its energy is summed leg by leg with the power model of :mod:`pcaoa.uav.flight`:
``P(|u d - w|, u d_z) x ℓ / u`` (multirotor: airspeed ``|u d - w|``, the wind ``w`` being
horizontal; fixed wing: Eq. (9.12b) at its cruise airspeed). The time on the ground before a
delayed departure costs nothing. The return after the goal (``end``) is that of
:func:`pcaoa.uav.energy.energy_report`; the vehicle fits when the energy out plus the energy
back is at most ``battery_wh x (1 - reserve)``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from ..energy import energy_report
from ..flight import power_w
from .trajectory import Trajectory

__all__ = ["trajectory_energy_wh", "vehicle_energy", "energy_reason"]


def trajectory_energy_wh(tr: Trajectory, vehicle: Any) -> float:
    """Electrical energy (Wh) of ``vehicle`` flying ``tr`` at the trajectory's speeds in ``tr.wind``."""
    d = np.diff(tr.path, axis=0)
    ell = tr.seg_lengths
    ok = ell > 0
    t = np.where(ok, ell / tr.speeds, 0.0)
    ts = np.where(ok, t, 1.0)
    u = tr.speeds
    unit = d / np.where(ok, ell, 1.0)[:, None]
    if tr.wind is None:
        w = np.zeros((ell.size, 2))
    else:
        w = tr.wind.at(0.5 * (tr.path[:-1, 2] + tr.path[1:, 2]))
    air = np.hypot(np.hypot(u * unit[:, 0] - w[:, 0], u * unit[:, 1] - w[:, 1]), u * unit[:, 2])
    e = np.where(ok, power_w(vehicle, air, d[:, 2] / ts) * t, 0.0)
    return float(e.sum()) / 3600.0


def vehicle_energy(scenario: Any, tr: Trajectory, end: str = "rtl") -> dict[str, Any] | None:
    """The energy report of a fleet vehicle (``None`` when there is nothing to report: no battery, no wind).

    Parameters
    ----------
    scenario
        The vehicle's scenario (its ``vehicle``: power model, battery, reserve; its terrain for the return).
    tr
        The trajectory it flies (its ``cruise_speed`` is the airspeed used).
    end
        What follows the goal (:data:`pcaoa.uav.energy.END_MODES`; ``loiter`` counts as ``rtl`` here).

    Returns
    -------
    dict or None
        ``energy_out_wh`` (on the trajectory), ``energy_back_wh``, ``battery_wh``, ``reserve``,
        ``budget_wh``, ``reserve_left_wh`` and ``fits`` (the battery fields ``None`` without a battery).
    """
    v = scenario.vehicle
    if v.battery_wh is None and tr.wind is None:
        return None
    if v.cruise_speed != tr.cruise_speed:
        v = replace(v, cruise_speed=tr.cruise_speed)
        scenario = replace(scenario, vehicle=v)
    rep = energy_report(scenario, tr.path, "rtl" if end == "loiter" else end)
    out = trajectory_energy_wh(tr, v)
    back = float(rep["energy_back_wh"])
    res: dict[str, Any] = {"end": rep["end"], "energy_out_wh": out, "energy_back_wh": back,
                           "battery_wh": v.battery_wh, "reserve": v.reserve, "budget_wh": None,
                           "reserve_left_wh": None, "fits": None}
    if v.battery_wh is not None:
        budget = v.battery_wh * (1.0 - v.reserve)
        res.update(budget_wh=budget, reserve_left_wh=v.battery_wh - out - back, fits=bool(out + back <= budget))
    return res


def energy_reason(vid: str, report: dict[str, Any] | None) -> str | None:
    """Why vehicle ``vid`` cannot fly its trajectory for the energy, or ``None``."""
    if report is None or report.get("fits") is not False:
        return None
    out, back, budget = report["energy_out_wh"], report["energy_back_wh"], report["budget_wh"]
    return (f"vehicle {vid!r}: energy: its trajectory needs {out:.4g} Wh out + {back:.4g} Wh back "
            f"({report['end']}) = {out + back:.4g} Wh > {budget:.4g} Wh usable (battery_wh "
            f"{report['battery_wh']:g} less the {100 * report['reserve']:g} % reserve); use a larger battery "
            "or shorter flights")
