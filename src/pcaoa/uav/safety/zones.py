"""No-fly zones: vertical prisms over simple polygons, as a constraint (SPEC §9.11).

A zone is a simple polygon in the scenario's ``(x, y)`` frame with an optional ``floor`` and
``ceiling`` (``None``: the ground / no top). A point is inside when its ground position is in the
polygon (boundary included) and ``floor <= z <= ceiling``.

Margin
------
The signed 3-D distance to the prism ``Z = polygon × [floor, ceiling]``: outside it is
``sqrt(dh² + dv²)`` with ``dh`` the horizontal distance to the polygon (0 inside it) and
``dv = max(floor - z, z - ceiling, 0)`` (the distance to a product of sets is the root sum of
squares of the distances to the factors); inside it is ``-min(dh_in, z - floor, ceiling - z)``,
``dh_in`` the distance to the polygon's boundary. A signed distance is 1-Lipschitz, so the
proof's tent bound of SPEC §9.7 applies with ``K = 1``. The margin of a scenario's zones is the
smallest over the zones, capped at ``cap`` (which keeps it 1-Lipschitz).

Planners that search above a floor (the lattice of the corridor and of the reference ``UB``)
see a zone through :meth:`NoFlyZones.raised_floor`: inside the polygon the floor rises to the
ceiling (above the box when there is none). A zone with a floor above the ground is thus flown
over or around, never under, by those planners (a conservative choice; the proof and the cost
use the exact prism).

Time windows (``active = (t0, t1)``, seconds) are data only here: :meth:`NoFlyZone.active_at`
and :meth:`NoFlyZone.intervals` tell when a zone holds; fleets apply them
(:mod:`pcaoa.uav.fleet.windows`), and a single plan treats every zone as always active.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._cache import cached_on
from .constraint import Constraint, Ground, register_kind

__all__ = ["NoFlyZone", "NoFlyZones", "NO_FLY", "polygon_distance", "zones_of", "zone_index_of", "check_polygon",
           "zone_containing", "zones_from_geojson", "with_zones", "zone_fences", "add_zone_file"]

FloatArray = NDArray[np.float64]

#: points per block in the vectorised distance (bounds memory at block × edges)
_BLOCK = 65_536


@dataclass(frozen=True)
class NoFlyZone:
    """One no-fly zone (SPEC §9.11).

    Attributes
    ----------
    name
        Shown in messages, the viewer and the exported fence.
    polygon
        ``(m, 2)`` vertices of a simple polygon (not repeated at the end), local ``x, y``.
    floor, ceiling
        Lowest and highest altitude of the zone (local ``z``); ``None``: the ground / no top.
    active
        ``(t0, t1)`` seconds during which the zone holds (``None``: always); used by fleets.
    """

    name: str
    polygon: tuple[tuple[float, float], ...]
    floor: float | None = None
    ceiling: float | None = None
    active: tuple[float, float] | None = None

    @property
    def vertices(self) -> FloatArray:
        """The polygon as a ``(m, 2)`` array."""
        return np.asarray(self.polygon, dtype=float).reshape(-1, 2)

    def active_at(self, t: float) -> bool:
        """Whether the zone holds at time ``t`` (seconds; always without a window)."""
        return self.active is None or self.active[0] <= t <= self.active[1]

    def intervals(self) -> list[tuple[float, float]]:
        """The time intervals during which the zone holds (``[(-inf, inf)]`` without a window)."""
        return [(-math.inf, math.inf)] if self.active is None else [tuple(self.active)]  # type: ignore[list-item]

    def contains(self, x: ArrayLike, y: ArrayLike, z: ArrayLike) -> NDArray[np.bool_]:
        """Whether points are inside the zone (boundary included)."""
        return NoFlyZones([self]).margin(x, y, z, math.inf) <= 0.0

    def to_dict(self, alt_offset: float = 0.0) -> dict[str, Any]:
        """The scenario document entry (altitudes in the document's datum: local ``z + alt_offset``)."""
        d: dict[str, Any] = {"name": self.name, "polygon": [list(p) for p in self.polygon],
                             "floor": None if self.floor is None else float(self.floor + alt_offset),
                             "ceiling": None if self.ceiling is None else float(self.ceiling + alt_offset)}
        if self.active is not None:
            d["active"] = list(self.active)
        return d


def polygon_distance(V: FloatArray, x: FloatArray, y: FloatArray) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Distance of points to the boundary of the polygon ``V`` ``(m, 2)`` and whether they are inside.

    Inside is decided by the even-odd rule (crossings of a ray in ``+x``); a point on the boundary
    has distance 0 and counts as inside (SPEC §9.11: boundary included).
    """
    x, y = np.ravel(x), np.ravel(y)
    A = V
    B = np.roll(V, -1, axis=0)
    D = B - A
    dd = np.maximum(np.einsum("ij,ij->i", D, D), 1e-300)
    dist = np.empty(x.size)
    inside = np.empty(x.size, dtype=bool)
    for s in range(0, x.size, _BLOCK):
        px, py = x[s:s + _BLOCK, None], y[s:s + _BLOCK, None]
        t = np.clip(((px - A[:, 0]) * D[:, 0] + (py - A[:, 1]) * D[:, 1]) / dd, 0.0, 1.0)
        d = np.hypot(px - (A[:, 0] + t * D[:, 0]), py - (A[:, 1] + t * D[:, 1])).min(axis=1)
        straddle = (A[:, 1] > py) != (B[:, 1] > py)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = A[:, 0] + (py - A[:, 1]) * D[:, 0] / D[:, 1]
        crossings = np.sum(straddle & (px < xc), axis=1)
        dist[s:s + _BLOCK] = d
        inside[s:s + _BLOCK] = (crossings % 2 == 1) | (d <= 0.0)
    return dist, inside


class NoFlyZones:
    """The zones of a scenario, with the margin, penetration, raised floor and projection of SPEC §9.11.

    Parameters
    ----------
    zones
        :class:`NoFlyZone` records.
    """

    def __init__(self, zones: Iterable[NoFlyZone]) -> None:
        self.zones = tuple(zones)
        self._V = [z.vertices for z in self.zones]
        self._lo = np.array([-math.inf if z.floor is None else z.floor for z in self.zones])
        self._hi = np.array([math.inf if z.ceiling is None else z.ceiling for z in self.zones])
        self._bbox = [np.concatenate([V.min(axis=0), V.max(axis=0)]) for V in self._V]

    def __len__(self) -> int:
        return len(self.zones)

    def _near(self, k: int, x: FloatArray, y: FloatArray, reach: float) -> NDArray[np.bool_]:
        b = self._bbox[k]
        return (x >= b[0] - reach) & (x <= b[2] + reach) & (y >= b[1] - reach) & (y <= b[3] + reach)

    def signed(self, k: int, x: FloatArray, y: FloatArray, z: FloatArray) -> FloatArray:
        """Signed 3-D distance of points to zone ``k`` (negative inside; see the module docstring)."""
        dh, inside = polygon_distance(self._V[k], x, y)
        lo, hi = self._lo[k], self._hi[k]
        dv = np.maximum(np.maximum(lo - z, z - hi), 0.0)
        outside = np.hypot(np.where(inside, 0.0, dh), dv)
        depth = np.minimum(np.minimum(dh, z - lo), hi - z)
        return np.where(inside & (dv <= 0.0), -depth, outside)

    def margin(self, x: ArrayLike, y: ArrayLike, z: ArrayLike, cap: float) -> FloatArray:
        """``min(cap, min_k signed_k)``: the 1-Lipschitz margin of points to every zone."""
        shape = np.shape(x)
        X, Y, Z = (np.ravel(np.asarray(a, dtype=float)) for a in (x, y, z))
        out = np.full(X.size, float(cap))
        for k in range(len(self.zones)):
            sel = np.flatnonzero(self._near(k, X, Y, cap)) if math.isfinite(cap) else np.arange(X.size)
            if sel.size:
                out[sel] = np.minimum(out[sel], self.signed(k, X[sel], Y[sel], Z[sel]))
        return out.reshape(shape)

    def penetration(self, x: ArrayLike, y: ArrayLike, z: ArrayLike) -> FloatArray:
        """``Σ_k max(0, -signed_k)``: summed depth inside the zones (the cost's violation)."""
        shape = np.shape(x)
        X, Y, Z = (np.ravel(np.asarray(a, dtype=float)) for a in (x, y, z))
        out = np.zeros(X.size)
        for k in range(len(self.zones)):
            sel = np.flatnonzero(self._near(k, X, Y, 0.0))
            if sel.size:
                out[sel] += np.maximum(-self.signed(k, X[sel], Y[sel], Z[sel]), 0.0)
        return out.reshape(shape)

    def raised_floor(self, x: ArrayLike, y: ArrayLike, pad: float, above_box: float) -> FloatArray:
        """Highest ceiling of the zones whose polygon (widened by ``pad``) holds each point (``-inf``: none).

        A zone without a ceiling gives ``above_box`` (a height above the box: unreachable).
        """
        shape = np.shape(x)
        X, Y = np.ravel(np.asarray(x, dtype=float)), np.ravel(np.asarray(y, dtype=float))
        out = np.full(X.size, -math.inf)
        for k in range(len(self.zones)):
            sel = np.flatnonzero(self._near(k, X, Y, pad))
            if not sel.size:
                continue
            dh, inside = polygon_distance(self._V[k], X[sel], Y[sel])
            hit = sel[inside | (dh <= pad)]
            top = above_box if math.isinf(self._hi[k]) else self._hi[k]
            out[hit] = np.maximum(out[hit], top)
        return out.reshape(shape)

    def piece_floor(self, e0: FloatArray, e1: FloatArray, low: FloatArray, above_box: float) -> FloatArray:
        """Highest ceiling of the zones that cover each whole ground segment ``e0[i] -> e1[i]`` and
        leave no room under them (``-inf``: none); ``above_box`` for a zone without a ceiling.

        A zone covers the segment when the segment's midpoint is inside the polygon farther than
        half the segment's length from its boundary (a disc around the midpoint, inside the polygon,
        holds the segment). There is no room under it when its floor is the ground or at most
        ``low``, a lower bound of terrain + clearance over the segment: every feasible point above
        the segment is then above the ceiling. A zone with room under it is left out (a valid,
        weaker floor).
        """
        e0, e1 = np.atleast_2d(e0), np.atleast_2d(e1)
        mid, half = 0.5 * (e0 + e1), 0.5 * np.hypot(e1[:, 0] - e0[:, 0], e1[:, 1] - e0[:, 1])
        low = np.broadcast_to(np.asarray(low, dtype=float), half.shape)
        out = np.full(half.shape, -math.inf)
        for k in range(len(self.zones)):
            sel = np.flatnonzero(self._near(k, mid[:, 0], mid[:, 1], 0.0) & (self._lo[k] <= low))
            if not sel.size:
                continue
            dh, inside = polygon_distance(self._V[k], mid[sel, 0], mid[sel, 1])
            hit = sel[inside & (dh > half[sel])]
            top = above_box if math.isinf(self._hi[k]) else self._hi[k]
            out[hit] = np.maximum(out[hit], top)
        return out

    def project(self, Q: FloatArray, margin: float, zmax: float) -> FloatArray:
        """Move points ``Q`` ``(k, 3)`` at least ``margin`` out of every zone, in place (the corridor's band).

        Each point inside a zone widened by ``margin`` goes to the nearer of the widened top (when it
        is below ``zmax``) and the widened polygon's rim (along the direction to the nearest
        boundary point).
        """
        for k, V in enumerate(self._V):
            sel = np.flatnonzero(self._near(k, Q[:, 0], Q[:, 1], margin))
            if not sel.size:
                continue
            g = self.signed(k, Q[sel, 0], Q[sel, 1], Q[sel, 2])
            bad = sel[g < margin]
            if not bad.size:
                continue
            P = Q[bad]
            near, inside = _nearest_on_boundary(V, P[:, 0], P[:, 1])
            d = P[:, :2] - near
            dist = np.hypot(d[:, 0], d[:, 1])
            sign = np.where(inside, -1.0, 1.0)
            unit = d / np.maximum(dist, 1e-12)[:, None] * sign[:, None]
            out_h = np.where(inside, dist + margin, margin - dist)
            top = self._hi[k] + margin
            out_v = top - P[:, 2]
            up = (out_v < out_h) & (top <= zmax)
            side = ~up
            Q[bad[up], 2] = top
            Q[bad[side], :2] = near[side] + unit[side] * margin
        return Q


def _nearest_on_boundary(V: FloatArray, x: FloatArray, y: FloatArray) -> tuple[FloatArray, NDArray[np.bool_]]:
    """The nearest boundary point of polygon ``V`` to each point, and whether the point is inside."""
    A, D = V, np.roll(V, -1, axis=0) - V
    dd = np.maximum(np.einsum("ij,ij->i", D, D), 1e-300)
    t = np.clip(((x[:, None] - A[:, 0]) * D[:, 0] + (y[:, None] - A[:, 1]) * D[:, 1]) / dd, 0.0, 1.0)
    cx, cy = A[:, 0] + t * D[:, 0], A[:, 1] + t * D[:, 1]
    j = np.argmin(np.hypot(x[:, None] - cx, y[:, None] - cy), axis=1)
    r = np.arange(x.size)
    _, inside = polygon_distance(V, x, y)
    return np.column_stack([cx[r, j], cy[r, j]]), inside


def zones_of(scenario: Any) -> tuple[NoFlyZone, ...]:
    """The scenario's no-fly zones (``()`` for a scenario object without them)."""
    return tuple(getattr(scenario, "no_fly", ()) or ())


def check_polygon(points: Sequence[Sequence[float]]) -> str | None:
    """Why ``points`` is not a usable simple polygon (``None`` when it is)."""
    V = np.asarray(points, dtype=float)
    if V.ndim != 2 or V.shape[1] != 2 or V.shape[0] < 3:
        return "needs at least 3 [x, y] vertices"
    if np.allclose(V[0], V[-1]) and V.shape[0] > 3:
        V = V[:-1]
    n = V.shape[0]
    for i in range(n):  # simple: no two non-adjacent edges cross (zones have few vertices)
        a, b = V[i], V[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if _segments_cross(a, b, V[j], V[(j + 1) % n]):
                return f"is not simple: edges {i} and {j} cross"
    area = 0.5 * float(np.sum(V[:, 0] * np.roll(V[:, 1], -1) - np.roll(V[:, 0], -1) * V[:, 1]))
    if not abs(area) > 0:
        return "has zero area"
    return None


def _segments_cross(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> bool:
    def orient(p: FloatArray, q: FloatArray, r: FloatArray) -> float:
        return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    return (o1 * o2 < 0) and (o3 * o4 < 0)


def zone_index_of(scenario: Any) -> NoFlyZones:
    """The (cached) :class:`NoFlyZones` of a scenario's zones."""
    zones = zones_of(scenario)
    pair = cached_on(scenario, "_pcaoa_zone_index", lambda: (zones, NoFlyZones(zones)),
                     lambda c: isinstance(c, tuple) and c[0] == zones)
    return pair[1]


def zone_containing(zones: Sequence[NoFlyZone], p: ArrayLike) -> NoFlyZone | None:
    """The first zone that holds the point ``p`` ``(3,)`` (boundary included), or ``None``."""
    P = np.asarray(p, dtype=float).reshape(3)
    for z in zones:
        if bool(z.contains(P[:1], P[1:2], P[2:3])[0]):
            return z
    return None


@dataclass
class _NoFly:
    """The proof term ``no_fly``: the 1-Lipschitz signed distance to the zones (capped)."""

    index: NoFlyZones
    cap: float
    above_box: float
    name: str = "no_fly"
    slope: bool = False
    liftable: bool = True
    offset: bool = True

    def margin(self, P: FloatArray, ground: Ground | None) -> FloatArray:
        return self.index.margin(P[:, 0], P[:, 1], P[:, 2], self.cap)

    def raised_floor(self, x: FloatArray, y: FloatArray, pad: float) -> FloatArray | None:
        return self.index.raised_floor(x, y, pad, self.above_box)

    def piece_floor(self, e0: FloatArray, e1: FloatArray, low: FloatArray) -> FloatArray | None:
        return self.index.piece_floor(e0, e1, low, self.above_box)

    def project(self, Q: FloatArray, margin: float, zmax: float) -> FloatArray:
        """Push points ``margin`` out of the zones (the corridor's taut string, as around threats)."""
        return self.index.project(Q, margin, zmax)


class _NoFlyKind:
    """Cost term ``no_fly``: the summed depth inside the zones, integrated along the path."""

    term, rank, liftable, proof_terms = "no_fly", 7.0, True, ("no_fly",)

    def active(self, scenario: Any) -> bool:
        return bool(zones_of(scenario))

    def violation(self, x: FloatArray, y: FloatArray, z: FloatArray, above: FloatArray, scenario: Any,
                  margin: float) -> FloatArray:
        index = zone_index_of(scenario)
        return index.penetration(x, y, z) if len(index) else np.zeros_like(x)

    def constraints(self, validity: Any) -> list[Constraint]:
        index = zone_index_of(validity.scenario)
        if not len(index):
            return []
        b = np.asarray(validity.scenario.bounds, dtype=float)  # the scenario's box (a model may lift its ceiling)
        top = float(b[2, 1])
        return [_NoFly(index, float(validity.threat_cap), top + max(1.0, top - float(b[2, 0])))]


NO_FLY = register_kind(_NoFlyKind())


def zones_from_geojson(doc: Any, geo: Any, *, source: str = "GeoJSON") -> tuple[NoFlyZone, ...]:
    """No-fly zones from a GeoJSON document: Polygon / MultiPolygon features (SPEC §9.11).

    Parameters
    ----------
    doc
        A ``FeatureCollection``, a ``Feature`` or a bare ``Polygon`` / ``MultiPolygon`` geometry, in
        longitude/latitude (RFC 7946). Feature properties: ``name``, ``floor_m`` and ``ceiling_m``
        (metres AMSL; absent or null: the ground / no top). Holes are filled (the zone is their
        outer ring: conservative).
    geo
        The scenario's georeference (:class:`~pcaoa.uav.world.geo.Georef`): ``from_lonlat`` and ``alt0``.
    source
        Named in error messages (the file name).

    Raises
    ------
    ScenarioError
        Not GeoJSON polygons, no georeference (an analytic scenario), a bad ring.
    """
    from ...errors import ScenarioError

    def fail(msg: str) -> ScenarioError:
        return ScenarioError(f"{source}: {msg}")

    if geo is None:
        raise fail("no-fly zones in GeoJSON (longitude/latitude) need a geographic (DEM) scenario; analytic "
                   "scenarios take \"no_fly\": [{\"polygon\": [[x, y], ...]}] in local coordinates")
    if not isinstance(doc, dict) or "type" not in doc:
        raise fail("not a GeoJSON object (needs \"type\")")
    feats = doc.get("features") if doc["type"] == "FeatureCollection" else [doc]
    if not isinstance(feats, list):
        raise fail("a FeatureCollection needs a \"features\" list")
    out: list[NoFlyZone] = []
    alt0 = float(getattr(geo, "alt0", 0.0))
    for i, feat in enumerate(feats):
        geom = feat.get("geometry") if isinstance(feat, dict) and feat.get("type") == "Feature" else feat
        props = (feat.get("properties") or {}) if isinstance(feat, dict) and feat.get("type") == "Feature" else {}
        if not isinstance(geom, dict) or geom.get("type") not in ("Polygon", "MultiPolygon"):
            got = geom.get("type") if isinstance(geom, dict) else type(geom).__name__
            raise fail(f"feature {i}: only Polygon and MultiPolygon geometries are no-fly zones, got {got!r}")
        polys = [geom.get("coordinates")] if geom["type"] == "Polygon" else list(geom.get("coordinates") or [])
        lim = {}
        for key in ("floor_m", "ceiling_m"):
            v = props.get(key)
            if v is not None and (isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v)):
                raise fail(f"feature {i}: property {key} must be a number (metres AMSL) or null, got {v!r}")
            lim[key] = None if v is None else float(v) - alt0
        if lim["floor_m"] is not None and lim["ceiling_m"] is not None and not lim["floor_m"] < lim["ceiling_m"]:
            raise fail(f"feature {i}: ceiling_m must be above floor_m")
        name = str(props.get("name") or f"zone {i}")
        for j, rings in enumerate(polys):
            try:
                ring = np.asarray(rings[0], dtype=float)[:, :2]
            except (TypeError, ValueError, IndexError):
                raise fail(f"feature {i}: polygon {j} has no [[lon, lat], ...] outer ring") from None
            if ring.shape[0] > 3 and np.allclose(ring[0], ring[-1]):
                ring = ring[:-1]
            why = check_polygon(ring)
            if why is not None or not np.all(np.isfinite(ring)):
                raise fail(f"feature {i}: polygon {j} {why or 'has non-finite coordinates'}")
            x, y = geo.from_lonlat(ring[:, 0], ring[:, 1])
            out.append(NoFlyZone(name=name if len(polys) == 1 else f"{name} [{j}]",
                                 polygon=tuple((float(a), float(b)) for a, b in zip(x, y, strict=True)),
                                 floor=lim["floor_m"], ceiling=lim["ceiling_m"]))
    return tuple(out)


def with_zones(scenario: Any, zones: Sequence[NoFlyZone]) -> Any:
    """The scenario with more no-fly zones; a start or goal inside one is refused with its name.

    Raises
    ------
    ScenarioError
        The start or the goal lies inside one of the zones.
    """
    import dataclasses

    from ...errors import ScenarioError

    for key in ("start", "goal"):
        z = zone_containing(zones, getattr(scenario, key))
        if z is not None:
            raise ScenarioError(f"the {key} lies inside the no-fly zone {z.name!r}: every path would be infeasible; "
                                "move the point or the zone")
    return dataclasses.replace(scenario, no_fly=tuple(zones_of(scenario)) + tuple(zones))


def zone_fences(scenario: Any, geo: Any, poly: FloatArray, skipped: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The no-fly zones as QGC exclusion polygons (SPEC §9.11): ``[{"polygon": [[lat, lon], ...], "zone", "note"}]``.

    A zone whose polygon the mission's ground track ``poly`` ``(m, 3)`` crosses (it flies over the
    zone's ceiling, or under its floor) is not fenced, since a 2-D fence would be breached; it goes
    to ``skipped`` with the reason. A fenced zone with a floor or a ceiling carries a note: QGC
    fences have no altitude limits.
    """
    out: list[dict[str, Any]] = []
    P = np.asarray(poly, dtype=float)
    seg = np.linalg.norm(np.diff(P[:, :2], axis=0), axis=1)
    step = max(float(seg.sum()) / 4000.0, 1e-9)
    t = [np.linspace(0.0, 1.0, max(2, int(math.ceil(s / step)) + 1)) for s in seg]
    X = np.vstack([P[i, :2] + ti[:, None] * (P[i + 1, :2] - P[i, :2]) for i, ti in enumerate(t)]) if t else P[:, :2]
    for i, z in enumerate(zones_of(scenario)):
        _, inside = polygon_distance(z.vertices, X[:, 0], X[:, 1])
        if np.any(inside):
            skipped.append({"zone": z.name, "index": i, "reason": "flown over or under (its polygon is crossed "
                            "outside its altitudes)"})
            continue
        lon, lat = geo.to_lonlat(z.vertices[:, 0], z.vertices[:, 1])
        entry: dict[str, Any] = {"polygon": [[float(a), float(b)] for a, b in zip(lat, lon, strict=True)],
                                 "zone": z.name}
        if z.floor is not None or z.ceiling is not None:
            entry["note"] = "QGC fences have no altitude limits: the zone's floor/ceiling are not enforced"
        out.append(entry)
    return out


def add_zone_file(scenario: Any, path: str | None) -> Any:
    """The scenario with the zones of a GeoJSON file (``pcaoa plan --no-fly FILE``); ``None``: unchanged.

    Raises
    ------
    ScenarioError
        The file cannot be read or is not GeoJSON polygons (see :func:`zones_from_geojson`), or an
        endpoint lies in a zone.
    """
    if path is None:
        return scenario
    import json

    from ...errors import ScenarioError

    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except OSError as exc:
        raise ScenarioError(f"--no-fly {path}: cannot be read ({exc.strerror})") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ScenarioError(f"--no-fly {path}: not a JSON (GeoJSON) file ({exc})") from None
    return with_zones(scenario, zones_from_geojson(doc, getattr(scenario, "geo", None), source=f"--no-fly {path}"))
