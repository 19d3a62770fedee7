"""Fleet presets and a random fleet generator (SPEC §9.9).

``crossing`` (8 vehicles) and ``crossing-4`` / ``crossing-16``: the ``pass`` preset's wall (above
the box top everywhere but one gap near (24.5, 75.5)), half of the vehicles flying from the
south-west side to the north-east side, the other half the opposite way. Every path must use the
one gap, so opposing and merging traffic meet there: without deconfliction the conflict cannot be
avoided. The endpoints sit on two arcs of radius 42 around the point where the single shortest
paths cross the wall, (28.5, 71.5): the south-west arc from 235 to 292 degrees, the north-east
arc from -12 to 40 degrees. All vehicles leave at t = 0 at the same cruise speed, so they would
all reach the gap at about the same instant. Starts and goals interleave along each arc, the
lanes of one direction cross each other (slot ``i`` to slot ``k - 1 - i``), and slot altitudes
alternate 30 / 34 (at least 6 above the ground) so that 16 vehicles keep their endpoints
``separation`` (2.5) apart.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from ...errors import ParameterError
from ..presets import preset_doc
from ..scenario.reader import scenario_from_dict

__all__ = ["crossing_doc", "fleet_preset_doc", "fleet_preset_names", "FLEET_PRESETS", "random_fleet_scenario"]

_GAP = np.array([28.5, 71.5])  # where the single shortest paths cross the wall
_RADIUS = 42.0
_SW = (235.0, 292.0)  # degrees, arc of the south-west endpoints around _GAP
_NE = (40.0, -12.0)


def _slots(arc: tuple[float, float], n: int, terrain: Any) -> list[list[float]]:
    out = []
    for i, deg in enumerate(np.linspace(arc[0], arc[1], n)):
        th = np.radians(deg)
        x, y = (round(float(v), 3) for v in _GAP + _RADIUS * np.array([np.cos(th), np.sin(th)]))
        z = 30.0 if i % 2 == 0 else 34.0
        z = max(z, float(np.ceil(float(terrain.height(x, y)) + 6.0)))  # 6 above the ground at least
        out.append([x, y, z])
    return out


def crossing_doc(n: int = 8, *, separation: float = 2.5, cruise_speed: float = 10.0) -> dict[str, Any]:
    """The crossing fleet document with ``n`` vehicles (2 to 20; see the module docstring)."""
    if not isinstance(n, int) or isinstance(n, bool) or not 2 <= n <= 20:
        raise ParameterError(f"a crossing fleet has 2 to 20 vehicles, got {n!r}")
    n_east = (n + 1) // 2
    n_west = n - n_east
    k = max(n_east, n_west)
    doc = preset_doc("pass")
    terrain = scenario_from_dict(doc).terrain
    sw, ne = _slots(_SW, 2 * k, terrain), _slots(_NE, 2 * k, terrain)
    fleet = []
    for i in range(n_east):
        fleet.append({"id": f"e{i + 1}", "start": sw[2 * i], "goal": ne[2 * (k - 1 - i)],
                      "cruise_speed": cruise_speed})
    for j in range(n_west):
        fleet.append({"id": f"w{j + 1}", "start": ne[2 * j + 1], "goal": sw[2 * (k - 1 - j) + 1],
                      "cruise_speed": cruise_speed})
    for key in ("start", "goal"):
        doc.pop(key)
    doc["name"] = "crossing" if n == 8 else f"crossing-{n}"
    doc["description"] = (f"{n} vehicles crossing the 'pass' wall through its one gap in opposite directions "
                          f"({n_east} north-east-bound, {n_west} south-west-bound), separation {separation:g}")
    doc["separation"] = float(separation)
    doc["fleet"] = fleet
    return doc


FLEET_PRESETS: dict[str, dict[str, Any]] = {
    "crossing": crossing_doc(8),
    "crossing-4": crossing_doc(4),
    "crossing-16": crossing_doc(16),
}


def fleet_preset_names() -> list[str]:
    """Names of the fleet presets."""
    return list(FLEET_PRESETS)


def fleet_preset_doc(name: str) -> dict[str, Any]:
    """A deep copy of a fleet preset's document (raises ``KeyError`` if unknown)."""
    return copy.deepcopy(FLEET_PRESETS[name])


def random_fleet_scenario(seed: int | np.random.Generator | None, n: int, *, world: str | dict[str, Any] = "paper",
                          separation: float = 3.0, cruise_speed: float = 10.0, min_trip: float = 0.4,
                          altitude: tuple[float, float] = (5.0, 20.0)) -> dict[str, Any]:
    """A random fleet document: ``n`` vehicles with random starts and goals in a world.

    Parameters
    ----------
    seed
        Seed or generator (same seed, same fleet).
    n
        Number of vehicles (2 to 20).
    world
        A preset name or a single-scenario document whose box, terrain, threats and clearance are shared.
    separation, cruise_speed
        Written into the document.
    min_trip
        Smallest start-goal horizontal distance as a fraction of the box diagonal.
    altitude
        Endpoints are this many units (uniform in the range) above terrain + clearance, within the box.

    Returns
    -------
    dict
        A fleet document (:func:`~pcaoa.uav.fleet.scenario.fleet_from_dict` validates it).
    """
    if not isinstance(n, int) or isinstance(n, bool) or not 2 <= n <= 20:
        raise ParameterError(f"a fleet has 2 to 20 vehicles, got {n!r}")
    rng = np.random.default_rng(seed)
    doc = preset_doc(world) if isinstance(world, str) else copy.deepcopy(world)
    sc = scenario_from_dict(doc)
    b = np.asarray(sc.bounds, dtype=float)
    diag = float(np.hypot(*(b[:2, 1] - b[:2, 0])))
    thr = [(t.x, t.y, t.radius) for t in sc.threats]

    def point() -> list[float]:
        for _ in range(10_000):
            x, y = rng.uniform(b[0, 0], b[0, 1]), rng.uniform(b[1, 0], b[1, 1])
            if any(np.hypot(x - tx, y - ty) <= r + separation for tx, ty, r in thr):
                continue
            z = float(sc.terrain.height(x, y)) + sc.clearance + rng.uniform(*altitude)
            if z <= b[2, 1]:
                return [round(float(x), 3), round(float(y), 3), round(z, 3)]
        raise ParameterError("could not place a vehicle endpoint: the world has no room (box too low?)")

    used: list[list[float]] = []
    fleet = []
    for i in range(n):
        for _ in range(10_000):
            s, g = point(), point()
            far = np.hypot(s[0] - g[0], s[1] - g[1]) >= min_trip * diag
            if far and all(np.linalg.norm(np.subtract(p, q)) >= 1.5 * separation for p in (s, g) for q in used):
                break
        else:
            raise ParameterError(f"could not place {n} vehicles {separation:g} apart in this world")
        used += [s, g]
        fleet.append({"id": f"v{i + 1}", "start": s, "goal": g, "cruise_speed": float(cruise_speed)})
    for key in ("start", "goal"):
        doc.pop(key, None)
    doc["name"] = f"random-fleet-{n}"
    doc["description"] = f"{n} random vehicles over {sc.name!r}"
    doc["separation"] = float(separation)
    doc["fleet"] = fleet
    return doc
