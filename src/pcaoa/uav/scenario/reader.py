"""One reader for every kind of scenario document (SPEC §9.2, §9.6).

:func:`scenario_from_dict` reads analytic scenarios (Eq. 1-2 terrain, ``[x, y, z]``
points) and DEM scenarios (a terrain file, points in the local metric frame or in
latitude/longitude) through the same typed field layer
(:mod:`pcaoa.uav.scenario.fields`) and the same checks:

* the document: ``version`` 1 (required), only known keys at every level, ``name`` a
  non-empty string, numbers finite, of magnitude <= ``MAX_MAGNITUDE`` and never
  strings or booleans, vectors of exactly the right length;
* the world: a box at least ``MIN_BOX_WIDTH`` wide on every axis, peak widths that a
  path sampling can see (:func:`_peak_width`), threats with a radius > 0;
* the mission: start and goal inside the box, at least ``clearance`` above the
  terrain, outside every threat cylinder and every no-fly zone (named), and distinct;
* ``no_fly`` (SPEC §9.11): ``[{"name", "polygon": [[x, y], ...], "floor", "ceiling",
  "active": [t0, t1]}]``, ``polygon_lonlat`` ``[[lon, lat], ...]`` instead in DEM scenarios
  (``floor``/``ceiling`` AMSL there, local ``z`` in analytic ones; ``null``: ground / no top).

Every failure raises :class:`~pcaoa.errors.ScenarioError` naming the field and the fix.
DEM-specific parts (terrain file, geographic points, ``bbox``) are in
:mod:`pcaoa.uav.scenario.geographic`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import ScenarioError
from ..safety.threats import ThreatIndex
from ..safety.zones import NoFlyZone, check_polygon, zone_containing
from ..vehicle import BAND_KEYS, band_endpoint_error, band_from_doc
from ..world.terrain import BASE_KEYS, AnalyticTerrain, Peak, Terrain
from . import geographic
from .fields import MIN_BOX_WIDTH, Field, Obj, check_depth, read_bounds, show
from .model import SCHEMA_VERSION, Limits, Scenario, Threat

__all__ = ["scenario_from_dict", "terrain_from_dict", "check_outside_zones", "MIN_BOX_WIDTH", "MIN_PEAK_WIDTH_RATIO"]

#: a peak's ``sx``/``sy`` must be at least this fraction of the scene's horizontal scale
MIN_PEAK_WIDTH_RATIO = 1e-6

_COMMON_KEYS = ("version", "name", "description", "bounds", "start", "goal", "terrain", "clearance", "threats",
                "limits", "no_fly", *BAND_KEYS)
_ZONE_KEYS = ("name", "polygon", "polygon_lonlat", "floor", "ceiling", "active")
_ANALYTIC_KEYS = _COMMON_KEYS
_DEM_KEYS = (*_COMMON_KEYS, "bbox", "z_margin", "geo")
_TERRAIN_KEYS = ("kind", "combine", "base", "peaks")
_PEAK_KEYS = ("x", "y", "height", "sx", "sy")
_LIMITS = (("max_climb_deg", 90.0), ("max_turn_deg", 180.0))


def _kind(doc: Mapping[str, Any]) -> str:
    terrain = doc.get("terrain")
    if isinstance(terrain, Mapping) and "kind" in terrain:
        return Field(terrain["kind"], "terrain.kind").string(choices=("analytic", "dem"))
    return "analytic"


def scenario_from_dict(doc: Any, base_dir: Path | str | None = None) -> Scenario:
    """Validate a scenario document (any kind) and build the :class:`Scenario`.

    Parameters
    ----------
    doc
        The JSON document (SPEC §9.2): ``terrain.kind`` ``"analytic"`` (default) or
        ``"dem"`` (SPEC §9.6, see :mod:`pcaoa.uav.scenario.geographic`).
    base_dir
        Directory relative paths in the document (a DEM file) are resolved against.

    Raises
    ------
    ScenarioError
        Naming the offending field and the fix (:class:`~pcaoa.uav.world.dem.DEMError`, a
        subclass, when a DEM file cannot be used).

    Examples
    --------
    >>> from pcaoa.uav.presets import preset_doc
    >>> s = scenario_from_dict(preset_doc("paper"))
    >>> s.name, s.start.tolist()
    ('paper', [1.0, 1.0, 1.0])
    """
    check_depth(doc)
    root = Field(doc, "")
    if not root.is_object():
        raise ScenarioError(f"a scenario must be a JSON object {{...}}, got {show(doc)}")
    kind = _kind(doc)
    top = root.obj(_DEM_KEYS if kind == "dem" else _ANALYTIC_KEYS, ("version", "start", "goal", "terrain"))
    version = top["version"]
    if version.value != SCHEMA_VERSION or isinstance(version.value, bool):
        raise version.fail(f"must be {SCHEMA_VERSION} (this pcaoa reads schema version {SCHEMA_VERSION}), "
                           f"got {show(version.value)}")
    description = top.string("description", "")
    clearance = top.number("clearance", 0.0, low=0.0)
    limits = _limits(top)
    if kind == "dem":
        world = geographic.read_world(top, clearance, base_dir)  # alt_max is AMSL there
        name = top.string("name", _dem_name(world.terrain.spec.get("path", "dem")), nonempty=True)
        bounds, terrain, start, goal, geo = world.bounds, world.terrain, world.start, world.goal, world.geo
        threats = _threats(top, geographic.THREAT_KEYS, lambda t: geographic.threat_center(t, world.geo))
        top_offset = world.geo.alt0
    else:
        if not top.has("bounds"):
            raise top["bounds"].fail("is required for an analytic scenario")
        name = top.string("name", "scenario", nonempty=True)
        start, goal = (_local_point(top[k]) for k in ("start", "goal"))
        bounds = read_bounds(top["bounds"])
        terrain = _analytic_terrain(top["terrain"], bounds)
        geo = None
        threats = _threats(top, ("x", "y", "radius", "top"), _local_center)
        top_offset = 0.0
    threats = tuple(Threat(x=t.x, y=t.y, radius=t.radius, top=t.top - top_offset) for t in threats)
    ve = float(getattr(terrain, "vertical_error", 0.0))  # SPEC 9.10: what the proof will require of the ends
    agl = doc.get("agl_max")
    if ve and isinstance(agl, int | float) and not isinstance(agl, bool) and agl - ve <= clearance + ve:
        raise top["terrain"].fail(f"vertical_error {ve:g} leaves no altitude band: the proof needs clearance + "
                                  f"vertical_error < agl_max - vertical_error ({clearance + ve:g} >= "
                                  f"{agl - ve:g}); widen the band or give the DEM's error at a lower "
                                  "confidence")
    no_fly = _no_fly(top, geo, top_offset)  # SPEC 9.11
    for key, p in (("start", start), ("goal", goal)):
        check_endpoint(top[key], p, bounds, terrain, clearance + ve, threats)
        check_outside_zones(top[key], p, no_fly)
    _check_distinct(top, start, goal, bounds)
    agl_max, alt_max, vehicle = band_from_doc(doc, clearance, top_offset)  # SPEC 9.8
    for key, p in (("start", start), ("goal", goal)):
        why = band_endpoint_error(key, float(p[2]), float(terrain.height(p[0], p[1])),
                                  None if agl_max is None else agl_max - ve, alt_max)
        if why is not None:
            raise Field(None, f"{key}[2]").fail(why)
    for arr in (bounds, start, goal):
        arr.setflags(write=False)
    return Scenario(name=name, bounds=bounds, start=start, goal=goal, terrain=terrain, clearance=clearance,
                    threats=threats, limits=limits, geo=geo, description=description, agl_max=agl_max,
                    alt_max=alt_max, vehicle=vehicle, no_fly=no_fly)


# ------------------------------------------------------------------- parts
def _peak_width(f: Field, centre: float, lo: float, hi: float) -> float:
    w = f.number(low=0.0, low_open=True)
    scale = max(abs(centre), abs(lo), abs(hi), hi - lo)
    need = MIN_PEAK_WIDTH_RATIO * scale
    if w < need:
        raise f.fail(f"{w:g} is absurdly narrow: a peak narrower than {MIN_PEAK_WIDTH_RATIO:g} x the scene's "
                     f"scale ({scale:g}) is invisible to any path sampling and breaks the cost's arithmetic; "
                     f"use a width >= {need:.3g}")
    return w


def _analytic_terrain(f: Field, bounds: NDArray[np.float64] | None) -> AnalyticTerrain:
    obj = f.obj(_TERRAIN_KEYS, ("base",))
    combine = obj.string("combine", "sum", choices=("sum", "max"))
    base_obj = obj["base"].obj(BASE_KEYS, BASE_KEYS)
    base = {k: base_obj.number(k) for k in BASE_KEYS}
    peaks = []
    for pf in obj["peaks"].items() if obj.has("peaks") else []:
        po = pf.obj(_PEAK_KEYS, _PEAK_KEYS)
        x, y, height = po.number("x"), po.number("y"), po.number("height")
        if bounds is None:
            sx, sy = po.number("sx", low=0.0, low_open=True), po.number("sy", low=0.0, low_open=True)
        else:
            sx = _peak_width(po["sx"], x, *bounds[0])
            sy = _peak_width(po["sy"], y, *bounds[1])
        peaks.append(Peak(x=x, y=y, height=height, sx=sx, sy=sy))
    return AnalyticTerrain(base, peaks, combine)  # type: ignore[arg-type]


def terrain_from_dict(spec: Any, base_dir: Path | str | None = None) -> Terrain:
    """Build a terrain from a scenario file's ``"terrain"`` object (analytic or DEM).

    Parameters
    ----------
    spec
        ``{"kind": "analytic", "base": {...}, "peaks": [...]}`` or
        ``{"kind": "dem", "path": ..., "fill": ..., "crs": ..., "resolution": ...}``.
    base_dir
        Folder a relative DEM path is resolved against (default: the working directory).

    Raises
    ------
    ScenarioError
        A malformed object (the field named), or a DEM file that cannot be used.
    """
    check_depth(spec)
    f = Field(spec, "terrain")
    kind = _kind({"terrain": spec})
    if kind == "dem":
        return geographic.dem_terrain(f, base_dir)
    return _analytic_terrain(f, None)


def _local_point(f: Field) -> NDArray[np.float64]:
    if f.is_object():
        raise f.fail("latitude/longitude points need a DEM terrain ({\"kind\": \"dem\", \"path\": ...}); analytic "
                     "scenarios take [x, y, z] (export them with --origin LAT,LON,ALT)")
    return f.vector(3, "[x, y, z]")


def _local_center(obj: Obj) -> tuple[float, float]:
    return obj.number("x"), obj.number("y")


def _threats(top: Obj, keys: tuple[str, ...], center: Callable[[Obj], tuple[float, float]]) -> tuple[Threat, ...]:
    if not top.has("threats") or top.data["threats"] is None:
        return ()
    out = []
    for tf in top["threats"].items():
        obj = tf.obj(keys, ("radius", "top"))
        x, y = center(obj)
        out.append(Threat(x=x, y=y, radius=obj.number("radius", low=0.0, low_open=True), top=obj.number("top")))
    return tuple(out)


def _no_fly(top: Obj, geo: Any, alt_offset: float) -> tuple[NoFlyZone, ...]:
    """``no_fly``: zones with a local ``polygon`` or (geographic scenarios) a ``polygon_lonlat`` (SPEC 9.11)."""
    if not top.has("no_fly") or top.data["no_fly"] is None:
        return ()
    out = []
    for zf in top["no_fly"].items():
        obj = zf.obj(_ZONE_KEYS)
        if obj.has("polygon") == obj.has("polygon_lonlat"):
            raise zf.fail("needs exactly one of polygon ([[x, y], ...] local) and polygon_lonlat ([[lon, lat], ...])")
        key = "polygon" if obj.has("polygon") else "polygon_lonlat"
        if key == "polygon_lonlat" and geo is None:
            raise obj[key].fail("needs a DEM (geographic) scenario; analytic scenarios take polygon [[x, y], ...]")
        pts = np.array([f.vector(2, "[x, y]" if key == "polygon" else "[lon, lat]") for f in obj[key].items()])
        if key == "polygon_lonlat":
            pts = np.column_stack(geo.from_lonlat(pts[:, 0], pts[:, 1]))
        why = check_polygon(pts)
        if why is not None:
            raise obj[key].fail(why)
        floor, ceiling = (obj.number(k, None, nullable=True) for k in ("floor", "ceiling"))
        if floor is not None and ceiling is not None and not floor < ceiling:
            raise obj["ceiling"].fail(f"must be above the floor ({floor:g}), got {ceiling:g}")
        active = obj["active"].interval() if obj.has("active") and obj.data["active"] is not None else None
        out.append(NoFlyZone(name=obj.string("name", f"no_fly[{len(out)}]", nonempty=True),
                             polygon=tuple((float(x), float(y)) for x, y in pts),
                             floor=None if floor is None else floor - alt_offset,
                             ceiling=None if ceiling is None else ceiling - alt_offset, active=active))
    return tuple(out)


def check_outside_zones(f: Field, p: NDArray[np.float64], zones: tuple[NoFlyZone, ...]) -> None:
    """Refuse an endpoint inside a no-fly zone, naming the zone."""
    z = zone_containing(zones, p)
    if z is not None:
        lo = "the ground" if z.floor is None else f"{z.floor:g}"
        hi = "no top" if z.ceiling is None else f"{z.ceiling:g}"
        raise f.fail(f"lies inside the no-fly zone {z.name!r} (altitudes {lo} to {hi}): every path would be "
                     "infeasible; move the point or the zone")


def _limits(top: Obj) -> Limits:
    if not top.has("limits") or top.data["limits"] is None:
        return Limits()
    obj = top["limits"].obj(tuple(k for k, _ in _LIMITS))
    vals = {k: obj.number(k, None, nullable=True, low=0.0, low_open=True, high=hi, unit="degrees")
            for k, hi in _LIMITS}
    return Limits(**vals)


def check_endpoint(f: Field, p: NDArray[np.float64], bounds: NDArray[np.float64], terrain: Terrain,
                   clearance: float, threats: tuple[Threat, ...]) -> None:
    """Refuse an endpoint outside the box, below terrain + clearance or inside a threat."""
    def box(i: int) -> None:
        lo, hi = bounds[i]
        axis = "xyz"[i]
        if p[i] < lo or p[i] > hi:
            side, by, limit = ("below", lo - p[i], f"{axis} >= {lo:g}") if p[i] < lo else \
                ("above", p[i] - hi, f"{axis} <= {hi:g}")
            raise Field(None, f"{f.path}[{i}]").fail(
                f"{axis} = {p[i]:g} is outside the box, {by:g} {side} the box ({limit}); move the point or "
                f"widen bounds.{axis}")

    box(0)
    box(1)
    ground = float(terrain.height(p[0], p[1]))
    need = ground + clearance
    if p[2] < need - 1e-9 * max(1.0, abs(need)):
        also = f" (it is also {bounds[2, 0] - p[2]:g} below the box)" if p[2] < bounds[2, 0] else ""
        raise Field(None, f"{f.path}[2]").fail(
            f"z = {p[2]:g} is {need - p[2]:.4g} too low (below terrain + clearance): the terrain there is "
            f"{ground:.4g} and the clearance {clearance:g}, so z must be >= {need:.4g}{also}")
    box(2)
    inside = ThreatIndex(threats).containing(p[0], p[1], p[2])
    if inside is not None:
        k, d = inside
        t = threats[k]
        raise f.fail(f"lies inside threats[{k}] ({d:.4g} from its centre, radius {t.radius:g}, top {t.top:g}): "
                     "every path would be infeasible; move the point or the threat")


def _check_distinct(top: Obj, start: NDArray[np.float64], goal: NDArray[np.float64],
                    bounds: NDArray[np.float64]) -> None:
    span = float(np.linalg.norm(bounds[:, 1] - bounds[:, 0]))
    if float(np.linalg.norm(goal - start)) <= 1e-9 * span:
        raise top["goal"].fail("is the start point: a path needs two distinct ends; move the goal")
    if float(np.linalg.norm(goal[:2] - start[:2])) <= 1e-9 * span:
        raise top["goal"].fail(
            "is straight above or below the start: a path needs two distinct horizontal positions (a climb on "
            "the spot is not a mission); move the goal")


def _dem_name(path: object) -> str:
    """A default scenario name from a DEM ``path``: a file's stem, or the first tile's for a list of tiles."""
    if isinstance(path, (list, tuple)):
        path = path[0] if path else "dem"
    return Path(str(path)).stem or "dem"
