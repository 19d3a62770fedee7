"""Flight time and energy of a path for a small multirotor (SPEC §9.8).

The path is flown along its arc at the vehicle's ``cruise_speed`` ``V``, slowed down
where a vertical rate limit binds. On a segment of length ``ℓ`` with height change
``Δz`` the time is

    ``t = max(ℓ / V, Δz⁺ / climb_rate, Δz⁻ / descent_rate)``

(``Δz⁺ = max(Δz, 0)``, ``Δz⁻ = max(−Δz, 0)``), so the speed along the arc is
``u = ℓ / t ≤ V`` and the vertical speed ``w = Δz / t``. The electrical power is a
momentum-theory multirotor model [1]_ [2]_:

    ``P = (P_i + P_p + P_c) / η``, with
    ``P_i = (m g)^{3/2} / sqrt(2 ρ A)`` (ideal induced power in hover),
    ``P_p = ½ ρ C_D A_f u³`` (parasite drag power of forward flight),
    ``P_c = m g w⁺`` (the climb term: potential energy gained per second),

``m`` the mass, ``A`` the total rotor disk area, ``C_D A_f`` the drag area, ``η`` the
electrical-to-thrust efficiency, ``ρ = 1.225 kg/m³`` (ISA sea level), ``g = 9.80665
m/s²``. The induced power is kept at its hover value in forward flight (translational
lift, which lowers it, is ignored) and a descent recovers no energy: both make the
estimate conservative. Energy ``E = Σ P t``, reported in watt-hours. The vehicle's
parameters and their defaults (a 1.4 kg quadrotor) are in :mod:`pcaoa.uav.vehicle`.
Scenario length units are taken as metres (as for the export).

Wind and fixed wings (SPEC §9.12)
---------------------------------
``cruise_speed`` is the airspeed ``v_a``. In a wind (:mod:`pcaoa.uav.wind`) the speed along a
segment of unit direction ``d`` is the ground speed ``v_g`` of Eq. (9.12a) instead of ``V``
(in calm air ``v_g = V``: the model above, unchanged); a segment that cannot be flown takes an
infinite time. A multirotor's power uses its airspeed ``|u d − w|`` in the parasite term (``u``
its speed along the path, ``w`` the wind), which is ``u`` in calm air.

A fixed wing flies every segment at its airspeed ``v_a`` (its climb is bounded by the
``max_climb_deg`` / ``max_descent_deg`` angles, not by ``climb_rate``, which it ignores). Its
power is the drag polar of steady level flight plus the climb term [3]_:

    ``P = (½ ρ v_a³ S C_D0 + 2 W² / (ρ v_a S π e AR) + W w⁺) / η``   # Eq. (9.12b)

with ``W = m g``, ``S`` the wing area, ``AR`` the aspect ratio, ``e`` the Oswald factor;
descents recover nothing (conservative). The defaults are in :mod:`pcaoa.uav.vehicle`.

References
----------
.. [1] J. G. Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed., Cambridge
   University Press, 2006, ch. 2 (momentum theory: hover and climb power).
.. [2] J. K. Stolaroff et al., "Energy use and life cycle greenhouse gas emissions of
   drones for commercial package delivery", *Nature Communications* 9, 409, 2018
   (the sum of induced, parasite and climb power over an efficiency, for multirotors).
.. [3] J. D. Anderson, *Aircraft Performance and Design*, McGraw-Hill, 1999, ch. 5 (power
   required from the drag polar ``C_D = C_D0 + C_L² / (π e AR)``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ShapeError
from .vehicle import DEFAULT_VEHICLE, G, Vehicle
from .wind import leg_ground_speeds

__all__ = ["Flight", "flight_of", "segment_times", "segment_energy", "power_w", "hover_power_w",
           "fixed_wing_power_w", "RHO", "G"]

RHO = 1.225  # kg/m³, ISA sea level


@dataclass(frozen=True)
class Flight:
    """Flight time (s), energy (Wh), total climb and descent (m) of a path.

    Attributes
    ----------
    time_s : float
        Flight time along the whole path (s), the sum of the segment times (``inf`` when a
        segment cannot be flown in the wind).
    energy_wh : float
        Electrical energy of the flight (Wh), ``Σ P t / 3600``: the energy out.
    climb_m : float
        Total height gained, the sum of the positive segment height changes (m).
    descent_m : float
        Total height lost, the sum of the negative segment height changes (m, positive).
    energy : dict or None
        With a battery, a wind or a return: the energy reserve of :mod:`pcaoa.uav.energy`
        (``energy_out_wh``, ``energy_back_wh``, ``budget_wh``, ``reserve_left_wh``,
        ``point_of_no_return``, ...); ``None`` otherwise (and not written).
    """

    time_s: float
    energy_wh: float
    climb_m: float
    descent_m: float
    energy: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """The ``flight`` object of ``plan.json`` (the energy report merged in; ``inf`` written as ``null``)."""
        d = asdict(self)
        if d["energy"] is None:
            del d["energy"]
        else:
            d.update(d.pop("energy"))
        return _finite(d)

    def summary(self) -> str:
        out = (f"{self.time_s / 60:.1f} min, {self.energy_wh:.1f} Wh, climb {self.climb_m:.0f} m, "
               f"descent {self.descent_m:.0f} m")
        e = self.energy or {}
        if e.get("reserve_left_wh") is not None:
            out += f", back {e['energy_back_wh']:.1f} Wh, reserve left {e['reserve_left_wh']:.1f} Wh"
        return out


def _finite(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def hover_power_w(v: Vehicle = DEFAULT_VEHICLE) -> float:
    """Electrical hover power ``P_i / η`` (W)."""
    return (v.mass * G) ** 1.5 / math.sqrt(2.0 * RHO * v.rotor_area) / v.efficiency


def power_w(v: Vehicle, speed: ArrayLike, climb_rate: ArrayLike) -> NDArray[np.float64]:
    """Electrical power (W) at airspeed ``speed`` and vertical speed ``climb_rate`` (m/s).

    A multirotor: the momentum-theory model of the module doc; a fixed wing: Eq. (9.12b)
    (:func:`fixed_wing_power_w`, whose airspeed is always ``cruise_speed``).
    """
    if v.fixed_wing:
        return fixed_wing_power_w(v, climb_rate)
    u = np.asarray(speed, dtype=float)
    w = np.maximum(np.asarray(climb_rate, dtype=float), 0.0)
    p_i = (v.mass * G) ** 1.5 / math.sqrt(2.0 * RHO * v.rotor_area)
    p_p = 0.5 * RHO * v.drag_area * u**3
    p_c = v.mass * G * w
    return np.asarray((p_i + p_p + p_c) / v.efficiency, dtype=float)


def fixed_wing_power_w(v: Vehicle, climb_rate: ArrayLike) -> NDArray[np.float64]:
    """Electrical power (W) of a fixed wing at airspeed ``cruise_speed`` climbing at ``climb_rate`` (Eq. 9.12b)."""
    va, weight = v.cruise_speed, v.mass * G
    w = np.maximum(np.asarray(climb_rate, dtype=float), 0.0)
    parasite = 0.5 * RHO * va**3 * v.wing_area * v.cd0
    induced = 2.0 * weight**2 / (RHO * va * v.wing_area * math.pi * v.oswald * v.aspect_ratio)
    return np.asarray((parasite + induced + weight * w) / v.efficiency, dtype=float)


def segment_times(path: ArrayLike, v: Vehicle = DEFAULT_VEHICLE) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                                        NDArray[np.float64]]:
    """Time (s), length and height change of each segment of a polyline ``(m, 3)``.

    The time is ``max(ℓ / v_g, Δz⁺ / climb_rate, Δz⁻ / descent_rate)`` (a fixed wing: ``ℓ / v_g``),
    ``v_g`` the ground speed in the vehicle's wind; ``inf`` on a segment that cannot be flown.
    """
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2:
        raise ShapeError(f"a path must have shape (m, 3) with m >= 2, got {p.shape}")
    d = np.diff(p, axis=0)
    ell = np.linalg.norm(d, axis=1)
    dz = d[:, 2]
    if v.wind is None:
        along = ell / v.cruise_speed
    else:
        vg = leg_ground_speeds(p, v.cruise_speed, v.wind)
        along = np.where(np.isfinite(vg), ell / np.where(np.isfinite(vg), vg, 1.0), np.inf)
    if v.fixed_wing:
        return along, ell, dz
    t = np.maximum.reduce([along, np.maximum(dz, 0.0) / v.climb_rate, np.maximum(-dz, 0.0) / v.descent_rate])
    return t, ell, dz


def segment_energy(path: ArrayLike, v: Vehicle = DEFAULT_VEHICLE) -> tuple[NDArray[np.float64],
                                                                         NDArray[np.float64]]:
    """Time (s) and electrical energy (J) of each segment of a polyline ``(m, 3)`` (``inf``: it cannot be flown)."""
    p = np.asarray(path, dtype=float)
    t, ell, dz = segment_times(p, v)
    ok = np.isfinite(t) & (t > 0)
    ts = np.where(ok, t, 1.0)
    u = np.where(ok, ell / ts, 0.0)
    w = np.where(ok, dz / ts, 0.0)
    if v.wind is None or v.fixed_wing:
        air = u
    else:  # the airspeed is |u d - w| (the wind is horizontal)
        d = np.diff(p, axis=0) / np.where(ell > 0, ell, 1.0)[:, None]
        wv = v.wind.at(0.5 * (p[:-1, 2] + p[1:, 2]))
        air = np.hypot(u * d[:, 0] - wv[:, 0], u * d[:, 1] - wv[:, 1])
        air = np.hypot(air, u * d[:, 2])
    e = np.where(ok, power_w(v, air, w) * ts, 0.0)
    return t, np.where(np.isfinite(t), e, np.inf)


def flight_of(path: ArrayLike, vehicle: Vehicle | None = None) -> Flight:
    """Flight time and energy of a polyline flown by ``vehicle`` (see the module doc).

    Parameters
    ----------
    path : array_like, shape (m, 3)
        The polyline's vertices ``(x, y, z)`` in metres (scenario length units),
        ``m >= 2``.
    vehicle : Vehicle, optional
        The vehicle flying it (speed, rate limits, power-model parameters, wind); ``None``
        uses :data:`~pcaoa.uav.vehicle.DEFAULT_VEHICLE`.

    Returns
    -------
    Flight
        Time, energy, total climb and descent of the path (``inf`` time and energy when a
        segment cannot be flown in the wind).

    Raises
    ------
    ShapeError
        ``path`` is not of shape ``(m, 3)`` with ``m >= 2``.

    Examples
    --------
    >>> f = flight_of([[0, 0, 10], [1000, 0, 10]])  # 1 km level at 10 m/s
    >>> round(f.time_s, 6), f.climb_m
    (100.0, 0.0)
    """
    v = DEFAULT_VEHICLE if vehicle is None else vehicle
    t, e = segment_energy(path, v)
    dz = np.diff(np.asarray(path, dtype=float)[:, 2])
    return Flight(time_s=float(t.sum()), energy_wh=float(e.sum()) / 3600.0,
                  climb_m=float(np.maximum(dz, 0.0).sum()), descent_m=float(np.maximum(-dz, 0.0).sum()))
