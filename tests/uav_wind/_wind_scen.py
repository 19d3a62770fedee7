"""Small scenarios the wind tests compute by hand."""

from __future__ import annotations

import copy
from typing import Any

from pcaoa.uav.scenario import load_scenario

#: T(x, y) = sin(y): zero along y = 0, slopes at most 1
FLAT_ALONG_Y0: dict[str, Any] = {
    "version": 1, "name": "flat-y0",
    "bounds": {"x": [0.0, 100.0], "y": [-50.0, 50.0], "z": [0.0, 100.0]},
    "start": [10.0, 0.0, 20.0], "goal": [90.0, 0.0, 20.0],
    "terrain": {"kind": "analytic", "base": {"a": 0.0, "b": 0.0, "c": 0.0, "d": 1.0, "e": 0.0, "f": 1.0, "g": 0.0},
                "peaks": []},
    "clearance": 5.0,
}


def scenario(**fields: Any):
    doc = copy.deepcopy(FLAT_ALONG_Y0)
    doc.update(fields)
    return load_scenario(doc)
