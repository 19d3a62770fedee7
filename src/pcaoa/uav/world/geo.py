"""Georeferencing of UAV scenarios: the local metric frame and longitude/latitude.

A planner works in a local Cartesian frame ``(x, y, z)``: ``x`` points east, ``y``
north, ``z`` up, all in metres. A :class:`Georef` ties that frame to the Earth:

* ``kind="projected"`` (DEM scenarios): the local frame is a shifted projected CRS,
  usually the UTM zone of the area, ``x = easting - x0``, ``y = northing - y0``;
  the transform to longitude/latitude goes through pyproj (``pip install pcaoa[geo]``).
* ``kind="lonlat"`` (DEMs in longitude/latitude): the local frame is the source grid's own
  frame, affine in longitude and latitude, ``x = (lon - lon0) kx``, ``y = (lat - lat0) ky``
  with ``kx``, ``ky`` the ellipsoid's metres per degree along the parallel and the meridian
  at a reference latitude (:func:`lonlat_georef`). A bilinear interpolant of a lon/lat grid
  is then exactly a bilinear grid in metres: the planner and the proof work on the raster
  the user gave, not on a resampled copy (SPEC §9.10). The price is a horizontal scale error
  away from the reference latitude, ``|cos(lat) N(lat) / (cos(lat_ref) N(lat_ref)) - 1|``
  east-west (about ``|tan(lat_ref)| |lat - lat_ref|`` in radians: 0.6 % at 0.5 degree from
  it at 36 degrees north) and a few 1e-4 north-south; heights, hence clearances and AGL,
  are unaffected (:func:`lonlat_scale_error`).
* ``kind="enu"`` (analytic scenarios given an anchor ``--origin LAT,LON,ALT``): the
  local frame is the east-north tangent plane of the WGS 84 ellipsoid at the anchor,
  converted exactly through Earth-centred coordinates (pure numpy, no extra needed).
  The analytic scenario's units are taken as metres.

In both kinds, the altitude above mean sea level is ``z + alt0`` (``alt0 = 0`` for
DEM scenarios, whose ``z`` is already the DEM's height datum, normally AMSL).

References
----------
.. [1] NIMA TR8350.2, *Department of Defense World Geodetic System 1984*, 3rd ed., 2000
   (ellipsoid constants, geodetic/ECEF conversion).
.. [2] J. P. Snyder, *Map Projections: A Working Manual*, USGS PP 1395, 1987 (UTM zones).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import MissingDependencyError, ParameterError

__all__ = [
    "Georef",
    "georef_from_dict",
    "enu_georef",
    "parse_origin",
    "utm_crs_for",
    "require_pyproj",
    "lonlat_georef",
    "lonlat_scale_error",
    "metres_per_degree",
]

# WGS 84 ellipsoid [1]
_A = 6378137.0
_F = 1.0 / 298.257223563
_E2 = _F * (2.0 - _F)


def require_pyproj() -> Any:
    """Import pyproj or raise :class:`MissingDependencyError` naming the extra."""
    try:
        import pyproj
    except ImportError:  # pragma: no cover - exercised only without the extra
        raise MissingDependencyError(
            "georeferenced (DEM) scenarios need pyproj: pip install pcaoa[geo]"
        ) from None
    return pyproj


def utm_crs_for(lon: float, lat: float) -> str:
    """The EPSG code of the WGS 84 / UTM zone containing ``(lon, lat)``.

    Zones are 6° wide starting at 180° W; codes are 326zz north of the equator and
    327zz south of it [2]_. (The Norway/Svalbard exceptions are ignored: the
    standard zone is still a valid conformal frame there.)

    Examples
    --------
    >>> utm_crs_for(7.5, 46.5)
    'EPSG:32632'
    >>> utm_crs_for(-70.0, -33.0)
    'EPSG:32719'
    """
    if not (-180.0 <= lon <= 180.0 and -80.0 <= lat <= 84.0):
        raise ParameterError(f"({lon}, {lat}) is outside the UTM domain (lon in [-180, 180], lat in [-80, 84])")
    zone = min(int(math.floor((lon + 180.0) / 6.0)) + 1, 60)
    return f"EPSG:{32600 + zone if lat >= 0 else 32700 + zone}"


def parse_origin(text: str | tuple[float, float, float] | list[float]) -> tuple[float, float, float]:
    """Parse an anchor ``"LAT,LON,ALT"`` (degrees, degrees, metres AMSL).

    Examples
    --------
    >>> parse_origin("46.5, 7.25, 1200")
    (46.5, 7.25, 1200.0)
    """
    if isinstance(text, str):
        parts = [p for p in text.replace(";", ",").split(",") if p.strip()]
    else:
        parts = list(text)
    try:
        vals = tuple(float(p) for p in parts)
    except (TypeError, ValueError):
        raise ParameterError(f"origin {text!r} is not LAT,LON,ALT numbers, e.g. --origin 46.5,7.25,1200") from None
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise ParameterError(f"origin {text!r} needs three finite numbers LAT,LON,ALT, e.g. 46.5,7.25,1200")
    lat, lon, alt = vals
    if not (-90.0 < lat < 90.0 and -180.0 <= lon <= 180.0):
        raise ParameterError(f"origin latitude {lat} / longitude {lon} out of range: lat (-90, 90), lon [-180, 180]")
    return lat, lon, alt


def _geodetic_to_ecef(lat: NDArray, lon: NDArray, h: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    phi, lam = np.radians(lat), np.radians(lon)
    n = _A / np.sqrt(1.0 - _E2 * np.sin(phi) ** 2)  # prime-vertical radius [1]
    x = (n + h) * np.cos(phi) * np.cos(lam)
    y = (n + h) * np.cos(phi) * np.sin(lam)
    z = (n * (1.0 - _E2) + h) * np.sin(phi)
    return x, y, z


def _ecef_to_geodetic(x: NDArray, y: NDArray, z: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    lam = np.arctan2(y, x)
    p = np.hypot(x, y)
    phi = np.arctan2(z, p * (1.0 - _E2))
    for _ in range(6):  # fixed-point iteration; converges to < 1e-12 rad near the surface
        n = _A / np.sqrt(1.0 - _E2 * np.sin(phi) ** 2)
        h = p / np.cos(phi) - n
        phi = np.arctan2(z, p * (1.0 - _E2 * n / (n + h)))
    n = _A / np.sqrt(1.0 - _E2 * np.sin(phi) ** 2)
    h = p / np.cos(phi) - n
    return np.degrees(phi), np.degrees(lam), h


def _enu_rotation(lat0: float, lon0: float) -> NDArray[np.float64]:
    """Rows: the east, north, up unit vectors at (lat0, lon0) in ECEF coordinates."""
    phi, lam = math.radians(lat0), math.radians(lon0)
    sp, cp, sl, cl = math.sin(phi), math.cos(phi), math.sin(lam), math.cos(lam)
    return np.array([[-sl, cl, 0.0], [-sp * cl, -sp * sl, cp], [cp * cl, cp * sl, sp]])


def metres_per_degree(lat: float) -> tuple[float, float]:
    """Metres per degree of longitude (along the parallel) and of latitude (along the meridian) at ``lat``.

    ``N cos(lat) pi/180`` and ``M pi/180`` with ``N = a / w``, ``M = a (1 - e^2) / w^3``,
    ``w = sqrt(1 - e^2 sin^2 lat)`` (the prime-vertical and meridian radii of WGS 84 [1]_).

    Examples
    --------
    >>> [round(v) for v in metres_per_degree(0.0)]
    [111319, 110574]
    """
    phi = math.radians(lat)
    w = math.sqrt(1.0 - _E2 * math.sin(phi) ** 2)
    return _A / w * math.cos(phi) * math.pi / 180.0, _A * (1.0 - _E2) / w**3 * math.pi / 180.0


def lonlat_scale_error(lat_ref: float, lat_lo: float, lat_hi: float) -> float:
    """Largest relative error of horizontal distances of a ``lonlat`` frame over latitudes ``[lat_lo, lat_hi]``.

    The frame's metres per degree are those of ``lat_ref``; the true ones vary with the
    latitude (:func:`metres_per_degree`); both are monotonic in ``lat`` between the poles
    and the equator, so the extremes are at the two ends (and at 0 when the range crosses it).
    """
    kx, ky = metres_per_degree(lat_ref)
    lats = [lat_lo, lat_hi] + ([0.0] if lat_lo < 0.0 < lat_hi else [])
    err = 0.0
    for la in lats:
        tx, ty = metres_per_degree(la)
        err = max(err, abs(tx / kx - 1.0), abs(ty / ky - 1.0))
    return err


@dataclass(frozen=True)
class Georef:
    """Ties a scenario's local metric frame to longitude/latitude and AMSL altitude.

    Parameters
    ----------
    kind
        ``"projected"`` (local = projected CRS shifted by ``(x0, y0)``), ``"enu"``
        (local = tangent plane at ``(lat0, lon0)``) or ``"lonlat"`` (local = affine in
        lon/lat: ``x = (lon - lon0) kx``, ``y = (lat - lat0) ky``).
    crs
        The projected CRS (e.g. ``"EPSG:32632"``) for ``kind="projected"``.
    x0, y0
        Projected coordinates of the local origin (``kind="projected"``).
    lat0, lon0
        Geographic position of the local origin (informative for ``"projected"``).
    alt0
        AMSL altitude of ``z = 0``: AMSL = ``z + alt0``.
    kx, ky
        Metres per degree of longitude and latitude (``kind="lonlat"``).
    """

    kind: str
    crs: str | None = None
    x0: float = 0.0
    y0: float = 0.0
    lat0: float = 0.0
    lon0: float = 0.0
    alt0: float = 0.0
    kx: float = 0.0
    ky: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("projected", "enu", "lonlat"):
            raise ParameterError(f"georef kind {self.kind!r} unknown: use 'projected', 'enu' or 'lonlat'")
        if self.kind == "projected" and not self.crs:
            raise ParameterError("a projected georef needs its crs, e.g. 'EPSG:32632'")
        if self.kind == "lonlat" and not (self.kx > 0 and self.ky > 0):
            raise ParameterError("a lonlat georef needs kx, ky > 0 (metres per degree; see lonlat_georef)")

    def _transformer(self, inverse: bool) -> Any:
        pyproj = require_pyproj()
        src, dst = (self.crs, "EPSG:4326") if not inverse else ("EPSG:4326", self.crs)
        return pyproj.Transformer.from_crs(src, dst, always_xy=True)

    def to_lonlat(self, x: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Longitude and latitude (degrees, WGS 84) of local points (broadcast)."""
        xa, ya = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        if self.kind == "projected":
            lon, lat = self._transformer(False).transform(xa + self.x0, ya + self.y0)
            return np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)
        if self.kind == "lonlat":
            return self.lon0 + xa / self.kx, self.lat0 + ya / self.ky
        r = _enu_rotation(self.lat0, self.lon0)
        ox, oy, oz = _geodetic_to_ecef(np.float64(self.lat0), np.float64(self.lon0), np.float64(0.0))
        ex = ox + r[0, 0] * xa + r[1, 0] * ya
        ey = oy + r[0, 1] * xa + r[1, 1] * ya
        ez = oz + r[0, 2] * xa + r[1, 2] * ya
        lat, lon, _ = _ecef_to_geodetic(ex, ey, ez)
        return lon, lat

    def from_lonlat(self, lon: ArrayLike, lat: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Local ``(x, y)`` of longitude/latitude points (inverse of :meth:`to_lonlat`).

        For ``kind="enu"`` the inverse is solved by a few Newton-like corrections of
        the tangent-plane projection (round trip < 1 mm within 50 km of the anchor).
        """
        lo, la = np.broadcast_arrays(np.asarray(lon, dtype=float), np.asarray(lat, dtype=float))
        if self.kind == "projected":
            e, n = self._transformer(True).transform(lo, la)
            return np.asarray(e, dtype=float) - self.x0, np.asarray(n, dtype=float) - self.y0
        if self.kind == "lonlat":
            return (lo - self.lon0) * self.kx, (la - self.lat0) * self.ky
        r = _enu_rotation(self.lat0, self.lon0)
        ox, oy, oz = _geodetic_to_ecef(np.float64(self.lat0), np.float64(self.lon0), np.float64(0.0))
        px, py, pz = _geodetic_to_ecef(la, lo, np.zeros_like(la))
        dx, dy, dz = px - ox, py - oy, pz - oz
        e = r[0, 0] * dx + r[0, 1] * dy + r[0, 2] * dz
        n = r[1, 0] * dx + r[1, 1] * dy + r[1, 2] * dz
        phi = np.radians(la)
        w = np.sqrt(1.0 - _E2 * np.sin(phi) ** 2)
        m_rad, n_rad = _A * (1.0 - _E2) / w**3, _A / w  # meridian and prime-vertical radii [1]
        for _ in range(3):
            lo_f, la_f = self.to_lonlat(e, n)
            e = e + np.radians(lo - lo_f) * n_rad * np.cos(phi)
            n = n + np.radians(la - la_f) * m_rad
        return e, n

    def amsl(self, z: ArrayLike) -> NDArray[np.float64]:
        """AMSL altitude (metres) of local heights ``z``."""
        return np.asarray(z, dtype=float) + self.alt0

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready description (``georef_from_dict`` reads it back)."""
        doc: dict[str, Any] = {
            "kind": self.kind, "crs": self.crs, "x0": float(self.x0), "y0": float(self.y0),
            "lat0": float(self.lat0), "lon0": float(self.lon0), "alt0": float(self.alt0),
            "axes": "x east, y north, z up; metres; AMSL = z + alt0",
        }
        if self.kind == "lonlat":
            doc.update(kx=float(self.kx), ky=float(self.ky),
                       axes="x = (lon - lon0) kx, y = (lat - lat0) ky (metres); z up; AMSL = z + alt0")
        return doc


def georef_from_dict(doc: dict[str, Any]) -> Georef:
    """Rebuild a :class:`Georef` from :meth:`Georef.to_dict` output."""
    if not isinstance(doc, dict) or "kind" not in doc:
        raise ParameterError("a georef must be an object with a 'kind' ('projected' or 'enu')")
    try:
        return Georef(
            kind=str(doc["kind"]), crs=doc.get("crs"), x0=float(doc.get("x0", 0.0)), y0=float(doc.get("y0", 0.0)),
            lat0=float(doc.get("lat0", 0.0)), lon0=float(doc.get("lon0", 0.0)), alt0=float(doc.get("alt0", 0.0)),
            kx=float(doc.get("kx", 0.0)), ky=float(doc.get("ky", 0.0)),
        )
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ParameterError):
            raise
        raise ParameterError(f"georef fields must be numbers: {exc}") from None


def enu_georef(lat: float, lon: float, alt: float) -> Georef:
    """The tangent-plane georef of an analytic scenario anchored at ``(lat, lon, alt)``.

    Local ``(0, 0, 0)`` maps to ``(lat, lon)`` at ``alt`` metres AMSL; ``x`` is east,
    ``y`` north, in metres.

    Examples
    --------
    >>> g = enu_georef(46.5, 7.25, 1000.0)
    >>> lon, lat = g.to_lonlat(0.0, 111.2)
    >>> round(float(lat), 3), round(float(lon), 6)
    (46.501, 7.25)
    """
    la, lo, al = parse_origin((lat, lon, alt))
    return Georef(kind="enu", lat0=la, lon0=lo, alt0=al)


def lonlat_georef(lon0: float, lat0: float, lat_ref: float, alt0: float = 0.0) -> Georef:
    """The ``lonlat`` georef with origin ``(lon0, lat0)`` and the metres per degree of ``lat_ref``.

    Examples
    --------
    >>> g = lonlat_georef(7.0, 46.0, 46.5)
    >>> x, y = g.from_lonlat(7.5, 46.5)
    >>> lon, lat = g.to_lonlat(x, y)
    >>> round(float(lon), 9), round(float(lat), 9)
    (7.5, 46.5)
    """
    if not (math.isfinite(lat_ref) and -90.0 < lat_ref < 90.0):
        raise ParameterError(f"reference latitude {lat_ref} must be in (-90, 90)")
    kx, ky = metres_per_degree(lat_ref)
    return Georef(kind="lonlat", lat0=float(lat0), lon0=float(lon0), alt0=float(alt0), kx=kx, ky=ky)
