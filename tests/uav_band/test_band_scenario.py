"""Altitude band and vehicle limits in scenarios, the cost, the certification and the export (SPEC §9.8)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pcaoa.uav.cost import PathCost
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.safety.constraints import certify
from pcaoa.uav.scenario import ScenarioError, scenario_from_dict


def _doc(**kw):
    d = copy.deepcopy(preset_doc("paper"))
    d.update(kw)
    return d


def test_band_fields_round_trip():
    sc = scenario_from_dict(_doc(agl_max=85.0, alt_max=95.0, vehicle={"cruise_speed": 12, "max_climb_deg": 35,
                                                                       "min_turn_radius": 3}))
    assert (sc.agl_max, sc.alt_max, sc.vehicle.cruise_speed, sc.vehicle.min_turn_radius) == (85.0, 95.0, 12.0, 3.0)
    doc = sc.to_dict()
    assert doc["agl_max"] == 85.0 and doc["alt_max"] == 95.0 and doc["vehicle"]["max_climb_deg"] == 35.0
    again = scenario_from_dict(doc)
    assert (again.agl_max, again.alt_max, again.vehicle) == (sc.agl_max, sc.alt_max, sc.vehicle)
    plain = scenario_from_dict(_doc())
    assert plain.agl_max is None and "agl_max" not in plain.to_dict() and "vehicle" not in plain.to_dict()


@pytest.mark.parametrize("kw, match", [
    ({"agl_max": 20.0}, r"goal is 59\.\d+ above the altitude band"),  # goal (100, 100, 80) is 79.6 above ground
    ({"alt_max": 50.0}, "goal is 30 above the ceiling"),
    ({"agl_max": 0.0, "clearance": 0.5}, "must exceed the clearance"),
    ({"agl_max": "high"}, "agl_max"),
    ({"vehicle": {"cruise_speed": -1}}, "vehicle.cruise_speed"),
    ({"vehicle": {"fins": 1}}, "vehicle.fins"),
])
def test_bad_bands_are_refused_with_the_amount(kw, match):
    with pytest.raises(ScenarioError, match=match):
        scenario_from_dict(_doc(**kw))


def _line(sc, n=400, z=None):
    t = np.linspace(0.0, 1.0, n)[:, None]
    p = sc.start + t * (sc.goal - sc.start)
    if z is not None:
        p[:, 2] = z
    return p


def test_band_and_vehicle_terms_in_the_cost_and_certification():
    sc = scenario_from_dict(_doc(agl_max=90.0, alt_max=95.0,
                                 vehicle={"max_climb_deg": 20.0, "max_descent_deg": 10.0, "min_turn_radius": 15.0}))
    cost = PathCost(sc, n_control=3, ds=0.5)
    assert cost.w["band"] == 1.0 and cost.w["radius"] == 1.0 and cost.w["climb"] == 1.0
    high = np.array([[[30, 30, 99.0], [60, 60, 99.0], [90, 90, 99.0]]])  # above the 95 ceiling
    low = np.array([[[30, 30, 60.0], [60, 60, 70.0], [90, 90, 79.0]]])
    d_hi, d_lo = cost.details(high), cost.details(low)
    assert d_hi["band"][0] > 0 and d_lo["band"][0] == 0.0
    # a zig-zag ground track breaks the 15 m turn radius, a straight one does not
    zig = np.array([[[80, 5, 60.0], [5, 80, 70.0], [95, 60, 79.0]]])
    assert cost.details(zig)["radius"][0] > 0 and d_lo["radius"][0] == 0.0
    cert = certify(sc, _line(sc, z=np.linspace(1, 80, 400)))
    assert cert.terms["band"] == 0.0 and cert.lower_bounds["agl"] >= 0 and cert.lower_bounds["alt"] >= 0
    over = certify(sc, _line(sc, z=99.0 * np.ones(400)) * [1, 1, 1])
    assert not over.feasible and over.terms["band"] > 0
    steep_down = np.array([[1, 1, 1.0], [50, 50, 90.0], [100, 100, 80.0]])
    cert2 = certify(scenario_from_dict(_doc(vehicle={"max_descent_deg": 1.0})), steep_down)
    assert cert2.terms["climb"] > 0 and not cert2.feasible


def test_the_export_keeps_every_leg_in_the_band():
    from pcaoa.uav.export import build_mission

    sc = scenario_from_dict(_doc(agl_max=60.0, clearance=1.0, start=[1, 1, 3], goal=[100, 100, 40]))
    # a path hugging the terrain at 20 m, far below its ridges' chords
    t = np.linspace(0.0, 1.0, 3000)[:, None]
    p = sc.start + t * (sc.goal - sc.start)
    p[:, 2] = sc.terrain.height(p[:, 0], p[:, 1]) + 20.0
    p[0], p[-1] = sc.start, sc.goal
    p[1:-1, 2] = np.maximum(p[1:-1, 2], 2.0)
    plan = {"scenario": "paper", "feasible": True, "path": p.tolist()}
    # end at the goal: a return at one altitude over these ridges would leave the band (its own tests)
    m = build_mission(plan, scenario=sc, origin="46.5,7.5,500", spacing=200.0, end="land")
    assert m.report["legs_clear"] and m.report["inserted"] > 0
    poly = m.local.copy()
    poly[0, 2] = m.takeoff_z
    for a, b in zip(poly[:-1], poly[1:], strict=True):  # every leg, sampled densely
        q = a + np.linspace(0, 1, 400)[:, None] * (b - a)
        agl = q[:, 2] - sc.terrain.height(q[:, 0], q[:, 1])
        assert agl.max() <= 60.0 + 1e-9 and agl.min() >= 1.0 - 1e-9
    assert m.report["max_leg_agl"] <= 60.0


def test_vehicle_limits_are_proven_on_the_curve():
    from pcaoa.uav.safety.limits import prove_limits

    goal = np.array([100.0, 100.0, 40.0])
    gentle = np.array([1.0, 1.0, 1.0]) + np.array([0.25, 0.5, 0.75])[:, None] * (goal - [1, 1, 1])  # a 15.6 deg line
    sc = scenario_from_dict(_doc(goal=goal.tolist(),
                                 vehicle={"max_climb_deg": 20.0, "max_descent_deg": 5.0, "min_turn_radius": 10.0}))
    lim = prove_limits(sc, gentle)
    true_climb = np.degrees(np.arctan2(39.0, np.hypot(99, 99)))
    assert lim["proven"] and true_climb - 1e-9 <= lim["max_climb_deg"] <= 20.0
    assert lim["min_turn_radius"] > 1e12 and lim["max_descent_deg"] == 0.0  # a straight track: no turn
    # the bound is an upper bound of the sampled climb angle, everywhere
    from pcaoa.uav.spline import smooth

    p = smooth(gentle, sc.start, sc.goal, ds=0.05)
    d = np.diff(p, axis=0)
    assert np.degrees(np.arctan2(d[:, 2], np.hypot(d[:, 0], d[:, 1]))).max() <= lim["max_climb_deg"] + 1e-9
    assert lim["max_climb_deg"] == pytest.approx(true_climb)  # exact on a straight line
    steep = scenario_from_dict(_doc(goal=goal.tolist(), vehicle={"max_climb_deg": 10.0}))
    assert not prove_limits(steep, gentle)["proven"]
    zig = np.array([[80, 5, 60.0], [5, 80, 70.0], [95, 60, 79.0]])
    tight = scenario_from_dict(_doc(vehicle={"min_turn_radius": 40.0}))
    res = prove_limits(tight, zig)
    assert not res["proven"] and res["min_turn_radius"] < 40.0
    cert = certify(sc, smooth(gentle, sc.start, sc.goal, ds=0.05), control_points=gentle, kind="bspline")
    assert cert.to_dict()["limits"]["proven"]
    assert prove_limits(scenario_from_dict(_doc(goal=goal.tolist())), gentle) is None  # no limits: nothing to prove
