"""What filled DEM voids mean for a plan: how much of the path flies over them (issue 22).

A DEM's void/nodata samples are filled when it is loaded (:func:`pcaoa.uav.world.dem.fill_voids`);
the proof then holds against the *filled* surface, which is a guess where data was missing.
:func:`void_statement` says so: the void count, the fill method and ``over_voids``, the
horizontal length of the path over a source cell with at least one filled corner sample
(the cells whose bilinear surface depends on a filled value), measured on the polyline
resampled at a quarter of the smallest source spacing.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["void_cells", "length_over_voids", "void_statement", "void_warning"]


def void_cells(void: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Cells ``(ny-1, nx-1)`` of a sample grid with at least one void corner sample."""
    v = np.asarray(void, dtype=bool)
    return v[:-1, :-1] | v[1:, :-1] | v[:-1, 1:] | v[1:, 1:]


def length_over_voids(cells: NDArray[np.bool_], dx: float, dy: float, path: ArrayLike) -> float:
    """Horizontal length (metres) of a polyline ``(n, >=2)`` over the marked cells of spacing ``dx, dy``."""
    p = np.asarray(path, dtype=float)[:, :2]
    if p.shape[0] < 2 or not cells.any():
        return 0.0
    seg = np.diff(p, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    h = 0.25 * min(dx, dy)
    total = 0.0
    for a, d, n_len in zip(p[:-1], seg, seg_len, strict=True):
        k = max(1, int(np.ceil(n_len / h)))
        t = (np.arange(k) + 0.5) / k  # midpoints of k equal pieces
        q = a + t[:, None] * d
        i = np.clip(np.floor(q[:, 0] / dx).astype(int), 0, cells.shape[1] - 1)
        j = np.clip(np.floor(q[:, 1] / dy).astype(int), 0, cells.shape[0] - 1)
        total += float(np.count_nonzero(cells[j, i])) * n_len / k
    return total


def void_statement(terrain: Any, path: ArrayLike) -> dict[str, Any] | None:
    """``{"count", "filled", "fill", "over_voids"}`` for a DEM with filled voids, else None."""
    cells = getattr(terrain, "void_cells", None)
    report = getattr(terrain, "report", {}) or {}
    if cells is None or not report.get("filled"):
        return None
    dx, dy = report["source_spacing"]
    return {"count": int(report.get("voids", 0)), "filled": int(report["filled"]), "fill": str(report["fill"]),
            "over_voids": length_over_voids(cells, float(dx), float(dy), path)}


def void_warning(stmt: dict[str, Any]) -> str:
    """One line: what was filled, how much of the path flies over it, and what "proven" means then."""
    where = (f"{stmt['over_voids']:.0f} m of the path fly over filled cells" if stmt["over_voids"] > 0
             else "the path flies over none of them")
    return (f"the DEM has {stmt['count']} void/nodata samples, filled by '{stmt['fill']}'; {where}; the plan is "
            "proven against the filled surface, not measured data there (terrain.fill 'none' refuses voids)")
