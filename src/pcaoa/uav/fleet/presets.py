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

__all__ = ["crossing_doc", "fleet_preset_doc", "fleet_preset_names", "FLEET_PRESETS", "random_fleet_scenario",
           "depot_fleet_doc", "scaled_world", "DEPOT_SIZES"]

#: most vehicles of a fleet (:data:`pcaoa.uav.fleet.scenario.MAX_VEHICLES` is this one)
MAX_VEHICLES = 10_000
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
#: depot presets (made on first use: :func:`depot_fleet_doc` with seed 1 and 3 depots)
DEPOT_SIZES = (50, 100, 200, 1000)


def fleet_preset_names() -> list[str]:
    """Names of the fleet presets."""
    return list(FLEET_PRESETS) + [f"depot-{n}" for n in DEPOT_SIZES]


def fleet_preset_doc(name: str) -> dict[str, Any]:
    """A deep copy of a fleet preset's document (raises ``KeyError`` if unknown)."""
    if name.startswith("depot-") and name[6:].isdigit() and int(name[6:]) in DEPOT_SIZES:
        return depot_fleet_doc(int(name[6:]))
    return copy.deepcopy(FLEET_PRESETS[name])


def scaled_world(doc: dict[str, Any], factor: float) -> dict[str, Any]:
    """An analytic world stretched horizontally by ``factor`` (box x/y, peaks' x, y, sx, sy, threats' x, y, radius).

    Heights (the box's z range, peak heights, clearance) are kept: the same hills, ``factor`` times
    wider, for fleets that need more room (:func:`random_fleet_scenario`, :func:`depot_fleet_doc`).
    """
    out = copy.deepcopy(doc)
    f = float(factor)
    if f == 1.0:
        return out
    terrain = out.get("terrain", {})
    if not isinstance(terrain, dict) or terrain.get("kind") != "analytic":
        raise ParameterError("only an analytic world can be scaled for a large fleet; give a smaller fleet or "
                             "an analytic world")
    for axis in ("x", "y"):
        out["bounds"][axis] = [float(v) * f for v in out["bounds"][axis]]
    for pk in terrain.get("peaks", []):
        for key in ("x", "y", "sx", "sy"):
            pk[key] = float(pk[key]) * f
    base = terrain.get("base")
    if isinstance(base, dict) and base:
        terrain["base"] = {k: 0.0 for k in base}  # the base's waves do not scale: a flat base under the hills
    for th in out.get("threats", []):
        for key in ("x", "y", "radius"):
            if key in th:
                th[key] = float(th[key]) * f
    return out


def _world(doc: dict[str, Any]) -> Any:
    """The shared world of a fleet document as a single scenario (start and goal at the box top's corners)."""
    bx, by, bz = (doc["bounds"][k] for k in ("x", "y", "z"))
    top = float(bz[1]) - 1e-3
    return scenario_from_dict(dict(doc, start=[bx[0], by[0], top], goal=[bx[1], by[1], top]))


def _room(n: int) -> float:
    """World stretch for ``n`` vehicles: about 20 vehicles per 100 x 100 (the density of the small fleets)."""
    return max(1.0, float(np.sqrt(n / 20.0)))


def _far_from(p: list[float], used: np.ndarray, k: int, d: float) -> bool:
    return k == 0 or bool(np.min(np.linalg.norm(used[:k] - np.asarray(p), axis=1)) >= d)


def random_fleet_scenario(seed: int | np.random.Generator | None, n: int, *, world: str | dict[str, Any] = "paper",
                          separation: float = 3.0, cruise_speed: float = 10.0, min_trip: float = 0.4,
                          altitude: tuple[float, float] = (5.0, 20.0), scale: float | None = None) -> dict[str, Any]:
    """A random fleet document: ``n`` vehicles with random starts and goals in a world.

    Parameters
    ----------
    seed
        Seed or generator (same seed, same fleet).
    n
        Number of vehicles (2 to :data:`~pcaoa.uav.fleet.scenario.MAX_VEHICLES`).
    world
        A preset name or a single-scenario document whose box, terrain, threats and clearance are shared.
    separation, cruise_speed
        Written into the document.
    min_trip
        Smallest start-goal horizontal distance as a fraction of the box diagonal.
    altitude
        Endpoints are this many units (uniform in the range) above terrain + clearance, within the box.
    scale
        Horizontal stretch of the world (:func:`scaled_world`); default ``max(1, sqrt(n / 20))``, so
        large fleets keep the density of a 20-vehicle fleet over the original world.

    Returns
    -------
    dict
        A fleet document (:func:`~pcaoa.uav.fleet.scenario.fleet_from_dict` validates it).
    """
    if not isinstance(n, int) or isinstance(n, bool) or not 2 <= n <= MAX_VEHICLES:
        raise ParameterError(f"a fleet has 2 to {MAX_VEHICLES} vehicles, got {n!r}")
    rng = np.random.default_rng(seed)
    doc = preset_doc(world) if isinstance(world, str) else copy.deepcopy(world)
    doc = scaled_world(doc, _room(n) if scale is None else scale)
    sc = _world(doc)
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

    used = np.zeros((2 * n, 3))
    fleet = []
    for i in range(n):
        for _ in range(10_000):
            s, g = point(), point()
            far = np.hypot(s[0] - g[0], s[1] - g[1]) >= min_trip * diag
            if far and _far_from(s, used, 2 * i, 1.5 * separation) and _far_from(g, used, 2 * i, 1.5 * separation) \
                    and np.linalg.norm(np.subtract(s, g)) >= 1.5 * separation:
                break
        else:
            raise ParameterError(f"could not place {n} vehicles {separation:g} apart in this world")
        used[2 * i], used[2 * i + 1] = s, g
        fleet.append({"id": f"v{i + 1}", "start": s, "goal": g, "cruise_speed": float(cruise_speed)})
    for key in ("start", "goal"):
        doc.pop(key, None)
    doc["name"] = f"random-fleet-{n}"
    doc["description"] = f"{n} random vehicles over {sc.name!r}" + (f" stretched {_room(n):.3g}x" if _room(n) > 1
                                                                  and scale is None else "")
    doc["separation"] = float(separation)
    doc["fleet"] = fleet
    return doc


def depot_fleet_doc(n: int, *, seed: int = 1, depots: int = 3, world: str = "paper", separation: float = 3.0,
                    cruise_speed: float = 10.0, min_trip: float = 0.35) -> dict[str, Any]:
    """A depot fleet: ``n`` vehicles leaving 2 or 3 depots together for scattered goals, crossing each other.

    The world is ``world`` stretched by ``max(1, sqrt(n / 20))`` (:func:`scaled_world`); depot ``k``
    sits at a fixed fraction of the box (south-west, east, north-west). Its vehicles start on a
    square pad around it, ``1.5 x separation`` apart, at 6 or 9 units above the ground (alternating);
    their goals are random points (``seed``) at least ``min_trip`` of the box diagonal away. Every
    vehicle leaves at ``t = 0``, so the flows of the depots cross in the middle of the box.
    """
    if not isinstance(n, int) or isinstance(n, bool) or not 2 <= n <= MAX_VEHICLES:
        raise ParameterError(f"a fleet has 2 to {MAX_VEHICLES} vehicles, got {n!r}")
    if depots not in (2, 3):
        raise ParameterError(f"a depot fleet has 2 or 3 depots, got {depots!r}")
    rng = np.random.default_rng(seed)
    doc = scaled_world(preset_doc(world), _room(n))
    sc = _world(doc)
    b = np.asarray(sc.bounds, dtype=float)
    span = b[:2, 1] - b[:2, 0]
    diag = float(np.hypot(*span))
    sites = np.array([[0.12, 0.15], [0.88, 0.45], [0.2, 0.85]])[:depots] * span + b[:2, 0]
    counts = [len(range(k, n, depots)) for k in range(depots)]
    fleet: list[dict[str, Any]] = []
    goals = np.zeros((n, 3))
    for i in range(n):
        k, slot = i % depots, i // depots
        side = int(np.ceil(np.sqrt(counts[k])))
        gx, gy = slot % side - (side - 1) / 2, slot // side - (side - 1) / 2
        x, y = sites[k] + 1.5 * separation * np.array([gx, gy])
        z = float(np.ceil(float(sc.terrain.height(x, y)) + sc.clearance + (6.0 if slot % 2 == 0 else 9.0)))
        start = [round(float(x), 3), round(float(y), 3), z]
        for _ in range(10_000):
            gx2, gy2 = rng.uniform(b[0, 0], b[0, 1]), rng.uniform(b[1, 0], b[1, 1])
            gz = float(sc.terrain.height(gx2, gy2)) + sc.clearance + rng.uniform(5.0, 20.0)
            g = [round(float(gx2), 3), round(float(gy2), 3), round(gz, 3)]
            if gz <= b[2, 1] and np.hypot(g[0] - x, g[1] - y) >= min_trip * diag and _far_from(
                    g, goals, i, 1.5 * separation) and np.min(np.linalg.norm(sites - np.asarray(g[:2]), axis=1)) > \
                    1.5 * separation * side:
                break
        else:
            raise ParameterError(f"could not place {n} goals {separation:g} apart in this world")
        goals[i] = g
        fleet.append({"id": f"d{k + 1}-{slot + 1}", "start": start, "goal": g, "cruise_speed": float(cruise_speed)})
    for key in ("start", "goal"):
        doc.pop(key, None)
    doc["name"] = f"depot-{n}"
    doc["description"] = (f"{n} vehicles leaving {depots} depots together for scattered goals over {world!r} "
                          f"stretched {_room(n):.3g}x, separation {separation:g}")
    doc["separation"] = float(separation)
    doc["fleet"] = fleet
    return doc
