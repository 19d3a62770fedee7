"""A real DEM that ships with a dependency: matplotlib's ``jacksboro_fault_dem.npz`` (the ``jacksboro`` preset).

**Provenance.** Matplotlib (the ``plot`` extra, ``pip install "pcaoa[plot]"``) ships
``mpl-data/sample_data/jacksboro_fault_dem.npz``, read with
``matplotlib.cbook.get_sample_data``. It was added in matplotlib pull request #3291
(J. Kington, 2014, for the ``LightSource`` hill-shading example) as "some SRTM
elevation data (public domain)": Shuttle Radar Topography Mission heights (NASA/USGS),
which as a work of the U.S. Government is in the public domain. The file holds
``elevation`` (344 × 403 int16, metres, 236 to 1076), ``dx = dy = 1/1200`` degree
(3 arc-seconds, about 93 m north-south and 74 m east-west there) and the extent
``xmin = -84.41375``, ``xmax = -84.07792`` (longitude) and ``ymin = 36.73292``,
``ymax = 36.44625`` (latitude, the first row's edge first). The extents are the outer
edges of the cells: ``(xmax − xmin) / dx = 403`` and ``(ymin − ymax) / dy = 344``
exactly, so sample ``[j, i]`` (row 0 north, as the file's ``ymin > ymax`` and
matplotlib's own examples read it) is the centre of its cell, at longitude
``xmin + (i + ½) dx`` and latitude ``ymin − (j + ½) dy``. The area is the Cumberland
Mountains around the Jacksboro fault on the Tennessee-Kentucky border, USA (heights
in metres above mean sea level, SRTM's EGM96 datum).

**Frame.** The grid is used as it is, in its own ``lonlat`` frame
(:func:`pcaoa.uav.world.geo.lonlat_georef`, pure numpy: no pyproj needed), so the planner and
the proof work on the SRTM samples themselves (SPEC §9.10); ``resolution`` coarsens it to
every ``k``-th sample with the exact per-cell error bound of :mod:`pcaoa.uav.world.dem`.

**Large areas.** :func:`mirrored_tiling` writes a mosaic of GeoTIFF (or ``.hgt``) tiles of
any size built from this DEM by mirroring it at its edges (a continuous surface with real
relief), optionally refined to 1 arc-second (about 30 m) samples: the real-missions
benchmark's 100 and 200 km areas.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import MissingDependencyError
from .dem import DEMError, DEMTerrain, _bilinear
from .geo import lonlat_georef, lonlat_scale_error

__all__ = ["SAMPLES", "sample_terrain", "read_sample", "mirrored_tiling"]

#: sample DEMs this module knows: name -> matplotlib sample-data file
SAMPLES = {"jacksboro": "jacksboro_fault_dem.npz"}
DEFAULT_RESOLUTION = 90.0


def read_sample(name: str) -> dict[str, Any]:
    """The arrays of a sample DEM: ``elevation`` (row 0 north), ``lon_w``, ``lat_n`` (cell centres), ``dx``, ``dy``.

    Raises
    ------
    MissingDependencyError
        Without matplotlib (``pip install "pcaoa[plot]"``).
    DEMError
        An unknown sample name, or a file whose fields are not as documented.
    """
    if name not in SAMPLES:
        raise DEMError(f"terrain.sample {name!r} unknown: samples are {', '.join(SAMPLES)}")
    with np.load(_sample_file(name)) as d:
        z, dx, dy = np.asarray(d["elevation"], dtype=float), float(d["dx"]), float(d["dy"])
        xmin, xmax, y_first, y_last = (float(d[k]) for k in ("xmin", "xmax", "ymin", "ymax"))
    rows, cols = z.shape
    if not (math.isclose((xmax - xmin) / dx, cols, abs_tol=1e-6) and math.isclose((y_first - y_last) / dy, rows,
                                                                                     abs_tol=1e-6)):
        raise DEMError(f"{SAMPLES[name]}: the extent does not match the grid; this matplotlib ships a different file")
    return {"elevation": z, "lon_w": xmin + 0.5 * dx, "lat_n": y_first - 0.5 * dy, "dx": dx, "dy": dy}


def _sample_file(name: str) -> Path:
    """matplotlib's sample-data file of ``name``, found without importing matplotlib when it can be.

    ``matplotlib.cbook.get_sample_data`` reads ``<package>/mpl-data/sample_data/<file>``; the package
    folder is located without running its ``__init__`` (0.1-0.3 s of CPU), and ``cbook`` is asked only
    when the file is not there (another layout).
    """
    import importlib.util

    try:
        spec = importlib.util.find_spec("matplotlib")
    except (ImportError, ValueError):
        spec = None
    if spec is None:
        raise MissingDependencyError(
            f"the {name!r} terrain is a DEM that matplotlib ships as sample data; install it with "
            'pip install "pcaoa[plot]"'
        )
    for folder in spec.submodule_search_locations or ():
        path = Path(folder) / "mpl-data" / "sample_data" / SAMPLES[name]
        if path.is_file():
            return path
    from matplotlib import cbook

    return Path(cbook.get_sample_data(SAMPLES[name], asfileobj=False))


def sample_terrain(spec: dict[str, Any]) -> DEMTerrain:
    """The :class:`~pcaoa.uav.world.dem.DEMTerrain` of ``{"kind": "dem", "sample": NAME, "resolution": metres}``.

    ``resolution`` (default 90 m, at least 10) keeps every ``k``-th sample per axis with
    ``k = max(1, round(resolution / spacing))`` (1 for jacksboro's 74 x 93 m samples at 90 m);
    ``vertical_error`` (metres, default 0) is the DEM's own error (:class:`DEMTerrain`).
    """
    unknown = set(spec) - {"kind", "sample", "resolution", "vertical_error"}
    if unknown:
        raise DEMError(f"a sample terrain takes sample, resolution and vertical_error, not {sorted(unknown)}")
    res = spec.get("resolution", DEFAULT_RESOLUTION)
    if isinstance(res, bool) or not isinstance(res, int | float) or not (math.isfinite(res) and res >= 10.0):
        raise DEMError(f"terrain.resolution must be a number of metres >= 10, got {res!r}")
    d = read_sample(str(spec.get("sample")))
    z = d["elevation"][::-1]  # row 0 south
    rows = z.shape[0]
    lat_s, lon_w = d["lat_n"] - (rows - 1) * d["dy"], d["lon_w"]
    lat_ref = 0.5 * (lat_s + d["lat_n"])
    geo = lonlat_georef(lon_w, lat_s, lat_ref)  # AMSL = z
    dx, dy = d["dx"] * geo.kx, d["dy"] * geo.ky
    step = (max(1, round(res / dy)), max(1, round(res / dx)))
    ny, nx = (z.shape[0] - 1) // step[0] + 1, (z.shape[1] - 1) // step[1] + 1
    if nx < 2 or ny < 2:
        raise DEMError(f"terrain.resolution {res} m leaves less than two grid nodes; use a finer one")
    src = np.ascontiguousarray(z[:(ny - 1) * step[0] + 1, :(nx - 1) * step[1] + 1])
    report = {"source": f"matplotlib sample data {SAMPLES[str(spec['sample'])]} (SRTM, public domain)",
              "format": "npz", "source_crs": "EPSG:4326", "voids": 0, "filled": 0, "reprojected": False,
              "crs": "lonlat (the source grid's own frame)", "step": [int(step[1]), int(step[0])],
              "source_shape": [int(v) for v in src.shape], "source_spacing": [float(dx), float(dy)],
              "scale_error": lonlat_scale_error(lat_ref, lat_s, d["lat_n"])}
    out: dict[str, Any] = {"kind": "dem", "sample": str(spec["sample"]), "resolution": float(res)}
    ve = spec.get("vertical_error", 0.0)
    if ve:
        out["vertical_error"] = ve
    return DEMTerrain(np.array(src[::step[0], ::step[1]]), float(dx * step[1]), float(dy * step[0]), georef=geo,
                      spec=out, report=report, vertical_error=ve, source=src if step != (1, 1) else None, step=step)


def _fold(index: NDArray[np.int64], n: int) -> NDArray[np.int64]:
    """Indices of a grid of ``n`` samples mirrored at its edges: 0, 1, ..., n-1, n-2, ..., 1, 0, 1, ..."""
    period = 2 * (n - 1)
    m = np.mod(index, period)
    return np.where(m < n, m, period - m)


def mirrored_tiling(out_dir: str | Path, *, tiles: tuple[int, int] = (2, 2), tile_samples: int | None = None,
                    refine: int = 1, sample: str = "jacksboro", fmt: str = "tif") -> list[Path]:
    """Write a large real-relief DEM as tiles: a sample DEM mirrored at its edges, optionally refined.

    The sample (e.g. jacksboro: 3 arc-second SRTM) is first refined ``refine`` times by
    bilinear interpolation (``refine=3``: 1 arc-second, about 30 m samples), then extended
    to any size by mirroring (sample ``(j, i)`` of the large grid is sample
    ``(fold(j), fold(i))`` of the refined one: continuous, with the sample's real slopes).
    The large grid starts at the sample's north-west sample and runs east and south.

    Parameters
    ----------
    out_dir
        Folder to write into (created if needed).
    tiles
        ``(columns, rows)`` of tiles, west to east and north to south.
    tile_samples
        Samples per tile side for ``fmt="tif"`` (default ``300 * refine``: a quarter degree,
        see Notes). For ``fmt="hgt"`` tiles are one degree: 1201 (``refine=1``) or 3601
        (``refine=3``) samples, sharing their edge rows, named by their south-west corner
        (the mosaic is then placed with its north-west corner at the whole degree north-west
        of the sample).
    refine
        Refinement factor (1 = the sample's own spacing).
    sample
        The sample DEM (:data:`SAMPLES`).
    fmt
        ``"tif"`` (float32 GeoTIFF, EPSG:4326, through rasterio) or ``"hgt"``.

    Returns
    -------
    list of Path
        The tile files, row by row from the north-west; pass them (or ``out_dir``) as
        ``terrain.path``.

    Notes
    -----
    A GeoTIFF tile of ``tile_samples`` samples per side at 1/(1200 refine) degree spans
    ``tile_samples / (1200 refine)`` degrees; the default (a quarter degree, about
    22 km east-west by 28 km north-south at jacksboro's latitude) keeps each tile small. Tiles do not
    overlap (each sample is in one tile). Memory: one tile at a time.

    Examples
    --------
    >>> import tempfile
    >>> paths = mirrored_tiling(tempfile.mkdtemp(), tiles=(2, 1), tile_samples=100)  # doctest: +SKIP
    """
    if fmt not in ("tif", "hgt"):
        raise DEMError(f"fmt {fmt!r} unknown: use 'tif' or 'hgt'")
    if not (isinstance(refine, int) and refine >= 1) or (fmt == "hgt" and refine not in (1, 3)):
        raise DEMError(f"refine must be an integer >= 1 (1 or 3 for .hgt tiles), got {refine!r}")
    nt_x, nt_y = (int(v) for v in tiles)
    if nt_x < 1 or nt_y < 1:
        raise DEMError(f"tiles must be two positive counts (columns, rows), got {tiles!r}")
    d = read_sample(sample)
    z = d["elevation"]  # row 0 north
    rows, cols = z.shape
    jj = np.arange((rows - 1) * refine + 1) / refine
    ii = np.arange((cols - 1) * refine + 1) / refine
    fine = _bilinear(z, ii[None, :], jj[:, None])
    step = d["dx"] / refine
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if fmt == "hgt":
        n = 1200 * refine + 1
        lon0, lat_top = math.floor(d["lon_w"]), math.ceil(d["lat_n"])
        paths = []
        for ty in range(nt_y):
            for tx in range(nt_x):
                block = fine[_fold(np.arange(n) + ty * (n - 1), fine.shape[0])[:, None],
                             _fold(np.arange(n) + tx * (n - 1), fine.shape[1])[None, :]]
                lat, lon = lat_top - ty - 1, lon0 + tx
                name = f"{'N' if lat >= 0 else 'S'}{abs(lat):02d}{'E' if lon >= 0 else 'W'}{abs(lon):03d}.hgt"
                np.round(block).astype(">i2").tofile(out / name)
                paths.append(out / name)
        return paths
    return _write_tif_tiles(out, fine, d["lon_w"], d["lat_n"], step, (nt_x, nt_y),
                            tile_samples or 300 * refine)


def _write_tif_tiles(out: Path, fine: NDArray[np.float64], lon_w: float, lat_n: float, step: float,
                     tiles: tuple[int, int], size: int) -> list[Path]:
    try:
        import rasterio
        from affine import Affine
    except ImportError:
        raise MissingDependencyError("writing GeoTIFF tiles needs rasterio: pip install pcaoa[geo]") from None
    if size < 2:
        raise DEMError(f"tile_samples must be at least 2, got {size}")
    paths = []
    for ty in range(tiles[1]):
        for tx in range(tiles[0]):
            block = fine[_fold(np.arange(size) + ty * size, fine.shape[0])[:, None],
                         _fold(np.arange(size) + tx * size, fine.shape[1])[None, :]]
            west = lon_w - 0.5 * step + tx * size * step  # outer edge of the tile's first column
            north = lat_n + 0.5 * step - ty * size * step
            p = out / f"tile_r{ty:02d}_c{tx:02d}.tif"
            with rasterio.open(p, "w", driver="GTiff", height=size, width=size, count=1, dtype="float32",
                               crs="EPSG:4326", transform=Affine(step, 0.0, west, 0.0, -step, north)) as ds:
                ds.write(block.astype(np.float32), 1)
            paths.append(p)
    return paths
