"""Ground speed, time and energy in a wind, and the turn radius of a bank: worked by hand (SPEC §9.12)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pcaoa.uav.flight import fixed_wing_power_w, flight_of, power_w
from pcaoa.uav.vehicle import Vehicle, VehicleError, bank_turn_radius, vehicle_from_dict
from pcaoa.uav.wind import Wind, WindError, WindLayer, ground_speed, wind_from_doc, wind_reason, wind_vector

G = 9.80665
V = Vehicle(cruise_speed=10.0, climb_rate=2.0, descent_rate=4.0, mass=2.0, rotor_area=0.2, drag_area=0.04,
            efficiency=0.5)
P10 = float(power_w(V, 10.0, 0.0))  # power at 10 m/s airspeed, level
LEG = [[0.0, 0.0, 50.0], [1000.0, 0.0, 50.0]]  # 1 km level, heading east


def windy(speed: float, from_deg: float, v: Vehicle = V) -> Vehicle:
    from dataclasses import replace

    return replace(v, wind=Wind((WindLayer(speed, from_deg),)))


def test_wind_vector_is_meteorological():
    assert wind_vector(5.0, 0.0) == pytest.approx((0.0, -5.0))  # from the north: blows towards -y
    assert wind_vector(5.0, 90.0) == pytest.approx((-5.0, 0.0))  # from the east: towards -x
    assert wind_vector(5.0, 270.0) == pytest.approx((5.0, 0.0))


@pytest.mark.parametrize(("from_deg", "vg"), [(270.0, 14.0), (90.0, 6.0), (0.0, 8.0), (180.0, 8.0)])
def test_a_level_leg_in_tail_head_and_cross_wind(from_deg, vg):
    # tail 4 m/s: 10 + 4; head 4 m/s: 10 - 4; cross 6 m/s: sqrt(10² - 6²) = 8
    speed = 6.0 if from_deg in (0.0, 180.0) else 4.0
    f = flight_of(LEG, windy(speed, from_deg))
    t = 1000.0 / vg
    assert f.time_s == pytest.approx(t)
    # the airspeed stays 10 m/s in every case (|v_g d - w| = v_a), so the power is the calm one
    assert f.energy_wh == pytest.approx(P10 * t / 3600.0)


def test_calm_wind_changes_nothing():
    a, b = flight_of(LEG, V), flight_of(LEG, windy(0.0, 123.0))
    assert (a.time_s, a.energy_wh) == pytest.approx((b.time_s, b.energy_wh), rel=1e-12)


def test_ground_speed_formula_against_the_air_triangle():
    rng = np.random.default_rng(3)
    d = rng.normal(size=(50, 2))
    d /= np.linalg.norm(d, axis=1)[:, None]
    w = rng.uniform(-6, 6, size=(50, 2))
    vg = ground_speed(10.0, w, d)
    assert np.all(np.isfinite(vg))
    assert np.linalg.norm(vg[:, None] * d - w, axis=1) == pytest.approx(np.full(50, 10.0))


def test_a_leg_that_cannot_be_flown_is_named():
    v = windy(12.0, 0.0)  # 12 m/s cross wind on an eastbound leg at 10 m/s airspeed
    assert math.isinf(flight_of(LEG, v).time_s)
    why = wind_reason(LEG, v.cruise_speed, v.wind)
    assert why is not None and why.startswith("wind:") and "heading 90" in why
    assert wind_reason(LEG, 10.0, windy(9.0, 0.0).wind) is None
    assert math.isnan(ground_speed(10.0, [-12.0, 0.0], [1.0, 0.0])[0])  # a 12 m/s head wind: blown back


def test_layers_by_altitude():
    w = wind_from_doc({"layers": [{"alt": 500, "speed": 12, "from_deg": 270}, {"alt": 0, "speed": 4, "from_deg": 90}]},
                      alt_offset=100.0)
    assert [la.alt for la in w.layers] == [-100.0, 400.0]
    assert w.at([-500.0, 0.0, 399.0, 400.0, 2000.0])[:, 0] == pytest.approx([-4, -4, -4, 12, 12])
    assert w.max_speed == 12.0
    assert w.to_doc(100.0)["layers"][1] == {"alt": 500.0, "speed": 12.0, "from_deg": 270.0}


@pytest.mark.parametrize("doc", [{"speed": -1, "from_deg": 0}, {"speed": 3}, {"speed": "3", "from_deg": 0},
                                 {"speed": 3, "from_deg": 0, "gust": 2}, {"layers": []},
                                 {"layers": [{"alt": 0, "speed": 1, "from_deg": 0}] * 2}, [3, 0]])
def test_bad_wind_is_refused_by_name(doc):
    with pytest.raises(WindError, match="wind"):
        wind_from_doc(doc)


def test_turn_radius_of_a_bank():
    assert bank_turn_radius(20.0, 30.0) == pytest.approx(400.0 / (G * math.tan(math.radians(30.0))))
    assert bank_turn_radius(20.0, 30.0) == pytest.approx(70.648, abs=1e-3)
    assert bank_turn_radius(20.0, 45.0) == pytest.approx(400.0 / G)


def test_fixed_wing_turn_radius_uses_the_strongest_wind():
    calm = vehicle_from_dict({"type": "fixed_wing", "cruise_speed": 20, "max_bank_deg": 30})
    assert calm.min_turn_radius == pytest.approx(70.648, abs=1e-3)
    w = Wind((WindLayer(2.0, 0.0, -math.inf), WindLayer(5.0, 90.0, 100.0)))
    gusty = vehicle_from_dict({"type": "fixed_wing", "cruise_speed": 20, "max_bank_deg": 30}, wind=w)
    assert gusty.min_turn_radius == pytest.approx(25.0**2 / (G * math.tan(math.radians(30))))
    big = vehicle_from_dict({"type": "fixed_wing", "min_turn_radius": 200})
    assert big.min_turn_radius == 200.0


@pytest.mark.parametrize(("doc", "field"), [({"type": "fixed_wing", "cruise_speed": 10, "stall_speed": 12}, "cruise"),
                                            ({"type": "glider"}, "type"), ({"reserve": 1.5}, "reserve"),
                                            ({"battery_wh": 0}, "battery_wh")])
def test_bad_vehicle_fields_are_refused(doc, field):
    with pytest.raises(VehicleError, match=field):
        vehicle_from_dict(doc)


def test_fixed_wing_drag_polar_by_hand():
    v = vehicle_from_dict({"type": "fixed_wing", "cruise_speed": 20, "mass": 3.0, "wing_area": 0.8,
                           "aspect_ratio": 6.0, "cd0": 0.025, "oswald": 0.8, "efficiency": 0.5})
    W = 3.0 * G
    parasite = 0.5 * 1.225 * 20**3 * 0.8 * 0.025  # 98 W
    induced = 2 * W**2 / (1.225 * 20 * 0.8 * math.pi * 0.8 * 6.0)  # 2.96 W
    assert parasite == pytest.approx(98.0)
    assert float(fixed_wing_power_w(v, 0.0)) == pytest.approx((parasite + induced) / 0.5)
    assert float(fixed_wing_power_w(v, 2.0)) == pytest.approx((parasite + induced + W * 2.0) / 0.5)
    # a fixed wing flies the whole leg at its airspeed: 1 km level in 50 s, a head wind of 5 m/s: 66.7 s
    f = flight_of(LEG, windy(5.0, 90.0, v))
    assert f.time_s == pytest.approx(1000 / 15)
    assert f.energy_wh == pytest.approx((parasite + induced) / 0.5 * 1000 / 15 / 3600)


def test_ground_speed_bound_for_trajectories():
    from pcaoa.uav.flight import segment_times
    from pcaoa.uav.wind import leg_ground_speeds, max_ground_speed

    v = windy(5.0, 45.0)
    assert max_ground_speed(10.0, v.wind) == 15.0 and max_ground_speed(10.0, None) == 10.0
    ring = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 73)), np.sin(np.linspace(0, 2 * np.pi, 73)),
                            np.zeros(73)]) * [100, 100, 1]
    vg = leg_ground_speeds(ring, 10.0, v.wind)
    assert vg.max() <= 15.0 and vg.min() >= 5.0 and vg.max() == pytest.approx(15.0, abs=0.01)
    t, ell, _ = segment_times(ring, v)
    assert t == pytest.approx(ell / vg)  # level legs: no rate limit binds
