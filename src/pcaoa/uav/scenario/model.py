"""The scenario model: :class:`Scenario`, :class:`Threat`, :class:`Limits` (SPEC §9.2).

These are plain frozen records; documents are turned into them (and checked) by
:mod:`pcaoa.uav.scenario.reader` only.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..safety.zones import NoFlyZone
from ..vehicle import DEFAULT_VEHICLE, Vehicle, band_to_doc
from ..world.terrain import Terrain

__all__ = ["Threat", "Limits", "Scenario", "SCHEMA_VERSION"]

SCHEMA_VERSION = 1


@dataclass(frozen=True)
class Threat:
    """A no-fly vertical cylinder centred at ``(x, y)``, from ``z = -inf`` up to ``top``.

    Attributes
    ----------
    x, y
        Centre of the cylinder's axis.
    radius
        Horizontal radius, > 0.
    top
        Height of the cylinder's top (required in scenario files).
    """

    x: float
    y: float
    radius: float
    top: float

    def to_dict(self) -> dict[str, float]:
        return {"x": self.x, "y": self.y, "radius": self.radius, "top": self.top}


@dataclass(frozen=True)
class Limits:
    """Flight limits: largest climb/descent angle, largest heading change per waypoint (degrees)."""

    max_climb_deg: float | None = None
    max_turn_deg: float | None = None

    def to_dict(self) -> dict[str, float | None]:
        return {"max_climb_deg": self.max_climb_deg, "max_turn_deg": self.max_turn_deg}


@dataclass(frozen=True)
class Scenario:
    """A path-planning task.

    Attributes
    ----------
    name
        Short name.
    bounds
        ``(3, 2)`` array ``[[xmin, xmax], [ymin, ymax], [zmin, zmax]]``.
    start, goal
        ``(3,)`` points inside the box, at least ``clearance`` above the terrain.
    terrain
        Any :class:`~pcaoa.uav.world.terrain.Terrain`.
    clearance
        Required height above the terrain.
    threats
        No-fly cylinders.
    limits
        Climb / turn limits (``None`` = unlimited).
    geo
        Georeference of a DEM scenario (defined by :mod:`pcaoa.uav.world.dem`), else ``None``.
    description
        Free text.
    agl_max, alt_max
        The altitude band (SPEC §9.8): largest height above the terrain and absolute
        ceiling (local ``z``); ``None``: no limit.
    vehicle
        Flight limits and flight-model parameters (:mod:`pcaoa.uav.vehicle`).
    no_fly
        No-fly zones (SPEC §9.11, :class:`~pcaoa.uav.safety.zones.NoFlyZone`), local ``z``.
    """

    name: str
    bounds: NDArray[np.float64]
    start: NDArray[np.float64]
    goal: NDArray[np.float64]
    terrain: Terrain
    clearance: float = 0.0
    threats: tuple[Threat, ...] = ()
    limits: Limits = field(default_factory=Limits)
    geo: Any = None
    description: str = ""
    agl_max: float | None = None
    alt_max: float | None = None
    vehicle: Vehicle = DEFAULT_VEHICLE
    no_fly: tuple[NoFlyZone, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """The scenario as a JSON document (SPEC §9.2, ``"version": 1``)."""
        b = np.asarray(self.bounds, dtype=float)
        doc: dict[str, Any] = {"version": SCHEMA_VERSION, "name": self.name}
        if self.description:
            doc["description"] = self.description
        doc.update({
            "bounds": {"x": b[0].tolist(), "y": b[1].tolist(), "z": b[2].tolist()},
            "start": np.asarray(self.start, dtype=float).tolist(),
            "goal": np.asarray(self.goal, dtype=float).tolist(),
            "terrain": self.terrain.to_dict(),
            "clearance": float(self.clearance),
            "threats": [t.to_dict() for t in self.threats],
            "limits": self.limits.to_dict(),
        })
        doc.update(band_to_doc(self.agl_max, self.alt_max, self.vehicle, getattr(self.geo, "alt0", 0.0)))
        if self.no_fly:
            doc["no_fly"] = [z.to_dict(getattr(self.geo, "alt0", 0.0)) for z in self.no_fly]
        if self.geo is not None and hasattr(self.geo, "to_dict"):
            doc["geo"] = self.geo.to_dict()
        return doc

    def to_json(self, **kw: Any) -> str:
        return json.dumps(self.to_dict(), **kw)

    @property
    def lower(self) -> NDArray[np.float64]:
        return np.asarray(self.bounds, dtype=float)[:, 0]

    @property
    def upper(self) -> NDArray[np.float64]:
        return np.asarray(self.bounds, dtype=float)[:, 1]
