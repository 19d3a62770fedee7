"""Pictures of fleet plans (SPEC §9.9): every vehicle in 3-D and from above, and the closest pair over time.

matplotlib only inside the functions (Agg canvas, no global backend), as :mod:`pcaoa.viz.uav`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .uav import _COLORS, DPI, FIGSIZE, _draw_3d, _draw_top, _figure, _save

if TYPE_CHECKING:
    from ..uav.fleet.plan import FleetPlan

__all__ = ["plot_fleet_3d", "plot_fleet_topview", "plot_closest_pair", "write_fleet_figures"]


def _paths(fp: FleetPlan) -> dict[str, Any]:
    return {v.id: v.trajectory.path for v in fp.vehicles}


def _unproven(fp: FleetPlan) -> set[str]:
    return {v.id for v in fp.vehicles if not v.proven}  # drawn dashed and tagged, as infeasible single plans


def plot_fleet_3d(fp: FleetPlan, path: str | Path, *, dpi: int = DPI) -> Path:
    """Terrain surface with every vehicle's flown path, its start (circle) and goal (star)."""
    fig = _figure(FIGSIZE)
    ax = fig.add_subplot(projection="3d", computed_zorder=False)  # paths over the surface, not behind walls
    _draw_3d(ax, fp.fleet.world, _paths(fp), _unproven(fp), endpoints=False, lw=1.6)
    for i, v in enumerate(fp.vehicles):
        p, c = v.trajectory.path, _COLORS[i % len(_COLORS)]
        ax.scatter(*p[0], color=c, edgecolor="black", s=30, depthshade=False, zorder=11)
        ax.scatter(*p[-1], color=c, edgecolor="black", marker="*", s=80, depthshade=False, zorder=11)
    ax.view_init(elev=62, azim=-100)  # steeper than a single plan's view: walls hide less of the traffic
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    ax.set_title(f"{fp.fleet.name}: {len(fp.vehicles)} vehicles, {fp.method}", fontsize=10)
    return _save(fig, path, dpi)


def plot_fleet_topview(fp: FleetPlan, path: str | Path, *, dpi: int = DPI) -> Path:
    """Contours with every vehicle's ground track, start (circle) and goal (star)."""
    fig = _figure((7.0, 6.5))
    ax = fig.add_subplot()
    cs = _draw_top(ax, fp.fleet.world, _paths(fp), _unproven(fp), endpoints=False, lw=1.6)
    for i, v in enumerate(fp.vehicles):
        p, c = v.trajectory.path, _COLORS[i % len(_COLORS)]
        ax.plot(*p[0, :2], "o", color=c, mec="black", ms=6)
        ax.plot(*p[-1, :2], "*", color=c, mec="black", ms=11)
    ax.legend(loc="lower right", fontsize=7, ncol=2)
    fig.colorbar(cs, ax=ax, label="terrain height")
    return _save(fig, path, dpi)


def plot_closest_pair(fp: FleetPlan, path: str | Path, *, dpi: int = DPI) -> Path:
    """Distance of the closest airborne pair over time, against the separation line."""
    from ..uav.fleet.separation import INDEX_FROM, closest_pair_series

    big = len(fp.vehicles) > INDEX_FROM  # large fleets: only the pairs the index finds within 4 separations
    t, d, _ = closest_pair_series([v.trajectory for v in fp.vehicles], cap=4 * fp.fleet.separation if big else None)
    fig = _figure((8.0, 4.0))
    ax = fig.add_subplot()
    finite = np.isfinite(d)
    ax.plot(t[finite], d[finite], color="tab:blue", lw=1.4, label="closest airborne pair")
    ax.axhline(fp.fleet.separation, color="tab:red", ls="--", lw=1.2, label=f"separation {fp.fleet.separation:g}")
    ms = fp.proof.min_separation
    if np.isfinite(ms):
        ax.axhline(ms, color="tab:green", ls=":", lw=1.2, label=f"proven bound {ms:.3g}")
    top = float(np.nanpercentile(d[finite], 60)) if finite.any() else 1.0
    ax.set_ylim(0, max(3 * fp.fleet.separation, top))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("3-D distance")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path, dpi)


def write_fleet_figures(fp: FleetPlan, out_dir: str | Path, *, dpi: int = DPI) -> list[Path]:
    """``fleet3d.png``, ``fleet_topview.png`` and ``separation.png`` in ``out_dir``."""
    out = Path(out_dir)
    return [plot_fleet_3d(fp, out / "fleet3d.png", dpi=dpi), plot_fleet_topview(fp, out / "fleet_topview.png", dpi=dpi),
            plot_closest_pair(fp, out / "separation.png", dpi=dpi)]
