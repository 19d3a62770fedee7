"""Checks of a mission's options and size that need no plan: speeds, the origin, spacing, item count, frame errors.

Used by :func:`~pcaoa.uav.export.mission.build_mission` and by its :func:`~pcaoa.uav.export.mission.preflight`
(which refuses bad options before any planning).
"""

from __future__ import annotations

import copy
import math
from dataclasses import replace
from typing import Any

from ..world.geo import parse_origin
from ._common import EXTRA_ITEMS, MAX_MISSION_ITEMS, ExportError

#: default cruise speed written into a mission (m/s) when the scenario has no vehicle
DEFAULT_CRUISE_SPEED = 10.0


#: largest cruise speed written into a mission (m/s): beyond any multirotor or small fixed wing
MAX_MISSION_SPEED = 150.0


#: range of origin altitudes (m AMSL): the Dead Sea shore to above Everest
ORIGIN_ALT_RANGE = (-500.0, 9000.0)


def _flight_numbers(origin_alt: float | None, speed: float) -> None:
    """Refuse an origin altitude or a cruise speed no aircraft flies (instead of writing it into the mission)."""
    lo, hi = ORIGIN_ALT_RANGE
    if origin_alt is not None and not lo <= origin_alt <= hi:
        raise ExportError(f"--origin altitude {origin_alt:g} m is outside [{lo:g}, {hi:g}] m AMSL; give the "
                          "ground altitude of the scenario's (0, 0) in metres, e.g. --origin 46.5,7.25,1200")
    if speed > MAX_MISSION_SPEED:
        raise ExportError(f"cruise speed {speed:g} m/s is above the {MAX_MISSION_SPEED:g} m/s a mission may "
                          "request; give --cruise-speed in m/s (e.g. 10)")


def _mission_speed(scenario: Any, cruise_speed: float | None, origin: Any) -> float:
    """The cruise speed written into the mission (default: the vehicle's), with the origin altitude checked."""
    if cruise_speed is None:
        cruise_speed = getattr(getattr(scenario, "vehicle", None), "cruise_speed", None) or DEFAULT_CRUISE_SPEED
    speed = _positive(cruise_speed, "cruise speed")
    _flight_numbers(None if origin is None else parse_origin(origin)[2], speed)
    _fixed_wing_speed(scenario, speed)
    return speed


def _fixed_wing_speed(scenario: Any, speed: float) -> None:
    """A fixed wing flies its mission between its stall speed and the airspeed its turns were proven for.

    Its turn radius (and the loiter's) grows with the square of the speed: a mission written faster
    than the planned cruise speed would fly wider turns than were proven; below the stall speed it
    cannot fly at all.
    """
    veh = getattr(scenario, "vehicle", None)
    if veh is None or not getattr(veh, "fixed_wing", False):
        return
    planned = float(veh.cruise_speed)
    stall = getattr(veh, "stall_speed", None)
    if speed > planned * (1.0 + 1e-9):
        raise ExportError(f"cruise speed {speed:g} m/s is above the fixed wing's planned {planned:g} m/s, so its "
                          f"turns (radius x{(speed / planned) ** 2:.3g}) and its loiter would be wider than proven; "
                          f"export at most {planned:g} m/s, or plan with vehicle.cruise_speed {speed:g}")
    if stall is not None and speed < float(stall):
        raise ExportError(f"cruise speed {speed:g} m/s is below the fixed wing's stall speed {float(stall):g} m/s; "
                          f"give a --cruise-speed from {float(stall):g} to {planned:g} m/s")


def _positive(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (math.isfinite(value) and value > 0):
        raise ExportError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


def _spacing_ok(length: float, spacing: float, what: str = "spacing") -> None:
    """Refuse a spacing whose waypoints would not fit in a MAVLink mission (before allocating them)."""
    room = MAX_MISSION_ITEMS - EXTRA_ITEMS
    if length / spacing > room:
        raise ExportError(
            f"{what} {spacing:g} would need about {length / spacing:.3g} waypoints for a path of length "
            f"{length:.6g}; a MAVLink mission holds at most {MAX_MISSION_ITEMS} items: use a spacing of at least "
            f"{length / room:.3g}"
        )


def _relative_frame(scenario: Any, altitude: str) -> tuple[Any, float]:
    """The scenario the legs are proven against in ``altitude``'s frame, and the error added for home.

    In the relative frame (MAV_FRAME 3) each altitude is the planned AMSL less the DEM's height of
    home; the vehicle adds the true height of home, which the DEM gives only to within its vertical
    error ``e``. The flown height above the true ground can then be off by ``e`` at home and ``e``
    under the vehicle: the legs and the way home are proven with ``2 e`` (``0`` added without an error).
    """
    from .home import vertical_error_of

    ve = vertical_error_of(scenario)
    if altitude != "relative" or ve <= 0.0:
        return scenario, 0.0
    terrain = copy.copy(scenario.terrain)
    terrain.vertical_error = 2.0 * ve
    return replace(scenario, terrain=terrain), ve


def _items_fit(outbound: int, back: int, spacing: float) -> None:
    """Refuse a mission whose waypoints out and back (a planned return's too) exceed MAVLink's item limit."""
    room = MAX_MISSION_ITEMS - EXTRA_ITEMS
    if outbound + back > room:
        raise ExportError(f"the mission needs {outbound} waypoints out and {back} back ({outbound + back} with the "
                          f"return), more than a MAVLink mission's {MAX_MISSION_ITEMS} items; use a spacing of at "
                          f"least {spacing * (outbound + back) / room:.3g}")
