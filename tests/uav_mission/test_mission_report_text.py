"""The refusal of an unproven plan is one readable line: the violated terms only, and what the proof needs."""

from __future__ import annotations

import pytest


def test_refusal_lists_violated_terms_and_the_needed_clearance():
    from pcaoa.uav.export import ExportError, build_mission
    from pcaoa.uav.planner import plan

    doc = plan("paper").to_dict()
    doc["feasible"] = False
    doc["certification"]["proven"] = False
    doc["certification"]["reason"] = "sampled terrain margin -2.5 at [1.0, 2.0, 3.0]"
    doc["terms"] = {name: 0.0 for name in doc["terms"]} | {"terrain": 2.5}
    with pytest.raises(ExportError) as info:
        build_mission(doc, origin="46.5,7.5,500")
    msg = str(info.value)
    assert "violated terms: terrain 2.5" in msg
    assert "(needs >= 0)" in msg  # the paper preset's clearance is 0 and it has no vertical error
    assert "'box': 0.0" not in msg and len(msg) < 300


def test_refusal_of_a_plan_with_nothing_sampled_violated_says_so():
    from pcaoa.uav.export.mission import _why_not

    assert _why_not(41.96, {"agl": 0.0, "terrain": 0.0}, "not liftable") == (
        "not liftable; min_clearance 41.96, no sampled term violated")


def test_mission_section_gives_exported_waypoints_per_km():
    """QA: plan.json's only per-km figure counted the curve's control points, not the waypoints flown."""
    from pcaoa.uav.export import build_mission, mission_section
    from pcaoa.uav.planner import plan

    m = mission_section(build_mission(plan("paper"), origin="46.5,7.5,500", spacing=10.0))
    flown_km = sum(leg["length_m"] for leg in m["legs"]) / 1000.0  # the legs, about the curve's length
    assert m["waypoints_per_km"] == pytest.approx(m["waypoints"] / flown_km, rel=0.05)
