"""Local slope bounds of a terrain: a Lipschitz constant of ``T`` over a disc (SPEC §9.7).

The proof of feasibility (:mod:`pcaoa.uav.safety.validity`) bounds how fast the terrain can rise under a
piece of curve. A global constant is valid but loose (on the presets it sums every peak's
steepest slope); these bounds are local:

* :class:`~pcaoa.uav.world.terrain.AnalyticTerrain`: the base model contributes its global constant
  (its gradient is bounded everywhere by ``sqrt(a² + (1 + |g|)²) + |c d| + |e f|``), and a
  Gaussian peak ``H exp(-(u² + v²))`` (``u = (x - x_m)/sx``, ``v = (y - y_m)/sy``) has gradient
  norm at most ``2 |H| ρ exp(-ρ²) / min(sx, sy)`` with ``ρ`` the normalised distance to its
  centre, ``ρ >= d / max(sx, sy)`` for horizontal distance ``d``; ``ρ exp(-ρ²)`` peaks at
  ``ρ = 1/√2`` and decreases after it, so a peak far from the disc contributes its small tail
  bound. Sum of the parts for ``combine="sum"``, largest part for ``combine="max"``.
* A bilinear grid (:class:`~pcaoa.uav.world.dem.DEMTerrain`: ``heights``, ``dx``, ``dy``): on a cell
  ``∂T/∂x`` is a convex combination of the cell's two x-edge differences over ``dx`` (likewise
  ``y``), so ``|∇T| <= hypot(max |x-edge diff| / dx, max |y-edge diff| / dy)`` per cell; a
  max-pyramid of those per-cell bounds answers a disc query with four look-ups (the disc's
  bounding square is covered by at most 2 x 2 blocks of the right level). Outside the grid the
  height is clamped, which cannot steepen it. A coarsened DEM's proof envelopes
  (``upper_heights``, ``lower_heights``: :meth:`~pcaoa.uav.world.dem.DEMTerrain.envelope`) are
  bilinear grids on the same nodes: the per-cell bound is the largest of the three grids', so
  one bound serves the clearance (upper envelope) and the band's top (lower envelope).
* Any other terrain: its global ``slope_bound``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._cache import cached_on

__all__ = ["SlopeBound", "slope_bound_of", "local_slope_bound"]

FloatArray = NDArray[np.float64]


class SlopeBound:
    """Local Lipschitz constants of one terrain (see the module docstring).

    Parameters
    ----------
    terrain
        Any :class:`~pcaoa.uav.world.terrain.Terrain`.
    """

    def __init__(self, terrain: Any) -> None:
        from .terrain import AnalyticTerrain

        self.terrain = terrain
        self.global_bound = float(terrain.slope_bound)
        self._kind = "global"
        if isinstance(terrain, AnalyticTerrain):
            a, c, d, e, f, g = (terrain.base[k] for k in ("a", "c", "d", "e", "f", "g"))
            self._base = math.hypot(a, 1.0 + abs(g)) + abs(c * d) + abs(e * f)  # as AnalyticTerrain.slope_bound
            self._tab = np.array([[p.x, p.y, abs(p.height), min(p.sx, p.sy), max(p.sx, p.sy)]
                                  for p in terrain.peaks], dtype=float).reshape(-1, 5)
            self._combine = terrain.combine
            self._kind = "analytic"
        elif all(hasattr(terrain, k) for k in ("heights", "dx", "dy")):
            grids = [np.asarray(terrain.heights, dtype=float)]
            for name in ("upper_heights", "lower_heights"):
                g = getattr(terrain, name, None)
                if g is not None and g is not terrain.heights:
                    grids.append(np.asarray(g, dtype=float))
            self.global_bound = max(self.global_bound, float(getattr(terrain, "envelope_slope_bound", 0.0)))
            self._build_pyramid(grids, float(terrain.dx), float(terrain.dy))
            self._kind = "grid"

    # ------------------------------------------------------------------------------ grids
    def _build_pyramid(self, grids: list[FloatArray], dx: float, dy: float) -> None:
        ny, nx = grids[0].shape
        cell = np.zeros((ny - 1, nx - 1))
        rows = max(1, 2_000_000 // nx)  # blocks of rows: the temporaries stay small on a large mosaic
        for j0 in range(0, ny - 1, rows):
            j1 = min(ny - 1, j0 + rows)
            for g in grids:
                h = g[j0:j1 + 1]
                ex = np.abs(np.diff(h, axis=1)) / dx  # x-edges of the block's rows
                ey = np.abs(np.diff(h, axis=0)) / dy  # y-edges
                c = np.hypot(np.maximum(ex[:-1], ex[1:]), np.maximum(ey[:, :-1], ey[:, 1:]))
                np.maximum(cell[j0:j1], c, out=cell[j0:j1])
        levels = [cell]
        while max(levels[-1].shape) > 1:
            a = levels[-1]
            rows = a[0::2].copy()  # pairs of rows, then of columns (an odd last one stands alone)
            np.maximum(rows[:a.shape[0] // 2], a[1::2], out=rows[:a.shape[0] // 2])
            b = rows[:, 0::2].copy()
            np.maximum(b[:, :a.shape[1] // 2], rows[:, 1::2], out=b[:, :a.shape[1] // 2])
            levels.append(b)
        self._levels = levels
        self._dx, self._dy = dx, dy

    def _grid_bound(self, x: FloatArray, y: FloatArray, r: FloatArray) -> FloatArray:
        ny, nx = self._levels[0].shape
        i0 = np.clip(np.floor((x - r) / self._dx), 0, nx - 1).astype(np.int64)
        i1 = np.clip(np.floor((x + r) / self._dx), 0, nx - 1).astype(np.int64)
        j0 = np.clip(np.floor((y - r) / self._dy), 0, ny - 1).astype(np.int64)
        j1 = np.clip(np.floor((y + r) / self._dy), 0, ny - 1).astype(np.int64)
        span = np.maximum(i1 - i0, j1 - j0) + 1  # cells per side of the query square
        lev = np.minimum(np.ceil(np.log2(np.maximum(span, 1))).astype(np.int64), len(self._levels) - 1)
        out = np.empty(x.shape)
        for k in np.unique(lev):
            sel = lev == k
            a = self._levels[int(k)]
            ci0, ci1, cj0, cj1 = (v[sel] >> k for v in (i0, i1, j0, j1))
            ci1, cj1 = np.minimum(ci1, a.shape[1] - 1), np.minimum(cj1, a.shape[0] - 1)
            out[sel] = np.maximum.reduce([a[cj0, ci0], a[cj0, ci1], a[cj1, ci0], a[cj1, ci1]])
        return out

    # ---------------------------------------------------------------------------- queries
    def __call__(self, x: ArrayLike, y: ArrayLike, radius: ArrayLike) -> FloatArray:
        """A Lipschitz constant of the terrain over each disc of centre ``(x, y)`` and ``radius``."""
        x, y, r = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float),
                                      np.asarray(radius, dtype=float))
        if self._kind == "grid":
            return np.minimum(self._grid_bound(x.ravel(), y.ravel(), r.ravel()).reshape(x.shape), self.global_bound)
        if self._kind != "analytic":
            return np.full(x.shape, self.global_bound)
        tab = self._tab
        if tab.shape[0] == 0:
            return np.full(x.shape, self._base)
        dist = np.hypot(x[..., None] - tab[:, 0], y[..., None] - tab[:, 1]) - r[..., None]
        rho = np.maximum(np.maximum(dist, 0.0) / tab[:, 4], 1.0 / math.sqrt(2.0))
        per_peak = 2.0 * tab[:, 2] * rho * np.exp(-rho * rho) / tab[:, 3]
        if self._combine == "max":
            return np.maximum(per_peak.max(axis=-1), self._base)
        return self._base + per_peak.sum(axis=-1)


def slope_bound_of(terrain: Any) -> SlopeBound:
    """The (cached) :class:`SlopeBound` of a terrain."""
    return cached_on(terrain, "_pcaoa_slope_bound", lambda: SlopeBound(terrain),
                     lambda c: isinstance(c, SlopeBound) and c.terrain is terrain)


def local_slope_bound(terrain: Any, x: ArrayLike, y: ArrayLike, radius: ArrayLike) -> FloatArray:
    """A Lipschitz constant of ``terrain`` over each disc of centre ``(x, y)`` and ``radius``."""
    return slope_bound_of(terrain)(x, y, radius)
