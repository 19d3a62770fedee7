"""Shared pieces of the viewer tests: a quick plan document (also in the wind), a synthetic fleet plan."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from pcaoa.uav.planner import plan
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import load_scenario


def quick_plan_doc(seed: int = 1, iterations: int = 40) -> dict[str, Any]:
    """A real plan of the paper preset, cut short (a second or so)."""
    return plan("paper", "pcaoa", seed=seed, max_iter=iterations).to_dict()


def fleet_doc(base: dict[str, Any]) -> dict[str, Any]:
    """A fleet plan.json in the format ``pcaoa plan -s crossing-4`` writes (SPEC §9.9), made by hand.

    The 4 vehicles of the ``crossing-4`` preset fly straight from start to goal at 10 units/s after their
    departure times (a real fleet plan takes minutes to compute); the last one is marked infeasible.
    """
    from pcaoa.uav.fleet.presets import fleet_preset_doc

    sd = fleet_preset_doc("crossing-4")
    fleet = []
    for k, v in enumerate(sd["fleet"]):
        a, b, dep = np.asarray(v["start"], float), np.asarray(v["goal"], float), float(v.get("departure_s", 0.0))
        length = float(np.linalg.norm(b - a))
        s = np.linspace(0.0, 1.0, 30)
        t = dep + s * length / 10.0
        xyz = a + s[:, None] * (b - a)
        fleet.append({"id": v["id"], "feasible": k != 3, "length": length, "flight_time_s": float(t[-1] - t[0]),
                      "delay_s": 0.0, "departure_s": dep, "arrival_s": float(t[-1]),
                      "trajectory": np.column_stack([t, xyz]).tolist()})
    doc = {k: base[k] for k in ("algorithm", "seed")}
    doc.update({"scenario": sd["name"], "scenario_doc": sd, "kind": "fleet", "method": "by hand", "feasible": False,
                "reason": "test", "fleet": fleet, "separation": sd["separation"], "min_separation": 3.0,
                "separation_proven": True})
    return doc


WIND = {"speed": 5.0, "from_deg": 270.0}  # from the west: the air moves east (+x)


def wind_doc(battery: float | None = None) -> dict[str, Any]:
    """The quick paper plan (:func:`quick_plan_doc`) in a west wind, with a battery (``battery_wh``) if given."""
    d = preset_doc("paper")
    d["wind"] = dict(WIND)
    if battery is not None:
        d["vehicle"] = {"battery_wh": battery}
    return json.loads(json.dumps(plan(load_scenario(d), "pcaoa", seed=1, max_iter=40).to_dict()))


def write_json(doc: dict[str, Any], path: Path) -> Path:
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path
