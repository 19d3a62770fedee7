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

**Frame.** The grid is resampled bilinearly onto a square metric grid in the tangent
(east-north) plane of the WGS 84 ellipsoid at its south-west cell centre
(:func:`pcaoa.uav.geo.enu_georef`, pure numpy: no pyproj needed); the few metres by
which the tangent plane's rectangle pokes out of the geographic rectangle near its
eastern corners take the nearest edge heights.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import MissingDependencyError
from .dem import DEMError, DEMTerrain, _bilinear
from .geo import enu_georef

__all__ = ["SAMPLES", "sample_terrain", "read_sample"]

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
    try:
        from matplotlib import cbook
    except ImportError:
        raise MissingDependencyError(
            f"the {name!r} terrain is a DEM that matplotlib ships as sample data; install it with "
            'pip install "pcaoa[plot]"'
        ) from None
    with np.load(cbook.get_sample_data(SAMPLES[name], asfileobj=False)) as d:
        z, dx, dy = np.asarray(d["elevation"], dtype=float), float(d["dx"]), float(d["dy"])
        xmin, xmax, y_first, y_last = (float(d[k]) for k in ("xmin", "xmax", "ymin", "ymax"))
    rows, cols = z.shape
    if not (math.isclose((xmax - xmin) / dx, cols, abs_tol=1e-6) and math.isclose((y_first - y_last) / dy, rows,
                                                                                     abs_tol=1e-6)):
        raise DEMError(f"{SAMPLES[name]}: the extent does not match the grid; this matplotlib ships a different file")
    return {"elevation": z, "lon_w": xmin + 0.5 * dx, "lat_n": y_first - 0.5 * dy, "dx": dx, "dy": dy}


def sample_terrain(spec: dict[str, Any]) -> DEMTerrain:
    """The :class:`~pcaoa.uav.dem.DEMTerrain` of ``{"kind": "dem", "sample": NAME, "resolution": metres}``."""
    unknown = set(spec) - {"kind", "sample", "resolution"}
    if unknown:
        raise DEMError(f"a sample terrain takes sample and resolution, not {sorted(unknown)}")
    res = spec.get("resolution", DEFAULT_RESOLUTION)
    if isinstance(res, bool) or not isinstance(res, int | float) or not (math.isfinite(res) and res >= 10.0):
        raise DEMError(f"terrain.resolution must be a number of metres >= 10, got {res!r}")
    d = read_sample(str(spec.get("sample")))
    z = d["elevation"][::-1]  # row 0 south
    rows, cols = z.shape
    lat_s, lon_w = d["lat_n"] - (rows - 1) * d["dy"], d["lon_w"]
    geo = enu_georef(lat_s, lon_w, 0.0)  # AMSL = z
    lon_e, lat_n = lon_w + (cols - 1) * d["dx"], d["lat_n"]
    xe, _ = geo.from_lonlat(np.array([lon_e]), np.array([lat_s]))
    _, yn = geo.from_lonlat(np.array([lon_w]), np.array([lat_n]))
    nx, ny = int(float(xe[0]) // res) + 1, int(float(yn[0]) // res) + 1
    xx, yy = np.meshgrid(res * np.arange(nx), res * np.arange(ny))
    lon, lat = geo.to_lonlat(xx, yy)
    grid = _bilinear(z, (lon - lon_w) / d["dx"], (lat - lat_s) / d["dy"])
    report = {"source": f"matplotlib sample data {SAMPLES[str(spec['sample'])]} (SRTM, public domain)",
              "format": "npz", "source_crs": "EPSG:4326", "voids": 0, "filled": 0, "reprojected": True,
              "crs": "local east-north tangent plane (WGS 84)"}
    out = {"kind": "dem", "sample": str(spec["sample"]), "resolution": float(res)}
    return DEMTerrain(grid, float(res), float(res), georef=geo, spec=out, report=report)
