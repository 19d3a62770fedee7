"""The loiter circle at the goal: proven like a path, tangent to it, its radius at least the turn radius."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from _wind_scen import FLAT_ALONG_Y0, scenario

from pcaoa.uav.loiter import find_loiter, prove_circle

PATH = np.column_stack([np.linspace(10, 70, 61), np.zeros(61), np.full(61, 20.0)])  # ends 30 from the box edge


def test_a_circle_over_low_ground_is_proven_and_one_through_the_floor_is_not():
    sc = scenario()  # T = sin(y) <= 1, clearance 5
    ok = prove_circle(sc, [50.0, 0.0], 20.0, 10.0)
    assert ok["proven"] and ok["clearance_lower_bound"] >= 5.0 - 1e-9
    assert ok["min_clearance"] == pytest.approx(9.0, abs=0.01)  # z - max sin(y) on the circle
    low = prove_circle(sc, [50.0, 0.0], 20.0, 5.5)  # sin(y) reaches 1 under it: 4.5 < 5 above the terrain
    assert not low["proven"] and low["status"] == "violated"
    out = prove_circle(sc, [95.0, 0.0], 20.0, 20.0)  # leaves the box
    assert not out["proven"]


def test_loiter_is_tangent_to_the_path_with_the_turn_radius():
    sc = scenario(vehicle={"min_turn_radius": 12.0})
    lo = find_loiter(sc, PATH)
    assert lo["proven"] and lo["radius"] >= 12.0 and lo["turn_radius"] == 12.0
    c = np.asarray(lo["center"])
    goal = PATH[-1]
    assert np.hypot(*(goal[:2] - c)) == pytest.approx(lo["radius"])
    assert (goal[:2] - c) @ np.array([1.0, 0.0]) == pytest.approx(0.0, abs=1e-9)  # radius ⟂ final heading
    assert lo["z"] == goal[2]


def test_loiter_tries_larger_circles_then_names_the_failure():
    sc = scenario(vehicle={"min_turn_radius": 8.0})
    near_edge = PATH.copy()
    near_edge[:, 1] = 40.0  # 10 from the box's y edge (50); sin(40) terrain, z = 20
    lo = find_loiter(sc, near_edge)
    assert lo["proven"] and lo["clockwise"]  # the left circle (counter-clockwise) would leave the box
    c = np.asarray(lo["center"])
    assert abs(c[1]) + lo["radius"] <= 50.0  # inside the box
    huge = scenario(vehicle={"min_turn_radius": 60.0})
    bad = find_loiter(huge, PATH)
    assert not bad["proven"] and bad["reason"].startswith("loiter:")


def test_a_multirotor_hovers_at_the_goal():
    lo = find_loiter(scenario(), PATH)
    assert lo["proven"] and lo["radius"] == 0.0 and lo["center"] == PATH[-1, :2].tolist()


def test_export_writes_the_loiter_item_with_its_radius():
    from pcaoa.uav.export import build_mission, render
    from pcaoa.uav.planner import plan

    sc = scenario(vehicle={"min_turn_radius": 12.0}, goal=[70.0, 0.0, 20.0])
    p = plan(sc, seed=1, end="loiter")
    assert p.feasible and p.extra["loiter"]["proven"]
    doc = json.loads(json.dumps(p.to_dict()))
    m = build_mission(doc, origin=(46.5, 7.25, 500.0), end="loiter")
    item = json.loads(render(m, "qgc-plan"))["mission"]["items"][-1]
    lo = p.extra["loiter"]
    assert item["command"] == 17
    assert abs(item["params"][2]) == pytest.approx(lo["radius"], abs=0.01)
    assert math.copysign(1.0, item["params"][2]) == (1.0 if lo["clockwise"] else -1.0)
    lat, lon = m.geo.to_lonlat(np.array([lo["center"][0]]), np.array([lo["center"][1]]))[::-1]
    assert item["params"][4:6] == pytest.approx([lat[0], lon[0]], abs=1e-7)
    assert FLAT_ALONG_Y0["clearance"] == 5.0


def test_loiter_moves_to_a_band_height_over_rising_ground():
    from pcaoa.uav.export import build_mission, render

    # a hill on the far side of the circle: at the goal's height 6 the circle is 2.4 m too low there
    terrain = dict(FLAT_ALONG_Y0["terrain"], peaks=[{"x": 70.0, "y": 22.0, "height": 3.0, "sx": 4.0, "sy": 4.0}])
    sc = scenario(terrain=terrain, start=[10.0, 0.0, 6.0], goal=[70.0, 0.0, 6.0], agl_max=12.0,
                  vehicle={"min_turn_radius": 10.0})
    path = np.column_stack([np.linspace(10, 70, 61), np.zeros(61), np.full(61, 6.0)])
    flat = prove_circle(sc, [70.0, 10.0], 10.0, 6.0)
    assert not flat["proven"]
    lo = find_loiter(sc, path)
    assert lo["proven"] and lo["entry_z"] == 6.0 and lo["z"] > 6.0 and lo["laps_to_alt"] > 0
    assert lo["way_lower_bounds"]["terrain"] >= 0.0 and lo["lower_bounds"]["agl"] >= 0.0
    m = build_mission({"path": path.tolist(), "feasible": True, "extra": {"loiter": lo}}, scenario=sc,
                      origin=(46.5, 7.25, 500.0), end="loiter", altitude="amsl")
    items = json.loads(render(m, "qgc-plan"))["mission"]["items"]
    assert [it["command"] for it in items[-2:]] == [31, 17]
    assert items[-1]["params"][6] - m.amsl[-1] == pytest.approx(lo["z"] - 6.0, abs=1e-3)


def test_loiter_keeps_clear_of_no_fly_zones():
    # a zone over the counter-clockwise circle (left of the eastbound path): the clockwise one is chosen
    zone = {"name": "left", "polygon": [[60.0, 2.0], [80.0, 2.0], [80.0, 30.0], [60.0, 30.0]], "floor": None,
            "ceiling": None}
    sc = scenario(vehicle={"min_turn_radius": 12.0}, no_fly=[zone])
    lo = find_loiter(sc, PATH)
    assert lo["proven"] and lo["clockwise"] and lo["center"][1] < 0
    assert lo["lower_bounds"]["no_fly"] >= 0.0
    assert not prove_circle(sc, [70.0, 12.0], 12.0, 20.0)["proven"]
