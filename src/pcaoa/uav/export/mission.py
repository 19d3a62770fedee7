"""From a plan to a georeferenced, leg-checked mission (SPEC §9.6; see :mod:`pcaoa.uav.export`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...errors import PcaoaError
from ...registries import Registry
from ..plan_io import PlanFileError, check_endpoints, validate_plan
from ..safety.threats import threat_index_of
from ..safety.validity import validity_of
from ..safety.zones import zone_fences
from ..world.geo import Georef, enu_georef, parse_origin
from ._common import _TOL, MAX_MISSION_ITEMS, ExportError
from .checks import (
    DEFAULT_CRUISE_SPEED,
    _items_fit,
    _mission_speed,
    _positive,
    _relative_frame,
    _spacing_ok,
)
from .home import HomeReturn
from .loiter import loiter_of
from .waypoints import _home_return, _select_waypoints, refuse_legs

if TYPE_CHECKING:
    from ..planner import Plan
    from ..scenario import Scenario

__all__ = ["ExportError", "Mission", "build_mission", "preflight", "read_plan", "ALTITUDE_MODES", "END_ITEMS",
           "MAV_FRAME", "MAX_MISSION_ITEMS", "DEFAULT_LEGS", "SYNTHETIC_NOTE"]

ALTITUDE_MODES = ("amsl", "relative", "terrain")
#: MAV_FRAME of each altitude mode
MAV_FRAME = {"amsl": 0, "relative": 3, "terrain": 10}
#: what the vehicle does after the last waypoint: return to launch (proven, with a climb), fly a planned return
#: and land at home, land at the goal, loiter there, nothing
END_ITEMS = ("rtl", "return", "land", "loiter", "none")
DEFAULT_LEGS = 40
MAX_CHECK_SAMPLES = 2_000_000
SYNTHETIC_NOTE = ("synthetic terrain: this mission was planned over an analytic (made-up) terrain placed at --origin; "
                  "its altitudes do not refer to the real ground there")


@dataclass
class Mission:
    """A georeferenced waypoint list, start to goal, with its take-off and end item.

    Attributes
    ----------
    local
        ``(m, 3)`` waypoints in the scenario frame; ``local[0]`` is the start, ``local[-1]`` the goal.
    lon, lat
        Degrees (WGS 84) of ``local``.
    amsl
        Altitude above mean sea level (metres) of ``local``.
    ground
        Terrain height (AMSL) under each waypoint.
    home
        ``(lat, lon, amsl)`` of the ground under the start (the take-off point).
    altitude
        The altitude mode (``"amsl"``, ``"relative"``, ``"terrain"``).
    takeoff_z
        Local height the take-off climbs to above the start: the first waypoint's
        (``max(z_start, z_1)``); the leg from there to waypoint 1 is checked like the others.
    end
        ``"rtl"``, ``"land"``, ``"loiter"`` or ``"none"``.
    cruise_speed
        Speed written into the mission (m/s).
    fence
        ``{"polygon": [[lat, lon], ...] (clockwise), "circles": [{"center": [lat, lon], "radius": r}],
        "zones": [{"polygon": [[lat, lon], ...], "zone": name, "note": ...}], "skipped": [...]}``: the
        scenario box as the inclusion polygon, the threat cylinders the mission does not fly over as
        exclusion circles and the no-fly zones it does not fly over as exclusion polygons
        (:func:`pcaoa.uav.safety.zones.zone_fences`).
    synthetic
        The terrain is analytic (placed at an ``origin``), not real ground.
    report
        ``waypoints``, ``inserted``, ``min_leg_clearance``, ``min_leg_margin``,
        ``check_spacing``, ``legs_proven``, ``spacing``, ``length``, ``legs`` (one row per flown
        leg, :meth:`~pcaoa.uav.export.legs.FlownLegs.rows`), ``leg_extremes``, ``return``
        (:meth:`~pcaoa.uav.export.home.HomeReturn.to_dict`), ...
    home_return
        The proven way home of ``end="rtl"`` / ``"return"`` (:class:`~pcaoa.uav.export.home.HomeReturn`).
    return_local, return_ground
        ``(k, 3)`` local points of the way home after the goal (:meth:`return_track`) and the
        local terrain height under them.
    loiter
        With ``end="loiter"``: the proven loiter circle (:func:`~pcaoa.uav.export.loiter.loiter_of`).
    """

    local: NDArray[np.float64]
    lon: NDArray[np.float64]
    lat: NDArray[np.float64]
    amsl: NDArray[np.float64]
    ground: NDArray[np.float64]
    home: tuple[float, float, float]
    altitude: str
    name: str = "pcaoa mission"
    takeoff_z: float = math.nan
    end: str = "rtl"
    cruise_speed: float = DEFAULT_CRUISE_SPEED
    fence: dict[str, Any] = field(default_factory=dict)
    synthetic: bool = False
    geo: Georef | None = None
    report: dict[str, Any] = field(default_factory=dict)
    home_return: HomeReturn | None = None
    return_local: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    return_ground: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    loiter: dict[str, Any] | None = None  # end "loiter": the proven circle, georeferenced

    def to_mode(self, amsl: Any, ground: Any) -> NDArray[np.float64]:
        """AMSL altitudes (over ground AMSL ``ground``) in the mission's altitude mode."""
        a = np.asarray(amsl, dtype=float)
        if self.altitude == "amsl":
            return a
        if self.altitude == "relative":
            return a - self.home[2]
        return a - np.asarray(ground, dtype=float)

    @property
    def alt(self) -> NDArray[np.float64]:
        """Waypoint altitudes in the mission's altitude mode."""
        return self.to_mode(self.amsl, self.ground)

    @property
    def takeoff_amsl(self) -> float:
        return float(self.takeoff_z + (self.geo.alt0 if self.geo is not None else 0.0))

    @property
    def takeoff_alt(self) -> float:
        """The take-off altitude in the mission's altitude mode."""
        return float(self.to_mode(self.takeoff_amsl, self.ground[0]))

    def track(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``lon, lat, amsl`` of the flown polyline: the take-off point, then waypoints 1..m-1."""
        amsl = np.concatenate([[self.takeoff_amsl], self.amsl[1:]])
        return self.lon, self.lat, amsl

    def return_track(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                                    NDArray[np.float64]]:
        """``lon, lat, amsl, ground`` of the way home after the goal (empty without one).

        ``"rtl"``: the top of the climb over the goal, the point over home at the return
        altitude, the start; ``"return"``: the planned return's waypoints (the start last).
        """
        P = np.asarray(self.return_local, dtype=float).reshape(-1, 3)
        if P.shape[0] == 0 or self.geo is None:
            e = np.zeros(0)
            return e, e, e, e
        lon, lat = self.geo.to_lonlat(P[:, 0], P[:, 1])
        return (np.asarray(lon, float), np.asarray(lat, float), self.geo.amsl(P[:, 2]),
                self.geo.amsl(np.asarray(self.return_ground, dtype=float)))


# ------------------------------------------------------------------ inputs


def read_plan(path: str | Path) -> dict[str, Any]:
    """Read a ``plan.json`` written by ``pcaoa plan`` (or :meth:`Plan.to_dict`).

    Parameters
    ----------
    path : str or Path
        The ``plan.json`` file (UTF-8 JSON).

    Returns
    -------
    PlanDocument
        The plan document (:class:`pcaoa.uav.plandoc.PlanDocument`, a dict), its fields checked by
        :func:`pcaoa.uav.plan_io.read_plan_file` (the reader ``pcaoa view`` uses too) and its schema
        version; :func:`build_mission` checks the rest.

    Raises
    ------
    ExportError
        The file is not a regular UTF-8 file of at most 32 MiB, not JSON, or not a plan.
    """
    from ..plandoc import PlanDocument

    return PlanDocument.read(path, error=ExportError)


@dataclass
class _PlanParts:
    path: NDArray[np.float64]
    scenario: Any
    feasible: bool | None
    check_spacing: float | None
    name: str
    why: str


def _why_not(min_clearance: Any, terms: Any, reason: Any, scenario: Any = None) -> str:
    """Why a plan is not feasible, for the refusal: the proof's own reason first (the sampled numbers
    alone can all read as fine when only the proof, e.g. of the band's top, fails), then the sampled
    clearance beside what the proof needs, and only the terms that are violated (not every zero)."""
    try:
        sampled = f"min_clearance {float(min_clearance):.4g}"
    except (TypeError, ValueError):
        sampled = f"min_clearance {min_clearance}"
    need = getattr(scenario, "clearance", None)
    if isinstance(need, (int, float)):
        from .home import vertical_error_of

        ve = vertical_error_of(scenario)
        sampled += (f" (needs >= {need + ve:.4g}: clearance {need:g} + vertical_error {ve:g})" if ve
                    else f" (needs >= {need:g})")
    if isinstance(terms, Mapping):
        bad = [f"{k} {float(v):.4g}" for k, v in terms.items() if isinstance(v, (int, float)) and v > 0]
        sampled += f", violated terms: {', '.join(bad)}" if bad else ", no sampled term violated"
    return f"{reason}; {sampled}" if isinstance(reason, str) and reason else sampled


def _plan_parts(plan: Plan | Mapping[str, Any], scenario: Scenario | None, base_dir: Path | str | None
                ) -> _PlanParts:
    if isinstance(plan, Mapping):
        _checked_doc(plan)
        if scenario is None:
            doc = plan.get("scenario_doc")
            if not isinstance(doc, dict):
                raise ExportError("the plan has no scenario_doc (the full scenario); export a plan.json written "
                                  "by pcaoa plan")
            from ..scenario import scenario_from_dict  # the UAV core (lazy)

            scenario = scenario_from_dict(doc, base_dir)
        try:
            path = np.asarray(plan["path"], dtype=float)
        except (KeyError, TypeError, ValueError):
            raise ExportError("the plan has no dense path ('path': [[x, y, z], ...])") from None
        feasible = plan.get("feasible")
        _check_ends(path, scenario)
        spacing = (plan.get("problem") or {}).get("certification_spacing")
        name = str(plan.get("scenario") or getattr(scenario, "name", "pcaoa mission"))
        cert = plan.get("certification")
        why = _why_not(plan.get("min_clearance"), plan.get("terms"), cert.get("reason") if isinstance(cert, Mapping)
                       else None, scenario)
    elif hasattr(plan, "path") and hasattr(plan, "scenario"):
        scenario = plan.scenario if scenario is None else scenario
        path = np.asarray(plan.path, dtype=float)
        feasible, spacing = bool(plan.feasible), plan.problem.get("certification_spacing")
        cert = getattr(plan, "certification", None)
        name, why = str(scenario.name), _why_not(plan.min_clearance, plan.terms, getattr(cert, "reason", None),
                                               scenario)
    else:
        raise ExportError(f"a mission is made from a Plan or a plan.json document (a dict), got "
                          f"{type(plan).__name__}; pass pcaoa.uav.plan(...) or read_plan('plan.json')")
    if path.ndim != 2 or path.shape[1] != 3 or path.shape[0] < 2 or not np.all(np.isfinite(path)):
        raise ExportError(f"the plan's path must be finite [[x, y, z], ...] with >= 2 points, got shape {path.shape}")
    if spacing is not None and not (isinstance(spacing, int | float) and math.isfinite(spacing) and spacing > 0):
        spacing = None
    return _PlanParts(path, scenario, None if feasible is None else bool(feasible), spacing, name, why)


def _checked_doc(doc: Mapping[str, Any]) -> None:
    """The plan.json reader's field checks (also for documents passed in by a library caller)."""
    try:
        validate_plan(dict(doc))
    except PlanFileError as exc:
        raise ExportError(str(exc)) from None
    if "fleet" in doc:
        raise ExportError("this plan.json is a fleet plan: its missions (one per vehicle, plan-<id>.*) are written "
                          "by pcaoa plan -s FLEET --export FORMATS")


def _check_ends(path: NDArray[np.float64], scenario: Any) -> None:
    """A hand-cut or reversed path must not be exported: it must run from the scenario's start to its goal."""
    start, goal = getattr(scenario, "start", None), getattr(scenario, "goal", None)
    if start is None or goal is None or path.ndim != 2 or path.shape[0] < 2 or path.shape[1] != 3:
        return
    b = np.asarray(scenario.bounds, dtype=float)
    tol = 1e-6 * max(1.0, float(np.linalg.norm(b[:, 1] - b[:, 0])))
    try:
        check_endpoints(path, start, goal, tol=tol)
    except PlanFileError as exc:
        raise ExportError(str(exc)) from None


def _georef(scenario: Any, origin: Any) -> Georef:
    geo = getattr(scenario, "geo", None)
    if geo is not None:
        if origin is not None:
            raise ExportError("this scenario is already georeferenced (a DEM scenario); drop --origin")
        if not isinstance(geo, Georef):
            raise ExportError(f"scenario.geo is a {type(geo).__name__}, not a pcaoa.uav.world.geo.Georef")
        return geo
    if origin is None:
        raise ExportError(
            "this analytic scenario has no geographic position: give --origin LAT,LON,ALT "
            "(local x east and y north of it in metres, AMSL = z + ALT), e.g. --origin 46.5,7.25,1200"
        )
    try:
        return enu_georef(*parse_origin(origin))
    except PcaoaError as exc:
        raise ExportError(str(exc)) from None


def preflight(scenario: Scenario, formats: Any = None, *, origin: Any = None, spacing: float | None = None,
              altitude: str = "amsl", end: str = "rtl", cruise_speed: float | None = None, force: bool = False
              ) -> None:
    """Check export options against a scenario before any planning is done.

    Everything that can be refused without a plan is refused here: unknown or empty
    formats, an altitude mode or end item that does not exist, ``origin`` missing for an
    analytic scenario (or given for a georeferenced one), a non-positive cruise speed, a
    ``spacing`` so small that even the straight line from start to goal (a lower bound of
    any path's length) would exceed the mission item limit, and an unsafe return to launch.

    Parameters
    ----------
    scenario : Scenario
        The scenario that will be planned (its ``geo``, ``start`` and ``goal`` are read).
    formats : str or list of str, optional
        The export formats, as for :func:`~pcaoa.uav.export.formats.parse_formats`
        (names, a comma-separated string, or ``"all"``); ``None`` skips the check.
    origin : str or tuple of float, optional
        ``(lat, lon, alt)`` or ``"LAT,LON,ALT"`` (degrees, degrees, metres AMSL) anchoring
        an analytic scenario; required for one, refused for a georeferenced (DEM) scenario.
    spacing : float, optional
        Largest arc distance between waypoints (scenario units); must be positive and
        large enough for the start-to-goal distance to fit in :data:`MAX_MISSION_ITEMS`.
        ``None``: the export's default, not checked here.
    altitude : str, default "amsl"
        The altitude mode, one of :data:`ALTITUDE_MODES` (``"amsl"``, ``"relative"``,
        ``"terrain"``).
    end : str, default "rtl"
        The item after the last waypoint, one of :data:`END_ITEMS` (``"rtl"``, ``"land"``,
        ``"loiter"``, ``"none"``).
    cruise_speed : float, optional
        Speed to write into the mission (m/s); must be positive and finite. ``None``: the
        export's default (the scenario vehicle's), not checked here.
    force : bool, default False
        Without it, ``end="rtl"`` is refused here when the way home (a climb over the goal,
        then the straight line to the start, :func:`~pcaoa.uav.export.home.rtl_return`) cannot
        be proven or leaves the band: it does not depend on the plan.

    Raises
    ------
    ExportError
        The first option refused, with the fix in the message.
    """
    if formats is not None:
        parse_formats(formats)
    if altitude not in ALTITUDE_MODES:
        raise ExportError(f"altitude {altitude!r} unknown: use one of {', '.join(ALTITUDE_MODES)}")
    if end not in END_ITEMS:
        raise ExportError(f"end item {end!r} unknown: use one of {', '.join(END_ITEMS)}")
    if cruise_speed is not None:
        _positive(cruise_speed, "cruise speed")
    geo = _georef(scenario, origin)
    _mission_speed(scenario, cruise_speed, origin)  # the origin's altitude and the speed, before any planning
    if spacing is not None:
        s = _positive(spacing, "waypoint spacing")
        line = float(np.linalg.norm(np.asarray(scenario.goal) - np.asarray(scenario.start)))
        _spacing_ok(line * (2.0 if end == "return" else 1.0), s)  # a planned return is at least as long again
    if end == "rtl" and not force:  # the line home runs from the goal to the start: known before planning
        from .home import rtl_return

        ret = rtl_return(scenario, scenario.goal, scenario.start, spacing=0.05 * validity_of(scenario).scale,
                         alt0=geo.alt0)
        if not ret.safe:
            raise ExportError(ret.reason or "the return to launch is not proven safe; use --end return")


# ------------------------------------------------------------------ checks


def _band(scenario: Any) -> tuple[float | None, float | None]:
    return getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)


def _fence(scenario: Any, geo: Georef, poly: NDArray[np.float64]) -> dict[str, Any]:
    """Inclusion polygon from the box (clockwise: NW, NE, SE, SW), exclusion circles from the threats not flown over."""
    (x0, x1), (y0, y1) = np.asarray(scenario.bounds, dtype=float)[:2]
    cx, cy = np.array([x0, x1, x1, x0]), np.array([y1, y1, y0, y0])
    lon, lat = geo.to_lonlat(cx, cy)
    out: dict[str, Any] = {"polygon": [[float(a), float(b)] for a, b in zip(lat, lon, strict=True)],
                           "circles": [], "skipped": []}
    dist = threat_index_of(scenario).track_distance(poly)
    for i, t in enumerate(getattr(scenario, "threats", ()) or ()):
        near = float(dist[i])
        if near < t.radius:  # the mission flies over this cylinder (above its top): a 2-D fence would be breached
            out["skipped"].append({"threat": i, "reason": f"flown over above its top ({near:.1f} from the axis)"})
            continue
        tlon, tlat = geo.to_lonlat(t.x, t.y)
        out["circles"].append({"center": [float(tlat), float(tlon)], "radius": float(t.radius), "threat": i})
    out["zones"] = zone_fences(scenario, geo, poly, out["skipped"])
    return out


def parse_formats(formats: str | list[str] | tuple[str, ...]) -> list[str]:
    """Normalise ``"all"`` / ``"wpl,kml"`` / ``["wpl", "kml"]`` to a list of known format names."""
    known = Registry.of("format")  # the formats registered by pcaoa.uav.export.formats (imported on first use)
    items = formats.split(",") if isinstance(formats, str) else list(formats)
    names: list[str] = []
    for f in (str(x).strip() for x in items):
        if not f:
            continue
        for g in (known if f == "all" else [f]):
            if g not in known:
                raise ExportError(f"format {g!r} unknown: use one of {', '.join(known)} or all")
            if g not in names:
                names.append(g)
    if not names:
        raise ExportError(f"no export format given: use one of {', '.join(known)} or all")
    return names


# ------------------------------------------------------------------ building


def _path_length(path: NDArray[np.float64]) -> float:
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    if not length > 0:
        raise ExportError("the plan's path has zero length")
    return length


def _refuse_legs_in_frame(scenario: Any, bad: set[int], worst: dict[str, Any], leg_g: NDArray[np.float64], force: bool,
                          home_error: float) -> None:
    """:func:`~pcaoa.uav.export.waypoints.refuse_legs`, naming the relative frame's doubled error when it applies."""
    try:
        refuse_legs(scenario, bad, worst, leg_g, force)
    except ExportError as exc:
        if home_error:
            raise ExportError(f"{exc} (in the relative frame the DEM's vertical error at home, {home_error:g} m, "
                              "counts twice; --altitude amsl avoids that)") from None
        raise


def _add_voids(report: dict[str, Any], scenario: Any, poly: NDArray[np.float64]) -> None:
    """The DEM voids under the flown legs into the report, with their warning (proven on the filled surface only)."""
    from ..world.voids import void_statement, void_warning

    voids = void_statement(scenario.terrain, poly)
    if voids is not None:
        report["voids"] = voids
        report["warnings"].append(void_warning(voids))


def _add_return(report: dict[str, Any], home_return: HomeReturn | None, end: str, alt0: float,
                home_amsl: float) -> NDArray[np.float64]:
    """The way home into the report (with a warning if it is unsafe); returns its waypoints after the goal."""
    if home_return is None:
        return np.zeros((0, 3))
    report["return"] = home_return.to_dict(alt0, home_amsl)
    if not home_return.safe:
        report["warnings"].append(f"unsafe return (--force): {home_return.reason}")
    return home_return.path[1:] if end == "rtl" else home_return.waypoints


def build_mission(
    plan: Plan | Mapping[str, Any],
    *,
    altitude: str = "amsl",
    spacing: float | None = None,
    origin: Any = None,
    scenario: Scenario | None = None,
    check_spacing: float | None = None,
    force: bool = False,
    base_dir: Path | str | None = None,
    end: str = "rtl",
    cruise_speed: float | None = None,
    return_kw: Mapping[str, Any] | None = None,
) -> Mission:
    """Turn a plan into a georeferenced, leg-checked waypoint list.

    Parameters
    ----------
    plan
        A :class:`~pcaoa.uav.planner.Plan`, or a ``plan.json`` document (:func:`read_plan`;
        needs ``path``, and ``scenario_doc`` unless ``scenario`` is given).
    altitude
        ``"amsl"`` (default), ``"relative"`` (to home) or ``"terrain"`` (above ground).
    spacing
        Largest arc distance between waypoints along the path (scenario units;
        default: path length / 40). Refused, before any waypoint is made, if the
        mission would exceed :data:`MAX_MISSION_ITEMS`.
    origin
        ``(lat, lon, alt)`` or ``"LAT,LON,ALT"`` anchoring an analytic scenario.
    scenario
        The scenario (default: the plan's).
    check_spacing
        Sample spacing of the leg check (default: the plan's certification spacing, else
        0.05; coarsened so that at most two million points are checked).
    force
        Export even if the plan or a leg is not clear (the report says so).
    base_dir
        Folder a relative DEM path in the scenario is resolved against.
    end
        The item after the last waypoint: ``"rtl"`` (default), ``"land"`` (at the goal),
        ``"loiter"`` (unlimited, at the goal) or ``"none"``.
    cruise_speed
        Speed written into the mission (default: the scenario vehicle's, else 10 m/s).
    return_kw
        ``end="return"``: keywords of :func:`~pcaoa.uav.export.home.planned_return` (``algorithm``,
        ``seed``, the planner's options).

    Returns
    -------
    Mission

    Raises
    ------
    ExportError
        No georeference for an analytic scenario, an infeasible plan or leg (without
        ``force``), bad options, too many waypoints.
    """
    if altitude not in ALTITUDE_MODES:
        raise ExportError(f"altitude {altitude!r} unknown: use one of {', '.join(ALTITUDE_MODES)}")
    if end not in END_ITEMS:
        raise ExportError(f"end item {end!r} unknown: use one of {', '.join(END_ITEMS)}")
    parts = _plan_parts(plan, scenario, base_dir)
    scenario, path = parts.scenario, parts.path
    geo = _georef(scenario, origin)
    speed = _mission_speed(scenario, cruise_speed, origin)
    if parts.feasible is False and not force:
        raise ExportError(f"the plan is not certified feasible ({parts.why}); re-plan, or export anyway with --force")
    scenario, home_error = _relative_frame(scenario, altitude)
    length = _path_length(path)
    spacing = length / DEFAULT_LEGS if spacing is None else _positive(spacing, "waypoint spacing")
    _spacing_ok(length, spacing)
    h = _positive(check_spacing if check_spacing is not None else (parts.check_spacing or 0.05), "check spacing")
    h = max(h, length / MAX_CHECK_SAMPLES)
    wp, poly, bad, worst, inserted = _select_waypoints(scenario, path, spacing, h, altitude, takeoff=True)
    leg_g = worst.pop("leg_g")
    flown = worst.pop("flown")
    _refuse_legs_in_frame(scenario, bad, worst, leg_g, force, home_error)
    home_return = None
    if end in ("rtl", "return"):
        home_return = _home_return(scenario, end, wp, poly, spacing, h, altitude, force, geo.alt0, return_kw)
    point_g = validity_of(scenario).margins(wp)
    ground_local = np.asarray(scenario.terrain.height(wp[:, 0], wp[:, 1]), dtype=float)
    lon, lat = geo.to_lonlat(wp[:, 0], wp[:, 1])
    home = (float(lat[0]), float(lon[0]), float(geo.amsl(ground_local[0])))
    synthetic = getattr(scenario, "geo", None) is None
    report: dict[str, Any] = {
        "waypoints": int(wp.shape[0]), "inserted": int(inserted), "spacing": float(spacing),
        "waypoints_per_km": float(wp.shape[0]) / (length / 1000.0) if length > 0 else None,  # as exported
        "length": length, "check_spacing": float(h), "min_waypoint_margin": float(point_g.min()),
        "min_leg_margin": float(np.min(leg_g)), **worst, "takeoff_z": float(poly[0, 2]),
        "legs_proven": bool(worst["min_leg_proven"] >= -_TOL),
        "legs_clear": not bad and not worst["tight_turns"] and not worst["steep_legs"],
        "altitude": altitude, "frame": MAV_FRAME[altitude], "clearance": float(scenario.clearance),
        "vertical_error": float(getattr(scenario.terrain, "vertical_error", 0.0)) - home_error,  # SPEC 9.10
        "home_error": home_error,  # added once more in the relative frame (_relative_frame)
        "agl_max": _band(scenario)[0], "alt_max": _band(scenario)[1], "end": end, "cruise_speed": speed,
        "terrain": "synthetic" if synthetic else "dem", "georef": geo.to_dict(),
        "warnings": [SYNTHETIC_NOTE] if synthetic else [],
    }
    _add_voids(report, scenario, poly)
    report["legs"] = flown.rows()
    report["leg_extremes"] = flown.summary()
    fence = _fence(scenario, geo, poly if home_return is None else np.vstack([poly, home_return.path]))
    report["fence"] = {"circles": len(fence["circles"]), "zones": len(fence["zones"]), "skipped": fence["skipped"]}
    ret_local = _add_return(report, home_return, end, geo.alt0, home[2])
    _items_fit(wp.shape[0], ret_local.shape[0], spacing)
    loiter = loiter_of(plan, scenario, path, geo, force) if end == "loiter" else None
    if loiter is not None:
        report["loiter"] = loiter
    return Mission(local=wp, lon=np.asarray(lon, float), lat=np.asarray(lat, float), amsl=geo.amsl(wp[:, 2]),
                   ground=geo.amsl(ground_local), home=home, altitude=altitude, name=parts.name,
                   takeoff_z=float(poly[0, 2]), end=end, cruise_speed=speed, fence=fence, synthetic=synthetic,
                   geo=geo, report=report, home_return=home_return, return_local=ret_local,
                   return_ground=np.asarray(scenario.terrain.height(ret_local[:, 0], ret_local[:, 1]), dtype=float),
                   loiter=loiter)
