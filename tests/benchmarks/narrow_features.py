"""A generator of small worlds with narrow features (issue 22): walls of threats with offset gaps, a ridge
with a narrow saddle, a slalom between peaks, a low box ceiling forcing a detour, a fine (1 m) DEM.

Every function takes a seed (``rng``: the features' positions jitter with it) and returns a scenario
document (``scenario_from_dict``) or, for the DEM, a :class:`~pcaoa.uav.scenario.Scenario`. The worlds are
100 x 100 (the presets' scale) unless said otherwise; the narrow passages are 2-4 units wide, narrower
than the corridor search's coarse lattices (spacing 3-4).
"""

from __future__ import annotations

from typing import Any

import numpy as np

FLAT = {"a": 0.0, "b": 0.0, "c": 0.0, "d": 0.0, "e": 0.0, "f": 0.0, "g": 0.0}


def _doc(name: str, peaks: list[dict[str, float]], *, start: list[float], goal: list[float],
         threats: list[dict[str, float]] | None = None, z_top: float = 100.0, clearance: float = 0.0) -> dict[str, Any]:
    return {"version": 1, "name": name, "bounds": {"x": [0.0, 100.0], "y": [0.0, 100.0], "z": [0.0, z_top]},
            "start": start, "goal": goal, "clearance": clearance,
            "terrain": {"kind": "analytic", "combine": "max", "base": dict(FLAT), "peaks": peaks},
            "threats": threats or []}


def threat_walls(rng: int = 0, *, walls: int = 3, gap: float = 3.0, radius: float = 3.0) -> dict[str, Any]:
    """``walls`` walls of overlapping threat cylinders across the direct line, taller than the box, each with
    one gap of width ``gap``, the gaps offset from wall to wall (low, high, low, ...)."""
    g = np.random.default_rng(rng)
    xs = np.linspace(25.0, 75.0, walls)
    threats = []
    for k, x in enumerate(xs):
        centre = (25.0 if k % 2 == 0 else 75.0) + float(g.uniform(-5, 5))
        step = 1.5 * radius  # centres closer than a diameter: the cylinders overlap
        ys = np.arange(-radius, 100.0 + radius, step)
        for y in ys:
            if abs(y - centre) < radius + 0.5 * gap:
                continue
            threats.append({"x": float(x), "y": float(y), "radius": radius, "top": 150.0})
        # close the wall up to the gap's edges exactly: one cylinder each side touching the gap
        for side in (-1.0, 1.0):
            threats.append({"x": float(x), "y": float(centre + side * (0.5 * gap + radius)), "radius": radius,
                            "top": 150.0})
    return _doc(f"threat-walls-{rng}", [{"x": 50.0, "y": 50.0, "height": 5.0, "sx": 30.0, "sy": 30.0}],
                start=[5.0, 50.0, 20.0], goal=[95.0, 50.0, 20.0], threats=threats)


def saddle(rng: int = 0, *, width: float = 3.0, depth: float = 40.0) -> dict[str, Any]:
    """A ridge above the box top across the direct line, with one saddle ``width`` wide, ``depth`` below the
    box top, off the direct line."""
    g = np.random.default_rng(rng)
    at = 50.0 + float(g.uniform(10, 25)) * (1 if g.uniform() < 0.5 else -1)
    # a peak of height 160 and width 4 is above the box top (100) within 4 sqrt(ln 1.6) = 2.74 of its
    # centre; peaks every 5 close the ridge, and the two beside the saddle leave it ``width`` wide
    edge = 4.0 * float(np.sqrt(np.log(1.6)))
    offsets = 0.5 * width + edge + 5.0 * np.arange(25)
    peaks = [{"x": 50.0, "y": float(at + side * o), "height": 160.0, "sx": 4.0, "sy": 4.0}
             for side in (-1.0, 1.0) for o in offsets]
    peaks.append({"x": 50.0, "y": at, "height": 100.0 - depth, "sx": 4.0, "sy": 4.0})
    return _doc(f"saddle-{rng}", peaks, start=[10.0, 50.0, 30.0], goal=[90.0, 50.0, 30.0])


def slalom(rng: int = 0, *, gates: int = 5) -> dict[str, Any]:
    """Peaks above the box top alternately left and right of the direct line, leaving a winding valley."""
    g = np.random.default_rng(rng)
    peaks = []
    for k, x in enumerate(np.linspace(20.0, 80.0, gates)):
        side = 1.0 if k % 2 == 0 else -1.0
        for off in (6.0, 14.0, 22.0, 30.0, 38.0, 46.0):
            peaks.append({"x": float(x), "y": 50.0 + side * (off - 12.0) + float(g.uniform(-1, 1)), "height": 130.0,
                          "sx": 4.5, "sy": 4.5})
    return _doc(f"slalom-{rng}", peaks, start=[5.0, 50.0, 20.0], goal=[95.0, 50.0, 20.0])


def low_ceiling(rng: int = 0, *, z_top: float = 40.0) -> dict[str, Any]:
    """A box whose top (``z_top``) is below a wide massif on the direct line: the path must detour around it."""
    g = np.random.default_rng(rng)
    peaks = [{"x": 50.0 + float(g.uniform(-5, 5)), "y": 50.0 + float(g.uniform(-5, 5)), "height": 70.0, "sx": 14.0,
              "sy": 10.0},
             {"x": 30.0, "y": 75.0, "height": 35.0, "sx": 8.0, "sy": 8.0},
             {"x": 70.0, "y": 25.0, "height": 35.0, "sx": 8.0, "sy": 8.0}]
    return _doc(f"low-ceiling-{rng}", peaks, start=[10.0, 50.0, 15.0], goal=[90.0, 50.0, 15.0], z_top=z_top)


def fine_dem(rng: int = 0, *, size: int = 400, cell: float = 1.0) -> Any:
    """A ``size`` x ``size`` DEM of ``cell``-metre cells: a rough hillside with a ridge and a boulder field."""
    from pcaoa.uav.scenario import Scenario
    from pcaoa.uav.world.dem import DEMTerrain

    g = np.random.default_rng(rng)
    x, y = np.meshgrid(np.arange(size) * cell, np.arange(size) * cell)
    L = (size - 1) * cell
    h = 20.0 * np.exp(-(((x + y - L) / (0.08 * L)) ** 2))  # a ridge across the diagonal
    for _ in range(25):  # boulders
        cx, cy, r = g.uniform(0.1 * L, 0.9 * L), g.uniform(0.1 * L, 0.9 * L), g.uniform(3, 9) * cell
        h += g.uniform(4, 12) * np.exp(-(((x - cx) ** 2 + (y - cy) ** 2) / r ** 2))
    h += g.normal(0.0, 0.05, h.shape)  # sensor noise: a rough surface at 1 m
    t = DEMTerrain(h, cell, cell, spec={"kind": "dem"})
    S = np.array([0.1 * L, 0.1 * L, float(t.height(0.1 * L, 0.1 * L)) + 3.0])
    G = np.array([0.9 * L, 0.9 * L, float(t.height(0.9 * L, 0.9 * L)) + 3.0])
    bounds = np.array([[0.0, L], [0.0, L], [float(h.min()) - 1.0, float(h.max()) + 15.0]])
    return Scenario(name=f"fine-dem-{rng}", bounds=bounds, start=S, goal=G, terrain=t, clearance=2.0)


GENERATORS = {"threat_walls": threat_walls, "saddle": saddle, "slalom": slalom, "low_ceiling": low_ceiling,
              "fine_dem": fine_dem}
