"""Small duck-typed terrains and scenarios for the reference tests (any object with the Terrain protocol)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pcaoa.uav.scenario import Limits, Threat


@dataclass(frozen=True)
class GaussTerrain:
    """Sum of Gaussian peaks ``(x, y, height, sigma)`` on a flat base ``z0``."""

    peaks: tuple[tuple[float, float, float, float], ...]
    z0: float = 0.0

    def height(self, x: Any, y: Any) -> np.ndarray:
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        out = np.full(x.shape, self.z0)
        for px, py, h, s in self.peaks:
            out = out + h * np.exp(-((x - px) / s) ** 2 - ((y - py) / s) ** 2)
        return out

    @property
    def slope_bound(self) -> float:
        return float(sum(abs(h) * math.sqrt(2.0) * math.exp(-0.5) / s for _, _, h, s in self.peaks)) or 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "gauss-test", "z0": self.z0, "peaks": [list(p) for p in self.peaks]}


@dataclass(frozen=True)
class DuckScenario:
    name: str
    bounds: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    terrain: GaussTerrain
    clearance: float = 0.0
    threats: tuple[Threat, ...] = ()
    limits: Limits = field(default_factory=Limits)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "bounds": np.asarray(self.bounds).tolist(), "start": list(map(float, self.start)),
                "goal": list(map(float, self.goal)), "terrain": self.terrain.to_dict(),
                "clearance": self.clearance, "threats": [vars(t) for t in self.threats],
                "limits": vars(self.limits)}


def hill_scenario(height: float = 25.0, *, clearance: float = 0.0, threats: tuple[Threat, ...] = (),
                  peaks: tuple[tuple[float, float, float, float], ...] | None = None,
                  name: str = "hill") -> DuckScenario:
    """A 40 x 40 x 40 box, start (2, 2, 2), goal (38, 38, 10), one hill on the straight line."""
    pk = ((20.0, 20.0, height, 5.0),) if peaks is None else peaks
    return DuckScenario(name, np.array([[0.0, 40.0], [0.0, 40.0], [0.0, 40.0]]), np.array([2.0, 2.0, 2.0]),
                        np.array([38.0, 38.0, 10.0]), GaussTerrain(pk), clearance, threats)


def random_scenario(seed: int) -> DuckScenario:
    """A few random hills in the 40-box; start and goal kept above ground."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(2, 5))
    peaks = tuple((float(rng.uniform(8, 32)), float(rng.uniform(8, 32)), float(rng.uniform(8, 30)),
                   float(rng.uniform(3, 7))) for _ in range(k))
    sc = hill_scenario(peaks=peaks, name=f"random-{seed}")
    zs = float(sc.terrain.height(2.0, 2.0)) + 1.0
    zg = float(sc.terrain.height(38.0, 38.0)) + 5.0
    return DuckScenario(sc.name, sc.bounds, np.array([2.0, 2.0, zs]), np.array([38.0, 38.0, zg]), sc.terrain)


def random_analytic_scenario(seed: int) -> Any:
    """Like :func:`random_scenario` but with the UAV core's AnalyticTerrain (local slope bounds apply)."""
    from pcaoa.uav.scenario import Scenario
    from pcaoa.uav.world.terrain import AnalyticTerrain, Peak

    rng = np.random.default_rng(seed)
    k = int(rng.integers(2, 6))
    peaks = [Peak(float(rng.uniform(8, 32)), float(rng.uniform(8, 32)), float(rng.uniform(8, 30)),
                  float(rng.uniform(3, 7)), float(rng.uniform(3, 7))) for _ in range(k)]
    base = {"a": 0.5, "b": 4.0, "c": 0.5, "d": 0.5, "e": 0.5, "f": 0.5, "g": 0.5}
    terrain = AnalyticTerrain(base, peaks, "sum" if seed % 2 == 0 else "max")
    zs = float(terrain.height(2.0, 2.0)) + 1.0
    zg = float(terrain.height(38.0, 38.0)) + 5.0
    return Scenario(f"analytic-{seed}", np.array([[0.0, 40.0], [0.0, 40.0], [0.0, 40.0]]), np.array([2.0, 2.0, zs]),
                    np.array([38.0, 38.0, zg]), terrain)


START, GOAL = [5.0, 30.0, 3.0], [55.0, 30.0, 3.0]


def zone_scenario(zone: dict):
    """Flat ground (one small hill off the route) in a 60 x 60 x 30 box, from (5, 30) to (55, 30) at z = 3."""
    from pcaoa.uav import scenario_from_dict

    return scenario_from_dict({
        "version": 1, "name": "zone-across", "bounds": {"x": [0, 60], "y": [0, 60], "z": [0, 30]},
        "start": START, "goal": GOAL,
        "terrain": {"kind": "analytic", "combine": "sum", "base": dict.fromkeys("abcdefg", 0),
                    "peaks": [{"x": 10, "y": 10, "height": 4, "sx": 3, "sy": 3}]},
        "clearance": 0.5, "threats": [], "no_fly": [zone],
        "limits": {"max_climb_deg": None, "max_turn_deg": None}})
