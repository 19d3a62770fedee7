"""No-fly cylinders indexed in the plane, so that a query costs what the threats *near* it cost.

A threat is a vertical cylinder of radius ``r`` around ``(x, y)`` from ``-inf`` up to ``top``; a
point is clear of it when its horizontal distance to the axis is at least ``r`` or its altitude is
at least ``top``. With up to :data:`DENSE_MAX` threats every query compares every point with every
threat (array broadcasting); above that the centres go into a :class:`scipy.spatial.cKDTree` and a
query looks only at the threats whose disc comes within the query's reach (issue 13: 10,000
threats made one evaluation cost 0.13 s).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .._cache import cached_on

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["ThreatIndex", "DENSE_MAX", "threat_index_of"]

FloatArray = NDArray[np.float64]

#: threat counts up to which queries compare every point with every threat
DENSE_MAX = 24


class ThreatIndex:
    """The threats of a scenario, as arrays and (when there are many) a k-d tree of their centres.

    Parameters
    ----------
    threats
        Objects with ``x``, ``y``, ``radius``, ``top``.
    """

    def __init__(self, threats: Iterable[Any]) -> None:
        rows = [(float(t.x), float(t.y), float(t.radius), float(t.top)) for t in threats]
        arr = np.asarray(rows, dtype=float).reshape(len(rows), 4)
        self.array = arr
        self.n = arr.shape[0]
        self.x, self.y, self.r, self.top = (arr[:, k].copy() for k in range(4))
        self.rmax = float(self.r.max()) if self.n else 0.0
        self._r = np.append(self.r, 0.0)  # index n = "no threat"
        self._top = np.append(self.top, -np.inf)
        self._tree: Any = None
        if self.n > DENSE_MAX:
            from scipy.spatial import cKDTree

            self._tree = cKDTree(arr[:, :2])

    def __len__(self) -> int:
        return self.n

    def near(self, x: FloatArray, y: FloatArray, reach: float) -> tuple[NDArray[np.intp], FloatArray]:
        """Threats whose disc comes within ``reach`` of each point.

        Returns
        -------
        idx : ndarray (P, k)
            Threat indices; ``n`` pads rows with fewer neighbours.
        dist : ndarray (P, k)
            Horizontal distance from the point to each threat's axis (``inf`` for padding).
        """
        x, y = np.ravel(x), np.ravel(y)
        if self.n == 0:
            return np.zeros((x.size, 0), dtype=np.intp), np.zeros((x.size, 0))
        if self._tree is None:
            d = np.hypot(x[:, None] - self.x, y[:, None] - self.y)
            idx = np.broadcast_to(np.arange(self.n), d.shape)
            far = d >= self.r + reach
            return np.where(far, self.n, idx), np.where(far, np.inf, d)
        pts = np.column_stack([x, y])
        k = 4
        while True:
            d, idx = self._tree.query(pts, k=min(k, self.n), distance_upper_bound=reach + self.rmax)
            d, idx = d.reshape(x.size, -1), idx.reshape(x.size, -1)
            if k >= self.n or not np.any(np.isfinite(d[:, -1])):
                break
            k *= 4
        far = ~(d < self._r[idx] + reach)
        return np.where(far, self.n, idx), np.where(far, np.inf, d)

    def margin(self, x: FloatArray, y: FloatArray, z: FloatArray, cap: float) -> FloatArray:
        """``min(cap, min_t max(d_t - r_t, z - top_t))``: how far each point is from every cylinder.

        Negative inside a cylinder. Capped at ``cap`` (threats farther than that are not looked
        at), which keeps the value 1-Lipschitz along any curve.
        """
        shape = np.shape(x)
        idx, d = self.near(x, y, cap)
        if idx.shape[1] == 0:
            return np.full(shape, float(cap))
        zz = np.ravel(z)[:, None]
        g = np.maximum(d - self._r[idx], zz - self._top[idx])
        return np.minimum(g.min(axis=1), cap).reshape(shape)

    def penetration(self, x: FloatArray, y: FloatArray, z: FloatArray) -> FloatArray:
        """``Σ_t max(0, min(r_t - d_t, top_t - z))``: summed penetration depth into the cylinders."""
        shape = np.shape(x)
        idx, d = self.near(x, y, 0.0)
        if idx.shape[1] == 0:
            return np.zeros(shape)
        pen = np.minimum(self._r[idx] - d, self._top[idx] - np.ravel(z)[:, None])
        return np.maximum(pen, 0.0).sum(axis=1).reshape(shape)

    def containing(self, x: float, y: float, z: float) -> tuple[int, float] | None:
        """The first threat whose cylinder holds the point (``d < r`` and ``z < top``), with the
        point's horizontal distance ``d`` to its axis; ``None`` when the point is clear of every one."""
        idx, d = self.near(np.array([float(x)]), np.array([float(y)]), 0.0)
        hit = [(int(k), float(dk)) for k, dk in zip(idx[0], d[0], strict=True) if k < self.n and z < self._top[k]]
        return min(hit) if hit else None

    def track_distance(self, poly: FloatArray) -> FloatArray:
        """Horizontal distance from a polyline's ground track ``(m, >= 2)`` to each threat's axis, ``(n,)``.

        Less than a threat's radius: the track crosses its disc (a path along it flies over the
        cylinder or through it).
        """
        P = np.asarray(poly, dtype=float)[:, :2]
        p, d = P[:-1], P[1:] - P[:-1]
        dd = np.maximum(np.einsum("kc,kc->k", d, d), 1e-300)
        out = np.empty(self.n)
        for i in range(self.n):  # one threat at a time: memory stays at the track's size
            c = self.array[i, :2]
            s = np.clip(np.einsum("kc,kc->k", c - p, d) / dd, 0.0, 1.0)
            out[i] = float(np.min(np.linalg.norm(p + s[:, None] * d - c, axis=1)))
        return out

    def covering_top(self, e0: FloatArray, e1: FloatArray) -> FloatArray:
        """Highest ``top`` of the threats whose disc holds both ends of each ground segment ``e0[i] -> e1[i]``.

        A disc is convex, so such a threat covers the whole segment: every point above it lower than
        that top is inside the cylinder. ``-inf`` where no disc covers the segment.
        """
        e0, e1 = np.atleast_2d(e0), np.atleast_2d(e1)
        idx, _ = self.near(e0[:, 0], e0[:, 1], 0.0)
        if idx.shape[1] == 0:
            return np.full(e0.shape[0], -np.inf)
        both = np.hypot(e1[:, 0, None] - np.append(self.x, 0.0)[idx], e1[:, 1, None] - np.append(self.y, 0.0)[idx]) \
            < self._r[idx]
        return np.where(both & (idx < self.n), self._top[idx], -np.inf).max(axis=1)  # type: ignore[no-any-return]

    def raised_floor(self, x: FloatArray, y: FloatArray, pad: float = 0.0) -> FloatArray:
        """Highest ``top`` of the threats whose disc (widened by ``pad``) contains each point (``-inf``: none)."""
        shape = np.shape(x)
        idx, d = self.near(x, y, pad)
        if idx.shape[1] == 0:
            return np.full(shape, -np.inf)
        return self._top[idx].max(axis=1).reshape(shape)


def threat_index_of(scenario: Scenario) -> ThreatIndex:
    """The (cached) :class:`ThreatIndex` of a scenario's threats."""
    threats = tuple(getattr(scenario, "threats", ()) or ())
    pair = cached_on(scenario, "_pcaoa_threat_index", lambda: (threats, ThreatIndex(threats)),
                     lambda c: isinstance(c, tuple) and c[0] is threats)
    return pair[1]
