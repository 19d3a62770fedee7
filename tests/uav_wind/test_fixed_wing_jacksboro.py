"""A fixed wing (20 m/s, 30° bank) over the real jacksboro DEM: a proven plan in the band ending in a proven loiter."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("matplotlib")  # the DEM ships with matplotlib's sample data

from pcaoa.uav.planner import plan  # noqa: E402
from pcaoa.uav.presets import preset_doc  # noqa: E402
from pcaoa.uav.safety.limits import sampled_limits  # noqa: E402
from pcaoa.uav.safety.validity import validity_of  # noqa: E402
from pcaoa.uav.scenario import load_scenario  # noqa: E402

R_TURN = 20.0**2 / (9.80665 * math.tan(math.radians(30.0)))  # 70.648 m


@pytest.fixture(scope="module")
def result():
    doc = preset_doc("jacksboro")
    doc["vehicle"] = {"type": "fixed_wing", "cruise_speed": 20.0, "max_bank_deg": 30.0, "battery_wh": 80.0}
    return plan(load_scenario(doc), seed=1, end="loiter")


def test_proven_in_the_band_with_the_turn_radius(result):
    sc = result.scenario
    assert sc.vehicle.min_turn_radius == pytest.approx(R_TURN) and R_TURN > 70.6
    assert result.feasible and result.certification.proven and result.certification.limits_proven
    lim = result.certification.limits
    assert lim["min_turn_radius"] >= R_TURN and lim["max_climb_deg"] <= 30.0 + 1e-9
    above = result.path[:, 2] - sc.terrain.height(result.path[:, 0], result.path[:, 1])
    assert above.min() >= sc.clearance - 1e-6 and above.max() <= sc.agl_max + 1e-6
    assert sampled_limits(result.path)[2] >= R_TURN * (1 - 1e-6)


def test_ends_in_a_proven_loiter(result):
    lo = result.extra["loiter"]
    assert lo["proven"] and lo["radius"] >= 70.6
    assert lo["clearance_lower_bound"] >= result.scenario.clearance - 1e-9
    assert lo["lower_bounds"]["agl"] >= 0.0
    # a dense check of the circle, independent of its proof
    th = np.linspace(0, 2 * np.pi, 4001)
    pts = np.column_stack([lo["center"][0] + lo["radius"] * np.cos(th), lo["center"][1] + lo["radius"] * np.sin(th),
                           np.full(th.size, lo["z"])])
    assert validity_of(result.scenario).margins(pts, box=True).min() >= -1e-9


def test_reports_the_energy(result):
    f = result.to_dict()["flight"]
    assert f["fits"] is True and f["budget_wh"] == pytest.approx(64.0)
    assert f["energy_out_wh"] > 0 and f["energy_back_wh"] > 0
    assert f["reserve_left_wh"] == pytest.approx(80.0 - f["energy_out_wh"] - f["energy_back_wh"])
    assert f["point_of_no_return"]["at_goal"]
