"""Digital elevation models as planning terrain (SPEC §9.6).

:class:`DEMTerrain` implements the Terrain protocol of ``pcaoa.uav.terrain`` over a
regular grid of heights in a local metric frame (``x`` east, ``y`` north, metres;
``(0, 0)`` is the centre of the south-west grid cell). Inputs:

* **GeoTIFF** (or any single-band raster GDAL reads) through rasterio;
* **SRTM ``.hgt``** tiles read directly with numpy: big-endian int16, 1201 x 1201
  (3 arc-second) or 3601 x 3601 (1 arc-second) samples, row 0 along the north edge,
  voids -32768. The file name (e.g. ``N46E007.hgt``) gives the south-west corner:
  a 1201 tile's sample centres run from ``lat`` to ``lat + 1`` and from ``lon`` to
  ``lon + 1`` with spacing 1/1200 degree.

Geographic rasters (longitude/latitude) are resampled (bilinearly) to the UTM zone
of the area; projected rasters must be in metres (a CRS in feet is refused). Voids
and nodata cells are filled (nearest valid cell, or inverse-distance weighting of the
valid cells around each void) before resampling; ``DEMTerrain.report`` says how many.

Getting a real DEM: SRTM tiles (public domain, NASA/USGS) and the Copernicus GLO-30
DEM are distributed by the national space agencies' and the USGS's public data
portals; download the ``.hgt`` (or GeoTIFF) tile that covers your area and put its
path into the scenario's ``terrain.path``. ``pip install pcaoa[geo]`` installs the
readers (rasterio, pyproj).

References
----------
.. [1] T. G. Farr et al., "The Shuttle Radar Topography Mission", *Reviews of
   Geophysics* 45, RG2004, 2007 (tile layout, voids).
.. [2] D. Shepard, "A two-dimensional interpolation function for irregularly-spaced
   data", *Proc. ACM National Conference*, 1968 (inverse-distance weighting).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ScenarioError
from .geo import Georef, require_pyproj, utm_crs_for

__all__ = [
    "DEMError",
    "DEMTerrain",
    "read_hgt",
    "fill_voids",
    "FILL_METHODS",
    "DEFAULT_Z_MARGIN",
]

FILL_METHODS = ("nearest", "idw", "none")
HGT_VOID = -32768
#: refuse to build grids larger than this many cells (pass a coarser ``resolution``)
MAX_CELLS = 40_000_000
#: default head room above the highest terrain + clearance for the z bound (metres)
DEFAULT_Z_MARGIN = 150.0

_HGT_NAME = re.compile(r"^([NS])(\d{1,2})([EW])(\d{1,3})", re.IGNORECASE)


class DEMError(ScenarioError):
    """A DEM file cannot be used: unreadable, not a raster, all void, wrong units, ...

    A :class:`~pcaoa.errors.ScenarioError`: the DEM is part of the scenario.
    """


def _require_rasterio() -> Any:
    try:
        import rasterio
    except ImportError:  # pragma: no cover - exercised only without the extra
        from ..errors import MissingDependencyError

        raise MissingDependencyError("reading GeoTIFF DEMs needs rasterio: pip install pcaoa[geo]") from None
    return rasterio


# --------------------------------------------------------------------------- reading


@dataclass
class _Raster:
    """Heights with row 0 at the north edge and a north-up axis-aligned grid."""

    heights: NDArray[np.float64]  # (rows, cols), NaN = void
    x_first: float  # x (lon or easting) of column 0's centre
    y_first: float  # y (lat or northing) of row 0's centre (the northernmost row)
    dx: float  # > 0, column spacing
    dy: float  # > 0, row spacing (rows go south)
    crs: Any  # pyproj.CRS or None (hgt: WGS 84)
    fmt: str
    voids: int = 0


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
    m = _HGT_NAME.match(p.name)
    if m is None:
        raise DEMError(
            f"{p.name}: an SRTM .hgt file must be named after its south-west corner, e.g. N46E007.hgt"
        )
    lat = int(m.group(2)) * (1 if m.group(1).upper() == "N" else -1)
    lon = int(m.group(4)) * (1 if m.group(3).upper() == "E" else -1)
    if not (-90 <= lat < 90 and -180 <= lon < 180):
        raise DEMError(f"{p.name}: corner ({lat}, {lon}) is not a valid latitude/longitude")
    size = p.stat().st_size
    for n in (1201, 3601):
        if size == 2 * n * n:
            break
    else:
        raise DEMError(
            f"{p.name}: {size} bytes is not an SRTM tile (expected {2 * 1201**2} bytes for 1201x1201 "
            f"or {2 * 3601**2} for 3601x3601 big-endian int16); is the file complete and unzipped?"
        )
    raw = np.fromfile(p, dtype=">i2").reshape(n, n)
    heights = raw.astype(np.float64)
    heights[raw == HGT_VOID] = np.nan
    return heights, float(lon), float(lat + 1), 1.0 / (n - 1)


def _read_geotiff(path: Path, crs_override: str | None) -> _Raster:
    rasterio = _require_rasterio()
    try:
        ds = rasterio.open(path)
    except Exception as exc:  # rasterio raises RasterioIOError for non-rasters
        raise DEMError(
            f"{path.name} is not a readable raster (GeoTIFF or SRTM .hgt expected): {exc}"
        ) from None
    with ds:
        if ds.count < 1:
            raise DEMError(f"{path.name} has no raster band")
        band = ds.read(1, masked=True)
        heights = np.ma.filled(band.astype(np.float64), np.nan)
        t = ds.transform
        crs = crs_override if crs_override is not None else (ds.crs.to_wkt() if ds.crs is not None else None)
    if crs is None:
        raise DEMError(f"{path.name} has no coordinate reference system; give one as terrain.crs, e.g. 'EPSG:4326'")
    crs = _user_crs(crs)
    if abs(t.b) > 0 or abs(t.d) > 0:
        raise DEMError(f"{path.name} has a rotated or sheared grid; warp it to a north-up grid first (gdalwarp)")
    heights[~np.isfinite(heights)] = np.nan
    a, e = float(t.a), float(t.e)
    if a < 0:  # columns running west: flip to east-running
        heights = heights[:, ::-1]
        x_first = t.c + (heights.shape[1] - 0.5) * a
        a = -a
    else:
        x_first = t.c + 0.5 * a
    if e > 0:  # rows running north: flip to north-first
        heights = heights[::-1, :]
        y_first = t.f + (heights.shape[0] - 0.5) * e
        e = -e
    else:
        y_first = t.f + 0.5 * e
    return _Raster(heights, float(x_first), float(y_first), a, -e, crs, "geotiff")


def _user_crs(crs: Any) -> Any:
    """A pyproj CRS from ``terrain.crs`` (or a raster's WKT), or :class:`DEMError` naming the field."""
    pyproj = require_pyproj()
    try:
        return pyproj.CRS.from_user_input(crs)
    except Exception as exc:  # pyproj raises CRSError (and TypeError for odd input)
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DEMError(f"terrain.crs {crs!r} is not a CRS pyproj understands ({first}); give e.g. 'EPSG:4326'"
                       ) from None


def _horizontal_crs(crs: Any) -> Any:
    if crs.is_compound:
        for sub in crs.sub_crs_list:
            if sub.is_geographic or sub.is_projected:
                return sub
    return crs


# --------------------------------------------------------------------------- voids


def fill_voids(heights: NDArray[np.float64], method: str = "nearest") -> tuple[NDArray[np.float64], int]:
    """Fill NaN cells of a height grid.

    Parameters
    ----------
    heights
        2-D grid, NaN marks voids.
    method
        ``"nearest"``: the value of the nearest valid cell (Euclidean in cells);
        ``"idw"``: inverse-distance weighting (power 2) of the 8 nearest valid cells
        bordering voids [2]_; ``"none"``: any void is an error.

    Returns
    -------
    filled : ndarray
        A copy without NaN.
    count : int
        How many cells were filled.

    Raises
    ------
    DEMError
        All cells void, an unknown method, or voids with ``method="none"``.

    Examples
    --------
    >>> h = np.array([[1.0, np.nan], [3.0, 4.0]])
    >>> fill_voids(h)[1]
    1
    """
    if method not in FILL_METHODS:
        raise DEMError(f"terrain.fill {method!r} unknown: use one of {', '.join(FILL_METHODS)}")
    h = np.array(heights, dtype=np.float64)
    void = ~np.isfinite(h)
    count = int(void.sum())
    if count == h.size:
        raise DEMError("the DEM has no valid height at all (every cell is void/nodata); use another tile")
    if count == 0:
        return h, 0
    if method == "none":
        raise DEMError(f"the DEM has {count} void/nodata cells; set terrain.fill to 'nearest' or 'idw' to fill them")
    from scipy import ndimage

    if method == "nearest":
        idx = ndimage.distance_transform_edt(void, return_distances=False, return_indices=True)
        h[void] = h[tuple(i[void] for i in idx)]
        return h, count
    from scipy.spatial import cKDTree

    border = ndimage.binary_dilation(void, structure=np.ones((3, 3), bool)) & ~void
    src = np.argwhere(border)
    k = min(8, len(src))
    tree = cKDTree(src)
    dst = np.argwhere(void)
    dist, nn = tree.query(dst, k=k)
    dist, nn = dist.reshape(len(dst), k), nn.reshape(len(dst), k)
    w = 1.0 / np.maximum(dist, 1e-12) ** 2  # Shepard weights, power 2 [2]
    vals = h[src[nn, 0], src[nn, 1]]
    h[void] = np.sum(w * vals, axis=1) / np.sum(w, axis=1)
    return h, count


# --------------------------------------------------------------------------- resampling


def _bilinear(grid: NDArray[np.float64], u: NDArray, v: NDArray) -> NDArray[np.float64]:
    """Bilinear interpolation of ``grid[v, u]`` at fractional indices (clamped to the grid)."""
    ny, nx = grid.shape
    u = np.clip(u, 0.0, nx - 1.0)
    v = np.clip(v, 0.0, ny - 1.0)
    i = np.minimum(np.floor(u).astype(np.intp), nx - 2)
    j = np.minimum(np.floor(v).astype(np.intp), ny - 2)
    fu, fv = u - i, v - j
    return (
        (1.0 - fu) * (1.0 - fv) * grid[j, i] + fu * (1.0 - fv) * grid[j, i + 1]
        + (1.0 - fu) * fv * grid[j + 1, i] + fu * fv * grid[j + 1, i + 1]
    )


def _geographic_to_utm(r: _Raster, resolution: float | None) -> tuple[NDArray, float, Georef]:
    """Resample a north-up lon/lat grid onto a square grid in its UTM zone.

    The target grid is the largest axis-aligned rectangle of the UTM plane inside
    the source's footprint (so no target cell needs extrapolation).
    """
    pyproj = require_pyproj()
    rows, cols = r.heights.shape
    lon_w, lat_n = r.x_first, r.y_first
    lon_e, lat_s = lon_w + (cols - 1) * r.dx, lat_n - (rows - 1) * r.dy
    lon_c, lat_c = 0.5 * (lon_w + lon_e), 0.5 * (lat_s + lat_n)
    crs = utm_crs_for(float(np.clip(lon_c, -180, 180)), float(np.clip(lat_c, -80, 84)))
    fwd = pyproj.Transformer.from_crs(r.crs if r.crs is not None else "EPSG:4326", crs, always_xy=True)
    inv = pyproj.Transformer.from_crs(crs, r.crs if r.crs is not None else "EPSG:4326", always_xy=True)
    t = np.linspace(0.0, 1.0, 257)
    ew, _ = fwd.transform(np.full_like(t, lon_w), lat_s + t * (lat_n - lat_s))
    ee, _ = fwd.transform(np.full_like(t, lon_e), lat_s + t * (lat_n - lat_s))
    _, ns = fwd.transform(lon_w + t * (lon_e - lon_w), np.full_like(t, lat_s))
    _, nn = fwd.transform(lon_w + t * (lon_e - lon_w), np.full_like(t, lat_n))
    e0, e1 = float(np.max(ew)), float(np.min(ee))  # inner rectangle of the footprint
    n0, n1 = float(np.max(ns)), float(np.min(nn))
    if resolution is None:
        ec, nc = fwd.transform([lon_c, lon_c + r.dx, lon_c], [lat_c, lat_c, lat_c + r.dy])
        sx = math.hypot(ec[1] - ec[0], nc[1] - nc[0])
        sy = math.hypot(ec[2] - ec[0], nc[2] - nc[0])
        resolution = min(sx, sy)
    nx = int(math.floor((e1 - e0) / resolution + 1e-9)) + 1
    ny = int(math.floor((n1 - n0) / resolution + 1e-9)) + 1
    if nx < 2 or ny < 2:
        raise DEMError("the DEM covers less than two cells once reprojected; use a larger tile or a finer resolution")
    if nx * ny > MAX_CELLS:
        raise DEMError(
            f"the reprojected DEM would have {nx}x{ny} cells; set terrain.resolution (metres), e.g. "
            f"{math.ceil(resolution * math.sqrt(nx * ny / MAX_CELLS))}"
        )
    east = e0 + resolution * np.arange(nx)
    north = n0 + resolution * np.arange(ny)
    ee2, nn2 = np.meshgrid(east, north)
    lon, lat = inv.transform(ee2, nn2)
    u = (np.asarray(lon) - lon_w) / r.dx
    v = (lat_n - np.asarray(lat)) / r.dy
    grid = _bilinear(r.heights, u, v)  # rows of the result go north (row 0 = south)
    lon0, lat0 = inv.transform(e0, n0)
    geo = Georef(kind="projected", crs=crs, x0=float(e0), y0=float(n0), lat0=float(lat0), lon0=float(lon0))
    return grid, float(resolution), geo


# --------------------------------------------------------------------------- terrain


@dataclass(eq=False)
class DEMTerrain:
    """Bilinearly interpolated height grid in a local metric frame.

    Parameters
    ----------
    heights
        ``(ny, nx)`` heights in metres, ``heights[j, i]`` at ``x = i*dx``,
        ``y = j*dy`` (row 0 is the **south** edge), no NaN; ``nx, ny >= 2``.
    dx, dy
        Grid spacing in metres.
    georef
        The georeference of the local frame (None for a purely local grid).
    spec
        The scenario-file ``terrain`` object (returned by :meth:`to_dict`).
    report
        What loading did: source, CRS, shape, spacing, voids filled, ...

    Notes
    -----
    Outside the grid the height is that of the nearest grid point (constant
    extension); scenario boxes are kept inside the grid.

    **Slope bound.** On a cell, the bilinear surface's partial derivatives are
    convex combinations of the cell's edge differences, so ``|dT/dx| <= sx`` and
    ``|dT/dy| <= sy`` with ``sx = max |h[j,i+1] - h[j,i]| / dx`` and
    ``sy = max |h[j+1,i] - h[j,i]| / dy`` over the grid; hence
    ``|grad T| <= sqrt(sx^2 + sy^2) <= sqrt(2) * max(sx, sy)``, a valid Lipschitz
    constant for horizontal distance over the whole plane (clamping outside the grid
    is 1-Lipschitz). ``report["diagonal_slope"]`` gives the steepest diagonal
    difference, which never exceeds the bound (a check, not part of it).
    """

    heights: NDArray[np.float64]
    dx: float
    dy: float
    georef: Georef | None = None
    spec: dict[str, Any] = field(default_factory=lambda: {"kind": "dem"})
    report: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        h = np.ascontiguousarray(self.heights, dtype=np.float64)
        if h.ndim != 2 or h.shape[0] < 2 or h.shape[1] < 2:
            raise DEMError(f"a DEM grid needs at least 2x2 cells, got shape {h.shape}")
        if not np.all(np.isfinite(h)):
            raise DEMError("DEM heights contain NaN/inf: fill voids first (fill_voids)")
        if not (self.dx > 0 and self.dy > 0):
            raise DEMError(f"DEM spacing must be positive, got dx={self.dx}, dy={self.dy}")
        self.heights = h
        h.setflags(write=False)
        sx = float(np.max(np.abs(np.diff(h, axis=1)))) / self.dx
        sy = float(np.max(np.abs(np.diff(h, axis=0)))) / self.dy
        diag = math.hypot(self.dx, self.dy)
        sd = max(float(np.max(np.abs(h[1:, 1:] - h[:-1, :-1]))), float(np.max(np.abs(h[1:, :-1] - h[:-1, 1:])))) / diag
        self._slope = math.hypot(sx, sy)
        self.report.update({
            "shape": [int(h.shape[0]), int(h.shape[1])], "spacing": [float(self.dx), float(self.dy)],
            "extent": [float(self.x_max), float(self.y_max)], "min": float(h.min()), "max": float(h.max()),
            "slope_x": sx, "slope_y": sy, "diagonal_slope": sd, "slope_bound": self._slope,
        })

    # Terrain protocol -----------------------------------------------------------
    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Terrain height (metres) at local points; broadcasts ``x`` against ``y``."""
        xa, ya = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return _bilinear(self.heights, xa / self.dx, ya / self.dy)

    @property
    def slope_bound(self) -> float:
        """Lipschitz constant of :meth:`height` for horizontal distance (see Notes)."""
        return self._slope

    def to_dict(self) -> dict[str, Any]:
        """The scenario-file ``terrain`` object that rebuilds this terrain."""
        return dict(self.spec)

    # helpers ----------------------------------------------------------------------
    @property
    def x_max(self) -> float:
        """Largest local x covered by the grid (the smallest is 0)."""
        return (self.heights.shape[1] - 1) * self.dx

    @property
    def y_max(self) -> float:
        """Largest local y covered by the grid (the smallest is 0)."""
        return (self.heights.shape[0] - 1) * self.dy

    def contains(self, x: ArrayLike, y: ArrayLike, tol: float = 1e-6) -> NDArray[np.bool_]:
        """Whether local points lie on the grid (not in the constant extension)."""
        xa, ya = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        return (xa >= -tol) & (xa <= self.x_max + tol) & (ya >= -tol) & (ya <= self.y_max + tol)

    def range_over(self, xlim: tuple[float, float], ylim: tuple[float, float]) -> tuple[float, float]:
        """Min and max of the interpolated height over a local rectangle (exact for bilinear)."""
        ny, nx = self.heights.shape
        i0 = int(np.clip(math.floor(xlim[0] / self.dx), 0, nx - 1))
        i1 = int(np.clip(math.ceil(xlim[1] / self.dx), 0, nx - 1))
        j0 = int(np.clip(math.floor(ylim[0] / self.dy), 0, ny - 1))
        j1 = int(np.clip(math.ceil(ylim[1] / self.dy), 0, ny - 1))
        block = self.heights[j0:j1 + 1, i0:i1 + 1]
        return float(block.min()), float(block.max())

    @classmethod
    def from_file(
        cls,
        path: str | Path,
        *,
        fill: str = "nearest",
        crs: str | None = None,
        resolution: float | None = None,
        spec_path: str | None = None,
    ) -> DEMTerrain:
        """Load a GeoTIFF or SRTM ``.hgt`` DEM.

        Parameters
        ----------
        path
            The DEM file.
        fill
            Void filling: ``"nearest"`` (default), ``"idw"`` or ``"none"`` (see :func:`fill_voids`).
        crs
            CRS of a raster that has none (or to override a wrong one), e.g. ``"EPSG:4326"``.
        resolution
            Grid spacing in metres after reprojecting a geographic raster (default:
            the finer of the raster's two spacings at its centre).
        spec_path
            The path to record in :meth:`to_dict` (default: the absolute path).

        Raises
        ------
        DEMError
            Unreadable/non-raster file, all-void tile, a CRS whose units are not
            metres or degrees, a grid too large.
        """
        p = Path(path)
        if not p.exists():
            raise DEMError(f"DEM file {p} does not exist (terrain.path is relative to the scenario file)")
        if p.is_dir():
            raise DEMError(f"DEM path {p} is a directory; terrain.path must name a GeoTIFF or SRTM .hgt file")
        if not p.is_file():
            raise DEMError(f"DEM path {p} is not a regular file (a device or pipe?); terrain.path must name a "
                           "GeoTIFF or SRTM .hgt file")
        if resolution is not None and (isinstance(resolution, bool) or not isinstance(resolution, int | float)
                                       or not math.isfinite(resolution) or resolution <= 0):
            raise DEMError(f"terrain.resolution must be a positive number of metres, got {resolution!r}")
        if p.suffix.lower() == ".hgt":
            pyproj = require_pyproj()
            h, lon_w, lat_n, step = read_hgt(p)
            raster = _Raster(h, lon_w, lat_n, step, step, pyproj.CRS.from_epsg(4326), "hgt")
            if crs is not None:
                raster.crs = _user_crs(crs)
        else:
            raster = _read_geotiff(p, crs)
        hcrs = _horizontal_crs(raster.crs)
        raster.voids = int(np.sum(~np.isfinite(raster.heights)))
        raster.heights, filled = fill_voids(raster.heights, fill)
        report: dict[str, Any] = {
            "path": str(p), "format": raster.fmt, "source_crs": hcrs.to_string(),
            "voids": raster.voids, "filled": filled, "fill": fill,
        }
        if hcrs.is_geographic:
            grid, res, geo = _geographic_to_utm(raster, resolution)
            dx = dy = res
            report["reprojected"] = True
        elif hcrs.is_projected:
            unit = hcrs.axis_info[0].unit_name if hcrs.axis_info else "unknown"
            factor = hcrs.axis_info[0].unit_conversion_factor if hcrs.axis_info else float("nan")
            if not math.isclose(factor, 1.0, rel_tol=1e-9):
                raise DEMError(
                    f"{p.name} uses {hcrs.name!r} whose horizontal unit is {unit!r}, not metres; "
                    "reproject it to a metric CRS first (e.g. gdalwarp -t_srs EPSG:326zz for UTM zone zz)"
                )
            if resolution is not None:
                raise DEMError("terrain.resolution applies to geographic rasters only; resample projected ones first")
            grid = raster.heights[::-1, :]  # row 0 = south
            dx, dy = raster.dx, raster.dy
            y_south = raster.y_first - (raster.heights.shape[0] - 1) * raster.dy
            lon0, lat0 = require_pyproj().Transformer.from_crs(hcrs, "EPSG:4326", always_xy=True).transform(
                raster.x_first, y_south)
            epsg = hcrs.to_epsg()
            geo = Georef(kind="projected", crs=f"EPSG:{epsg}" if epsg else hcrs.to_wkt(), x0=raster.x_first,
                         y0=float(y_south), lat0=float(lat0), lon0=float(lon0))
            report["reprojected"] = False
        else:
            raise DEMError(f"{p.name}: CRS {hcrs.name!r} is neither geographic nor projected; use a standard CRS")
        report["crs"] = geo.crs
        spec: dict[str, Any] = {"kind": "dem", "path": spec_path if spec_path is not None else str(p.resolve()),
                                "fill": fill}
        if crs is not None:
            spec["crs"] = crs
        if resolution is not None:
            spec["resolution"] = float(resolution)
        return cls(np.array(grid), float(dx), float(dy), georef=geo, spec=spec, report=report)
