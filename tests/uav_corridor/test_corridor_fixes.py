"""Corridor fixes: tightened corridors stay valid, the lift near a low end point, the time limit (issue 12)."""

from __future__ import annotations

import numpy as np
import pytest

from pcaoa.errors import ParameterError
from pcaoa.uav import random_scenario, scenario_from_dict
from pcaoa.uav.planner import plan
from pcaoa.uav.planners.corridor.band import tighten
from pcaoa.uav.planners.corridor.fit import lift_control_points
from pcaoa.uav.planners.reference.path import lattice_routes, shortcut
from pcaoa.uav.safety.validity import Validity
from pcaoa.uav.scenario import get_preset


def test_tighten_keeps_proven_shortcut_routes_valid() -> None:
    # random_scenario(113, peaks=25): steep peaks beside the x = 100 face; tightening at spacing 4 used to leave
    # vertices under the terrain (the box clipped the Newton step) and pieces sagging through it (-16.3)
    sc = scenario_from_dict(random_scenario(113, peaks=25))
    val = Validity(sc)
    routes = lattice_routes(sc, spacing=4.0, z_spacing=4.0, n_routes=3)
    assert routes
    for r in routes:
        c = shortcut(sc, r)
        P, info = tighten(sc, c, margin=0.02, levels=(4.0,), iterations=60, threat_margin=0.245, normal_margin=0.15)
        floor = sc.terrain.height(P[:, 0], P[:, 1]) + sc.clearance
        assert np.all(P[:, 2] >= floor - 1e-9)
        assert val.prove_polyline(P).status != "violated"
        assert info["length"] <= info["length_in"] + 1e-9


def test_lift_near_a_goal_less_than_the_margin_above_the_floor() -> None:
    doc = get_preset("paper").to_dict()
    sc = scenario_from_dict(doc)
    pk = doc["terrain"]["peaks"][0]
    doc["goal"] = [pk["x"], pk["y"], float(sc.terrain.height(pk["x"], pk["y"])) + 0.01]
    sc = scenario_from_dict(doc)
    S, G = np.asarray(sc.start), np.asarray(sc.goal)
    ctrl = S + np.linspace(0.0, 1.0, 8)[1:-1, None] * (G - S)
    out = lift_control_points(sc, ctrl, tol=0.02, ds=0.05)  # tol above the goal's own 0.01: was None
    assert out is not None
    assert np.all(out[:, 2] >= ctrl[:, 2]) and np.array_equal(out[:, :2], ctrl[:, :2])


def test_a_tiny_time_limit_returns_a_proven_plan_and_says_what_it_cut() -> None:
    sc = get_preset("paper")
    full = plan(sc, algorithm="corridor", seed=1)
    cut = plan(sc, algorithm="corridor", seed=1, time_limit=1e-6)
    assert full.params["time_limit_cut"] == [] and full.params["time_limit"] is None
    assert cut.feasible and cut.certification.proven
    assert "fit" in cut.params["time_limit_cut"]
    assert len(cut.params["stages"]["fit"]["corridors"]) == 1 < len(full.params["stages"]["fit"]["corridors"])
    assert cut.length >= full.length - 1e-9


def test_a_time_limit_also_bounds_the_polish() -> None:
    res = plan(get_preset("paper"), algorithm="corridor", seed=1, time_limit=1e-6,
               refine="de", refine_evals=200)
    assert res.feasible
    assert "polish" in res.params["time_limit_cut"] and res.params["stages"]["polish"]["runs"] == []


@pytest.mark.parametrize("bad", [0.0, -1.0])
def test_a_non_positive_time_limit_is_named(bad: float) -> None:
    with pytest.raises(ParameterError, match="time_limit"):
        plan(get_preset("paper"), algorithm="corridor", seed=1, time_limit=bad)
