"""The ``reference`` planner with a fixed wing: its polish leaves the proof room below the climb limit."""

from __future__ import annotations

import pytest

from pcaoa.uav.planner import plan
from pcaoa.uav.planners.reference.planner import LIMIT_SLACK, _polish_scenario
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import load_scenario


def _fixed_wing_paper():
    doc = preset_doc("paper")  # the case of benchmarks/fixed_wing_planners.py
    doc["vehicle"] = {"type": "fixed_wing", "cruise_speed": 10, "stall_speed": 6, "max_bank_deg": 45}
    doc["wind"] = {"speed": 2, "from_deg": 90}
    return load_scenario(doc)


def test_polish_limits_are_stricter_by_the_slack_and_absent_limits_stay_absent():
    sc = _fixed_wing_paper()
    tight = _polish_scenario(sc, LIMIT_SLACK)
    assert tight.vehicle.max_climb_deg == pytest.approx(30.0 * (1 - LIMIT_SLACK))
    assert tight.vehicle.max_descent_deg == pytest.approx(30.0 * (1 - LIMIT_SLACK))
    assert tight.vehicle.min_turn_radius == pytest.approx(sc.vehicle.min_turn_radius * (1 + LIMIT_SLACK))
    assert _polish_scenario(sc, 0.0) is sc
    plain = load_scenario("paper")  # no climb or turn limit: the same scenario, so no second polish
    assert _polish_scenario(plain, LIMIT_SLACK) is plain


@pytest.mark.slow
def test_reference_on_the_fixed_wing_paper_case_is_proven():
    sc = _fixed_wing_paper()
    p = plan(sc, "reference", seed=1)
    assert p.feasible and p.certification.proven and p.certification.limits_proven
    lim = p.certification.limits
    assert lim["max_climb_deg"] <= 30.0 and lim["min_turn_radius"] >= sc.vehicle.min_turn_radius
    assert p.params["fit"]["polish_slack"] == LIMIT_SLACK
