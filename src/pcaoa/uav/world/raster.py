"""Reading DEM rasters: one file, a list of tiles or a folder, as one grid, windowed (SPEC §9.6, §9.10).

Inputs are GeoTIFFs (or any single-band raster GDAL reads, through rasterio) and SRTM
``.hgt`` tiles (read directly: big-endian int16, 1201 x 1201 or 3601 x 3601 samples, row 0
along the north edge, voids -32768; the name, e.g. ``N46E007.hgt``, gives the south-west
corner). Several tiles make one **mosaic**: they must share one horizontal CRS and one
sample spacing, and their sample grids must line up (offsets whole multiples of the spacing).
Samples two tiles both hold (SRTM tiles share their edge rows) are taken from the first tile
listed. A **window** ``(west, south, east, north)`` in the CRS's coordinates limits what is
read to the samples around it (GeoTIFFs through rasterio's windowed reads, ``.hgt`` through a
memory map), so a mission's corridor of a large mosaic is loaded without the rest. A window
point no tile covers is an error naming the missing area (a gap is not filled with invented
heights); voids *inside* tiles are left as NaN for :func:`pcaoa.uav.world.dem.fill_voids`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import ScenarioError
from .geo import require_pyproj

__all__ = ["DEMError", "Raster", "TileInfo", "read_hgt", "resolve_paths", "tile_info", "read_mosaic", "TILE_SUFFIXES"]

HGT_VOID = -32768
TILE_SUFFIXES = (".tif", ".tiff", ".hgt", ".vrt")
_HGT_NAME = re.compile(r"^([NS])(\d{1,2})([EW])(\d{1,3})", re.IGNORECASE)


class DEMError(ScenarioError):
    """A DEM file cannot be used: unreadable, not a raster, all void, wrong units, ...

    A :class:`~pcaoa.errors.ScenarioError`: the DEM is part of the scenario.
    """


def _require_rasterio() -> Any:
    try:
        import rasterio
    except ImportError:  # pragma: no cover - exercised only without the extra
        from ...errors import MissingDependencyError

        raise MissingDependencyError("reading GeoTIFF DEMs needs rasterio: pip install pcaoa[geo]") from None
    return rasterio


@dataclass
class Raster:
    """Heights with row 0 at the north edge and a north-up axis-aligned grid."""

    heights: NDArray[np.float64]  # (rows, cols), NaN = void
    x_first: float  # x (lon or easting) of column 0's centre
    y_first: float  # y (lat or northing) of row 0's centre (the northernmost row)
    dx: float  # > 0, column spacing
    dy: float  # > 0, row spacing (rows go south)
    crs: Any  # pyproj.CRS
    fmt: str
    voids: int = 0
    tiles: int = 1
    extent: tuple[float, float, float, float] | None = None  # the whole mosaic's samples: west, south, east, north


@dataclass
class TileInfo:
    """Where one tile's samples are, without reading them."""

    path: Path
    fmt: str  # "hgt" or "geotiff"
    crs: Any  # horizontal pyproj.CRS
    x_first: float
    y_first: float
    dx: float
    dy: float
    rows: int
    cols: int
    flip_x: bool = False
    flip_y: bool = False


def _hgt_header(p: Path) -> tuple[int, float, float]:
    m = _HGT_NAME.match(p.name)
    if m is None:
        raise DEMError(f"{p.name}: an SRTM .hgt file must be named after its south-west corner, e.g. N46E007.hgt")
    lat = int(m.group(2)) * (1 if m.group(1).upper() == "N" else -1)
    lon = int(m.group(4)) * (1 if m.group(3).upper() == "E" else -1)
    if not (-90 <= lat < 90 and -180 <= lon < 180):
        raise DEMError(f"{p.name}: corner ({lat}, {lon}) is not a valid latitude/longitude")
    size = p.stat().st_size
    for n in (1201, 3601):
        if size == 2 * n * n:
            return n, float(lon), float(lat + 1)
    raise DEMError(
        f"{p.name}: {size} bytes is not an SRTM tile (expected {2 * 1201**2} bytes for 1201x1201 "
        f"or {2 * 3601**2} for 3601x3601 big-endian int16); is the file complete and unzipped?")


def read_hgt(path: str | Path) -> tuple[NDArray[np.float64], float, float, float]:
    """Read an SRTM ``.hgt`` tile.

    Parameters
    ----------
    path
        A file named like ``N46E007.hgt`` (the south-west corner) holding
        1201 x 1201 or 3601 x 3601 big-endian int16 heights in metres.

    Returns
    -------
    heights : ndarray
        ``(n, n)`` float heights, row 0 along the north edge, voids as NaN.
    lon_west, lat_north : float
        Longitude of column 0 and latitude of row 0 (sample centres), degrees.
    step : float
        Sample spacing in degrees (1/1200 or 1/3600).

    Raises
    ------
    DEMError
        If the name does not encode a corner or the size is not a known tile size.
    """
    p = Path(path)
    n, lon, lat_n = _hgt_header(p)
    raw = np.fromfile(p, dtype=">i2").reshape(n, n)
    heights = raw.astype(np.float64)
    heights[raw == HGT_VOID] = np.nan
    return heights, lon, lat_n, 1.0 / (n - 1)


def user_crs(crs: Any) -> Any:
    """A pyproj CRS from ``terrain.crs`` (or a raster's WKT), or :class:`DEMError` naming the field."""
    pyproj = require_pyproj()
    try:
        return pyproj.CRS.from_user_input(crs)
    except Exception as exc:  # pyproj raises CRSError (and TypeError for odd input)
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DEMError(f"terrain.crs {crs!r} is not a CRS pyproj understands ({first}); give e.g. 'EPSG:4326'"
                       ) from None


def horizontal_crs(crs: Any) -> Any:
    """The horizontal part of a compound CRS (the CRS itself otherwise)."""
    if crs.is_compound:
        for sub in crs.sub_crs_list:
            if sub.is_geographic or sub.is_projected:
                return sub
    return crs


def resolve_paths(path: str | Path | list[str | Path] | tuple[str | Path, ...],
                  base_dir: str | Path | None = None) -> list[Path]:
    """The tile files of ``terrain.path``: one file, a list of files, or a folder (its DEM files, sorted).

    Relative paths are taken from ``base_dir``. Raises :class:`DEMError` for a missing file,
    an empty list or a folder without ``.tif``/``.tiff``/``.hgt``/``.vrt`` files.
    """
    items = list(path) if isinstance(path, list | tuple) else [path]
    if not items:
        raise DEMError("terrain.path is an empty list; name at least one GeoTIFF or SRTM .hgt tile")
    out: list[Path] = []
    for item in items:
        p = Path(item).expanduser()
        if not p.is_absolute() and base_dir is not None:
            p = Path(base_dir) / p
        if not p.exists():
            raise DEMError(f"DEM file {p} does not exist (terrain.path is relative to the scenario file); "
                           "fix the name or remove it from the list")
        if p.is_dir():
            found = sorted(q for q in p.iterdir() if q.is_file() and q.suffix.lower() in TILE_SUFFIXES)
            if not found:
                raise DEMError(f"DEM folder {p} holds no {'/'.join(TILE_SUFFIXES)} file; put the tiles there "
                               "or name the files in terrain.path")
            out.extend(found)
        elif not p.is_file():
            raise DEMError(f"DEM path {p} is not a regular file (a device or pipe?); terrain.path must name a "
                           "GeoTIFF or SRTM .hgt file, a list of them or a folder")
        else:
            out.append(p)
    return out


def tile_info(path: Path, crs_override: str | None = None) -> TileInfo:
    """The header of one tile (no samples read)."""
    if path.suffix.lower() == ".hgt":
        n, lon, lat_n = _hgt_header(path)
        crs = user_crs(crs_override if crs_override is not None else "EPSG:4326")
        return TileInfo(path, "hgt", horizontal_crs(crs), lon, lat_n, 1.0 / (n - 1), 1.0 / (n - 1), n, n)
    rasterio = _require_rasterio()
    try:
        ds = rasterio.open(path)
    except Exception as exc:  # rasterio raises RasterioIOError for non-rasters
        raise DEMError(f"{path.name} is not a readable raster (GeoTIFF or SRTM .hgt expected): {exc}") from None
    with ds:
        if ds.count < 1:
            raise DEMError(f"{path.name} has no raster band")
        t, rows, cols = ds.transform, int(ds.height), int(ds.width)
        crs = crs_override if crs_override is not None else (ds.crs.to_wkt() if ds.crs is not None else None)
    if crs is None:
        raise DEMError(f"{path.name} has no coordinate reference system; give one as terrain.crs, e.g. 'EPSG:4326'")
    if abs(t.b) > 0 or abs(t.d) > 0:
        raise DEMError(f"{path.name} has a rotated or sheared grid; warp it to a north-up grid first (gdalwarp)")
    a, e = float(t.a), float(t.e)
    x_first = t.c + (cols - 0.5) * a if a < 0 else t.c + 0.5 * a
    y_first = t.f + (rows - 0.5) * e if e > 0 else t.f + 0.5 * e
    return TileInfo(path, "geotiff", horizontal_crs(user_crs(crs)), float(x_first), float(y_first), abs(a), abs(e),
                    rows, cols, flip_x=a < 0, flip_y=e > 0)


def _scaled(raw: NDArray[np.float64], ds: Any) -> NDArray[np.float64]:
    """Heights from stored values: the band's scale and offset (GDAL metadata) applied, ``h = raw * scale + offset``.

    Many national DEMs store integer decimetres or centimetres with a scale of 0.1 or 0.01; read
    as metres they would put the terrain ten or a hundred times too high.
    """
    scale = float((ds.scales or (1.0,))[0] or 1.0)
    offset = float((ds.offsets or (0.0,))[0] or 0.0)
    if not (math.isfinite(scale) and math.isfinite(offset)) or scale <= 0.0:
        raise DEMError(f"{Path(ds.name).name} has band scale {scale:g} and offset {offset:g}: heights cannot be "
                       "read from it; fix its metadata (gdal_edit.py -scale / -offset)")
    return raw if (scale == 1.0 and offset == 0.0) else raw * scale + offset


#: below the deepest point of the Earth's surface (the Challenger Deep, about -10,935 m): no height, a void marker
LOWEST_HEIGHT_M = -12_000.0


def _undeclared_voids(heights: NDArray[np.float64], ds: Any) -> None:
    """Refuse void markers (e.g. -32768) that a file does not declare as nodata: read, they are pits km deep."""
    low = np.isfinite(heights) & (heights < LOWEST_HEIGHT_M)
    if low.any():
        v = float(heights[low].min())
        raise DEMError(f"{Path(ds.name).name} has {int(low.sum())} samples at {v:.6g} m, below any height on Earth, "
                       f"and declares {'a nodata of ' + repr(ds.nodata) if ds.nodata is not None else 'no nodata'}: "
                       f"they look like voids; declare them (gdal_edit.py -a_nodata {v:.6g} FILE) and they are filled "
                       "and reported")


def _read_block(info: TileInfo, r0: int, r1: int, c0: int, c1: int) -> NDArray[np.float64]:
    """Rows ``r0:r1`` and columns ``c0:c1`` of a tile (row 0 north, column 0 west), voids NaN."""
    if info.fmt == "hgt":
        raw = np.memmap(info.path, dtype=">i2", mode="r", shape=(info.rows, info.cols))
        block = np.asarray(raw[r0:r1, c0:c1])
        out = block.astype(np.float64)
        out[block == HGT_VOID] = np.nan
        return out
    rasterio = _require_rasterio()
    from rasterio.windows import Window

    try:
        with rasterio.open(info.path) as ds:
            if info.flip_x or info.flip_y:  # rare: read it all, then orient north-up east-running
                band = np.ma.filled(ds.read(1, masked=True).astype(np.float64), np.nan)
                band = band[::-1 if info.flip_y else 1, ::-1 if info.flip_x else 1]
                out = band[r0:r1, c0:c1]
            else:
                band = ds.read(1, window=Window(c0, r0, c1 - c0, r1 - r0), masked=True)
                out = np.ma.filled(band.astype(np.float64), np.nan)
            out = _scaled(out, ds)
            _undeclared_voids(out, ds)
    except rasterio.errors.RasterioError as exc:  # a truncated or corrupt file: its header read, its data not
        cause = exc.__cause__ or exc.__context__ or exc
        raise DEMError(f"{info.path} could not be read (rows {r0}-{r1}, columns {c0}-{c1}: {cause}); the file is "
                       "truncated or corrupt: copy or download it again") from None
    out[~np.isfinite(out)] = np.nan
    return out


def _check_compatible(infos: list[TileInfo]) -> None:
    first = infos[0]
    for t in infos[1:]:
        if not t.crs.equals(first.crs, ignore_axis_order=True):
            raise DEMError(
                f"tiles {first.path.name} ({first.crs.to_string()}) and {t.path.name} ({t.crs.to_string()}) are in "
                f"different CRSs; reproject them to one (e.g. gdalwarp -t_srs {first.crs.to_string()}) or set "
                "terrain.crs if one is mislabelled")
        if not (math.isclose(t.dx, first.dx, rel_tol=1e-6) and math.isclose(t.dy, first.dy, rel_tol=1e-6)):
            raise DEMError(
                f"tiles {first.path.name} (spacing {first.dx:.9g} x {first.dy:.9g}) and {t.path.name} "
                f"({t.dx:.9g} x {t.dy:.9g}) have different sample spacings; resample them to one (gdalwarp -tr)")
        ox, oy = (t.x_first - first.x_first) / first.dx, (first.y_first - t.y_first) / first.dy
        if abs(ox - round(ox)) > 1e-3 or abs(oy - round(oy)) > 1e-3:
            raise DEMError(f"the sample grid of {t.path.name} does not line up with that of {first.path.name} "
                           f"(offset {ox:.4g}, {oy:.4g} samples); resample them onto one grid (gdalwarp -tap)")


def _outline(w: float, s: float, e: float, n: float, k: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``k`` points along each side of the rectangle ``[w, e] x [s, n]`` (to project its outline)."""
    t = np.linspace(0.0, 1.0, k)
    return (np.concatenate([w + t * (e - w), np.full_like(t, e), e - t * (e - w), np.full_like(t, w)]),
            np.concatenate([np.full_like(t, s), s + t * (n - s), np.full_like(t, n), n - t * (n - s)]))


def _window_in(crs: Any, window: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    w, s, e, n = (float(v) for v in window)
    if not (-180 <= w < e <= 180 and -90 <= s < n <= 90):
        raise DEMError(f"the window {list(window)} is empty or not degrees: need west < east and south < north")
    if crs.is_geographic:
        return w, s, e, n
    lon, lat = _outline(w, s, e, n, 65)
    x, y = require_pyproj().Transformer.from_crs("EPSG:4326", crs, always_xy=True).transform(lon, lat)
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise DEMError(f"the window {list(window)} cannot be projected into {crs.to_string()}; use one over the DEM")
    return float(x.min()), float(y.min()), float(x.max()), float(y.max())


#: largest height difference (m) tolerated where two tiles hold the same sample (rounding of shared edge rows)
OVERLAP_TOL_M = 0.5


def _check_overlap(t: TileInfo, infos: list[TileInfo], sub: NDArray[np.float64], cov: NDArray[np.bool_],
                   block: NDArray[np.float64]) -> None:
    """Refuse tiles that hold the same samples with different heights: the proof would silently use one."""
    both = cov & np.isfinite(sub) & np.isfinite(block)
    if not both.any():
        return
    diff = np.abs(sub[both] - block[both])
    if float(diff.max()) > OVERLAP_TOL_M:
        others = ", ".join(i.path.name for i in infos[: infos.index(t)])
        raise DEMError(f"tile {t.path.name} overlaps {others} on {int(both.sum())} samples whose heights differ by "
                       f"up to {float(diff.max()):.4g} m (more than {OVERLAP_TOL_M:g} m): two versions of one area? "
                       "give one tile per area (or tiles that only share their edge rows)")


def _extent_text(crs: Any, extent: tuple[float, float, float, float]) -> str:
    """The mosaic's extent for a message: in degrees, and in its own CRS when that is projected."""
    w, s, e, n = extent
    own = f"[{w:.6g}, {s:.6g}, {e:.6g}, {n:.6g}] in {crs.to_string()}"
    if crs.is_geographic:
        return f"lon {w:.6g}..{e:.6g}, lat {s:.6g}..{n:.6g} ({crs.to_string()})"
    try:
        x, y = _outline(w, s, e, n, 17)
        lon, lat = require_pyproj().Transformer.from_crs(crs, "EPSG:4326", always_xy=True).transform(x, y)
        lon, lat = np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)
    except Exception:  # an extent that does not map to degrees is still worth naming in its own CRS
        return own
    if not (np.all(np.isfinite(lon)) and np.all(np.isfinite(lat))):
        return own
    return f"lon {lon.min():.6g}..{lon.max():.6g}, lat {lat.min():.6g}..{lat.max():.6g} ({own})"


def read_mosaic(paths: list[Path], *, crs: str | None = None,
                window: tuple[float, float, float, float] | None = None, max_cells: int | None = None,
                pad: int = 1) -> Raster:
    """Read tiles as one grid, optionally only around ``window`` (west, south, east, north; degrees).

    The grid read is the smallest block of the mosaic's samples holding the window plus ``pad``
    samples on every side (clipped to the mosaic); for a projected CRS, the window is the
    bounding box of the degree rectangle's projected outline. See the module docstring.
    """
    infos = [tile_info(p, crs) for p in paths]
    _check_compatible(infos)
    f = infos[0]
    dx, dy = f.dx, f.dy
    x0 = min(t.x_first for t in infos)
    y0 = max(t.y_first for t in infos)
    ncol = max(int(round((t.x_first - x0) / dx)) + t.cols for t in infos)
    nrow = max(int(round((y0 - t.y_first) / dy)) + t.rows for t in infos)
    c0, c1, r0, r1 = 0, ncol, 0, nrow
    if window is not None:
        w, s, e, n = _window_in(f.crs, window)
        c0 = max(0, int(math.floor((w - x0) / dx + 1e-9)) - pad)
        c1 = min(ncol, int(math.ceil((e - x0) / dx - 1e-9)) + 1 + pad)
        r0 = max(0, int(math.floor((y0 - n) / dy + 1e-9)) - pad)
        r1 = min(nrow, int(math.ceil((y0 - s) / dy - 1e-9)) + 1 + pad)
        if c1 - c0 < 2 or r1 - r0 < 2:
            raise DEMError(f"the window {list(window)} does not overlap the DEM tiles, which cover "
                           f"{_extent_text(f.crs, (x0, y0 - (nrow - 1) * dy, x0 + (ncol - 1) * dx, y0))}; move the "
                           "bbox onto them, or set terrain.crs if the file's CRS is wrong")
    if max_cells is not None and (c1 - c0) * (r1 - r0) > max_cells:
        raise DEMError(f"the DEM area to read has {r1 - r0}x{c1 - c0} samples (more than {max_cells}); give a bbox "
                       "around the mission so that only its corridor is read, or coarser tiles")
    out = np.full((r1 - r0, c1 - c0), np.nan)
    covered = np.zeros(out.shape, dtype=bool)
    for t in infos:
        tc, tr = int(round((t.x_first - x0) / dx)), int(round((y0 - t.y_first) / dy))
        a0, a1 = max(c0, tc), min(c1, tc + t.cols)
        b0, b1 = max(r0, tr), min(r1, tr + t.rows)
        if a0 >= a1 or b0 >= b1:
            continue
        block = _read_block(t, b0 - tr, b1 - tr, a0 - tc, a1 - tc)
        sub, cov = out[b0 - r0:b1 - r0, a0 - c0:a1 - c0], covered[b0 - r0:b1 - r0, a0 - c0:a1 - c0]
        _check_overlap(t, infos, sub, cov, block)
        take = ~cov | ~np.isfinite(sub)  # a void of an earlier tile is filled from a later one
        sub[take] = block[take]
        cov |= True
    if not covered.all():
        j, i = np.argwhere(~covered)[0]
        raise DEMError(f"no tile covers the sample at ({x0 + (c0 + i) * dx:.6g}, {y0 - (r0 + j) * dy:.6g}) "
                       f"({int((~covered).sum())} samples uncovered); add the missing tile or give a bbox inside "
                       "the tiles")
    return Raster(out, x0 + c0 * dx, y0 - r0 * dy, dx, dy, f.crs, f.fmt if len(infos) == 1 else "mosaic",
                  tiles=len(infos), extent=(x0, y0 - (nrow - 1) * dy, x0 + (ncol - 1) * dx, y0))
