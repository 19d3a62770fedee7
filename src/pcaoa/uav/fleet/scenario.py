"""Fleet scenarios: one shared world, several vehicles, a separation (SPEC §9.9).

A fleet document is a single-vehicle scenario document (SPEC §9.2) without the top-level
``start`` / ``goal`` and with two more keys::

    {"version": 1, "name": "crossing", "bounds": ..., "terrain": ..., "clearance": 0,
     "separation": 3.0,
     "fleet": [{"id": "e1", "start": [8, 22, 30], "goal": [84, 76, 30],
                "departure_s": 0.0, "cruise_speed": 10.0}, ...]}

Each vehicle's ``start`` / ``goal`` is read exactly as a single scenario's (a list ``[x, y, z]``,
or in a geographic scenario the same ``lat``/``lon`` objects): the shared part of the document is
validated by :func:`pcaoa.uav.scenario.scenario_from_dict` once per vehicle, with that vehicle's
endpoints, so a start inside the terrain or a threat fails with the single reader's message,
re-labelled with the vehicle's field (``fleet[3].start[2]: ...``). On top of that: 2 to 10,000
vehicles, ids unique non-empty strings, ``separation > 0``, two starts (and two goals) at least
``separation`` apart, ``departure_s`` in [0, 1e6] s, ``cruise_speed`` in (0, 1000], ids of at most 64
printable characters, and a deconfliction time grid of at most :data:`MAX_TIME_SAMPLES` instants. An
optional ``deconfliction`` object sets the limits of :class:`~pcaoa.uav.fleet.deconflict.DeconflictionLimits`
(``min_speed_ratio``, ``max_offset``, ``max_delay_s``, ``lateral``).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import ParameterError
from ..scenario import Scenario, ScenarioError, read_scenario_file, scenario_from_dict
from .deconflict import DeconflictionLimits
from .presets import MAX_VEHICLES

__all__ = ["Vehicle", "FleetScenario", "fleet_from_dict", "load_fleet", "is_fleet_doc", "fleet_doc_of",
           "DEFAULT_CRUISE_SPEED", "MIN_VEHICLES", "MAX_VEHICLES"]

#: cruise speed (scenario units per second) of a vehicle that gives none and whose scenario has none
DEFAULT_CRUISE_SPEED = 10.0
MIN_VEHICLES = 2
#: bounds of the timing fields: departures in [0, MAX_DEPARTURE_S] s, speeds in (0, MAX_CRUISE_SPEED]
MAX_DEPARTURE_S = 1e6
MAX_CRUISE_SPEED = 1000.0
#: most instants of the deconfliction's time grid (step margin x separation / fastest speed, margin 0.05):
#: a fleet that would need more (a separation tiny against the flights, departures days apart) is refused
MAX_TIME_SAMPLES = 5_000_000
#: longest vehicle id (ids become file names)
MAX_ID_LENGTH = 64
_FLEET_KEYS = ("fleet", "separation", "deconfliction")
_LIMIT_KEYS = ("min_speed_ratio", "max_offset", "max_delay_s", "lateral")
_VEHICLE_KEYS = ("id", "start", "goal", "departure_s", "cruise_speed")


@dataclass(frozen=True)
class Vehicle:
    """One vehicle of a fleet.

    Attributes
    ----------
    id
        Unique name (used in file names: ``plan-<id>.plan``).
    scenario
        The shared world with this vehicle's start and goal (a single :class:`Scenario`).
    departure_s
        Earliest departure time (seconds).
    cruise_speed
        Largest speed along the path (scenario units per second).
    """

    id: str
    scenario: Scenario
    departure_s: float
    cruise_speed: float

    @property
    def start(self) -> NDArray[np.float64]:
        return np.asarray(self.scenario.start, dtype=float)

    @property
    def goal(self) -> NDArray[np.float64]:
        return np.asarray(self.scenario.goal, dtype=float)


@dataclass(frozen=True)
class FleetScenario:
    """A fleet planning task: vehicles sharing one world, kept ``separation`` apart."""

    name: str
    vehicles: tuple[Vehicle, ...]
    separation: float
    doc: dict[str, Any]
    limits: DeconflictionLimits = field(default_factory=DeconflictionLimits)

    @property
    def world(self) -> Scenario:
        """The shared world (the first vehicle's scenario: terrain, box, threats, clearance)."""
        return self.vehicles[0].scenario

    def to_dict(self) -> dict[str, Any]:
        """The fleet document as loaded (a deep copy)."""
        return copy.deepcopy(self.doc)

    def vehicle(self, vid: str) -> Vehicle:
        for v in self.vehicles:
            if v.id == vid:
                return v
        raise KeyError(vid)


def _fail(field_name: str, message: str) -> ScenarioError:
    return ScenarioError(f"scenario field {field_name!r}: {message}")


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise _fail(name, f"must be a finite number, got {value!r}")
    return float(value)


def _bounded(value: Any, name: str, low: float, high: float, unit: str, *, low_open: bool) -> float:
    v = _number(value, name)
    if (v <= low if low_open else v < low) or v > high:
        raise _fail(name, f"must be in {'(' if low_open else '['}{low:g}, {high:g}] {unit}, got {v:g}")
    return v


def _check_id(vid: Any, name: str) -> None:
    if not isinstance(vid, str) or not vid or any(c in vid for c in '/\\:*?"<>| ') or not vid.isprintable() \
            or len(vid) > MAX_ID_LENGTH:
        raise _fail(f"{name}.id", f"must be a non-empty string of at most {MAX_ID_LENGTH} printable characters "
                                  f"without spaces, tabs, newlines or path characters (it names files), got {vid!r}")


def _check_time_grid(vehicles: list[Vehicle], separation: float) -> None:
    """Refuse timings whose deconfliction time grid could not be built (estimated from straight flights).

    The grid step is ``0.05 x separation / fastest speed`` over the departures and about three times the
    longest flight; the message names the field that makes it too long.
    """
    deps = [v.departure_s for v in vehicles]
    times = [float(np.linalg.norm(v.goal - v.start)) / v.cruise_speed for v in vehicles]
    fast = max(v.cruise_speed for v in vehicles)
    spread, flight = max(deps) - min(deps), 3.25 * max(times)
    n = (spread + flight) * fast / (0.05 * separation)
    if n <= MAX_TIME_SAMPLES:
        return
    if flight >= spread and fast / min(v.cruise_speed for v in vehicles) > 100:
        k = int(np.argmax(times))
        field_name, why = f"fleet[{k}].cruise_speed", (f"{vehicles[k].cruise_speed:g} is so slow against the "
                                                        f"fastest vehicle's {fast:g} that")
    elif spread > flight:
        k = int(np.argmax(deps))
        field_name, why = f"fleet[{k}].departure_s", f"departures spread over {spread:.3g} s are so far apart that"
    else:
        field_name, why = "separation", f"{separation:g} is so small against the flights that"
    raise _fail(field_name, f"{why} proving the separation would need a time grid of about {n:.3g} instants (at "
                f"most {MAX_TIME_SAMPLES:,}); raise the separation, bring the departures closer or the cruise "
                "speeds nearer each other")


def is_fleet_doc(doc: Any) -> bool:
    """Whether a JSON document is a fleet scenario (it has a ``fleet`` key)."""
    return isinstance(doc, dict) and "fleet" in doc


def _relabel(exc: ScenarioError, prefix: str) -> ScenarioError:
    """The single reader's message about ``start`` / ``goal``, naming the vehicle's field instead."""
    msg = str(exc)
    if "scenario field '" in msg:
        for key in ("start", "goal"):
            msg = msg.replace(f"scenario field '{key}", f"scenario field '{prefix}.{key}")
        return ScenarioError(msg)
    for key in ("start", "goal"):  # the geographic reader says "start is ... below terrain"
        if msg.startswith(key):
            return ScenarioError(f"scenario field '{prefix}.{key}': {msg}")
    return ScenarioError(f"{prefix}: {msg}")


def _check_threats(sc: Scenario, name: str) -> None:
    for key in ("start", "goal"):
        p = np.asarray(getattr(sc, key), dtype=float)
        for k, t in enumerate(sc.threats):
            d = float(np.hypot(p[0] - t.x, p[1] - t.y))
            if d < t.radius and p[2] < t.top:
                raise _fail(f"{name}.{key}", f"{p.tolist()} is inside threats[{k}] (horizontal distance {d:.4g} < "
                                             f"radius {t.radius:g}, z below its top {t.top:g}); move it out")


def fleet_from_dict(doc: Any, base_dir: Path | str | None = None) -> FleetScenario:
    """Validate a fleet document and build the :class:`FleetScenario`.

    Parameters
    ----------
    doc
        The JSON document (see the module docstring).
    base_dir
        Directory relative paths (a DEM file) are resolved against.

    Raises
    ------
    ScenarioError
        Naming the offending field (``fleet[i].start``, ``separation``, ...) and the fix.
    """
    if not isinstance(doc, dict):
        raise ScenarioError(f"a scenario must be a JSON object, got {type(doc).__name__}")
    if "fleet" not in doc:
        raise _fail("fleet", "is required in a fleet scenario (a list of vehicles)")
    for key in ("start", "goal"):
        if key in doc:
            raise _fail(key, f"a fleet scenario gives each vehicle's {key} in fleet[i].{key}; remove the "
                             f"top-level {key}")
    if "separation" not in doc:
        raise _fail("separation", "is required in a fleet scenario (smallest 3-D distance between vehicles)")
    separation = _bounded(doc["separation"], "separation", 0.0, 1e12, "scenario units", low_open=True)
    fleet = doc["fleet"]
    if not isinstance(fleet, list):
        raise _fail("fleet", f"must be a list of vehicle objects, got {type(fleet).__name__}")
    if not MIN_VEHICLES <= len(fleet) <= MAX_VEHICLES:
        raise _fail("fleet", f"must have {MIN_VEHICLES} to {MAX_VEHICLES} vehicles, got {len(fleet)}")
    shared = {k: copy.deepcopy(v) for k, v in doc.items() if k not in _FLEET_KEYS}
    vehicles: list[Vehicle] = []
    seen: dict[str, int] = {}
    for i, item in enumerate(fleet):
        name = f"fleet[{i}]"
        if not isinstance(item, dict):
            raise _fail(name, f"must be an object with {', '.join(_VEHICLE_KEYS)}, got {type(item).__name__}")
        unknown = sorted(set(item) - set(_VEHICLE_KEYS))
        if unknown:
            raise _fail(f"{name}.{unknown[0]}", f"unknown key; allowed keys are {', '.join(_VEHICLE_KEYS)}")
        for key in ("id", "start", "goal"):
            if key not in item:
                raise _fail(f"{name}.{key}", "is required")
        vid = item["id"]
        _check_id(vid, name)
        if vid in seen:
            raise _fail(f"{name}.id", f"duplicate id {vid!r} (also fleet[{seen[vid]}].id); ids must be unique")
        seen[vid] = i
        dep = _bounded(item.get("departure_s", 0.0), f"{name}.departure_s", 0.0, MAX_DEPARTURE_S, "s",
                       low_open=False)
        one = dict(shared, start=item["start"], goal=item["goal"])
        one["name"] = f"{doc.get('name', 'fleet')}-{vid}"
        try:
            sc = scenario_from_dict(one, base_dir)
        except ScenarioError as exc:
            raise _relabel(exc, name) from None
        _check_threats(sc, name)
        if "cruise_speed" in item:
            speed = _bounded(item["cruise_speed"], f"{name}.cruise_speed", 0.0, MAX_CRUISE_SPEED, "m/s",
                             low_open=True)
        else:
            speed = float(getattr(getattr(sc, "vehicle", None), "cruise_speed", None) or DEFAULT_CRUISE_SPEED)
        if float(np.linalg.norm(sc.goal - sc.start)) < separation:
            raise _fail(f"{name}.goal", f"is only {float(np.linalg.norm(sc.goal - sc.start)):.4g} from the "
                                       "vehicle's start; a flight must be longer than the separation")
        vehicles.append(Vehicle(id=vid, scenario=sc, departure_s=dep, cruise_speed=speed))
    b0 = np.asarray(vehicles[0].scenario.bounds, dtype=float)
    for i, v in enumerate(vehicles[1:], start=1):
        if not np.allclose(np.asarray(v.scenario.bounds, dtype=float), b0, rtol=0, atol=1e-9):
            raise _fail(f"fleet[{i}]", "its box differs from fleet[0]'s (a geographic box derived from each "
                                       "vehicle's own start and goal); give the shared 'bbox' explicitly")
    for key in ("start", "goal"):
        pts = np.array([getattr(v, key) for v in vehicles])
        close = _closest(pts, separation)
        if close is not None:
            i, j, dij = close
            raise _fail(f"fleet[{j}].{key}", f"is {dij:.4g} from fleet[{i}].{key} (vehicles "
                                           f"{vehicles[i].id!r} and {vehicles[j].id!r}), closer than the separation "
                                           f"{separation:g}; move one of them")
    _check_time_grid(vehicles, separation)
    name = doc.get("name", "fleet")
    return FleetScenario(name=str(name), vehicles=tuple(vehicles), separation=separation, doc=copy.deepcopy(doc),
                         limits=_limits(doc.get("deconfliction", {})))


def _closest(pts: NDArray[np.float64], separation: float) -> tuple[int, int, float] | None:
    """The closest pair ``(i, j, d)``, ``i < j``, of points closer than ``separation``, or ``None``."""
    from scipy.spatial import cKDTree

    pairs = cKDTree(pts).query_pairs(separation * (1 - 1e-12), output_type="ndarray")
    if not len(pairs):
        return None
    d = np.linalg.norm(pts[pairs[:, 0]] - pts[pairs[:, 1]], axis=1)
    k = int(np.lexsort((pairs[:, 0], pairs[:, 1], d))[0])
    i, j = sorted(int(v) for v in pairs[k])
    return i, j, float(d[k])


def _limits(obj: Any) -> DeconflictionLimits:
    if not isinstance(obj, dict):
        raise _fail("deconfliction", f"must be an object with keys among {', '.join(_LIMIT_KEYS)}")
    unknown = sorted(set(obj) - set(_LIMIT_KEYS))
    if unknown:
        raise _fail(f"deconfliction.{unknown[0]}", f"unknown key; allowed keys are {', '.join(_LIMIT_KEYS)}")
    vals: dict[str, Any] = {}
    for k, v in obj.items():
        if k == "lateral":
            if not isinstance(v, bool):
                raise _fail("deconfliction.lateral", f"must be true or false, got {v!r}")
            vals[k] = v
        else:
            vals[k] = None if v is None and k != "min_speed_ratio" else _number(v, f"deconfliction.{k}")
    try:
        return DeconflictionLimits(**vals)
    except ParameterError as exc:
        raise _fail("deconfliction", str(exc)) from None


def fleet_doc_of(name_or_path: str | Path) -> tuple[dict[str, Any], Path] | None:
    """The fleet document of a fleet preset name or fleet JSON file, or ``None`` if it is not a fleet."""
    from .presets import fleet_preset_doc, fleet_preset_names

    text = str(name_or_path)
    if text in fleet_preset_names():
        return fleet_preset_doc(text), Path(".")
    path = Path(text)
    if path.is_file() and path.suffix == ".json":
        try:
            doc = read_scenario_file(path)  # the scenario reader's strict JSON (huge numbers, deep nesting)
        except ScenarioError:
            return None  # the single reader reports it
        if is_fleet_doc(doc):
            return doc, path.parent
    return None


def load_fleet(name_or_path: str | Path | FleetScenario) -> FleetScenario:
    """A fleet preset by name or a fleet JSON file by path.

    Parameters
    ----------
    name_or_path : str, Path or FleetScenario
        A fleet preset name (see :func:`~pcaoa.uav.fleet.presets.fleet_preset_names`), the
        path of a ``.json`` fleet document (one with a ``fleet`` list; relative files it
        names are resolved against its folder), or a :class:`FleetScenario`, returned as is.

    Returns
    -------
    FleetScenario
        The validated fleet.

    Raises
    ------
    ScenarioError
        If it is neither, or the document is invalid.
    """
    if isinstance(name_or_path, FleetScenario):
        return name_or_path
    found = fleet_doc_of(name_or_path)
    if found is None:
        from .presets import fleet_preset_names

        raise ScenarioError(f"{str(name_or_path)!r} is not a fleet scenario: give a JSON file with a 'fleet' list "
                            f"or a fleet preset ({', '.join(fleet_preset_names())})")
    doc, base = found
    try:
        return fleet_from_dict(doc, base)
    except ScenarioError as exc:
        if Path(str(name_or_path)).is_file():
            raise ScenarioError(f"{name_or_path}: {exc}") from None
        raise
