"""Export options checked against what was proven: a fixed wing's speed, the relative frame's error at home,
and the item count of a mission with its planned return."""

from __future__ import annotations

import pytest

from pcaoa.uav.export import ExportError


def _fixed_wing_scenario():
    from pcaoa.uav.presets import preset_doc
    from pcaoa.uav.scenario import scenario_from_dict

    doc = preset_doc("paper")
    doc["vehicle"] = {"type": "fixed_wing", "cruise_speed": 20.0, "stall_speed": 12.0, "max_bank_deg": 30.0}
    return scenario_from_dict(doc)


@pytest.mark.parametrize(("speed", "match"), [
    (30.0, r"above the fixed wing's planned 20 m/s, so its turns \(radius x2\.25\)"),
    (5.0, r"below the fixed wing's stall speed 12 m/s"),
])
def test_a_fixed_wing_is_not_exported_faster_than_planned_or_below_stall(speed, match):
    from pcaoa.uav.export.mission import preflight

    with pytest.raises(ExportError, match=match):
        preflight(_fixed_wing_scenario(), "qgc-plan", origin="46.5,7.5,500", cruise_speed=speed, end="land")
    preflight(_fixed_wing_scenario(), "qgc-plan", origin="46.5,7.5,500", cruise_speed=15.0, end="land")  # fine


def test_relative_frame_proves_legs_with_the_error_at_home_added():
    from pcaoa.uav.export.checks import _relative_frame
    from pcaoa.uav.presets import preset_doc
    from pcaoa.uav.safety.validity import validity_of
    from pcaoa.uav.scenario import scenario_from_dict

    doc = preset_doc("jacksboro")
    doc["terrain"]["vertical_error"] = 5.0
    sc = scenario_from_dict(doc)
    same, none = _relative_frame(sc, "amsl")
    assert same is sc and none == 0.0
    rel, home = _relative_frame(sc, "relative")
    assert home == 5.0
    assert validity_of(rel).clearance == pytest.approx(validity_of(sc).clearance + 5.0)
    assert validity_of(rel).agl_max == pytest.approx(validity_of(sc).agl_max - 5.0)
    assert sc.terrain.vertical_error == 5.0  # the user's scenario is not changed


def test_a_planned_return_counts_against_the_item_limit_before_planning():
    from pcaoa.uav.export.mission import preflight
    from pcaoa.uav.presets import preset_doc
    from pcaoa.uav.scenario import scenario_from_dict

    sc = scenario_from_dict(preset_doc("paper"))  # start to goal: about 161 units
    preflight(sc, "qgc-plan", origin="46.5,7.5,500", spacing=0.004, end="land")  # ~40,000 items: fits
    with pytest.raises(ExportError, match="a MAVLink mission holds at most 65535"):
        preflight(sc, "qgc-plan", origin="46.5,7.5,500", spacing=0.004, end="return")  # out and back: not
