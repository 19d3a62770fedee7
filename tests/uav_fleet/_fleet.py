"""Small fleet documents for the tests: a flat world, fast to plan."""

from __future__ import annotations

import copy
from typing import Any

FLAT: dict[str, Any] = {
    "version": 1, "name": "flat",
    "bounds": {"x": [0, 40], "y": [0, 40], "z": [0, 20]},
    "terrain": {"kind": "analytic", "combine": "sum",
                "base": {"a": 0, "b": 0, "c": 0, "d": 0, "e": 0, "f": 0, "g": 0}, "peaks": []},
    "clearance": 0.0, "threats": [], "limits": {"max_climb_deg": None, "max_turn_deg": None},
}


def flat_fleet(vehicles: list[dict[str, Any]], separation: float = 2.0, **extra: Any) -> dict[str, Any]:
    doc = copy.deepcopy(FLAT)
    doc["name"] = "flat-fleet"
    doc["separation"] = separation
    doc["fleet"] = copy.deepcopy(vehicles)
    doc.update(extra)
    return doc


#: two vehicles on one line in opposite directions, at the same altitude, leaving together
HEAD_ON = [{"id": "a", "start": [2, 20, 10], "goal": [38, 20, 10]},
           {"id": "b", "start": [38, 20.5, 10], "goal": [2, 20.5, 10]}]
