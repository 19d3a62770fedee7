"""Mission file formats: one registry ``{name: extension, writer, options}`` (see :mod:`pcaoa.uav.export`)."""

from __future__ import annotations

import json
import math
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import RegistryError
from ...registries import Registry
from .mission import MAV_FRAME, SYNTHETIC_NOTE, ExportError, Mission, parse_formats

__all__ = ["ExportFormat", "FORMATS", "register_format", "render", "parse_formats", "mission_items", "end_items",
           "ellipsoidal_heights", "FIRMWARE", "VEHICLE_TYPES", "QGC_ALT_MODE"]

#: QGroundControl's AltitudeMode enum (Mixed 0, Relative 1, Absolute 2, CalcAboveTerrain 3, TerrainFrame 4)
QGC_ALT_MODE = {"amsl": 2, "relative": 1, "terrain": 4}
KML_ALT_MODE = {"amsl": "absolute", "relative": "absolute", "terrain": "relativeToGround"}
#: MAV_CMD values [2]
MAV_CMD = {"waypoint": 16, "loiter": 17, "rtl": 20, "land": 21, "takeoff": 22, "loiter_to_alt": 31, "delay": 93,
           "speed": 178}
MAV_FRAME_MISSION = 2
#: MAV_AUTOPILOT values and MAV_TYPE values accepted by name
FIRMWARE = {"generic": 0, "ardupilot": 3, "px4": 12}
VEHICLE_TYPES = {"fixed-wing": 1, "quadrotor": 2, "helicopter": 4, "hexarotor": 13, "octorotor": 14, "vtol": 20}
#: the height datum assumed for AMSL altitudes (SRTM's and most DEMs'): EGM96
AMSL_CRS = "EPSG:4326+5773"


@dataclass(frozen=True)
class ExportFormat:
    """A mission file format.

    Attributes
    ----------
    name
        Its name on the command line (``--format``, ``--export``).
    extension
        File extension, with the dot.
    writer
        ``writer(mission, **options) -> str``.
    options
        Names of the writer's own options (``render`` refuses others).
    description
        One line for help texts.
    """

    name: str
    extension: str
    writer: Callable[..., str]
    options: tuple[str, ...] = ()
    description: str = ""


#: the formats (the generic registry of kind ``"format"``: a read-only mapping ``name -> ExportFormat``)
FORMATS = Registry.of("format")


def register_format(fmt: ExportFormat) -> None:
    """Add a format to :data:`FORMATS` (refuses a second format of the same name).

    Parameters
    ----------
    fmt : ExportFormat
        The format; it is stored under ``fmt.name``, and from then on :func:`render`,
        :func:`parse_formats` (and so ``--format`` / ``--export``) accept that name.

    Raises
    ------
    ExportError
        The name ``fmt.name`` is already registered (as a format, an optimizer or a planner).
    """
    try:
        FORMATS.add(fmt.name, fmt)
    except RegistryError as exc:
        raise ExportError(str(exc)) from None


def render(mission: Mission, fmt: str, **options: Any) -> str:
    """Write a :class:`Mission` in the format ``fmt`` of :data:`FORMATS` (``options``: the format's own)."""
    if fmt not in FORMATS:
        raise ExportError(f"format {fmt!r} unknown: use one of {', '.join(FORMATS)}")
    spec = FORMATS[fmt]
    extra = sorted(set(options) - set(spec.options))
    if extra:
        raise ExportError(f"option(s) {extra} do not apply to the {fmt} format"
                          f"{' (it takes ' + ', '.join(spec.options) + ')' if spec.options else ''}")
    return spec.writer(mission, **options)


# ------------------------------------------------------------------ shared items


def _r(v: float, nd: int) -> float:
    return float(round(float(v), nd))


def _up(v: float) -> float:
    """An altitude rounded *up* to the millimetre (rounding never lowers a waypoint)."""
    return math.ceil(round(float(v) * 1000.0, 6)) / 1000.0


def mission_items(m: Mission) -> list[dict[str, Any]]:
    """The MAVLink items of a mission, in order: take-off, speed, waypoints 1.., end item.

    Each item: ``command``, ``frame``, ``params`` (param1..4, lat, lon, alt; ``None`` where
    the autopilot should keep its default) and ``nav`` (whether it has a position).

    A timed mission (a fleet vehicle's, :mod:`pcaoa.uav.export.fleet`: ``m.report["timing"]``
    with ``start_delay_s`` and one speed per leg in ``leg_speeds``) waits on the ground for
    ``start_delay_s`` before the take-off (``NAV_DELAY``, 93), sets its climb speed (``DO_CHANGE_SPEED``
    type 2) to ``climb_rate`` when the timing gives one, and has a ``DO_CHANGE_SPEED`` before every leg whose
    speed differs from the one before.
    """
    frame = MAV_FRAME[m.altitude]
    alt = m.alt
    timing = m.report.get("timing") or {}
    speeds = [float(v) for v in timing.get("leg_speeds", [])] or [float(m.cruise_speed)] * (m.local.shape[0] - 1)

    def speed(v: float) -> dict[str, Any]:  # param1 1 = ground speed, param3 -1 = throttle unchanged
        return {"command": MAV_CMD["speed"], "frame": MAV_FRAME_MISSION, "nav": False,
                "params": [1, _r(v, 3), -1, 0, 0, 0, 0]}

    items = []
    if "start_delay_s" in timing:  # on the ground before take-off; param1: seconds, param2..4 = -1: no time of day
        items.append({"command": MAV_CMD["delay"], "frame": MAV_FRAME_MISSION, "nav": False,
                      "params": [_r(timing["start_delay_s"], 3), -1, -1, -1, 0, 0, 0]})
    if "climb_rate" in timing:  # the take-off climbs at the rate its timing assumes (param1 2 = climb speed)
        items.append({"command": MAV_CMD["speed"], "frame": MAV_FRAME_MISSION, "nav": False,
                      "params": [2, _r(timing["climb_rate"], 3), -1, 0, 0, 0, 0]})
    items += [{"command": MAV_CMD["takeoff"], "frame": frame, "nav": True,
               "params": [0, 0, 0, None, _r(m.lat[0], 8), _r(m.lon[0], 8), _up(m.takeoff_alt)]}, speed(speeds[0])]
    for i in range(1, m.local.shape[0]):
        if i >= 2 and _r(speeds[i - 1], 3) != _r(speeds[i - 2], 3):
            items.append(speed(speeds[i - 1]))
        items.append({"command": MAV_CMD["waypoint"], "frame": frame, "nav": True,
                      "params": [0, 0, 0, None, _r(m.lat[i], 8), _r(m.lon[i], 8), _up(alt[i])]})
    return items + end_items(m)


def end_items(m: Mission) -> list[dict[str, Any]]:
    """The items after the last waypoint (see :func:`mission_items`).

    ``"rtl"``: a climb over the goal to the proven return altitude (a waypoint, when a climb is
    needed), then RETURN_TO_LAUNCH; ``"return"``: the planned return's waypoints, then LAND at
    home; ``"land"`` / ``"loiter"``: at the goal; ``"none"``: nothing.
    """
    frame = MAV_FRAME[m.altitude]
    lon, lat, amsl, ground = m.return_track()

    def nav(command: int, i: int, a: float) -> dict[str, Any]:
        return {"command": command, "frame": frame, "nav": True,
                "params": [0, 0, 0, None, _r(lat[i], 8), _r(lon[i], 8), _up(a)]}

    items: list[dict[str, Any]] = []
    if m.end in ("rtl", "return"):
        alt = m.to_mode(amsl, ground)
        n = (1 if lon.size and m.home_return is not None and m.home_return.climb > 1e-9 else 0) if m.end == "rtl" \
            else lon.size
        items += [nav(MAV_CMD["waypoint"], i, float(alt[i])) for i in range(n)]
    if m.end == "rtl":
        items.append({"command": MAV_CMD["rtl"], "frame": MAV_FRAME_MISSION, "nav": False, "params": [0] * 7})
    elif m.end == "return":
        lat, lon = np.array([m.home[0]]), np.array([m.home[1]])
        items.append(nav(MAV_CMD["land"], 0, float(m.to_mode(m.home[2], m.home[2]))))
    elif m.end == "loiter":
        items.extend(loiter_items(m, frame, float(m.alt[-1])))
    elif m.end == "land":
        a = float(m.to_mode(m.ground[-1], m.ground[-1]))
        items.append({"command": MAV_CMD[m.end], "frame": frame, "nav": True,
                      "params": [0, 0, 0, None, _r(m.lat[-1], 8), _r(m.lon[-1], 8), _up(a)]})
    return items


def loiter_items(m: Mission, frame: int, alt: float) -> list[dict[str, Any]]:
    """``NAV_LOITER_UNLIM`` (17) around the mission's proven loiter circle, after ``LOITER_TO_ALT`` (31) if it moves.

    The radius is signed as MAVLink defines it (param3 of 17, param2 of 31: positive clockwise,
    negative counter-clockwise). A loiter whose height differs from the goal's (``m.loiter["climb"]``)
    first spirals there with ``LOITER_TO_ALT``. Without a loiter circle (``m.loiter`` ``None``) the
    item loiters at the goal with the autopilot's default radius (param3 0).
    """
    lo = m.loiter
    if lo is None or not lo.get("radius"):
        return [{"command": MAV_CMD["loiter"], "frame": frame, "nav": True,
                 "params": [0, 0, 0, None, _r(m.lat[-1], 8), _r(m.lon[-1], 8), _up(alt)]}]
    lat, lon = _r(lo["lat"], 8), _r(lo["lon"], 8)
    radius = _r(float(lo["radius"]) if lo.get("clockwise") else -float(lo["radius"]), 2)
    top = _up(alt + float(lo.get("climb", 0.0)))
    out = []
    if abs(float(lo.get("climb", 0.0))) > 1e-9:
        out.append({"command": MAV_CMD["loiter_to_alt"], "frame": frame, "nav": True,
                    "params": [0, radius, 0, 0, lat, lon, top]})
    out.append({"command": MAV_CMD["loiter"], "frame": frame, "nav": True,
                "params": [0, 0, radius, None, lat, lon, top]})
    return out


def _notes(m: Mission) -> dict[str, Any]:
    out: dict[str, Any] = {"generator": "pcaoa", "terrain": "synthetic" if m.synthetic else "dem",
                           "waypoints": int(m.local.shape[0]), "inserted": m.report.get("inserted", 0),
                           "min_leg_clearance": m.report.get("min_leg_clearance"), "end": m.end}
    if m.synthetic:
        out["warning"] = SYNTHETIC_NOTE
    if m.report.get("timing"):
        out["timing"] = {k: v for k, v in m.report["timing"].items() if k != "leg_speeds"}
    ret = m.report.get("return")
    if ret:
        out["return"] = {k: ret.get(k) for k in _RETURN_NOTES if k in ret}
    return out


#: the keys of ``report["return"]`` repeated in the files' notes
_RETURN_NOTES = ("end", "safe", "return_alt_amsl", "rtl_alt_above_home", "clearance_lower_bound", "agl_excess",
                 "length_m", "time_s", "vertical_error", "reason")


# ------------------------------------------------------------------ writers


def _qgc_plan(m: Mission, *, firmware: str | int = "px4", vehicle: str | int = "quadrotor",
              hover_speed: float | None = None) -> str:
    fw = FIRMWARE.get(firmware, firmware) if isinstance(firmware, str) else int(firmware)
    vt = VEHICLE_TYPES.get(vehicle, vehicle) if isinstance(vehicle, str) else int(vehicle)
    if not isinstance(fw, int) or not isinstance(vt, int):
        raise ExportError(f"firmware must be one of {sorted(FIRMWARE)} (or a MAV_AUTOPILOT number) and vehicle one "
                          f"of {sorted(VEHICLE_TYPES)} (or a MAV_TYPE number)")
    mode = QGC_ALT_MODE[m.altitude]
    items = []
    for i, it in enumerate(mission_items(m)):
        d: dict[str, Any] = {"autoContinue": True, "command": it["command"], "doJumpId": i + 1,
                             "frame": it["frame"], "params": it["params"], "type": "SimpleItem"}
        if it["nav"]:
            d.update({"AMSLAltAboveTerrain": None, "Altitude": it["params"][6], "AltitudeMode": mode})
        items.append(dict(sorted(d.items())))
    fence = {
        "circles": [{"circle": {"center": [_r(c["center"][0], 8), _r(c["center"][1], 8)], "radius": _r(c["radius"], 3)},
                     "inclusion": False, "version": 1} for c in m.fence.get("circles", [])],
        "polygons": ([{"inclusion": True, "polygon": [[_r(a, 8), _r(b, 8)] for a, b in m.fence["polygon"]],
                       "version": 1}] if m.fence.get("polygon") else [])
        + [{"inclusion": False, "polygon": [[_r(a, 8), _r(b, 8)] for a, b in z["polygon"]], "version": 1}
           for z in m.fence.get("zones", [])],  # no-fly zones (SPEC 9.11): exclusion polygons
        "version": 2,
    }
    doc = {
        "fileType": "Plan",
        "geoFence": fence,
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": float(m.cruise_speed), "firmwareType": fw, "globalPlanAltitudeMode": mode,
            "hoverSpeed": float(m.cruise_speed if hover_speed is None else hover_speed), "items": items,
            "plannedHomePosition": [_r(m.home[0], 8), _r(m.home[1], 8), _r(m.home[2], 3)],  # the ground
            "vehicleType": vt, "version": 2,
        },
        "pcaoa": _notes(m),  # not read by QGroundControl, which ignores keys it does not know
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }
    return json.dumps(doc, indent=2) + "\n"


def _wpl(m: Mission) -> str:
    def row(i: int, cur: int, it: dict[str, Any]) -> str:
        p = [0.0 if v is None else float(v) for v in it["params"]]
        vals = [str(i), str(cur), str(it["frame"]), str(it["command"]), *(f"{v:g}" for v in p[:4]),
                f"{p[4]:.8f}", f"{p[5]:.8f}", f"{p[6]:.3f}", "1"]
        return "\t".join(vals)

    home = {"frame": 0, "command": MAV_CMD["waypoint"], "params": [0, 0, 0, 0, m.home[0], m.home[1], m.home[2]]}
    lines = ["QGC WPL 110", row(0, 1, home)]  # row 0: home (AMSL), as QGroundControl writes it
    lines += [row(i + 1, 0, it) for i, it in enumerate(mission_items(m))]
    return "\n".join(lines) + "\n"


def ellipsoidal_heights(lon: NDArray[np.float64], lat: NDArray[np.float64], amsl: NDArray[np.float64]
                        ) -> NDArray[np.float64] | None:
    """Heights above the WGS 84 ellipsoid of EGM96 (AMSL) heights, or ``None`` if pyproj has no geoid grid.

    Uses PROJ's EGM96 grid (``us_nga_egm96_15.tif``) when it is installed; without it PROJ
    would only offer a "ballpark" transformation that leaves heights unchanged, which
    this function refuses to pass off as ellipsoidal.
    """
    try:
        from pyproj.transformer import TransformerGroup
    except ImportError:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            group = TransformerGroup(AMSL_CRS, "EPSG:4979", always_xy=True)
        except Exception:  # noqa: BLE001 - any PROJ failure means: no usable geoid model
            return None
    good = [t for t in group.transformers if "ballpark" not in t.description.lower()]
    if not group.best_available or not good:
        return None
    _, _, h = good[0].transform(np.asarray(lon), np.asarray(lat), np.asarray(amsl))
    h = np.asarray(h, dtype=float)
    return h if np.all(np.isfinite(h)) else None


def _full_track(m: Mission) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                                      NDArray[np.float64], int]:
    """``lon, lat, amsl, ground`` of the flown polyline with the way home appended, and where the way home starts."""
    lon, lat, amsl = m.track()
    rlon, rlat, ramsl, rground = m.return_track()
    return (np.concatenate([lon, rlon]), np.concatenate([lat, rlat]), np.concatenate([amsl, ramsl]),
            np.concatenate([m.ground, rground]), int(lon.size))


def _geojson(m: Mission) -> str:
    lon, lat, amsl, ground, n_out = _full_track(m)
    ell = ellipsoidal_heights(lon, lat, amsl)
    if ell is not None:
        heights, ref = ell, "metres above the WGS 84 ellipsoid (RFC 7946), from AMSL via the EGM96 geoid"
    else:
        heights, ref = amsl, ("metres above mean sea level (the DEM's datum, EGM96 for SRTM), NOT above the WGS 84 "
                              "ellipsoid as RFC 7946 asks: pyproj has no geoid model here (install PROJ's "
                              "us_nga_egm96_15.tif grid to get ellipsoidal heights)")
    coords = [[_r(a, 8), _r(b, 8), _up(c)] for a, b, c in zip(lon, lat, heights, strict=True)]
    mode_alt = m.to_mode(amsl, ground)
    feature = {
        "type": "Feature",
        "bbox": [_r(lon.min(), 8), _r(lat.min(), 8), _r(heights.min(), 3),
                 _r(lon.max(), 8), _r(lat.max(), 8), _r(heights.max(), 3)],
        "geometry": {"type": "LineString", "coordinates": coords},
        "properties": {
            "name": m.name, "altitude_reference": ref, "ellipsoidal": ell is not None,
            "altitude_mode": m.altitude, "altitudes": [_up(a) for a in mode_alt],
            "home": [_r(m.home[1], 8), _r(m.home[0], 8), _r(m.home[2], 3)], **_notes(m),
            "return_from": n_out if lon.size > n_out else None,  # coordinates[return_from:]: the way home
        },
    }
    return json.dumps(feature, indent=2) + "\n"


def _kml(m: Mission) -> str:
    ns = "http://www.opengis.net/kml/2.2"
    ET.register_namespace("", ns)
    mode = KML_ALT_MODE[m.altitude]
    lon, lat, amsl = m.track()
    alt = amsl if mode == "absolute" else amsl - m.ground

    def q(tag: str) -> str:
        return f"{{{ns}}}{tag}"

    root = ET.Element(q("kml"))
    docu = ET.SubElement(root, q("Document"))
    ET.SubElement(docu, q("name")).text = m.name
    pm = ET.SubElement(docu, q("Placemark"))
    ET.SubElement(pm, q("name")).text = f"{m.name} path"
    note = "altitudes AMSL" if mode == "absolute" else "altitudes above ground"
    if m.altitude == "relative":
        note += " (KML has no relative-to-home mode)"
    text = (f"pcaoa mission: {m.local.shape[0]} waypoints, {note}, min leg clearance "
            f"{m.report.get('min_leg_clearance', float('nan')):.2f} m, end item {m.end}")
    ret = m.report.get("return")
    if ret:
        text += (f"; return {'proven safe' if ret['safe'] else 'NOT SAFE (forced)'} at "
                 f"{ret['return_alt_amsl']:.1f} m AMSL, {ret['length_m']:.0f} m, {ret['time_s']:.0f} s")
    if m.synthetic:
        text += f". WARNING: {SYNTHETIC_NOTE}"
    ET.SubElement(pm, q("description")).text = text
    ls = ET.SubElement(pm, q("LineString"))
    ET.SubElement(ls, q("extrude")).text = "0"
    ET.SubElement(ls, q("tessellate")).text = "0"
    ET.SubElement(ls, q("altitudeMode")).text = mode
    ET.SubElement(ls, q("coordinates")).text = " ".join(
        f"{lo:.8f},{la:.8f},{_up(a):.3f}" for lo, la, a in zip(lon, lat, alt, strict=True))
    _kml_return(m, docu, q, mode, lon, lat, alt)
    for label, i in (("start", 0), ("goal", -1)):
        p = ET.SubElement(docu, q("Placemark"))
        ET.SubElement(p, q("name")).text = label
        pt = ET.SubElement(p, q("Point"))
        ET.SubElement(pt, q("altitudeMode")).text = mode
        ET.SubElement(pt, q("coordinates")).text = f"{lon[i]:.8f},{lat[i]:.8f},{_up(alt[i]):.3f}"
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _kml_return(m: Mission, docu: ET.Element, q: Callable[[str], str], mode: str, lon: NDArray[np.float64],
               lat: NDArray[np.float64], alt: NDArray[np.float64]) -> None:
    """A second Placemark with the way home (from the goal), if the mission has one."""
    rlon, rlat, ramsl, rground = m.return_track()
    if rlon.size == 0:
        return
    ralt = ramsl if mode == "absolute" else ramsl - rground
    pm = ET.SubElement(docu, q("Placemark"))
    ET.SubElement(pm, q("name")).text = f"{m.name} return ({m.end})"
    ret = m.report.get("return") or {}
    ET.SubElement(pm, q("description")).text = (
        f"way home: {ret.get('end')}, return altitude {ret.get('return_alt_amsl', float('nan')):.1f} m AMSL, "
        f"proven clearance >= {ret.get('clearance_lower_bound', float('nan')):.1f} m, safe {ret.get('safe')}")
    ls = ET.SubElement(pm, q("LineString"))
    ET.SubElement(ls, q("altitudeMode")).text = mode
    pts = zip(np.concatenate([lon[-1:], rlon]), np.concatenate([lat[-1:], rlat]), np.concatenate([alt[-1:], ralt]),
              strict=True)
    ET.SubElement(ls, q("coordinates")).text = " ".join(f"{lo:.8f},{la:.8f},{_up(a):.3f}" for lo, la, a in pts)


for _fmt in (
    ExportFormat("qgc-plan", ".plan", _qgc_plan, ("firmware", "vehicle", "hover_speed"),
                 "QGroundControl plan (JSON): mission, geofence, rally points"),
    ExportFormat("wpl", ".waypoints", _wpl, (), "MAVLink QGC WPL 110 plain-text mission"),
    ExportFormat("geojson", ".geojson", _geojson, (), "RFC 7946 Feature with the flown LineString"),
    ExportFormat("kml", ".kml", _kml, (), "OGC KML 2.2 LineString"),
):
    register_format(_fmt)
