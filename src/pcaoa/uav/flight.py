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

References
----------
.. [1] J. G. Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed., Cambridge
   University Press, 2006, ch. 2 (momentum theory: hover and climb power).
.. [2] J. K. Stolaroff et al., "Energy use and life cycle greenhouse gas emissions of
   drones for commercial package delivery", *Nature Communications* 9, 409, 2018
   (the sum of induced, parasite and climb power over an efficiency, for multirotors).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ShapeError
from .vehicle import DEFAULT_VEHICLE, Vehicle

__all__ = ["Flight", "flight_of", "segment_times", "power_w", "hover_power_w", "RHO", "G"]

RHO = 1.225  # kg/m³, ISA sea level
G = 9.80665  # m/s²


@dataclass(frozen=True)
class Flight:
    """Flight time (s), energy (Wh), total climb and descent (m) of a path.

    Attributes
    ----------
    time_s : float
        Flight time along the whole path (s), the sum of the segment times.
    energy_wh : float
        Electrical energy of the flight (Wh), ``Σ P t / 3600``.
    climb_m : float
        Total height gained, the sum of the positive segment height changes (m).
    descent_m : float
        Total height lost, the sum of the negative segment height changes (m, positive).
    """

    time_s: float
    energy_wh: float
    climb_m: float
    descent_m: float

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def summary(self) -> str:
        return (f"{self.time_s / 60:.1f} min, {self.energy_wh:.1f} Wh, climb {self.climb_m:.0f} m, "
                f"descent {self.descent_m:.0f} m")


def hover_power_w(v: Vehicle = DEFAULT_VEHICLE) -> float:
    """Electrical hover power ``P_i / η`` (W)."""
    return (v.mass * G) ** 1.5 / math.sqrt(2.0 * RHO * v.rotor_area) / v.efficiency


def power_w(v: Vehicle, speed: ArrayLike, climb_rate: ArrayLike) -> NDArray[np.float64]:
    """Electrical power (W) at speed ``speed`` along the path and vertical speed ``climb_rate`` (m/s)."""
    u = np.asarray(speed, dtype=float)
    w = np.maximum(np.asarray(climb_rate, dtype=float), 0.0)
    p_i = (v.mass * G) ** 1.5 / math.sqrt(2.0 * RHO * v.rotor_area)
    p_p = 0.5 * RHO * v.drag_area * u**3
    p_c = v.mass * G * w
    return np.asarray((p_i + p_p + p_c) / v.efficiency, dtype=float)


def segment_times(path: ArrayLike, v: Vehicle = DEFAULT_VEHICLE) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                                        NDArray[np.float64]]:
    """Time (s), length and height change of each segment of a polyline ``(m, 3)``."""
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2:
        raise ShapeError(f"a path must have shape (m, 3) with m >= 2, got {p.shape}")
    d = np.diff(p, axis=0)
    ell = np.linalg.norm(d, axis=1)
    dz = d[:, 2]
    t = np.maximum.reduce([ell / v.cruise_speed, np.maximum(dz, 0.0) / v.climb_rate,
                           np.maximum(-dz, 0.0) / v.descent_rate])
    return t, ell, dz


def flight_of(path: ArrayLike, vehicle: Vehicle | None = None) -> Flight:
    """Flight time and energy of a polyline flown by ``vehicle`` (see the module doc).

    Parameters
    ----------
    path : array_like, shape (m, 3)
        The polyline's vertices ``(x, y, z)`` in metres (scenario length units),
        ``m >= 2``.
    vehicle : Vehicle, optional
        The vehicle flying it (speed, rate limits, power-model parameters); ``None``
        uses :data:`~pcaoa.uav.vehicle.DEFAULT_VEHICLE`.

    Returns
    -------
    Flight
        Time, energy, total climb and descent of the path.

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
    t, ell, dz = segment_times(path, v)
    moving = t > 0
    u = np.divide(ell, t, out=np.zeros_like(ell), where=moving)
    w = np.divide(dz, t, out=np.zeros_like(dz), where=moving)
    energy_j = float(np.sum(power_w(v, u, w) * t))
    return Flight(time_s=float(t.sum()), energy_wh=energy_j / 3600.0, climb_m=float(np.maximum(dz, 0.0).sum()),
                  descent_m=float(np.maximum(-dz, 0.0).sum()))
