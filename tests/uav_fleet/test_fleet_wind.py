"""Fleets in a wind: trajectories at ground speeds, separation proven on them, missions and energy."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _fleet import flat_fleet

from pcaoa.errors import ScenarioError
from pcaoa.uav.export.formats import MAV_CMD
from pcaoa.uav.fleet import fleet_from_dict, plan_fleet, prove_separation
from pcaoa.uav.fleet.energy import trajectory_energy_wh
from pcaoa.uav.fleet.trajectory import Trajectory
from pcaoa.uav.flight import flight_of
from pcaoa.uav.vehicle import Vehicle
from pcaoa.uav.wind import wind_from_doc

#: two vehicles crossing at right angles: ``a`` flies east (tail wind in a west wind), ``b`` north
CROSS = [{"id": "a", "start": [2, 20, 10], "goal": [38, 20, 10]},
         {"id": "b", "start": [20, 2, 10], "goal": [20, 38, 10], "departure_s": 0.2}]
WEST_4 = {"speed": 4.0, "from_deg": 270.0}  # blows from the west, towards +x


def test_hand_checked_ground_speeds_times_and_the_speed_bound() -> None:
    w = wind_from_doc(WEST_4)
    east = Trajectory.at_cruise("e", np.array([[0, 0, 10], [1000, 0, 10.0]]), 10.0, wind=w)
    west = Trajectory.at_cruise("w", np.array([[1000, 5, 10], [0, 5, 10.0]]), 10.0, wind=w)
    north = Trajectory.at_cruise("n", np.array([[0, 0, 10], [0, 1000, 10.0]]), 10.0, wind=w)
    assert east.speeds[0] == pytest.approx(14.0) and east.flight_time == pytest.approx(1000 / 14)
    assert west.speeds[0] == pytest.approx(6.0) and west.flight_time == pytest.approx(1000 / 6)
    assert north.speeds[0] == pytest.approx(np.sqrt(84)) and north.flight_time == pytest.approx(1000 / np.sqrt(84))
    assert east.speed_bound == pytest.approx(14.0) and not east.slow_segments()
    # a slowdown is a fraction of the leg's ground speed; undoing it gives the ground speed back
    slow = west.with_slowdown(0, 1, 0.5, 0.6)
    assert slow.speeds[0] == pytest.approx(0.6 * 6.0) and slow.slow_segments()[0]["speed"] == pytest.approx(3.6)
    assert slow.at_full_speed().speeds[0] == pytest.approx(6.0)
    # calm: unchanged
    calm = Trajectory.at_cruise("c", np.array([[0, 0, 10], [1000, 0, 10.0]]), 10.0, wind=None)
    assert calm.speeds[0] == 10.0 and calm.speed_bound == 10.0


def test_a_leg_the_wind_forbids_is_a_named_error() -> None:
    with pytest.raises(ScenarioError, match="vehicle 'x'.*wind"):
        Trajectory.at_cruise("x", np.array([[0, 0, 10], [0, 1000, 10.0]]), 10.0,
                             wind=wind_from_doc({"speed": 12.0, "from_deg": 270.0}))


def test_the_trajectory_energy_at_full_speed_equals_the_single_flight_model() -> None:
    w = wind_from_doc(WEST_4)
    veh = Vehicle(cruise_speed=10.0, wind=w)
    path = np.array([[0, 0, 10], [500, 0, 10], [500, 400, 10.0]])
    tr = Trajectory.at_cruise("e", path, 10.0, wind=w)
    assert trajectory_energy_wh(tr, veh) == pytest.approx(flight_of(path, veh).energy_wh, rel=1e-9)
    # slower on the first leg: longer in the air; the hover-dominated multirotor spends more
    assert trajectory_energy_wh(tr.with_slowdown(0, 1, 0.7, 0.6), veh) > trajectory_energy_wh(tr, veh)


@pytest.fixture(scope="module")
def pair():
    calm = plan_fleet(fleet_from_dict(flat_fleet(CROSS, separation=3.0)), bounds="lb0")
    windy = plan_fleet(fleet_from_dict(flat_fleet(CROSS, separation=3.0, wind=WEST_4)), bounds="lb0")
    return calm, windy


def test_a_fleet_in_a_wind_is_timed_by_ground_speeds_and_stays_proven(pair) -> None:
    calm, windy = pair
    assert calm.feasible and windy.feasible
    ta, tb = (v.trajectory for v in windy.vehicles)
    assert ta.wind is not None and tb.wind is not None
    # a flies 36 east (tail wind: 14 m/s at best), b 36 north (cross wind: sqrt(84) m/s at best)
    ca, _ = (v.trajectory for v in calm.vehicles)
    assert ta.flight_time >= 36 / 14 - 1e-9 and tb.flight_time >= 36 / np.sqrt(84) - 1e-9
    assert ta.flight_time < ca.flight_time - 0.5  # the timing differs from the calm fleet's
    assert ta.speeds.max() > 10.0 + 1e-6  # ground speed above the airspeed
    # separation re-proven independently, with the ground-speed bound
    proof = prove_separation([ta, tb], 3.0, index=False)
    assert proof.proven and windy.proof.proven
    dense = np.linspace(max(ta.t_dep, tb.t_dep), min(ta.t_arr, tb.t_arr), 20001)
    assert np.linalg.norm(ta.position(dense) - tb.position(dense), axis=1).min() >= 3.0
    d = windy.to_dict()
    assert "ground_speeds" in d["fleet"][0] and "energy" in d["fleet"][0]
    assert d["fleet"][0]["energy"]["energy_out_wh"] > 0


def test_the_exported_speeds_are_ground_speeds_and_replay_the_windy_trajectory(pair, tmp_path) -> None:
    from pcaoa.uav.export.fleet import export_fleet, replay_items

    _, windy = pair
    ex = export_fleet(windy, tmp_path, "qgc-plan", origin="46.5,7.25,1200")
    assert ex.report["separation_proven"]
    for v in windy.vehicles:
        items = json.loads((tmp_path / f"plan-{v.id}.plan").read_text())["mission"]["items"]
        sp = [it["params"] for it in items if it["command"] == MAV_CMD["speed"]]
        assert sp[0][0] == 2  # the take-off's climb speed first
        assert sp[1:] and all(p[0] == 1 for p in sp[1:])  # then the legs' speeds, type 1: ground speed
        rp = replay_items(items, ex.missions[v.id], v.id, v.trajectory.cruise_speed, v.trajectory.departure_s)
        assert abs(rp.t_arr - v.trajectory.t_arr) < 1.0
    east = next(v for v in windy.vehicles if v.id == "a")
    items = json.loads((tmp_path / "plan-a.plan").read_text())["mission"]["items"]
    first = next(it["params"][1] for it in items if it["command"] == MAV_CMD["speed"] and it["params"][0] == 1)
    assert first > east.trajectory.cruise_speed  # the tail wind's ground speed, not the airspeed


def test_a_battery_too_small_for_the_windy_fleet_makes_it_infeasible_and_names_the_energy() -> None:
    small = plan_fleet(fleet_from_dict(flat_fleet(CROSS, separation=3.0, wind=WEST_4,
                                                  vehicle={"battery_wh": 0.5})), bounds="lb0")
    big = plan_fleet(fleet_from_dict(flat_fleet(CROSS, separation=3.0, wind=WEST_4,
                                                vehicle={"battery_wh": 80.0})), bounds="lb0")
    assert big.feasible and all(v.energy["fits"] for v in big.vehicles)
    assert not small.feasible and "energy" in small.reason() and "Wh" in small.reason()
    e = big.vehicles[0].energy
    assert e["reserve_left_wh"] == pytest.approx(80.0 - e["energy_out_wh"] - e["energy_back_wh"])
