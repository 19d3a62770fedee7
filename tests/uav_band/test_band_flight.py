"""Flight time and energy: hand-computed cases (SPEC §9.8)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pcaoa.uav.flight import flight_of, hover_power_w
from pcaoa.uav.vehicle import Vehicle, VehicleError, vehicle_from_dict

# a round-number vehicle so that every case can be worked out by hand
V = Vehicle(cruise_speed=10.0, climb_rate=2.0, descent_rate=4.0, mass=2.0, rotor_area=0.2, drag_area=0.04,
            efficiency=0.5)
P_I = (2.0 * 9.80665) ** 1.5 / math.sqrt(2 * 1.225 * 0.2)  # 86.861 / 0.7 = 124.087 W ideal hover


def test_hover_power_by_hand():
    assert P_I == pytest.approx(124.087, abs=1e-3)
    assert hover_power_w(V) == pytest.approx(P_I / 0.5)


def test_a_level_straight_leg():
    f = flight_of([[0, 0, 50], [600, 800, 50]], V)  # 1000 m level
    t = 1000 / 10  # 100 s at cruise speed
    p = (P_I + 0.5 * 1.225 * 0.04 * 10**3) / 0.5  # induced + parasite (24.5 W), over eta
    assert f.time_s == pytest.approx(t)
    assert f.energy_wh == pytest.approx(p * t / 3600)
    assert f.energy_wh == pytest.approx(8.2549, abs=1e-4)  # 297.17 W for 100 s
    assert (f.climb_m, f.descent_m) == (0.0, 0.0)


def test_a_climb_limited_by_the_climb_rate():
    f = flight_of([[0, 0, 0], [30, 40, 100]], V)  # 50 m horizontal, 100 m up: length 111.80 m
    ell = math.hypot(50, 100)
    t = max(ell / 10, 100 / 2.0)  # 11.18 s at cruise speed, but 50 s at 2 m/s climb
    assert t == 50.0 and f.time_s == pytest.approx(50.0)
    u, w = ell / t, 100 / t  # 2.236 m/s along the path, 2 m/s up
    p = (P_I + 0.5 * 1.225 * 0.04 * u**3 + 2.0 * 9.80665 * w) / 0.5
    assert f.energy_wh == pytest.approx(p * t / 3600)
    # the climb term is m g h / eta whatever the rate: 2 kg * g * 100 m / 0.5 = 1.0897 Wh of it
    level_part = (P_I + 0.5 * 1.225 * 0.04 * u**3) / 0.5 * t / 3600
    assert f.energy_wh - level_part == pytest.approx(2.0 * 9.80665 * 100 / 0.5 / 3600)
    assert (f.climb_m, f.descent_m) == (pytest.approx(100.0), 0.0)


def test_a_descent_recovers_nothing():
    f = flight_of([[0, 0, 100], [30, 40, 0]], V)
    ell = math.hypot(50, 100)
    t = 100 / 4.0  # 25 s at the 4 m/s descent rate (> 11.18 s at cruise speed)
    u = ell / t
    assert f.time_s == pytest.approx(t)
    assert f.energy_wh == pytest.approx((P_I + 0.5 * 1.225 * 0.04 * u**3) / 0.5 * t / 3600)
    assert (f.climb_m, f.descent_m) == (0.0, pytest.approx(100.0))


def test_a_gentle_slope_is_flown_at_cruise_speed_and_sums_over_segments():
    path = np.array([[0, 0, 0], [100, 0, 5], [200, 0, 0], [300, 0, 0]], float)
    f = flight_of(path, V)
    ell = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert f.time_s == pytest.approx(ell.sum() / 10)  # 5 m in 10 s needs only 0.5 m/s vertical
    assert f.climb_m == pytest.approx(5) and f.descent_m == pytest.approx(5)
    parts = sum(flight_of(path[i:i + 2], V).energy_wh for i in range(3))
    assert f.energy_wh == pytest.approx(parts)


def test_vehicle_documents_are_validated():
    v = vehicle_from_dict({"cruise_speed": 12, "max_climb_deg": 20, "min_turn_radius": None})
    assert (v.cruise_speed, v.max_climb_deg, v.min_turn_radius, v.mass) == (12.0, 20.0, None, 1.38)
    for bad, field in [({"cruise_speed": 0}, "cruise_speed"), ({"max_climb_deg": 95}, "max_climb_deg"),
                       ({"efficiency": 1.5}, "efficiency"), ({"mass": "1"}, "mass"), ({"wings": 2}, "wings"),
                       ({"climb_rate": float("nan")}, "climb_rate"), ({"cruise_speed": None}, "cruise_speed")]:
        with pytest.raises(VehicleError, match=field):
            vehicle_from_dict(bad)
    assert vehicle_from_dict({"drag_area": 0}).drag_area == 0.0


def test_every_plan_reports_its_flight(tmp_path):
    from pcaoa.uav.planner import plan

    p = plan("paper", "pcaoa", seed=1, max_iter=5)
    doc = p.to_dict()
    assert set(doc["flight"]) == {"time_s", "energy_wh", "climb_m", "descent_m"}
    assert doc["flight"]["time_s"] >= p.length / 10.0 - 1e-9  # never faster than the cruise speed
    assert doc["flight"]["climb_m"] - doc["flight"]["descent_m"] == pytest.approx(
        float(p.scenario.goal[2] - p.scenario.start[2]))
    assert "Wh" in p.summary()
