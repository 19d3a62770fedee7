"""Digital elevation models as planning terrain (SPEC §9.6, §9.10).

:class:`DEMTerrain` implements the Terrain protocol of ``pcaoa.uav.world.terrain`` over a
regular grid of heights in a local metric frame (``x`` east, ``y`` north, metres;
``(0, 0)`` is the south-west grid node). Inputs (read by :mod:`pcaoa.uav.world.raster`):
a **GeoTIFF** (or any single-band raster GDAL reads) through rasterio, an **SRTM
``.hgt``** tile, or several tiles (a list or a folder) forming one mosaic, optionally
read only inside a window around the mission.

**The proof is about the raster the user gave.** No DEM is resampled onto another grid:

* a projected raster (metres; a CRS in feet is refused) is used in its own grid, the
  local frame being its CRS shifted to the south-west sample;
* a geographic raster (longitude/latitude) is used in its own grid too, through the
  ``lonlat`` frame of :func:`pcaoa.uav.world.geo.lonlat_georef` (``x``, ``y`` affine in
  longitude and latitude): the source's bilinear interpolant *is* the bilinear grid in
  metres. The frame's horizontal scale error (east-west distances off by about
  ``tan(lat) dlat`` away from the reference latitude, the middle of the area) is
  reported as ``report["scale_error"]``; heights and hence clearances are exact.

``resolution`` (metres) asks for a coarser working grid: every ``k``-th source sample per
axis (``k = max(1, round(resolution / spacing))``), so working nodes *are* source samples.
Then, on each working cell ``C``, the working surface ``W`` and the source interpolant
``S`` are both bilinear on every source cell inside ``C`` (the restriction of a bilinear
function to an axis-aligned sub-rectangle is bilinear), so ``S - W`` is of the form
``a + b x + c y + d x y`` there and its extremes lie at source samples:

``e_C = max |S(q) - W(q)|`` over the source samples ``q`` of ``C`` (its borders included)

is the exact supremum of ``|S - W|`` on ``C`` (the SPEC §9.10 bound with both grids
aligned, so the "distance between the grids" term is zero). The proof uses the bilinear
envelopes ``W ± ê`` with ``ê`` the bilinear grid whose node value is the largest ``e_C``
of the (up to four) cells around the node: on ``C``, ``ê`` is a convex combination of
values ``>= e_C``, so ``W - ê <= S <= W + ê`` everywhere. The clearance is proven above
the upper envelope and ``agl_max`` below the lower one (:meth:`DEMTerrain.envelope`);
AGL numbers are reported against ``S`` itself. With ``resolution`` unset ``k = 1`` and
both envelopes are ``S``.

``vertical_error`` (metres, >= 0; e.g. about 16 m for SRTM at 90 %) is the DEM's own
error: every proof adds it to the clearance and subtracts it from ``agl_max``
(:class:`pcaoa.uav.safety.validity.Validity`).

Voids and nodata cells are filled (nearest valid cell, or inverse-distance weighting of
the valid cells around each void); ``DEMTerrain.report`` says how many, ``void_cells`` marks
them and a plan states them (:mod:`pcaoa.uav.world.voids`: proven against the filled surface).

Getting a real DEM: SRTM tiles (public domain, NASA/USGS) and the Copernicus GLO-30
DEM are distributed by the national space agencies' and the USGS's public data
portals; download the ``.hgt`` (or GeoTIFF) tiles that cover your area and put their
paths (or their folder) into the scenario's ``terrain.path``. ``pip install pcaoa[geo]``
installs the readers (rasterio, pyproj).

References
----------
.. [1] T. G. Farr et al., "The Shuttle Radar Topography Mission", *Reviews of
   Geophysics* 45, RG2004, 2007 (tile layout, voids).
.. [2] D. Shepard, "A two-dimensional interpolation function for irregularly-spaced
   data", *Proc. ACM National Conference*, 1968 (inverse-distance weighting).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .geo import Georef, lonlat_georef, lonlat_scale_error, metres_per_degree, require_pyproj
from .raster import DEMError, Raster, read_hgt, read_mosaic, resolve_paths, tile_info
from .voids import void_cells

__all__ = [
    "DEMError",
    "DEMTerrain",
    "read_hgt",
    "fill_voids",
    "load_dem",
    "coarse_error",
    "FILL_METHODS",
    "DEFAULT_Z_MARGIN",
]

FILL_METHODS = ("nearest", "idw", "none")
#: refuse to read more source samples than this (give a bbox around the mission)
MAX_CELLS = 30_000_000
#: default head room above the highest terrain + clearance for the z bound (metres)
DEFAULT_Z_MARGIN = 150.0
#: added to every per-cell bound of |source - working| (rounding of two bilinear evaluations)
ERROR_TOL = 1e-7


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


def _edge_maxima(h: NDArray[np.float64]) -> tuple[float, float, float]:
    """Largest ``|difference|`` along x-edges, y-edges and both diagonals of a grid (in blocks of rows)."""
    ny, nx = h.shape
    rows = max(1, 2_000_000 // nx)  # bounded temporaries on a large mosaic
    ex = ey = ed = 0.0
    for j0 in range(0, ny, rows):
        b = h[j0:min(ny, j0 + rows + 1)]
        ex = max(ex, float(np.max(np.abs(np.diff(b[:rows], axis=1)))))
        if b.shape[0] > 1:
            ey = max(ey, float(np.max(np.abs(np.diff(b, axis=0)))))
            ed = max(ed, float(np.max(np.abs(b[1:, 1:] - b[:-1, :-1]))), float(np.max(np.abs(b[1:, :-1] - b[:-1, 1:]))))
    return ex, ey, ed


def _grid_slope(h: NDArray[np.float64], dx: float, dy: float) -> tuple[float, float]:
    """Largest x- and y-edge slopes of a grid (see :class:`DEMTerrain`, Notes)."""
    ex, ey, _ = _edge_maxima(h)
    return ex / dx, ey / dy


def coarse_error(source: NDArray[np.float64], step: tuple[int, int]) -> NDArray[np.float64]:
    """Per working cell, the exact ``max |S - W|`` of a grid coarsened to every ``step``-th sample.

    Parameters
    ----------
    source
        ``(ry, rx)`` source heights (row 0 south), with ``ry - 1`` and ``rx - 1`` multiples of
        ``step = (sy, sx)``.
    step
        Working nodes are ``source[::sy, ::sx]``.

    Returns
    -------
    ndarray
        ``(ny - 1, nx - 1)``: over each working cell, the largest ``|S(q) - W(q)|`` over the
        source samples ``q`` of the cell, borders included, which is the supremum of
        ``|S - W|`` on the cell (module docstring).
    """
    sy, sx = step
    w = source[::sy, ::sx]
    ny, nx = w.shape
    ic = np.arange(source.shape[1])
    i = np.minimum(ic // sx, nx - 2)
    fx = (ic - i * sx) / sx
    wx = (1.0 - fx) * w[:, i] + fx * w[:, i + 1]  # W along the working rows, at every source column
    jr = np.arange(source.shape[0])
    j = np.minimum(jr // sy, ny - 2)
    fy = ((jr - j * sy) / sy)[:, None]
    d = np.abs(source - ((1.0 - fy) * wx[j] + fy * wx[j + 1]))  # |S - W| at every source sample
    rows = np.maximum(d[:, :-1].reshape(d.shape[0], nx - 1, sx).max(axis=2), d[:, sx::sx])
    return np.maximum(rows[:-1].reshape(ny - 1, sy, nx - 1).max(axis=1), rows[sy::sy])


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
    vertical_error
        The DEM's own vertical error (metres, >= 0): added to the clearance and taken from
        ``agl_max`` by every proof.
    void_cells
        Source-grid cells (row 0 south) with a filled void corner sample, or None
        (:mod:`pcaoa.uav.world.voids`: what a plan says about them).
    source, step
        The source grid this one was coarsened from (``heights == source[::sy, ::sx]``,
        ``step = (sy, sx)``), or None: then the proof envelopes of :meth:`envelope` are
        ``heights ± ê`` (module docstring), else ``heights`` itself.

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
    difference, which never exceeds the bound (a check, not part of it). The
    envelopes' constant is the largest of the three grids' (``envelope_slope_bound``).
    """

    heights: NDArray[np.float64]
    dx: float
    dy: float
    georef: Georef | None = None
    spec: dict[str, Any] = field(default_factory=lambda: {"kind": "dem"})
    report: dict[str, Any] = field(default_factory=dict)
    vertical_error: float = 0.0
    source: NDArray[np.float64] | None = None
    step: tuple[int, int] = (1, 1)
    void_cells: NDArray[np.bool_] | None = None

    def __post_init__(self) -> None:
        h = np.ascontiguousarray(self.heights, dtype=np.float64)
        if h.ndim != 2 or h.shape[0] < 2 or h.shape[1] < 2:
            raise DEMError(f"a DEM grid needs at least 2x2 cells, got shape {h.shape}")
        if not np.all(np.isfinite(h)):
            raise DEMError("DEM heights contain NaN/inf: fill voids first (fill_voids)")
        if not (self.dx > 0 and self.dy > 0):
            raise DEMError(f"DEM spacing must be positive, got dx={self.dx}, dy={self.dy}")
        ve = self.vertical_error
        if isinstance(ve, bool) or not isinstance(ve, int | float) or not (math.isfinite(ve) and ve >= 0):
            raise DEMError(f"terrain.vertical_error must be a number of metres >= 0 (e.g. 16 for SRTM at 90 %), "
                           f"got {ve!r}")
        self.vertical_error = float(ve)
        self.heights = h
        h.setflags(write=False)
        ex, ey, ed = _edge_maxima(h)
        sx, sy, sd = ex / self.dx, ey / self.dy, ed / math.hypot(self.dx, self.dy)
        self._slope = math.hypot(sx, sy)
        self._set_envelope()
        self.report.update({
            "shape": [int(h.shape[0]), int(h.shape[1])], "spacing": [float(self.dx), float(self.dy)],
            "extent": [float(self.x_max), float(self.y_max)], "min": float(h.min()), "max": float(h.max()),
            "slope_x": sx, "slope_y": sy, "diagonal_slope": sd, "slope_bound": self._slope,
            "source_error_max": self.source_error_max, "vertical_error": self.vertical_error,
        })

    def _set_envelope(self) -> None:
        h = self.heights
        self.upper_heights = self.lower_heights = h
        self.source_error_max = 0.0
        self.envelope_slope_bound = self._slope
        if self.source is None or tuple(self.step) == (1, 1):
            self.source = None
            return
        sy, sx = (int(v) for v in self.step)
        src = np.ascontiguousarray(self.source, dtype=np.float64)
        if src.shape != ((h.shape[0] - 1) * sy + 1, (h.shape[1] - 1) * sx + 1) or not np.array_equal(
                src[::sy, ::sx], h):
            raise DEMError(f"the source grid {src.shape} is not the one these {h.shape} heights were taken from "
                           f"every {self.step} samples")
        src.setflags(write=False)
        self.source, self.step = src, (sy, sx)
        e = coarse_error(src, (sy, sx)) + ERROR_TOL
        pad = np.pad(e, 1)
        node = np.maximum.reduce([pad[:-1, :-1], pad[1:, :-1], pad[:-1, 1:], pad[1:, 1:]])  # cells around a node
        self.upper_heights, self.lower_heights = h + node, h - node
        self.source_error_max = float(e.max())
        self.report["source_error_mean"] = float(e.mean())
        self.envelope_slope_bound = max(self._slope, *(math.hypot(*_grid_slope(g, self.dx, self.dy))
                                                       for g in (self.upper_heights, self.lower_heights)))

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

    # the source and the proof envelopes --------------------------------------------
    def source_height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """The source raster's bilinear interpolant at local points (the working grid's when not coarsened)."""
        if self.source is None:
            return self.height(x, y)
        xa, ya = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        sy, sx = self.step
        return _bilinear(self.source, xa * (sx / self.dx), ya * (sy / self.dy))

    def envelope(self, x: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                            NDArray[np.float64]]:
        """``(lower, upper, source)`` heights at local points: ``lower <= source <= upper`` everywhere.

        The proof checks the clearance above ``upper`` and ``agl_max`` below ``lower``; both are
        bilinear grids (``heights ± ê``, module docstring) whose Lipschitz constant is at most
        :attr:`envelope_slope_bound`.
        """
        if self.source is None:
            h = self.height(x, y)
            return h, h, h
        xa, ya = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        u, v = xa / self.dx, ya / self.dy
        return (_bilinear(self.lower_heights, u, v), _bilinear(self.upper_heights, u, v), self.source_height(xa, ya))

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
    def from_file(cls, path: str | Path | list[str | Path], *, fill: str = "nearest", crs: str | None = None,
                  resolution: float | None = None, spec_path: Any = None,
                  window: tuple[float, float, float, float] | None = None, vertical_error: float = 0.0,
                  base_dir: str | Path | None = None) -> DEMTerrain:
        """Load a GeoTIFF or SRTM ``.hgt`` DEM, a list of tiles or a folder of them (:func:`load_dem`)."""
        return load_dem(path, fill=fill, crs=crs, resolution=resolution, spec_path=spec_path, window=window,
                        vertical_error=vertical_error, base_dir=base_dir)


# --------------------------------------------------------------------------- loading


def _check_resolution(resolution: Any) -> None:
    if resolution is not None and (isinstance(resolution, bool) or not isinstance(resolution, int | float)
                                   or not math.isfinite(resolution) or resolution <= 0):
        raise DEMError(f"terrain.resolution must be a positive number of metres, got {resolution!r}")


def _frame(r: Raster, name: str) -> tuple[Georef, float, float, dict[str, Any]]:
    """The local frame of a raster in its own grid: georef, spacing in metres and what to report."""
    hcrs = r.crs
    y_south = r.y_first - (r.heights.shape[0] - 1) * r.dy
    if hcrs.is_geographic:
        lat_ref = 0.5 * (y_south + r.y_first)
        geo = lonlat_georef(r.x_first, y_south, lat_ref)
        return geo, r.dx * geo.kx, r.dy * geo.ky, {
            "reprojected": False, "crs": "lonlat (the source grid's own frame)",
            "scale_error": lonlat_scale_error(lat_ref, y_south, r.y_first)}
    if not hcrs.is_projected:
        raise DEMError(f"{name}: CRS {hcrs.name!r} is neither geographic nor projected; use a standard CRS")
    unit = hcrs.axis_info[0].unit_name if hcrs.axis_info else "unknown"
    factor = hcrs.axis_info[0].unit_conversion_factor if hcrs.axis_info else float("nan")
    if not math.isclose(factor, 1.0, rel_tol=1e-9):
        raise DEMError(f"{name} uses {hcrs.name!r} whose horizontal unit is {unit!r}, not metres; "
                       "reproject it to a metric CRS first (e.g. gdalwarp -t_srs EPSG:326zz for UTM zone zz)")
    lon0, lat0 = require_pyproj().Transformer.from_crs(hcrs, "EPSG:4326", always_xy=True).transform(
        r.x_first, y_south)
    epsg = hcrs.to_epsg()
    geo = Georef(kind="projected", crs=f"EPSG:{epsg}" if epsg else hcrs.to_wkt(), x0=r.x_first, y0=float(y_south),
                 lat0=float(lat0), lon0=float(lon0))
    return geo, r.dx, r.dy, {"reprojected": False, "crs": geo.crs, "scale_error": 0.0}


def load_dem(path: str | Path | list[str | Path], *, fill: str = "nearest", crs: str | None = None,
             resolution: float | None = None, spec_path: Any = None,
             window: tuple[float, float, float, float] | None = None, vertical_error: float = 0.0,
             base_dir: str | Path | None = None) -> DEMTerrain:
    """Load a DEM (one file, a list of tiles or a folder) as a :class:`DEMTerrain` in its own grid.

    Parameters
    ----------
    path
        A GeoTIFF / ``.hgt`` file, a list of them, or a folder (:func:`pcaoa.uav.world.raster.resolve_paths`).
    fill
        Void filling: ``"nearest"`` (default), ``"idw"`` or ``"none"`` (see :func:`fill_voids`).
    crs
        CRS of rasters that have none (or to override a wrong one), e.g. ``"EPSG:4326"``.
    resolution
        Working spacing in metres: every ``k``-th sample is kept, ``k = max(1, round(resolution
        / spacing))`` per axis, and the proof adds the exact per-cell bound of the difference
        (module docstring). Default: the source grid itself.
    spec_path
        What to record as ``path`` in :meth:`DEMTerrain.to_dict` (default: the absolute path(s)).
    window
        ``(west, south, east, north)`` in degrees: read only the samples around it.
    vertical_error
        The DEM's vertical error in metres (>= 0).
    base_dir
        Folder that relative paths are taken from.

    Raises
    ------
    DEMError
        Missing/unreadable files, an empty folder, tiles in different CRSs or spacings, an
        uncovered window, an all-void area, a CRS whose units are not metres or degrees, a
        negative ``vertical_error``, an area too large to read.
    """
    _check_resolution(resolution)
    paths = resolve_paths(path, base_dir)
    pad = 1
    if resolution is not None and window is not None:  # room for the coarse grid's last cell inside the data
        info = tile_info(paths[0], crs)
        k = metres_per_degree(0.5 * (window[1] + window[3])) if info.crs.is_geographic else (1.0, 1.0)
        pad = 1 + max(1, round(resolution / min(info.dx * k[0], info.dy * k[1])))
    raster = read_mosaic(paths, crs=crs, window=window, max_cells=MAX_CELLS, pad=pad)
    raster.voids = int(np.sum(~np.isfinite(raster.heights)))
    void = ~np.isfinite(raster.heights[::-1, :]) if raster.voids else None
    if fill not in FILL_METHODS or raster.voids:
        heights, filled = fill_voids(raster.heights, fill)
    else:  # nothing to fill: no copy (a large mosaic is read once, flipped once)
        heights, filled = raster.heights, 0
    name = paths[0].name if len(paths) == 1 else f"{len(paths)} tiles"
    geo, dx, dy, frame = _frame(raster, name)
    raster.heights = np.empty((0, 0))
    src = heights[::-1, :]  # row 0 = south
    step = (1, 1) if resolution is None else (max(1, round(resolution / dy)), max(1, round(resolution / dx)))
    ny, nx = (src.shape[0] - 1) // step[0] + 1, (src.shape[1] - 1) // step[1] + 1
    if nx < 2 or ny < 2:
        raise DEMError(f"{name}: terrain.resolution {resolution} m leaves less than two grid nodes per axis; "
                       "use a finer resolution or a larger area")
    src = src[:(ny - 1) * step[0] + 1, :(nx - 1) * step[1] + 1]
    report: dict[str, Any] = {
        "path": str(paths[0]) if len(paths) == 1 else [str(p) for p in paths], "format": raster.fmt,
        "tiles": raster.tiles, "source_crs": raster.crs.to_string(), "voids": raster.voids, "filled": filled,
        "fill": fill, "source_shape": [int(v) for v in src.shape], "source_spacing": [float(dx), float(dy)],
        "step": [int(step[1]), int(step[0])], **frame}
    if window is not None:
        report["window"] = [float(v) for v in window]
        if raster.crs.is_geographic and raster.extent is not None:
            report["dem_extent"] = [float(v) for v in raster.extent]  # west, south, east, north of all tiles
    if spec_path is None:
        spec_path = str(paths[0].resolve()) if not isinstance(path, list | tuple) else [str(p.resolve()) for p in
                                                                                         paths]
    spec: dict[str, Any] = {"kind": "dem", "path": spec_path, "fill": fill}
    for key, val in (("crs", crs), ("resolution", resolution), ("window", window)):
        if val is not None:
            spec[key] = float(val) if key == "resolution" else (list(val) if key == "window" else val)
    if vertical_error:
        spec["vertical_error"] = vertical_error
    work = np.array(src[::step[0], ::step[1]])
    cells = None if void is None else void_cells(void[:src.shape[0], :src.shape[1]])
    source = np.ascontiguousarray(src) if step != (1, 1) else None
    del heights, src
    return DEMTerrain(work, float(dx * step[1]), float(dy * step[0]), georef=geo, spec=spec, report=report,
                      vertical_error=vertical_error, source=source, step=step, void_cells=cells)
