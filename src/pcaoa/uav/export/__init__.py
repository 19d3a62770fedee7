"""Mission export: QGroundControl ``.plan``, MAVLink ``QGC WPL 110``, GeoJSON, KML (SPEC §9.6).

A plan (a :class:`~pcaoa.uav.planner.Plan`, or its ``plan.json`` document read with
:func:`read_plan`) holds the dense smoothed path in the scenario's local frame.
:func:`build_mission` turns it into a mission an autopilot can fly:

1. **Georeference.** DEM scenarios carry their own (``Scenario.geo``). Analytic
   scenarios need an anchor ``origin=(lat, lon, alt)``: local ``x`` is east and ``y``
   north of it in **metres** (the analytic units are taken as metres) and
   AMSL = ``z + alt``. Such a terrain is made up: the CLI warns on stderr, and the
   ``.plan`` (key ``pcaoa``), GeoJSON (properties) and KML (description) say so; the
   WPL text format has no place for a note.
2. **Waypoints** follow the dense path at arc spacing ``<= spacing`` (default: the
   path length / 40), from the start to the goal. A spacing that would need more than
   :data:`MAX_MISSION_ITEMS` (65,535, MAVLink's limit) items is refused before any
   waypoint is made; :func:`preflight` refuses it before planning from the straight
   start-goal distance.
3. **Take-off** straight up from the start to the first waypoint's height
   (``max(z_start, z_1)``), then the waypoints, then the **way home** or an end item
   (``end``): ``"rtl"`` (default) climbs over the goal to a return altitude proven clear on
   the straight line home, then returns to launch; ``"return"`` flies a return path planned
   through the band as waypoints and lands at home; ``"land"`` or ``"loiter"`` at the goal;
   ``"none"``. A ``DO_CHANGE_SPEED`` item after the take-off sets the cruise speed (the
   scenario vehicle's, else 10 m/s). The way home is proven by :mod:`pcaoa.uav.export.home`
   (SPEC §9.10); one that is not proven, or whose climb leaves the band or the ceiling, is
   refused unless ``force`` (``report["return"]`` says why and names ``--end return``).
4. **Leg check.** The autopilot flies each leg as a straight line *in the altitude frame*
   (:mod:`pcaoa.uav.export.legs`: a 3-D line in AMSL / relative, a line of linearly varying
   height above ground in the terrain frame), the first from the take-off point. Every leg
   is *proven* (every point of the leg, not only samples at ``check_spacing``, default the
   plan's certification spacing, else 0.05) against terrain + clearance, threat cylinders and
   the altitude band (``agl_max``, ``alt_max``), and its steepest climb and the heading change
   at its end are checked against the scenario's limits. A leg that fails gets the
   dense-path vertex nearest its middle as an extra waypoint, until every leg passes.
   ``Mission.report["inserted"]`` says how many were added, ``report["legs_proven"]``
   whether every leg's proven bound is non-negative, ``report["legs"]`` gives per leg the
   lowest and highest height above ground and the steepest climb and descent (sampled, and
   proven bounds). A terrain-frame leg steeper than the climb limit (the terrain's slope)
   is refused unless ``force``.
5. **Geofence** (``.plan``): the scenario box as an inclusion polygon (clockwise, as
   QGroundControl documents it) and each threat cylinder as an exclusion circle, except
   cylinders the mission flies over above their top (a geofence is 2-D; those are listed
   in ``report["fence"]["skipped"]``).
6. **Altitude reference** ``altitude``: ``"amsl"`` (MAV_FRAME_GLOBAL, 0; default),
   ``"relative"`` to home (MAV_FRAME_GLOBAL_RELATIVE_ALT, 3; home = the ground under
   the start) or ``"terrain"`` above ground (MAV_FRAME_GLOBAL_TERRAIN_ALT, 10; the
   autopilot then uses its own terrain data, which may differ from the DEM; PX4 does
   not support this frame, ArduPilot does).

Formats (:data:`FORMATS`, one registry ``{name: ExportFormat(extension, writer,
options)}`` used by ``pcaoa plan --export`` and ``pcaoa export``): ``qgc-plan``
(options ``firmware``, ``vehicle``, ``hover_speed``), ``wpl`` (tab-separated
``QGC WPL 110``, home as row 0), ``geojson`` (an RFC 7946 Feature with the flown
``LineString`` of ``[lon, lat, h]``: ``h`` is the height above the WGS 84 ellipsoid
when pyproj has the EGM96 geoid grid, else the AMSL altitude, and the Feature's
``properties.altitude_reference`` says which), ``kml`` (``altitudeMode`` ``absolute``,
or ``relativeToGround`` for ``altitude="terrain"``; KML cannot express "relative to
home", so ``"relative"`` is written ``absolute``).

References
----------
.. [1] QGroundControl Developer Guide, "Plan File Format".
.. [2] MAVLink Developer Guide, "File Formats: Mission Plain-Text File Format";
   "MAV_CMD_NAV_WAYPOINT (16)", "MAV_CMD_NAV_TAKEOFF (22)", "MAV_CMD_NAV_RETURN_TO_LAUNCH (20)",
   "MAV_CMD_NAV_LAND (21)", "MAV_CMD_NAV_LOITER_UNLIM (17)", "MAV_CMD_DO_CHANGE_SPEED (178)", "MAV_FRAME".
.. [3] H. Butler et al., "The GeoJSON Format", RFC 7946, IETF, 2016.
.. [4] OGC 07-147r2, *OGC KML 2.2*, 2008.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .formats import FIRMWARE, FORMATS, VEHICLE_TYPES, ExportFormat, parse_formats, register_format, render
from .mission import (
    ALTITUDE_MODES,
    END_ITEMS,
    MAX_MISSION_ITEMS,
    SYNTHETIC_NOTE,
    ExportError,
    Mission,
    build_mission,
    preflight,
    read_plan,
)

if TYPE_CHECKING:
    from ..planner import Plan

__all__ = [
    "ExportError", "Mission", "ExportFormat", "FORMATS", "ALTITUDE_MODES", "END_ITEMS", "MAX_MISSION_ITEMS",
    "FIRMWARE", "VEHICLE_TYPES", "build_mission", "render", "export_plan", "export_files", "parse_formats",
    "register_format", "preflight", "read_plan", "split_options", "write_mission_files", "mission_section",
    "SECTION_KEYS",
]


def split_options(kw: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Split keyword arguments into :func:`build_mission`'s and the writers' options (any format's)."""
    writer_keys = {o for f in FORMATS.values() for o in f.options}
    return ({k: v for k, v in kw.items() if k not in writer_keys}, {k: v for k, v in kw.items() if k in writer_keys})


def _for(fmt: str, opts: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in opts.items() if k in FORMATS[fmt].options}


def export_plan(plan: Plan | Mapping[str, Any], fmt: str, **kw: Any) -> str:
    """Export a plan as the text of one mission file.

    Parameters
    ----------
    plan
        A :class:`~pcaoa.uav.planner.Plan` or a ``plan.json`` document.
    fmt
        A name of :data:`FORMATS`.
    **kw
        :func:`build_mission`'s keywords and the format's options (``firmware``, ``vehicle``,
        ``hover_speed`` for ``qgc-plan``).

    Returns
    -------
    str
        The file's text.
    """
    if fmt not in FORMATS:
        raise ExportError(f"format {fmt!r} unknown: use one of {', '.join(FORMATS)}")
    build, opts = split_options(kw)
    return render(build_mission(plan, **build), fmt, **_for(fmt, opts))


def export_files(plan: Plan | Mapping[str, Any], out_dir: str | Path, formats: str | list[str] | tuple[str, ...],
                 *, stem: str = "mission", report: dict[str, Any] | None = None, **kw: Any) -> list[Path]:
    """Write mission files for several formats into ``out_dir`` (the ``pcaoa plan --export`` hook).

    Parameters
    ----------
    plan
        A :class:`~pcaoa.uav.planner.Plan` or a ``plan.json`` document.
    out_dir
        Folder to write to (created if needed).
    formats
        Format names, a comma-separated string, or ``"all"``.
    stem
        File name stem: ``<stem>.plan``, ``<stem>.waypoints``, ``<stem>.geojson``, ``<stem>.kml``.
    report
        A dict that receives the mission's report (``Mission.report``), if given.
    **kw
        As for :func:`export_plan`; each format gets only its own options.

    Returns
    -------
    list of Path
        The files written, in the order of ``formats``.
    """
    build, opts = split_options(kw)
    mission = build_mission(plan, **build)
    if report is not None:
        report.update(mission.report)
    return write_mission_files(mission, out_dir, formats, stem=stem, **opts)


def write_mission_files(mission: Mission, out_dir: str | Path, formats: str | list[str] | tuple[str, ...], *,
                        stem: str = "mission", **opts: Any) -> list[Path]:
    """Write a built :class:`Mission` in several formats into ``out_dir`` (all rendered before any is written).

    Parameters
    ----------
    mission
        From :func:`build_mission`.
    out_dir
        Folder to write to (created if needed).
    formats
        Format names, a comma-separated string, or ``"all"``.
    stem
        File name stem.
    **opts
        The writers' options; each format gets only its own.

    Returns
    -------
    list of Path
        The files written, in the order of ``formats``.
    """
    names = parse_formats(formats)
    texts = [(f, render(mission, f, **_for(f, opts))) for f in names]  # render all before writing any
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for f, text in texts:
        p = out / f"{stem}{FORMATS[f].extension}"
        p.write_text(text, encoding="utf-8")
        paths.append(p)
    return paths


#: the keys of ``Mission.report`` copied into ``plan.json``'s ``mission`` section
SECTION_KEYS = ("altitude", "frame", "end", "waypoints", "waypoints_per_km", "inserted", "spacing", "check_spacing",
                "legs_proven", "legs_clear", "min_leg_clearance", "min_leg_margin", "max_leg_agl", "max_climb_deg",
                "max_descent_deg", "leg_extremes", "legs", "return", "warnings", "voids")


def mission_section(mission: Mission, *, georeferenced: bool = True) -> dict[str, Any]:
    """The ``plan.json`` ``mission`` section: the legs as flown and the way home.

    Parameters
    ----------
    mission
        From :func:`build_mission`.
    georeferenced
        ``False`` when the mission was built at a stand-in origin (an analytic scenario planned
        without ``--origin``): its AMSL altitudes are then local ``z`` (the section says so).

    Returns
    -------
    dict
        ``legs`` (one row per flown leg: ``agl_min``/``agl_max`` sampled, ``agl_min_bound``/
        ``agl_max_bound`` proven, ``climb_deg``/``descent_deg`` and their bounds, margins),
        ``leg_extremes``, ``return`` (:meth:`~pcaoa.uav.export.home.HomeReturn.to_dict`), and the
        waypoint counts and options.
    """
    out = {k: mission.report[k] for k in SECTION_KEYS if k in mission.report}
    if not georeferenced:
        out["warnings"] = [w for w in out.get("warnings", []) if w != SYNTHETIC_NOTE]
    out["altitudes"] = "amsl" if georeferenced else "local z (no --origin: AMSL = z + the origin's altitude)"
    return out
