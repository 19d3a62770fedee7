"""The DEM half of the scenario reader: terrain file, geographic points and box (SPEC §9.6).

Read through the same field layer as analytic scenarios (:mod:`.fields`):

* ``terrain``: ``{"kind": "dem", "path": "N46E007.hgt", "fill": "nearest", "crs": null,
  "resolution": null, "vertical_error": 0, "window": null}``; ``path`` (relative to the
  scenario file's folder) is one file, a list of tiles or a folder of tiles (one mosaic);
  ``vertical_error`` (metres) is the DEM's own error, added to the clearance and taken from
  ``agl_max`` by the proof; ``window`` ``[west, south, east, north]`` (degrees) limits what
  is read (default: the ``bbox`` when one is given, else everything).
* ``start``/``goal``: ``{"lat", "lon", "alt_agl"}`` or ``{"lat", "lon", "alt_amsl"}``
  (degrees, metres), or ``[x, y, z]`` in the local frame (metres, as
  ``Scenario.to_dict`` writes them back).
* the box: ``bounds`` in local metres (``z`` optional), or ``bbox`` ``[west, south,
  east, north]`` degrees (the smallest local rectangle containing it), else the DEM's
  whole extent. ``z`` bounds, unless given: from the lowest terrain in the box to the
  highest terrain + clearance + ``z_margin`` (default 150 m), raised to the start/goal
  altitude if those are higher.
* ``threats``: ``{"lat", "lon", "radius", "top"}`` (metres, ``top`` AMSL) or local
  ``{"x", "y", "radius", "top"}``.
* ``geo``: the georeference ``Scenario.to_dict`` writes (informative: it is recomputed
  from the DEM).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..world.dem import DEFAULT_Z_MARGIN, FILL_METHODS, DEMTerrain
from ..world.geo import Georef
from .fields import Field, Obj, read_bounds

__all__ = ["read_world", "dem_terrain", "threat_center", "World", "THREAT_KEYS"]

THREAT_KEYS = ("lat", "lon", "x", "y", "radius", "top")
_TERRAIN_KEYS = ("kind", "path", "fill", "crs", "resolution", "vertical_error", "window")
_SAMPLE_KEYS = ("kind", "sample", "resolution", "vertical_error")
_POINT_KEYS = ("lat", "lon", "alt_agl", "alt_amsl")
#: a start/goal this close to the DEM's edge (metres; typed degrees' rounding) is put onto it, not refused
EDGE_TOL = 1e-3
_GEO_KEYS = ("kind", "crs", "x0", "y0", "lat0", "lon0", "alt0", "axes", "kx", "ky")


@dataclass(frozen=True)
class World:
    """What the DEM half reads: the terrain, its georeference, the box and the endpoints."""

    terrain: DEMTerrain
    geo: Georef
    bounds: NDArray[np.float64]
    start: NDArray[np.float64]
    goal: NDArray[np.float64]


def _spec_path(text: str, base_dir: Path | str | None) -> str:
    path = Path(text).expanduser()
    return text if path.is_absolute() else str((Path(base_dir or ".") / path).resolve())


def dem_terrain(f: Field, base_dir: Path | str | None,
                window: tuple[float, float, float, float] | None = None) -> DEMTerrain:
    """The :class:`~pcaoa.uav.world.dem.DEMTerrain` of a ``terrain`` object with ``"kind": "dem"``.

    ``{"kind": "dem", "sample": NAME, "resolution": metres}`` is a DEM shipped as a dependency's
    sample data (:mod:`pcaoa.uav.world.sample_dem`, the real presets) instead of a file. ``window``
    (degrees) is what to read when the object gives none (the scenario's ``bbox``).
    """
    if f.is_object() and "sample" in f.value:
        from ..world.sample_dem import sample_terrain

        o = f.obj(_SAMPLE_KEYS, ("kind", "sample"))
        o.number("vertical_error", 0.0, low=0.0, unit="metres")
        return sample_terrain(dict(f.value))
    obj = f.obj(_TERRAIN_KEYS, ("kind", "path"))
    if isinstance(obj.data.get("path"), list):
        items = obj["path"].items()
        if not items:
            raise obj["path"].fail("is an empty list; name at least one GeoTIFF or SRTM .hgt tile")
        texts: str | list[str] = [it.string(nonempty=True) for it in items]
        spec_path: str | list[str] = [_spec_path(t, base_dir) for t in texts]
    else:
        texts = obj.string("path", nonempty=True)
        spec_path = _spec_path(texts, base_dir)
    fill = obj.string("fill", "nearest", choices=FILL_METHODS)
    crs = None if obj.data.get("crs") is None else obj.string("crs", nonempty=True)
    resolution = obj.number("resolution", None, nullable=True, low=0.0, low_open=True, unit="metres")
    ve = obj.number("vertical_error", 0.0, low=0.0, unit="metres")
    if obj.data.get("window") is not None:
        window = tuple(float(v) for v in obj["window"].vector(4, "[west, south, east, north] (degrees)"))
    return DEMTerrain.from_file(texts, fill=fill, crs=crs, resolution=resolution, spec_path=spec_path,
                                window=window, vertical_error=ve, base_dir=base_dir or ".")


def _lonlat(obj: Obj) -> tuple[float, float]:
    return obj.number("lon", low=-180.0, high=180.0, unit="degrees"), obj.number("lat", low=-90.0, high=90.0,
                                                                                   unit="degrees")


def _extent(terrain: DEMTerrain, geo: Georef) -> str:
    """The DEM's extent: all its tiles when only a window was read (then the window read too)."""
    lo0, la0 = geo.to_lonlat(0.0, 0.0)
    lo1, la1 = geo.to_lonlat(terrain.x_max, terrain.y_max)
    local = f"local x [0, {terrain.x_max:.1f}], y [0, {terrain.y_max:.1f}] metres"
    ext = terrain.report.get("dem_extent")
    if ext is None:
        return f"lat [{float(la0):.4f}, {float(la1):.4f}], lon [{float(lo0):.4f}, {float(lo1):.4f}] ({local})"
    return (f"lat [{ext[1]:.4f}, {ext[3]:.4f}], lon [{ext[0]:.4f}, {ext[2]:.4f}] (of which the area read around "
            f"the bbox / terrain.window is lat [{float(la0):.4f}, {float(la1):.4f}], lon [{float(lo0):.4f}, "
            f"{float(lo1):.4f}], {local})")


def _snap(terrain: DEMTerrain, x: float, y: float) -> tuple[float, float]:
    """A point on the grid's edge up to rounding (``EDGE_TOL``) put exactly onto it."""
    return min(max(x, 0.0), terrain.x_max), min(max(y, 0.0), terrain.y_max)


def _point(f: Field, terrain: DEMTerrain, geo: Georef) -> NDArray[np.float64]:
    if not f.is_object():
        p = f.vector(3, "[x, y, z] (local metres) or an object {lat, lon, alt_agl|alt_amsl}")
        if not terrain.contains(p[0], p[1], tol=EDGE_TOL):
            raise f.fail(f"({p[0]:.1f}, {p[1]:.1f}) is outside the DEM, which covers {_extent(terrain, geo)}")
        p[0], p[1] = _snap(terrain, float(p[0]), float(p[1]))
        return p
    obj = f.obj(_POINT_KEYS, ("lat", "lon"))
    if obj.has("alt_agl") == obj.has("alt_amsl"):
        raise f.fail("needs exactly one of alt_agl (metres above ground) or alt_amsl (metres above sea level)")
    lon, lat = _lonlat(obj)
    alt = obj.number("alt_agl" if obj.has("alt_agl") else "alt_amsl", unit="metres")
    x, y = (float(v) for v in geo.from_lonlat(lon, lat))
    if not (math.isfinite(x) and math.isfinite(y)) or not terrain.contains(x, y, tol=EDGE_TOL):
        ext = terrain.report.get("dem_extent")
        if "window" in terrain.report and ext is not None and ext[0] <= lon <= ext[2] and ext[1] <= lat <= ext[3]:
            raise f.fail(f"(lat {lat}, lon {lon}) is outside the box: only the area around the bbox / "
                         f"terrain.window {terrain.report['window']} is read from the DEM; widen it or move the point")
        raise f.fail(f"(lat {lat}, lon {lon}) is outside the DEM, which covers about {_extent(terrain, geo)}; "
                     "move the point or use a DEM that covers it")
    x, y = _snap(terrain, x, y)
    z = float(terrain.height(x, y)) + alt if obj.has("alt_agl") else alt - geo.alt0
    return np.array([x, y, z])


def _bbox(top: Obj) -> tuple[float, float, float, float] | None:
    """The scenario's ``bbox`` (west, south, east, north degrees), or None."""
    if not top.has("bbox"):
        return None
    f = top["bbox"]
    if f.is_object():
        o = f.obj(("west", "south", "east", "north"), ("west", "south", "east", "north"))
        w, s, e, n = (o.number(k) for k in ("west", "south", "east", "north"))
    else:
        w, s, e, n = (float(v) for v in f.vector(4, "[west, south, east, north] (degrees)"))
    if not (-180 <= w < e <= 180 and -90 <= s < n <= 90):
        raise f.fail(f"[{w:g}, {s:g}, {e:g}, {n:g}] is empty or not degrees: need -180 <= west < east <= 180 "
                     "and -90 <= south < north <= 90")
    return w, s, e, n


def _box(top: Obj, terrain: DEMTerrain, geo: Georef) -> NDArray[np.float64]:
    if top.has("bounds") and top.has("bbox"):
        raise top["bbox"].fail("give either bounds (local metres) or bbox (lon/lat degrees), not both")
    where = "bounds"
    if top.has("bounds"):
        b = read_bounds(top["bounds"], z_optional=True)
    elif top.has("bbox"):
        where = "bbox"
        f = top["bbox"]
        bb = _bbox(top)
        assert bb is not None
        w, s, e, n = bb
        t = np.linspace(0.0, 1.0, 65)
        lon = np.concatenate([w + t * (e - w), np.full_like(t, e), e - t * (e - w), np.full_like(t, w)])
        lat = np.concatenate([np.full_like(t, s), s + t * (n - s), np.full_like(t, n), n - t * (n - s)])
        bx, by = geo.from_lonlat(lon, lat)
        if not (np.all(np.isfinite(bx)) and np.all(np.isfinite(by))):
            raise f.fail("cannot be projected into the DEM's frame; use a bbox over the DEM")
        b = np.array([[bx.min(), bx.max()], [by.min(), by.max()], [np.nan, np.nan]], dtype=float)
    else:
        b = np.array([[0.0, terrain.x_max], [0.0, terrain.y_max], [np.nan, np.nan]])
    tol = 1e-6 * max(terrain.x_max, terrain.y_max)
    if b[0, 0] < -tol or b[1, 0] < -tol or b[0, 1] > terrain.x_max + tol or b[1, 1] > terrain.y_max + tol:
        raise top[where].fail(
            f"the box x {np.round(b[0], 1).tolist()}, y {np.round(b[1], 1).tolist()} (local metres) leaves the "
            f"DEM, which covers {_extent(terrain, geo)}; shrink bbox/bounds")
    b[0] = [max(b[0, 0], 0.0), min(b[0, 1], terrain.x_max)]
    b[1] = [max(b[1, 0], 0.0), min(b[1, 1], terrain.y_max)]
    return b


def read_world(top: Obj, clearance: float, base_dir: Path | str | None) -> World:
    """Read the DEM terrain, the box and the endpoints of a DEM scenario document."""
    window = _bbox(top) if not top.has("bounds") else None  # read only the mission's area of a large DEM
    terrain = dem_terrain(top["terrain"], base_dir, window)
    geo = terrain.georef
    if geo is None:  # pragma: no cover - from_file always georeferences
        raise top["terrain"].fail("the DEM has no georeference")
    margin = top.number("z_margin", DEFAULT_Z_MARGIN, low=0.0, unit="metres")
    if top.has("geo"):
        top["geo"].obj(_GEO_KEYS)  # informative (written by to_dict); recomputed from the DEM
    bounds = _box(top, terrain, geo)
    start, goal = _point(top["start"], terrain, geo), _point(top["goal"], terrain, geo)
    if np.isnan(bounds[2, 0]):
        tmin, tmax = terrain.range_over((bounds[0, 0], bounds[0, 1]), (bounds[1, 0], bounds[1, 1]))
        ceiling = tmax + clearance + margin
        for key, base in (("agl_max", tmax), ("alt_max", -geo.alt0)):  # no head room above the band (SPEC 9.8)
            cap = top.data.get(key)
            if isinstance(cap, int | float) and not isinstance(cap, bool) and math.isfinite(cap):
                ceiling = min(ceiling, base + cap)
        bounds[2] = [math.floor(tmin), math.ceil(max(ceiling, start[2], goal[2]))]
    return World(terrain=terrain, geo=geo, bounds=bounds, start=start, goal=goal)


def threat_center(obj: Obj, geo: Georef) -> tuple[float, float]:
    """Local ``(x, y)`` of a threat given by ``lat``/``lon`` or by local ``x``/``y`` (not both)."""
    geo_keys, local = obj.has("lat") or obj.has("lon"), obj.has("x") or obj.has("y")
    if geo_keys == local:
        raise obj.field.fail("needs either lat and lon (degrees) or x and y (local metres)")
    if local:
        return obj.number("x"), obj.number("y")
    lon, lat = _lonlat(obj)
    x, y = geo.from_lonlat(lon, lat)
    return float(x), float(y)
