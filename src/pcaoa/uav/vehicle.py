"""The vehicle: flight limits and the parameters of the flight-time / energy model (SPEC §9.8).

A scenario's ``vehicle`` object (all fields optional)::

    "vehicle": {"cruise_speed": 10, "max_climb_deg": 30, "max_descent_deg": 30,
                "min_turn_radius": 20, "climb_rate": 5, "descent_rate": 3,
                "mass": 1.38, "rotor_area": 0.18, "drag_area": 0.03, "efficiency": 0.43,
                "battery_wh": 81.3, "reserve": 0.2}
    "vehicle": {"type": "fixed_wing", "cruise_speed": 20, "stall_speed": 12, "max_bank_deg": 30,
                "wing_area": 0.75, "aspect_ratio": 5.88, "cd0": 0.02, "oswald": 0.8}

``cruise_speed``, ``climb_rate`` and ``descent_rate`` are in metres (scenario length
units) per second, angles in degrees, ``mass`` in kg, areas in m². A limit set to
``null`` (the default for the angles and the turn radius) is not enforced.

Defaults: a small quadrotor of the 1.4 kg class. The mass, the rate limits and the
battery behind the efficiency are the published specifications of the DJI Phantom 4
(take-off weight 1380 g; largest ascent speed 5 m/s and descent speed 3 m/s in its
positioning mode; 81.3 Wh battery, about 28 min hovering) [1]_. The rotor disk area is
that of four 9.4-inch (0.239 m) propellers, 4 π (0.1195 m)² = 0.179 m². The efficiency
``η = 0.43`` is chosen so that the model's hover power (momentum theory, see
:mod:`pcaoa.uav.flight`) matches that endurance: 81.3 Wh / (28/60 h) ≈ 174 W. The
drag area ``C_D A = 0.03 m²`` and the cruise speed 10 m/s are assumptions, not
measurements. Replace every value by your own vehicle's.

Energy reserve (SPEC §9.12): ``battery_wh`` (usable energy, Wh; ``null``: no energy check) and
``reserve`` (the fraction kept back, default 0.2): a plan is feasible only when the mission's
energy plus the return's fits in ``battery_wh × (1 − reserve)`` (:mod:`pcaoa.uav.energy`).

Fixed wing (``"type": "fixed_wing"``; the default ``"multirotor"``): ``cruise_speed`` is the
airspeed, ``stall_speed`` must be below it, ``max_bank_deg`` sets the turn radius
``R = v² / (g tan φ)`` with ``v = cruise_speed + |wind|`` (the largest ground speed in any
heading, SPEC §9.12), and ``min_turn_radius`` becomes ``max(min_turn_radius, R)``, so every
planner and proof that honours a turn radius honours the aircraft's. The power is a drag
polar (:mod:`pcaoa.uav.flight`) with ``wing_area`` ``S``, ``aspect_ratio`` ``AR``, ``cd0``
``C_D0`` and ``oswald`` ``e``. Defaults of a fixed wing (:data:`FIXED_WING_DEFAULTS`): a
Skywalker X8 class flying wing, mass 3.364 kg, wing area 0.75 m², span 2.1 m (``AR = 5.88``),
as modelled by Gryte et al. [2]_; ``C_D0 = 0.02`` and ``e = 0.8`` are assumptions in the
usual ranges for such airframes (Raymer [3]_ gives ``e`` of 0.7 to 0.85 for straight wings),
``η = 0.6`` (motor, controller and propeller together) an assumption; cruise 20 m/s, stall
12 m/s, bank 30°; climb and descent angles of 30°, PX4's default pitch limits
``FW_P_LIM_MAX`` / ``FW_P_LIM_MIN`` [4]_.

References
----------
.. [1] DJI, *Phantom 4 User Manual* v1.6, 2017, "Specifications".
.. [2] K. Gryte et al., "Aerodynamic modeling of the Skywalker X8 fixed-wing unmanned aerial
   vehicle", *International Conference on Unmanned Aircraft Systems (ICUAS)*, 2018.
.. [3] D. P. Raymer, *Aircraft Design: A Conceptual Approach*, 5th ed., AIAA, 2012, ch. 12.
.. [4] PX4 Autopilot, *Parameter Reference*, ``FW_P_LIM_MAX``, ``FW_P_LIM_MIN``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ScenarioError
from .safety.builtin import band_excess  # noqa: F401  (the band constraint's violation; named here too)
from .safety.turns import heading_change
from .wind import Wind, wind_from_doc

__all__ = ["Vehicle", "VehicleError", "vehicle_from_dict", "VEHICLE_KEYS", "DEFAULT_VEHICLE", "BAND_KEYS",
           "band_from_doc", "band_to_doc", "band_endpoint_error", "climb_limits", "turn_limits", "band_excess",
           "climb_excess", "radius_excess", "VEHICLE_TYPES", "FIXED_WING_DEFAULTS", "bank_turn_radius",
           "G"]

G = 9.80665  # m/s²
#: the kinds of vehicle a scenario may name
VEHICLE_TYPES = ("multirotor", "fixed_wing")


class VehicleError(ScenarioError):
    """A ``vehicle`` object or an altitude band of a scenario is invalid; the message names the field."""


@dataclass(frozen=True)
class Vehicle:
    """Flight limits and flight-model parameters (units: m, s, kg, degrees; see the module doc).

    Attributes
    ----------
    cruise_speed
        Speed along the path (m/s).
    max_climb_deg, max_descent_deg
        Steepest climb / descent angle of the path (``None``: unlimited).
    min_turn_radius
        Smallest horizontal turn radius (``None``: unlimited).
    climb_rate, descent_rate
        Largest vertical speeds (m/s): a steep leg is flown slower than ``cruise_speed``.
    mass
        Take-off mass (kg).
    rotor_area
        Total rotor disk area (m²).
    drag_area
        Drag coefficient times frontal area ``C_D A`` (m²).
    efficiency
        Electrical-to-thrust power efficiency ``η`` (0, 1].
    type
        ``"multirotor"`` (default) or ``"fixed_wing"``.
    battery_wh
        Usable battery energy (Wh); ``None``: no energy check.
    reserve
        Fraction of ``battery_wh`` kept back (default 0.2).
    stall_speed, max_bank_deg
        Fixed wing: stall airspeed (m/s) and steepest bank angle (degrees).
    wing_area, aspect_ratio, cd0, oswald
        Fixed wing drag polar: ``S`` (m²), ``AR``, ``C_D0``, Oswald factor ``e``.
    wind
        The wind the vehicle flies in (the scenario's top-level ``wind``, :mod:`pcaoa.uav.wind`),
        kept here because ground speed, time, energy and a fixed wing's turn radius depend on
        both; ``None``: calm air.
    """

    cruise_speed: float = 10.0
    max_climb_deg: float | None = None
    max_descent_deg: float | None = None
    min_turn_radius: float | None = None
    climb_rate: float = 5.0
    descent_rate: float = 3.0
    mass: float = 1.38
    rotor_area: float = 0.179
    drag_area: float = 0.03
    efficiency: float = 0.43
    type: str = "multirotor"
    battery_wh: float | None = None
    reserve: float = 0.2
    stall_speed: float | None = None
    max_bank_deg: float | None = None
    wing_area: float = 0.75
    aspect_ratio: float = 5.88
    cd0: float = 0.02
    oswald: float = 0.8
    wind: Wind | None = None

    def to_dict(self) -> dict[str, Any]:
        """The vehicle's fields (the wind, a scenario-level field, is not among them)."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "wind"}

    @property
    def fixed_wing(self) -> bool:
        return self.type == "fixed_wing"

    @property
    def wind_speed(self) -> float:
        """The strongest wind speed (m/s) of the wind the vehicle flies in (0 in calm air)."""
        return 0.0 if self.wind is None else self.wind.max_speed

    @property
    def limited(self) -> bool:
        """Whether any path limit (climb, descent, turn radius) is set."""
        return any(v is not None for v in (self.max_climb_deg, self.max_descent_deg, self.min_turn_radius))


DEFAULT_VEHICLE = Vehicle()

#: field -> (lower bound, upper bound, may be null, lower bound allowed); the upper bound is allowed. The upper
#: bounds are far beyond any UAV (speeds in m/s, mass in kg, areas in m², radius in scenario units) and keep the
#: flight model's powers (mass^1.5, speed^3) finite
_RANGES: dict[str, tuple[float, float, bool, bool]] = {
    "cruise_speed": (0.0, 1000.0, False, False),
    "max_climb_deg": (0.0, 90.0, True, False),
    "max_descent_deg": (0.0, 90.0, True, False),
    "min_turn_radius": (0.0, 1e12, True, False),
    "climb_rate": (0.0, 1000.0, False, False),
    "descent_rate": (0.0, 1000.0, False, False),
    "mass": (0.0, 1e6, False, False),
    "rotor_area": (0.0, 1e4, False, False),
    "drag_area": (0.0, 1e4, False, True),
    "efficiency": (0.0, 1.0, False, False),
    "battery_wh": (0.0, 1e7, True, False),
    "reserve": (0.0, 1.0, False, True),
    "stall_speed": (0.0, math.inf, True, False),
    "max_bank_deg": (0.0, 89.0, True, False),
    "wing_area": (0.0, math.inf, False, False),
    "aspect_ratio": (0.0, math.inf, False, False),
    "cd0": (0.0, 1.0, False, False),
    "oswald": (0.0, 1.0, False, False),
}
VEHICLE_KEYS = (*_RANGES, "type")

#: what ``"type": "fixed_wing"`` changes in the defaults (sources in the module doc)
FIXED_WING_DEFAULTS: dict[str, float] = {"cruise_speed": 20.0, "stall_speed": 12.0, "max_bank_deg": 30.0,
                                         "max_climb_deg": 30.0, "max_descent_deg": 30.0, "mass": 3.364,
                                         "efficiency": 0.6}


def bank_turn_radius(speed: float, bank_deg: float) -> float:
    """Turn radius ``v² / (g tan φ)`` of a coordinated turn at ground speed ``speed`` and bank ``bank_deg``.

    Parameters
    ----------
    speed
        The speed ``v`` (m/s): for a proven radius in a wind, ``cruise_speed + |w|``.
    bank_deg
        The bank angle ``φ`` (degrees, in ``(0, 90)``).

    Returns
    -------
    float
        The radius (m).

    Examples
    --------
    >>> round(bank_turn_radius(20.0, 30.0), 2)
    70.65
    """
    return speed**2 / (G * math.tan(math.radians(bank_deg)))


def vehicle_from_dict(doc: Any, name: str = "vehicle", wind: Wind | None = None) -> Vehicle:
    """Validate a scenario's ``vehicle`` object (missing fields take the defaults).

    Parameters
    ----------
    doc : dict or None
        The ``vehicle`` object of a scenario document: a mapping from the keys in
        :data:`VEHICLE_KEYS` to finite numbers (``null`` allowed for ``max_climb_deg``,
        ``max_descent_deg`` and ``min_turn_radius``). ``None`` returns
        :data:`DEFAULT_VEHICLE`.
    name : str, default "vehicle"
        The field name used in error messages (``'<name>.<key>'``).
    wind : Wind, optional
        The wind the vehicle flies in (a fixed wing's turn radius depends on it).

    Returns
    -------
    Vehicle
        The validated vehicle.

    Raises
    ------
    VehicleError
        Unknown keys, non-numbers, values out of range (the message names the field).
    """
    if doc is None:
        return DEFAULT_VEHICLE if wind is None else replace(DEFAULT_VEHICLE, wind=wind)
    if not isinstance(doc, dict):
        raise VehicleError(f"scenario field {name!r}: must be an object, got {type(doc).__name__}")
    unknown = sorted(set(doc) - set(VEHICLE_KEYS))
    if unknown:
        raise VehicleError(f"scenario field '{name}.{unknown[0]}': unknown key; allowed keys are "
                           f"{', '.join(VEHICLE_KEYS)}")
    kind = doc.get("type", "multirotor")
    if kind not in VEHICLE_TYPES:
        raise VehicleError(f"scenario field '{name}.type': must be one of {', '.join(VEHICLE_TYPES)}, got {kind!r}")
    vals: dict[str, Any] = dict(FIXED_WING_DEFAULTS) if kind == "fixed_wing" else {}
    for key, v in doc.items():
        if key == "type":
            continue
        lo, hi, nullable, lo_ok = _RANGES[key]
        if v is None and nullable:
            vals[key] = None
            continue
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(float(v)):
            raise VehicleError(f"scenario field '{name}.{key}': must be a finite number"
                               f"{' or null' if nullable else ''}, got {v!r}")
        fv = float(v)
        if not (lo < fv or (lo_ok and fv == lo)) or fv > hi:
            span = f"{'[' if lo_ok else '('}{lo:g}, {'inf)' if hi == math.inf else f'{hi:g}]'}"
            raise VehicleError(f"scenario field '{name}.{key}': must be in {span}, got {fv:g}")
        vals[key] = fv
    veh = Vehicle(**vals, type=kind, wind=wind)
    return _fixed_wing(veh, name) if kind == "fixed_wing" else veh


def _fixed_wing(veh: Vehicle, name: str) -> Vehicle:
    """Check a fixed wing's speeds and give it the turn radius of its bank in the strongest wind."""
    if veh.stall_speed is None or veh.max_bank_deg is None:
        raise VehicleError(f"scenario field '{name}': a fixed wing needs stall_speed and max_bank_deg (numbers)")
    if not veh.cruise_speed > veh.stall_speed:
        raise VehicleError(f"scenario field '{name}.cruise_speed': a fixed wing must cruise above its stall speed "
                           f"({veh.stall_speed:g} m/s), got {veh.cruise_speed:g}")
    radius = bank_turn_radius(veh.cruise_speed + veh.wind_speed, veh.max_bank_deg)
    return replace(veh, min_turn_radius=max(radius, veh.min_turn_radius or 0.0))


# ------------------------------------------------------------------ altitude band

#: the scenario fields this module reads
BAND_KEYS = ("agl_max", "alt_max", "vehicle", "wind")


def band_from_doc(doc: dict[str, Any], clearance: float, alt_offset: float = 0.0
                  ) -> tuple[float | None, float | None, Vehicle]:
    """``agl_max``, ``alt_max`` (local ``z``) and the vehicle of a scenario document.

    ``agl_max`` is the largest height above the terrain (must exceed ``clearance``);
    ``alt_max`` the absolute ceiling, in the document's altitude datum (local ``z`` =
    ``alt_max - alt_offset``; DEM scenarios give it in metres AMSL). Both ``null`` or
    absent: no band.

    Raises
    ------
    VehicleError
        A non-number, ``agl_max <= clearance``, a bad ``vehicle`` object.
    """
    out: list[float | None] = []
    for key in ("agl_max", "alt_max"):
        v = doc.get(key)
        if v is None:
            out.append(None)
            continue
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(float(v)):
            raise VehicleError(f"scenario field {key!r}: must be a finite number of metres or null, got {v!r}")
        out.append(float(v))
    agl_max, alt_max = out
    if agl_max is not None and not agl_max > clearance:
        raise VehicleError(f"scenario field 'agl_max': the largest height above the terrain ({agl_max:g}) must "
                           f"exceed the clearance ({clearance:g}), the smallest")
    if alt_max is not None:
        alt_max -= alt_offset
    wind = wind_from_doc(doc.get("wind"), alt_offset)  # SPEC 9.12
    return agl_max, alt_max, vehicle_from_dict(doc.get("vehicle"), wind=wind)


def band_to_doc(agl_max: float | None, alt_max: float | None, vehicle: Vehicle, alt_offset: float = 0.0
                ) -> dict[str, Any]:
    """The scenario fields of a band and a vehicle (only those that differ from the defaults)."""
    out: dict[str, Any] = {}
    if agl_max is not None:
        out["agl_max"] = float(agl_max)
    if alt_max is not None:
        out["alt_max"] = float(alt_max + alt_offset)
    if replace(vehicle, wind=None) != DEFAULT_VEHICLE:
        out["vehicle"] = {k: v for k, v in vehicle.to_dict().items() if v != getattr(DEFAULT_VEHICLE, k)}
    if vehicle.wind is not None:
        out["wind"] = vehicle.wind.to_doc(alt_offset)
    return out


def band_endpoint_error(name: str, z: float, ground: float, agl_max: float | None, alt_max: float | None
                        ) -> str | None:
    """Why a start or goal at height ``z`` over terrain ``ground`` is outside the band (``None`` if it is inside)."""
    if agl_max is not None and z - ground > agl_max:
        return (f"{name} is {z - ground - agl_max:.4g} above the altitude band: it is {z - ground:.4g} above the "
                f"terrain ({ground:.4g}) and agl_max is {agl_max:g}; lower it to z <= {ground + agl_max:.4g}")
    if alt_max is not None and z > alt_max:
        return f"{name} is {z - alt_max:.4g} above the ceiling alt_max ({alt_max:g}); lower it to z <= {alt_max:g}"
    return None


# ------------------------------------------------------------------ penalty terms (called by constraints.path_terms)


def climb_limits(scenario: Any) -> tuple[float | None, float | None]:
    """Steepest climb and descent angle (degrees): the stricter of ``limits.max_climb_deg`` and the vehicle's."""
    lim = getattr(getattr(scenario, "limits", None), "max_climb_deg", None)
    veh = getattr(scenario, "vehicle", None)
    up = [v for v in (lim, getattr(veh, "max_climb_deg", None)) if v is not None]
    down = [v for v in (lim, getattr(veh, "max_descent_deg", None)) if v is not None]
    return (min(up) if up else None), (min(down) if down else None)


def turn_limits(scenario: Any) -> tuple[float | None, float | None]:
    """The vehicle's ``min_turn_radius`` and the scenario's ``limits.max_turn_deg`` (``None`` when unset)."""
    return (getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None),
            getattr(getattr(scenario, "limits", None), "max_turn_deg", None))


def climb_excess(dz: NDArray[np.float64], dxy: NDArray[np.float64], seg: NDArray[np.float64], scenario: Any
                 ) -> NDArray[np.float64]:
    """``Σ_k max(0, climb angle_k − max_climb) |segment_k|`` plus the same for descents (radians × length)."""
    up, down = climb_limits(scenario)
    ang = np.arctan2(dz, dxy)
    total = np.zeros(dz.shape[1:])
    if up is not None:
        total += (np.maximum(ang - np.radians(up), 0.0) * seg).sum(axis=0)
    if down is not None:
        total += (np.maximum(-ang - np.radians(down), 0.0) * seg).sum(axis=0)
    return total


def radius_excess(dx: NDArray[np.float64], dy: NDArray[np.float64], radius: float) -> NDArray[np.float64]:
    """Turn-radius violation of sampled paths (length units).

    At each interior sample the horizontal heading changes by ``θ`` between segments of
    horizontal lengths ``a`` and ``b``; a turn of radius ``R`` needs arc ``R θ`` over that
    stretch, of length about ``(a + b) / 2``. The term sums ``max(0, R θ − (a + b) / 2)``.
    """
    if dx.shape[0] < 2:
        return np.zeros(dx.shape[1:])
    ax, ay, bx, by = dx[:-1], dy[:-1], dx[1:], dy[1:]
    theta = np.abs(heading_change(ax, ay, bx, by))
    half = 0.5 * (np.hypot(ax, ay) + np.hypot(bx, by))
    return np.asarray(np.maximum(radius * theta - half, 0.0).sum(axis=0), dtype=float)
