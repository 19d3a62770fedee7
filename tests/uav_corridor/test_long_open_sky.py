"""A long mission without a band under an open sky is planned and proven.

QA: 200 km on a real DEM with no ``agl_max`` was reported infeasible ("no corridor found"): the
lattice's node margin and vertical spacing, and the corridor's floor margin, are lengths of the
box's horizontal scale (here about 1.4 km), larger than the box's whole headroom. They are now
capped by the box's height and headroom (corridor/search.py ``_lattice_kw``, planner ``_band_room``).
"""

from __future__ import annotations

import pytest


def _long_world(climb: float | None):
    from pcaoa.uav.presets import preset_doc
    from pcaoa.uav.scenario import scenario_from_dict

    doc = preset_doc("paper")
    doc["bounds"] = {"x": [0.0, 200000.0], "y": [0.0, 6000.0], "z": [0.0, 400.0]}
    doc["terrain"]["base"] = {k: 0.0 for k in doc["terrain"]["base"]}
    doc["terrain"]["peaks"] = [{"x": 100000.0, "y": 3000.0, "height": 250.0, "sx": 3000.0, "sy": 1e6}]  # a ridge
    doc["start"], doc["goal"] = [1000.0, 3000.0, 50.0], [199000.0, 3000.0, 50.0]
    doc["clearance"] = 30.0
    doc["limits"] = {"max_climb_deg": climb, "max_turn_deg": None}
    return scenario_from_dict(doc)


def test_a_200_km_box_with_a_ridge_and_120_m_of_headroom_is_proven():
    from pcaoa.uav.planner import plan

    p = plan(_long_world(None))
    assert p.feasible and p.min_clearance >= 30.0 - 1e-6
    assert 198000.0 <= p.length <= 198000.0 * 1.001  # over the ridge: 280 m up and down on 198 km


@pytest.mark.slow
def test_the_same_with_a_20_degree_climb_limit():
    from pcaoa.uav.planner import plan

    p = plan(_long_world(20.0))
    assert p.feasible and p.length <= 198000.0 * 1.001


def test_the_margins_are_capped_by_the_headroom_only_when_it_is_smaller():
    from pcaoa.uav.planners.corridor.planner import _band_room
    from pcaoa.uav.planners.corridor.search import _lattice_kw
    from pcaoa.uav.presets import preset_doc
    from pcaoa.uav.scenario import scenario_from_dict

    long = _long_world(None)
    assert _band_room(long) == pytest.approx(400.0 - 280.0, abs=1.0)
    kw = _lattice_kw(long, 4.0, 4.0, 1400.0)
    assert kw["z_spacing"] == pytest.approx(40.0) and kw["margin"] == pytest.approx(20.0)
    paper = scenario_from_dict(preset_doc("paper"))
    assert _lattice_kw(paper, 4.0, 4.0, 1.0) == {"spacing": 4.0, "z_spacing": 4.0, "margin": 2.0}  # unchanged
