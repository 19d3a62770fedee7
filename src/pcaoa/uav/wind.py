"""Wind: ground speed along a path, and the legs that cannot be flown (SPEC §9.12).

A scenario's ``wind`` (optional) is either one horizontal wind or layers by altitude::

    "wind": {"speed": 8, "from_deg": 270}
    "wind": {"layers": [{"alt": 0, "speed": 4, "from_deg": 250},
                        {"alt": 600, "speed": 12, "from_deg": 270}]}

``speed`` is in m/s, ``from_deg`` the meteorological direction the wind blows *from*,
clockwise from north (north is ``+y`` of a local frame, east ``+x``): a wind from 270° (west)
pushes towards ``+x``. Its vector is ``w = -speed (sin φ, cos φ)``. A layer holds from its
``alt`` (in the scenario's altitude datum, metres AMSL for a DEM scenario, like ``alt_max``)
up to the next layer's; the lowest layer also holds below its ``alt``.

Ground speed
------------
On a leg with unit direction ``d`` flown at airspeed ``v_a`` (the vehicle's ``cruise_speed``),
the ground velocity ``v_g d`` is the air velocity plus the wind, ``|v_g d - w| = v_a``, so

    ``v_g = w·d + sqrt(v_a² − |w × d|²)``  with ``|w × d|² = |w|² − (w·d)²``   # Eq. (9.12a)

For a horizontal leg this is SPEC §9.12's formula; for a climbing leg ``d`` is the 3-D unit
direction (the wind has no vertical part), which reduces to it when the leg is level. A leg
with ``|w × d| >= v_a`` (the vehicle cannot hold the track) or ``v_g <= 0`` (it is blown
backwards) cannot be flown: :func:`leg_ground_speeds` marks it, and a plan with such a leg is
infeasible with a reason naming the leg. The wind at a leg is that of the layer of the leg's
mid-height (the dense legs of a plan are a few metres long).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ScenarioError

__all__ = ["Wind", "WindLayer", "WindError", "wind_from_doc", "wind_vector", "ground_speed", "leg_ground_speeds",
           "wind_reason", "max_ground_speed", "MAX_WIND"]

FloatArray = NDArray[np.float64]

#: largest accepted wind speed (m/s): beyond any flyable weather for a small UAV
MAX_WIND = 100.0


class WindError(ScenarioError):
    """A ``wind`` object of a scenario is invalid; the message names the field."""


@dataclass(frozen=True)
class WindLayer:
    """One wind layer: ``speed`` (m/s) blowing from ``from_deg`` (clockwise from north), from height ``alt`` up."""

    speed: float
    from_deg: float
    alt: float = -math.inf

    @property
    def vector(self) -> tuple[float, float]:
        """``(w_x, w_y)`` in m/s (east, north)."""
        return wind_vector(self.speed, self.from_deg)


@dataclass(frozen=True)
class Wind:
    """A horizontal wind, one layer or several by altitude (local ``z``), lowest first.

    Attributes
    ----------
    layers
        The layers, sorted by ``alt`` (local height); the first holds below its ``alt`` too.
    """

    layers: tuple[WindLayer, ...]

    @property
    def max_speed(self) -> float:
        """The strongest wind of all layers (m/s): what a turn radius valid at any height uses."""
        return max((la.speed for la in self.layers), default=0.0)

    @property
    def calm(self) -> bool:
        return self.max_speed == 0.0

    def at(self, z: ArrayLike) -> FloatArray:
        """Wind vectors ``(k, 2)`` at heights ``z`` (local)."""
        zz = np.atleast_1d(np.asarray(z, dtype=float))
        vec = np.array([la.vector for la in self.layers], dtype=float).reshape(-1, 2)
        if vec.shape[0] == 1:
            return np.repeat(vec, zz.size, axis=0)
        floors = np.array([la.alt for la in self.layers[1:]])
        return vec[np.searchsorted(floors, zz, side="right")]

    def to_doc(self, alt_offset: float = 0.0) -> dict[str, Any]:
        """The scenario's ``wind`` object (heights back in the document's datum)."""
        if len(self.layers) == 1 and not math.isfinite(self.layers[0].alt):
            la = self.layers[0]
            return {"speed": la.speed, "from_deg": la.from_deg}
        return {"layers": [{"alt": la.alt + alt_offset, "speed": la.speed, "from_deg": la.from_deg}
                           for la in self.layers]}


def wind_vector(speed: float, from_deg: float) -> tuple[float, float]:
    """``(w_x, w_y)`` of a wind of ``speed`` blowing from ``from_deg`` (0 = from north, 90 = from east)."""
    a = math.radians(from_deg)
    return (-speed * math.sin(a), -speed * math.cos(a))


def _number(v: Any, name: str, lo: float, hi: float) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(float(v)):
        raise WindError(f"scenario field {name!r}: must be a finite number, got {v!r}")
    if not lo <= float(v) <= hi:
        raise WindError(f"scenario field {name!r}: must be in [{lo:g}, {hi:g}], got {float(v):g}")
    return float(v)


def _layer(doc: Any, name: str, alt_offset: float, with_alt: bool) -> WindLayer:
    keys = ("alt", "speed", "from_deg") if with_alt else ("speed", "from_deg")
    if not isinstance(doc, dict):
        raise WindError(f"scenario field {name!r}: must be an object with {', '.join(keys)}, got "
                        f"{type(doc).__name__}")
    unknown = sorted(set(doc) - set(keys))
    if unknown:
        raise WindError(f"scenario field '{name}.{unknown[0]}': unknown key; allowed keys are {', '.join(keys)}")
    missing = [k for k in keys if k not in doc]
    if missing:
        raise WindError(f"scenario field '{name}.{missing[0]}' is required")
    speed = _number(doc["speed"], f"{name}.speed", 0.0, MAX_WIND)
    from_deg = _number(doc["from_deg"], f"{name}.from_deg", -360.0, 360.0) % 360.0
    alt = _number(doc["alt"], f"{name}.alt", -1e6, 1e6) - alt_offset if with_alt else -math.inf
    return WindLayer(speed=speed, from_deg=from_deg, alt=alt)


def wind_from_doc(doc: Any, alt_offset: float = 0.0) -> Wind | None:
    """Validate a scenario's ``wind`` object (see the module doc); ``None`` stays ``None`` (no wind).

    Parameters
    ----------
    doc
        ``{"speed", "from_deg"}`` or ``{"layers": [{"alt", "speed", "from_deg"}, ...]}``.
    alt_offset
        Subtracted from each layer's ``alt`` (the document's datum to local ``z``).

    Raises
    ------
    WindError
        Not an object, unknown or missing keys, non-numbers, a speed outside ``[0, 100]`` m/s,
        layers not at distinct heights.
    """
    if doc is None:
        return None
    if isinstance(doc, dict) and "layers" in doc:
        if set(doc) != {"layers"}:
            raise WindError("scenario field 'wind': give either 'layers' or 'speed' and 'from_deg', not both")
        raw = doc["layers"]
        if not isinstance(raw, list) or not raw:
            raise WindError(f"scenario field 'wind.layers': must be a non-empty list, got {raw!r}")
        layers = sorted((_layer(la, f"wind.layers[{i}]", alt_offset, True) for i, la in enumerate(raw)),
                        key=lambda la: la.alt)
        if any(b.alt == a.alt for a, b in zip(layers, layers[1:], strict=False)):
            raise WindError("scenario field 'wind.layers': two layers start at the same 'alt'; give each its own")
        return Wind(tuple(layers))
    return Wind((_layer(doc, "wind", alt_offset, False),))


def ground_speed(airspeed: float, wind_xy: ArrayLike, direction: ArrayLike) -> FloatArray:
    """Ground speed along unit directions ``direction`` ``(k, 2|3)`` in winds ``wind_xy`` ``(k, 2)`` (Eq. 9.12a).

    Parameters
    ----------
    airspeed
        The airspeed ``v_a`` (m/s).
    wind_xy
        Wind vectors ``(k, 2)`` or one ``(2,)`` (m/s, east and north).
    direction
        Unit directions of the legs, horizontal ``(k, 2)`` or 3-D ``(k, 3)``.

    Returns
    -------
    ndarray
        ``(k,)`` ground speeds; ``nan`` where the leg cannot be flown (``|w × d| >= v_a`` or ``v_g <= 0``).

    Examples
    --------
    >>> float(ground_speed(10.0, [0.0, -4.0], [0.0, 1.0])[0])  # 4 m/s head wind
    6.0
    """
    d = np.atleast_2d(np.asarray(direction, dtype=float))
    w = np.zeros((d.shape[0], d.shape[1]))
    w[:, :2] = np.broadcast_to(np.asarray(wind_xy, dtype=float).reshape(-1, 2), (d.shape[0], 2))
    along = np.einsum("ij,ij->i", w, d)
    cross2 = np.maximum(np.einsum("ij,ij->i", w, w) - along**2, 0.0)
    disc = airspeed**2 - cross2
    vg = along + np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc > 0.0) & (vg > 0.0), vg, np.nan)


def leg_ground_speeds(path: ArrayLike, airspeed: float, wind: Wind | None) -> FloatArray:
    """Ground speed on each leg of a polyline ``(m, 3)``: ``nan`` on a leg that cannot be flown.

    Parameters
    ----------
    path
        The polyline ``(m, 3)``.
    airspeed
        The airspeed (m/s).
    wind
        The wind (``None``: calm; every leg's ground speed is then ``airspeed``).

    Returns
    -------
    ndarray
        ``(m - 1,)`` ground speeds (zero-length legs get ``airspeed``).
    """
    P = np.asarray(path, dtype=float)
    D = np.diff(P, axis=0)
    ell = np.linalg.norm(D, axis=1)
    if wind is None or wind.calm:
        return np.full(ell.size, float(airspeed))
    u = D / np.where(ell > 0, ell, 1.0)[:, None]
    vg = ground_speed(airspeed, wind.at(0.5 * (P[:-1, 2] + P[1:, 2])), u)
    return np.where(ell > 0, vg, float(airspeed))


def wind_reason(path: ArrayLike, airspeed: float, wind: Wind | None) -> str | None:
    """Why a polyline cannot be flown in the wind (the first such leg), or ``None`` when every leg can."""
    vg = leg_ground_speeds(path, airspeed, wind)
    bad = np.flatnonzero(~np.isfinite(vg))
    if wind is None or bad.size == 0:
        return None
    P = np.asarray(path, dtype=float)
    k = int(bad[0])
    d = P[k + 1] - P[k]
    heading = math.degrees(math.atan2(d[0], d[1])) % 360.0
    w = wind.at([0.5 * (P[k, 2] + P[k + 1, 2])])[0]
    return (f"wind: {bad.size} leg(s) cannot be flown at airspeed {airspeed:g} m/s, the first at "
            f"{np.round(P[k], 2).tolist()} heading {heading:.0f} deg in a wind of {math.hypot(*w):.3g} m/s "
            "(cross wind >= airspeed or blown backwards); raise cruise_speed or fly another day")


def max_ground_speed(airspeed: float, wind: Wind | None) -> float:
    """The largest ground speed in any heading, ``v_a + |w|`` over the layers: the speed bound of a trajectory.

    Parameters
    ----------
    airspeed
        The airspeed ``v_a`` (m/s).
    wind
        The wind (``None``: calm).

    Returns
    -------
    float
        ``v_a`` plus the strongest layer's speed.

    A fleet's separation proof (SPEC §9.9) bounds ``|d dist/dt|`` by the two vehicles' speeds; in a
    wind their ground speeds, at most this, are what moves them.
    """
    return float(airspeed) + (0.0 if wind is None else wind.max_speed)
