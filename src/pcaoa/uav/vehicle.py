"""The vehicle: flight limits and the parameters of the flight-time / energy model (SPEC §9.8).

A scenario's ``vehicle`` object (all fields optional)::

    "vehicle": {"cruise_speed": 10, "max_climb_deg": 30, "max_descent_deg": 30,
                "min_turn_radius": 20, "climb_rate": 5, "descent_rate": 3,
                "mass": 1.38, "rotor_area": 0.18, "drag_area": 0.03, "efficiency": 0.43}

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

References
----------
.. [1] DJI, *Phantom 4 User Manual* v1.6, 2017, "Specifications".
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ScenarioError

__all__ = ["Vehicle", "VehicleError", "vehicle_from_dict", "VEHICLE_KEYS", "DEFAULT_VEHICLE", "BAND_KEYS",
           "band_from_doc", "band_to_doc", "band_endpoint_error", "climb_limits", "turn_limits", "band_excess",
           "climb_excess", "radius_excess"]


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

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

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
}
VEHICLE_KEYS = tuple(_RANGES)


def vehicle_from_dict(doc: Any, name: str = "vehicle") -> Vehicle:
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
        return DEFAULT_VEHICLE
    if not isinstance(doc, dict):
        raise VehicleError(f"scenario field {name!r}: must be an object, got {type(doc).__name__}")
    unknown = sorted(set(doc) - set(_RANGES))
    if unknown:
        raise VehicleError(f"scenario field '{name}.{unknown[0]}': unknown key; allowed keys are "
                           f"{', '.join(VEHICLE_KEYS)}")
    vals: dict[str, float | None] = {}
    for key, v in doc.items():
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
    return Vehicle(**vals)  # type: ignore[arg-type]


# ------------------------------------------------------------------ altitude band

#: the scenario fields this module reads
BAND_KEYS = ("agl_max", "alt_max", "vehicle")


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
    return agl_max, alt_max, vehicle_from_dict(doc.get("vehicle"))


def band_to_doc(agl_max: float | None, alt_max: float | None, vehicle: Vehicle, alt_offset: float = 0.0
                ) -> dict[str, Any]:
    """The scenario fields of a band and a vehicle (only those that differ from the defaults)."""
    out: dict[str, Any] = {}
    if agl_max is not None:
        out["agl_max"] = float(agl_max)
    if alt_max is not None:
        out["alt_max"] = float(alt_max + alt_offset)
    if vehicle != DEFAULT_VEHICLE:
        out["vehicle"] = {k: v for k, v in vehicle.to_dict().items() if v != getattr(DEFAULT_VEHICLE, k)}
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


def band_excess(above: NDArray[np.float64], z: NDArray[np.float64], scenario: Any) -> NDArray[np.float64]:
    """How far samples are above the band: ``max(0, (z - T) - agl_max) + max(0, z - alt_max)``."""
    out = np.zeros_like(above)
    agl_max, alt_max = getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)
    if agl_max is not None:
        out += np.maximum(above - agl_max, 0.0)
    if alt_max is not None:
        out += np.maximum(z - alt_max, 0.0)
    return out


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
    theta = np.abs(np.arctan2(ax * by - ay * bx, ax * bx + ay * by))
    half = 0.5 * (np.hypot(ax, ay) + np.hypot(bx, by))
    return np.asarray(np.maximum(radius * theta - half, 0.0).sum(axis=0), dtype=float)
