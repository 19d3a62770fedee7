"""Without wind, battery or fixed wing nothing changes: the presets' lengths and flight numbers of before (29f8cbf)."""

from __future__ import annotations

import pytest

from pcaoa.uav.planner import plan
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import load_scenario

# plan(name, seed=1).to_dict() with the code before wind, energy reserve and fixed wings (commit 29f8cbf)
BEFORE = {
    "paper": (161.9348627914997, {"time_s": 16.871914705817254, "energy_wh": 1.690085553797355, "climb_m": 79.0,
                                  "descent_m": 0.0}),
    "ridge": (163.58593795782957, {"time_s": 18.397537887269817, "energy_wh": 1.74484990578366, "climb_m": 79.0,
                                   "descent_m": 0.0}),
}


@pytest.mark.parametrize("name", sorted(BEFORE))
def test_preset_plans_are_unchanged(name):
    length, flight = BEFORE[name]
    d = plan(name, seed=1).to_dict()
    assert d["length"] == pytest.approx(length, rel=1e-6)
    assert set(d["flight"]) == set(flight)  # no energy block without a battery, a wind or a fixed wing
    for k, v in flight.items():
        assert d["flight"][k] == pytest.approx(v, rel=1e-6, abs=1e-9)


def test_a_calm_wind_and_a_battery_do_not_move_the_path():
    doc = preset_doc("paper")
    doc["wind"] = {"speed": 0.0, "from_deg": 200.0}
    doc["vehicle"] = {"battery_wh": 81.3}
    d = plan(load_scenario(doc), seed=1).to_dict()
    length, flight = BEFORE["paper"]
    assert d["length"] == pytest.approx(length, rel=1e-6) and d["feasible"]
    assert d["flight"]["time_s"] == pytest.approx(flight["time_s"], rel=1e-6)
    assert d["flight"]["energy_out_wh"] == pytest.approx(flight["energy_wh"], rel=1e-6)
    assert d["scenario_doc"]["wind"] == {"speed": 0.0, "from_deg": 200.0}
    assert load_scenario(d["scenario_doc"]).vehicle == load_scenario(doc).vehicle  # the document round-trips
