"""The energy reserve: a battery that just fits and one that does not, the return and the point of no return."""

from __future__ import annotations

import numpy as np
import pytest
from _wind_scen import scenario

from pcaoa.uav.energy import energy_report, plan_flight
from pcaoa.uav.export.home import rtl_return
from pcaoa.uav.flight import power_w

PATH = np.column_stack([np.linspace(10, 90, 81), np.zeros(81), np.full(81, 20.0)])  # along y = 0, T = 0


def _by_hand(v):
    out = float(power_w(v, 10.0, 0.0)) * 8.0  # 80 m at 10 m/s
    # back: already at the return height 20 (terrain 0 + clearance 5 < 20), 80 m home at 10 m/s,
    # then 20 m down at 3 m/s (6.67 s, 3 m/s along the path, no climb power)
    back = float(power_w(v, 10.0, 0.0)) * 8.0 + float(power_w(v, 3.0, -3.0)) * 20.0 / 3.0
    return out / 3600.0, back / 3600.0


THREAT = {"x": 50.0, "y": 0.0, "radius": 5.0, "top": 40.0}  # on the straight line home from the goal


def _wh(v, speed, rate, seconds):
    return float(power_w(v, speed, rate)) * seconds / 3600.0


def test_rtl_return_energy_is_the_proven_climb_then_the_line_home_at_the_return_altitude():
    """The return climbs over a threat on the line home: climb + 80 m at R + descent from R, by hand."""
    sc = scenario(threats=[THREAT], vehicle={"battery_wh": 100.0})
    v = sc.vehicle
    R = 40.0 + 1e-4  # the threat's top plus the return's pad (1e-4 of the scenario's scale, 1 here)
    climb = _wh(v, 5.0, 5.0, (R - 20.0) / 5.0)  # vertical at climb_rate 5 m/s
    line = _wh(v, 10.0, 0.0, 80.0 / 10.0)
    down = _wh(v, 3.0, -3.0, R / 3.0)  # from R over the start to the ground (T = 0) at 3 m/s
    rep = energy_report(sc, PATH, "rtl")
    assert rep["energy_back_wh"] == pytest.approx(climb + line + down, rel=1e-6)
    assert rep["return_path"][1][2] == pytest.approx(R, abs=1e-6)
    # the export's proven return to launch from the same goal, at the same check spacing: the same legs
    ret = rtl_return(sc, PATH[-1], sc.start, spacing=0.05)
    assert ret.proven and ret.return_z == pytest.approx(rep["return_path"][1][2], abs=1e-12)
    assert np.allclose(np.asarray(rep["return_path"])[:4], ret.path)
    # without the threat the line home is clear at the goal's height: no climb
    flat = energy_report(scenario(vehicle={"battery_wh": 100.0}), PATH, "rtl")
    assert flat["energy_back_wh"] == pytest.approx(line + _wh(v, 3.0, -3.0, 20.0 / 3.0), rel=1e-9)


def test_loiter_end_adds_a_lap_then_the_rtl_from_the_circle():
    sc = scenario(vehicle={"battery_wh": 100.0})
    v = sc.vehicle
    lo = {"center": [90.0, 10.0], "radius": 10.0, "z": 20.0}
    rep = energy_report(sc, PATH, "loiter", lo)
    lap = 2 * np.pi * 10.0 * np.sin(np.pi / 72) / (np.pi / 72)  # the 72 chords of the drawn lap
    back = _wh(v, 10.0, 0.0, (lap + 80.0) / 10.0) + _wh(v, 3.0, -3.0, 20.0 / 3.0)
    assert rep["energy_back_wh"] == pytest.approx(back, rel=1e-9)


@pytest.mark.parametrize(("factor", "fits"), [(1.0 + 1e-6, True), (1.0 - 1e-3, False)])
def test_a_battery_that_just_fits_and_one_that_does_not(factor, fits):
    sc0 = scenario()
    out, back = _by_hand(sc0.vehicle)
    battery = (out + back) / 0.75 * factor  # a 25 % reserve
    sc = scenario(vehicle={"battery_wh": battery, "reserve": 0.25})
    rep = energy_report(sc, PATH, "rtl")
    assert rep["energy_out_wh"] == pytest.approx(out, rel=1e-9)
    assert rep["energy_back_wh"] == pytest.approx(back, rel=1e-9)
    assert rep["budget_wh"] == pytest.approx(0.75 * battery)
    assert rep["reserve_left_wh"] == pytest.approx(battery - out - back)
    assert rep["fits"] is fits
    flight, _, why = plan_flight(sc, PATH, "rtl")
    assert flight.to_dict()["fits"] is fits
    if fits:
        assert why is None and rep["point_of_no_return"]["at_goal"]
    else:
        assert why is not None and why.startswith("energy:") and "battery_wh" in why


def test_landing_at_the_goal_needs_only_the_descent():
    sc = scenario(vehicle={"battery_wh": 100.0})
    rep = energy_report(sc, PATH, "land")
    v = sc.vehicle
    assert rep["energy_back_wh"] == pytest.approx(float(power_w(v, 3.0, -3.0)) * 20 / 3 / 3600)


def test_point_of_no_return_is_the_last_point_with_enough_energy_to_come_home():
    sc0 = scenario()
    out, back = _by_hand(sc0.vehicle)
    battery = (0.5 * out + 0.5 * back) / 0.8  # enough for about half the way there and back
    sc = scenario(vehicle={"battery_wh": battery})
    rep = energy_report(sc, PATH, "rtl")
    pnr = rep["point_of_no_return"]
    assert rep["fits"] is False and pnr is not None and not pnr["at_goal"]
    # flying out x metres and back x metres costs about 2 x P(10) / 10 plus the landing
    assert pnr["energy_so_far_wh"] + pnr["energy_home_wh"] <= rep["budget_wh"]
    nxt = PATH[pnr["index"] + 1]
    assert 10.0 < pnr["point"][0] < nxt[0] < 90.0
    assert pnr["s"] == pytest.approx(pnr["point"][0] - 10.0)
    assert energy_report(scenario(), PATH)["point_of_no_return"] is None  # no battery, no point of no return


def test_a_plan_whose_battery_is_too_small_is_infeasible_by_energy():
    from pcaoa.uav.planner import plan

    ok = plan(scenario(vehicle={"battery_wh": 50.0}), seed=1)
    assert ok.feasible and ok.to_dict()["flight"]["fits"] is True
    bad = plan(scenario(vehicle={"battery_wh": 0.5}), seed=1)
    assert not bad.feasible and bad.certification.reason.startswith("energy:")
    assert bad.length == pytest.approx(ok.length)  # the same path: only the energy decides


def test_a_wind_stronger_than_the_airspeed_makes_the_plan_infeasible_by_name():
    import json

    from pcaoa.uav.planner import plan

    p = plan(scenario(wind={"speed": 11.0, "from_deg": 90.0}), seed=1)  # a head wind above 10 m/s airspeed
    assert not p.feasible and p.certification.reason.startswith("wind:")
    d = json.loads(json.dumps(p.to_dict(), allow_nan=False))  # strict JSON: no Infinity
    assert d["flight"]["time_s"] is None and d["flight"]["energy_out_wh"] is None
