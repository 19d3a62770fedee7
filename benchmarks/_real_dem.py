"""Real-DEM scenarios for ``real_missions.py``: jacksboro, and larger areas tiled from it by mirroring.

``mirrored_tiles(nx, ny, resolution)`` resamples matplotlib's SRTM sample (the ``jacksboro``
terrain) onto a ``resolution`` metre grid and tiles it ``nx`` by ``ny`` times, every other copy
mirrored so that heights are continuous across tile borders (a real surface, larger than the
sample). ``mission(length_km, ...)`` puts a straight-line mission of that length into such an
area, start and goal at mid-band above the ground.
"""

from __future__ import annotations

import math

import numpy as np

from pcaoa.uav.scenario import Scenario
from pcaoa.uav.scenario.model import Limits
from pcaoa.uav.vehicle import DEFAULT_VEHICLE
from pcaoa.uav.world.dem import DEMTerrain
from pcaoa.uav.world.sample_dem import sample_terrain

AGL = (30.0, 120.0)  # the band above ground (clearance is the floor)


def resampled_heights(resolution: float = 30.0) -> np.ndarray:
    """jacksboro's SRTM surface (its samples' bilinear interpolant) sampled on a ``resolution`` metre grid.

    The sample DEM's own spacing is about 74 x 93 m; ``sample_terrain`` keeps those samples (its
    ``resolution`` only coarsens), so a 30 m grid is made here, as a user resampling the DEM to
    30 m cells would: the heights of the source surface at the new nodes.
    """
    src = sample_terrain({"kind": "dem", "sample": "jacksboro"})
    xs = np.arange(0.0, float(src.x_max) + 1e-9, float(resolution))
    ys = np.arange(0.0, float(src.y_max) + 1e-9, float(resolution))
    X, Y = np.meshgrid(xs, ys)
    return np.asarray(src.height(X, Y), dtype=float)


def mirrored_tiles(nx: int, ny: int, resolution: float = 30.0) -> DEMTerrain:
    """The jacksboro DEM at ``resolution`` metres, tiled ``nx`` x ``ny`` with alternate copies mirrored."""
    h = resampled_heights(resolution)
    base = sample_terrain({"kind": "dem", "sample": "jacksboro"})
    rows = []
    for j in range(ny):
        tile_row = [(h if i % 2 == 0 else h[:, ::-1]) for i in range(nx)]
        row = np.hstack([t[:, 1:] if i else t for i, t in enumerate(tile_row)])
        rows.append(row if j % 2 == 0 else row[::-1])
    grid = np.vstack([r[1:] if j else r for j, r in enumerate(rows)])
    spec = {"kind": "dem", "sample": "jacksboro", "resolution": float(resolution), "tiles": [nx, ny]}
    return DEMTerrain(grid, float(resolution), float(resolution), georef=base.georef, spec=spec,
                      report={"source": f"jacksboro mirrored {nx} x {ny}"})


def mission(length_km: float, *, resolution: float = 30.0, clearance: float = 30.0, climb_deg: float | None = 20.0,
            angle_deg: float = 0.0, inset: float = 2000.0, name: str | None = None) -> Scenario:
    """A straight-line mission of ``length_km`` across a mirrored tiling large enough to hold it.

    The start is ``inset`` metres inside the south-west corner; the goal ``length_km`` away at
    ``angle_deg`` from east (counter-clockwise). Start and goal fly mid-band above the ground;
    the band is ``[clearance, 120]`` m above ground, the climb / descent limit ``climb_deg``.
    """
    L = 1000.0 * length_km
    a = math.radians(angle_deg)
    dx, dy = L * math.cos(a), L * math.sin(a)
    tile = mirrored_tiles(1, 1, resolution)
    tw, th = tile.x_max, tile.y_max
    nx = max(1, math.ceil((abs(dx) + 2 * inset) / tw))
    ny = max(1, math.ceil((abs(dy) + 2 * inset) / th))
    terrain = tile if (nx, ny) == (1, 1) else mirrored_tiles(nx, ny, resolution)
    sx = inset if dx >= 0 else inset - dx
    sy = inset if dy >= 0 else inset - dy
    gx, gy = sx + dx, sy + dy
    x0, x1 = min(sx, gx) - inset / 2, max(sx, gx) + inset / 2
    y0, y1 = min(sy, gy) - inset / 2, max(sy, gy) + inset / 2
    lo, hi = terrain.range_over((x0, x1), (y0, y1))
    mid = 0.5 * (clearance + AGL[1])
    start = np.array([sx, sy, float(terrain.height(sx, sy)) + mid])
    goal = np.array([gx, gy, float(terrain.height(gx, gy)) + mid])
    bounds = np.array([[x0, x1], [y0, y1], [lo - 10.0, hi + AGL[1] + 10.0]])
    limits = Limits(max_climb_deg=climb_deg) if climb_deg is not None else Limits()
    vehicle = DEFAULT_VEHICLE
    return Scenario(name=name or f"jacksboro-{length_km:g}km", bounds=bounds, start=start, goal=goal,
                    terrain=terrain, clearance=clearance, limits=limits, geo=terrain.georef, agl_max=AGL[1],
                    vehicle=vehicle)
