"""Plans of every preset and of the 30 generated benchmark scenarios keep their lengths and proofs.

The values in ``regression_plans.json`` were recorded with the code of main at 6d967d5, before
the constraint protocol (uav/safety) replaced the hand-written terms, with
``plan(scenario, "corridor", seed=1)`` and ``plan(scenario, "pcaoa", seed=1, max_iter=30)``.
Lengths and proven bounds are compared with a relative tolerance (a planner that improves a length
on purpose updates the file).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pcaoa.uav import random_scenario, scenario_from_dict
from pcaoa.uav.planner import plan
from pcaoa.uav.scenario import get_preset, list_presets

VALUES = json.loads((Path(__file__).parent / "regression_plans.json").read_text())
REL = 1e-9
#: the cases in the default run (every case runs with ``-m slow``)
FAST = {"corridor|paper", "corridor|ridge", "corridor|pass", "corridor|dense", "pcaoa|ridge", "pcaoa|random-101",
        "corridor|random-101", "corridor|random-104", "corridor|random-111"}


def _scenario(name: str):
    if name in list_presets():
        return get_preset(name)
    k = int(name.split("-")[1]) - 100
    return scenario_from_dict(random_scenario(seed=100 + k, peaks=6 + 2 * (k % 5), threats=k % 3,
                                              clearance=0.0 if k % 2 == 0 else 1.0))


def _params():
    for key in sorted(VALUES):
        marks = () if key in FAST else (pytest.mark.slow,)
        yield pytest.param(key, marks=marks, id=key)


@pytest.mark.parametrize("key", list(_params()))
def test_plan_unchanged(key: str) -> None:
    alg, name = key.split("|")
    want = VALUES[key]
    kw = {"max_iter": 30} if alg == "pcaoa" else {}
    p = plan(_scenario(name), alg, seed=1, **kw)
    c = p.certification
    assert p.feasible == want["feasible"] and c.proven == want["proven"]
    assert p.length == pytest.approx(want["length"], rel=REL)
    assert p.cost == pytest.approx(want["cost"], rel=REL)
    assert c.clearance_lower_bound == pytest.approx(want["clearance_lower_bound"], rel=REL, abs=1e-12)
    for term, lb in want["lower_bounds"].items():
        assert c.lower_bounds[term] == pytest.approx(lb, rel=REL, abs=1e-12), term
    assert set(c.lower_bounds) == set(want["lower_bounds"])  # no new proof term where no constraint was added
