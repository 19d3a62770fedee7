"""Shared pieces of the viewer tests: a quick plan document and a synthetic fleet plan."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from pcaoa.uav.planner import plan


def quick_plan_doc(seed: int = 1, iterations: int = 40) -> dict[str, Any]:
    """A real plan of the paper preset, cut short (a second or so)."""
    return plan("paper", "pcaoa", seed=seed, max_iter=iterations).to_dict()


def fleet_doc(base: dict[str, Any]) -> dict[str, Any]:
    """A fleet plan.json in the format of SPEC §9.9, written by hand: three vehicles crossing the paper preset."""
    legs = [((2.0, 2.0, 97.0), (98.0, 98.0, 97.0), 0.0), ((98.0, 2.0, 92.0), (2.0, 98.0, 92.0), 8.0),
            ((50.0, 2.0, 99.0), (50.0, 98.0, 99.0), 20.0)]
    fleet = []
    for k, (a, b, dep) in enumerate(legs):
        a, b = np.asarray(a), np.asarray(b)
        length = float(np.linalg.norm(b - a))
        s = np.linspace(0.0, 1.0, 25)
        t = dep + s * length / 2.0  # 2 units per second
        xyz = a + s[:, None] * (b - a)
        fleet.append({"id": f"uav{k + 1}", "feasible": k != 2, "length": length, "flight_time_s": float(t[-1] - t[0]),
                      "delay_s": dep, "trajectory": np.column_stack([t, xyz]).tolist()})
    doc = {k: base[k] for k in ("scenario", "scenario_doc", "algorithm", "params", "seed", "nfev", "time_s")}
    doc.update({"fleet": fleet, "separation": 5.0, "min_separation": 7.5})
    return doc


def write_json(doc: dict[str, Any], path: Path) -> Path:
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path
