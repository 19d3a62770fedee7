"""QA regressions of the default planner on hand-made scenarios (issue 12: proven feasible where a path exists)."""

from __future__ import annotations

from pcaoa.uav import get_preset, plan
from pcaoa.uav.scenario import scenario_from_dict


def _goal_on_summit() -> dict:
    doc = get_preset("paper").to_dict()
    sc = scenario_from_dict(doc)
    pk = doc["terrain"]["peaks"][0]
    h = float(sc.terrain.height(pk["x"], pk["y"]))
    doc["goal"] = [pk["x"], pk["y"], h + 0.01]  # 0.01 above a summit, far below the box top: reachable from above
    return doc


def test_goal_just_above_a_summit_is_reached() -> None:
    doc = _goal_on_summit()
    assert doc["goal"][2] < doc["bounds"]["z"][1] - 10
    res = plan(scenario_from_dict(doc), algorithm="corridor", seed=1)
    assert res.feasible, res.certification.reason


def test_a_unit_box_is_planned_at_its_own_scale() -> None:
    # QA: scale_of was clamped to >= 1, so in a 1 x 1 x 1 box the corridor lattice and the sampling
    # were 100x too coarse: 'scenario random --seed 7 --size 1' came back infeasible (violated)
    from pcaoa.uav import random_scenario
    from pcaoa.uav.safety.validity import scale_of

    sc = scenario_from_dict(random_scenario(7, size=1.0))
    assert scale_of(sc) < 0.1
    res = plan(sc, algorithm="corridor", seed=1)
    assert res.feasible and res.certification.proven, res.certification.reason


#: lb1 of random_scenario(113, peaks=25), measured with `pcaoa reference -s FILE` (certified lower bound)
_LB1_113 = 85.07630046968625
#: the reference's certified ub of the same scenario (same command): 86.534223, 1.71 % above lb1, so the optimum
#: lies in [lb1, ub] and 1.015 x lb1 (86.35) is below what the reference itself proves; the plan is held to ub
_UB_113 = 86.534223


def test_global_corridor_is_valid_and_the_plan_is_near_lb1() -> None:
    import numpy as np

    from pcaoa.uav import random_scenario
    from pcaoa.uav.safety.validity import Validity

    sc = scenario_from_dict(random_scenario(113, peaks=25))
    res = plan(sc, algorithm="corridor", seed=1)
    assert res.feasible
    poly = np.asarray(res.extra["polyline"], dtype=float)
    assert Validity(sc).prove_polyline(poly).status != "violated"
    assert _LB1_113 <= res.length <= 1.005 * _UB_113  # was 98.12 (15.3 % above lb1)
