"""Planning scenarios: box, start, goal, terrain, clearance, threats, limits (SPEC §9.2).

A scenario is a JSON document with ``"version": 1``. :func:`scenario_from_dict`
validates it strictly: unknown keys, wrong types, a start or goal outside the box or
less than ``clearance`` above the terrain raise :class:`ScenarioError` naming the
field and by how much it is off.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import MissingDependencyError, PcaoaError
from .presets import preset_doc, preset_names, real_preset_names
from .terrain import BASE_KEYS, AnalyticTerrain, Peak, Terrain
from .vehicle import BAND_KEYS, DEFAULT_VEHICLE, Vehicle, VehicleError, band_endpoint_error, band_from_doc, band_to_doc

__all__ = [
    "Threat", "Limits", "Scenario", "ScenarioError", "scenario_from_dict", "load_scenario",
    "list_presets", "get_preset", "SCHEMA_VERSION",
]

SCHEMA_VERSION = 1

_TOP_KEYS = {"version", "name", "description", "bounds", "start", "goal", "terrain", "clearance", "threats",
             "limits", *BAND_KEYS}
_TERRAIN_KEYS = {"kind", "combine", "base", "peaks"}
_PEAK_KEYS = ("x", "y", "height", "sx", "sy")
_THREAT_KEYS = ("x", "y", "radius", "top")
_LIMIT_KEYS = ("max_climb_deg", "max_turn_deg")


class ScenarioError(PcaoaError, ValueError):
    """A scenario document or file is invalid; the message names the field and the fix."""


@dataclass(frozen=True)
class Threat:
    """A no-fly vertical cylinder centred at ``(x, y)``, from ``z = -inf`` up to ``top``."""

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
        Any :class:`~pcaoa.uav.terrain.Terrain`.
    clearance
        Required height above the terrain.
    threats
        No-fly cylinders.
    limits
        Climb / turn limits (``None`` = unlimited).
    geo
        Georeference of a DEM scenario (defined by :mod:`pcaoa.uav.dem`), else ``None``.
    description
        Free text.
    agl_max, alt_max
        The altitude band (SPEC §9.8): largest height above the terrain and absolute
        ceiling (local ``z``); ``None``: no limit.
    vehicle
        Flight limits and flight-model parameters (:mod:`pcaoa.uav.vehicle`).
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


# ------------------------------------------------------------------ validation
def _fail(field_name: str, message: str) -> ScenarioError:
    return ScenarioError(f"scenario field {field_name!r}: {message}")


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fail(name, f"must be a number, got {json.dumps(value) if _jsonable(value) else repr(value)}")
    v = float(value)
    if not math.isfinite(v):
        raise _fail(name, f"must be finite, got {value!r}")
    return v


def _jsonable(v: Any) -> bool:
    try:
        json.dumps(v)
        return True
    except (TypeError, ValueError):
        return False


def _object(value: Any, name: str, allowed: set[str] | tuple[str, ...], required: tuple[str, ...] = ()
            ) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise _fail(name, f"must be an object, got {type(value).__name__}")
    unknown = sorted(set(value) - set(allowed))
    if unknown:
        raise _fail(f"{name}.{unknown[0]}" if name else unknown[0],
                    f"unknown key; allowed keys are {', '.join(sorted(allowed))}")
    missing = [k for k in required if k not in value]
    if missing:
        raise _fail(f"{name}.{missing[0]}" if name else missing[0], "is required")
    return value


def _point(value: Any, name: str) -> NDArray[np.float64]:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise _fail(name, f"must be a list of 3 numbers [x, y, z], got {value!r}")
    return np.array([_number(v, f"{name}[{i}]") for i, v in enumerate(value)])


def _bounds(value: Any) -> NDArray[np.float64]:
    obj = _object(value, "bounds", ("x", "y", "z"), ("x", "y", "z"))
    rows = []
    for axis in "xyz":
        pair = obj[axis]
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise _fail(f"bounds.{axis}", f"must be a list [low, high], got {pair!r}")
        lo, hi = (_number(v, f"bounds.{axis}[{i}]") for i, v in enumerate(pair))
        if not lo < hi:
            raise _fail(f"bounds.{axis}", f"low must be < high, got [{lo:g}, {hi:g}]")
        rows.append((lo, hi))
    return np.array(rows)


def _analytic_terrain(value: Any) -> AnalyticTerrain:
    obj = _object(value, "terrain", _TERRAIN_KEYS, ("base",))
    combine = obj.get("combine", "sum")
    if combine not in ("sum", "max"):
        raise _fail("terrain.combine", f"must be 'sum' or 'max', got {combine!r}")
    base_obj = _object(obj["base"], "terrain.base", BASE_KEYS, BASE_KEYS)
    base = {k: _number(base_obj[k], f"terrain.base.{k}") for k in BASE_KEYS}
    peaks_in = obj.get("peaks", [])
    if not isinstance(peaks_in, list):
        raise _fail("terrain.peaks", f"must be a list of peak objects, got {type(peaks_in).__name__}")
    peaks = []
    for i, p in enumerate(peaks_in):
        name = f"terrain.peaks[{i}]"
        po = _object(p, name, _PEAK_KEYS, _PEAK_KEYS)
        vals = {k: _number(po[k], f"{name}.{k}") for k in _PEAK_KEYS}
        for k in ("sx", "sy"):
            if vals[k] <= 0:
                raise _fail(f"{name}.{k}", f"attenuation must be > 0, got {vals[k]:g}")
        peaks.append(Peak(**vals))
    return AnalyticTerrain(base, peaks, combine)


def _check_endpoint(name: str, p: NDArray[np.float64], bounds: NDArray[np.float64], terrain: Terrain,
                    clearance: float) -> None:
    for i, axis in enumerate("xyz"):
        lo, hi = bounds[i]
        if p[i] < lo:
            raise _fail(f"{name}[{i}]", f"{axis} = {p[i]:g} is {lo - p[i]:g} below the box ({axis} >= {lo:g})")
        if p[i] > hi:
            raise _fail(f"{name}[{i}]", f"{axis} = {p[i]:g} is {p[i] - hi:g} above the box ({axis} <= {hi:g})")
    ground = float(terrain.height(p[0], p[1]))
    need = ground + clearance
    if p[2] < need:
        raise _fail(f"{name}[2]", f"z = {p[2]:g} is {need - p[2]:.4g} too low: the terrain there is "
                                  f"{ground:.4g} and the clearance {clearance:g}, so z must be >= {need:.4g}")


def _is_geo(doc: dict[str, Any]) -> bool:
    terrain = doc.get("terrain")
    if isinstance(terrain, dict) and terrain.get("kind") == "dem":
        return True
    return any(isinstance(doc.get(k), dict) for k in ("start", "goal"))


def scenario_from_dict(doc: Any, base_dir: Path | str | None = None) -> Scenario:
    """Validate a scenario document and build the :class:`Scenario`.

    Parameters
    ----------
    doc
        The JSON document (SPEC §9.2).
    base_dir
        Directory relative paths in the document (a DEM file) are resolved against.

    Raises
    ------
    ScenarioError
        Naming the offending field and by how much it is off.

    Examples
    --------
    >>> from pcaoa.uav.presets import preset_doc
    >>> s = scenario_from_dict(preset_doc("paper"))
    >>> s.name, s.start.tolist()
    ('paper', [1.0, 1.0, 1.0])
    """
    if not isinstance(doc, dict):
        raise ScenarioError(f"a scenario must be a JSON object, got {type(doc).__name__}")
    if _is_geo(doc):
        try:
            from . import dem
        except ImportError as exc:
            raise MissingDependencyError(
                f"this scenario uses a DEM terrain or geographic points, which need pcaoa.uav.dem "
                f"(not importable: {exc}); install the geo extra: pip install pcaoa[geo]"
            ) from None
        return dem.scenario_from_geo_dict(doc, Path(base_dir or "."))  # type: ignore[no-any-return]
    _object(doc, "", _TOP_KEYS, ("version", "bounds", "start", "goal", "terrain"))
    if doc["version"] != SCHEMA_VERSION or isinstance(doc["version"], bool):
        raise _fail("version", f"must be {SCHEMA_VERSION} (this pcaoa reads schema version {SCHEMA_VERSION}), "
                               f"got {doc['version']!r}")
    name = doc.get("name", "scenario")
    if not isinstance(name, str) or not name:
        raise _fail("name", f"must be a non-empty string, got {name!r}")
    description = doc.get("description", "")
    if not isinstance(description, str):
        raise _fail("description", f"must be a string, got {type(description).__name__}")
    bounds = _bounds(doc["bounds"])
    kind = doc["terrain"].get("kind", "analytic") if isinstance(doc["terrain"], dict) else None
    if kind != "analytic":
        raise _fail("terrain.kind", f"must be 'analytic' or 'dem', got {kind!r}")
    terrain = _analytic_terrain(doc["terrain"])
    clearance = _number(doc.get("clearance", 0.0), "clearance")
    if clearance < 0:
        raise _fail("clearance", f"must be >= 0, got {clearance:g}")
    threats_in = doc.get("threats", [])
    if not isinstance(threats_in, list):
        raise _fail("threats", f"must be a list of threat objects, got {type(threats_in).__name__}")
    threats = []
    for i, t in enumerate(threats_in):
        tname = f"threats[{i}]"
        to = _object(t, tname, _THREAT_KEYS, _THREAT_KEYS)
        vals = {k: _number(to[k], f"{tname}.{k}") for k in _THREAT_KEYS}
        if vals["radius"] <= 0:
            raise _fail(f"{tname}.radius", f"must be > 0, got {vals['radius']:g}")
        threats.append(Threat(**vals))
    limits_in = _object(doc.get("limits", {}), "limits", _LIMIT_KEYS)
    lim: dict[str, float | None] = {}
    for k, top in (("max_climb_deg", 90.0), ("max_turn_deg", 180.0)):
        v = limits_in.get(k)
        if v is None:
            lim[k] = None
            continue
        fv = _number(v, f"limits.{k}")
        if not 0 < fv <= top:
            raise _fail(f"limits.{k}", f"must be in (0, {top:g}] degrees or null, got {fv:g}")
        lim[k] = fv
    start = _point(doc["start"], "start")
    goal = _point(doc["goal"], "goal")
    _check_endpoint("start", start, bounds, terrain, clearance)
    _check_endpoint("goal", goal, bounds, terrain, clearance)
    band = scenario_band(doc, clearance, {"start": start, "goal": goal}, terrain)
    for arr in (bounds, start, goal):
        arr.setflags(write=False)
    return Scenario(name=name, bounds=bounds, start=start, goal=goal, terrain=terrain, clearance=clearance,
                    threats=tuple(threats), limits=Limits(**lim), description=description, **band)


def scenario_band(doc: dict[str, Any], clearance: float, points: dict[str, NDArray[np.float64]], terrain: Terrain,
                  alt_offset: float = 0.0) -> dict[str, Any]:
    """``agl_max``, ``alt_max``, ``vehicle`` of a document, with start and goal checked against the band.

    Raises
    ------
    ScenarioError
        A bad field, or a start/goal outside the band (the message says by how much).
    """
    try:
        agl_max, alt_max, vehicle = band_from_doc(doc, clearance, alt_offset)
    except VehicleError as exc:
        raise ScenarioError(str(exc)) from None
    for key, p in points.items():
        why = band_endpoint_error(key, float(p[2]), float(terrain.height(p[0], p[1])), agl_max, alt_max)
        if why is not None:
            raise _fail(f"{key}[2]", why)
    return {"agl_max": agl_max, "alt_max": alt_max, "vehicle": vehicle}


# --------------------------------------------------------------------- loading
def list_presets() -> list[str]:
    """Names of the built-in scenarios, easiest first."""
    return preset_names()


def get_preset(name: str) -> Scenario:
    """The built-in scenario ``name`` (see :mod:`pcaoa.uav.presets`).

    Raises
    ------
    ScenarioError
        If there is no such preset (the message lists them).
    """
    try:
        doc = preset_doc(name)
    except KeyError:
        raise ScenarioError(
            f"unknown scenario preset {name!r}; presets are {', '.join([*list_presets(), *real_preset_names()])} "
            "(or pass a path to a scenario JSON file)"
        ) from None
    return scenario_from_dict(doc)


def load_scenario(name_or_path: str | Path | Scenario) -> Scenario:
    """A preset by name, or a scenario JSON file by path.

    Raises
    ------
    ScenarioError
        If the file is not valid JSON or not a valid scenario, or the name is unknown.
    """
    if isinstance(name_or_path, Scenario):
        return name_or_path
    text = str(name_or_path)
    path = Path(text)
    if isinstance(name_or_path, Path) or text.endswith(".json") or path.is_file():
        if not path.is_file():
            raise ScenarioError(f"scenario file {text!r} does not exist")
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except json.JSONDecodeError as exc:
            raise ScenarioError(f"{text}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})"
                                ) from None
        except UnicodeDecodeError:
            raise ScenarioError(f"{text}: not a UTF-8 text file") from None
        try:
            return scenario_from_dict(doc, path.parent)
        except ScenarioError as exc:
            raise ScenarioError(f"{text}: {exc}") from None
    return get_preset(text)
