"""Mission export: waypoint selection, leg check, and the four file formats."""

from __future__ import annotations

import json
import math
import types
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from pcaoa.uav.export import (
    FORMATS,
    ExportError,
    build_mission,
    export_files,
    export_plan,
    parse_formats,
    render,
)
from pcaoa.uav.world.geo import enu_georef


class _Hill:
    """A narrow hill: T = 40 exp(-((x-50)^2 + (y-50)^2) / 60)."""

    slope_bound = 40 * math.sqrt(2 / 60) * math.exp(-0.5) * 1.01

    def height(self, x, y):
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        return 40.0 * np.exp(-((x - 50.0) ** 2 + (y - 50.0) ** 2) / 60.0)

    def to_dict(self):
        return {"kind": "stand-in"}


def _scenario(clearance=2.0, threats=(), **kw):
    return types.SimpleNamespace(name="hill", terrain=_Hill(), clearance=clearance, threats=threats, geo=None,
                                 bounds=np.array([[0.0, 100.0], [0.0, 100.0], [0.0, 80.0]]), **kw)


def _plan(agl=5.0, n=600):
    """A dense path along the diagonal that hugs the hill at ``agl`` above it."""
    t = np.linspace(0.0, 1.0, n)
    x = y = 100.0 * t
    z = _Hill().height(x, y) + agl
    return {"scenario": "hill", "algorithm": "test", "feasible": True, "path": np.column_stack([x, y, z]).tolist()}


ORIGIN = (46.5, 7.25, 1000.0)


def _flown(m):
    """The polyline the autopilot flies: the take-off point above the start, then waypoints 1.."""
    poly = m.local.copy()
    poly[0, 2] = m.takeoff_z
    return poly


def _legs_clear(m, scen, h=0.01):
    poly = _flown(m)
    for a, b in zip(poly[:-1], poly[1:], strict=True):
        k = max(2, int(np.linalg.norm(b - a) / h))
        p = a + np.linspace(0, 1, k)[:, None] * (b - a)
        if np.any(p[:, 2] < scen.terrain.height(p[:, 0], p[:, 1]) + scen.clearance - 1e-9):
            return False
    return True


def test_coarse_waypoints_get_intermediate_ones_until_legs_clear():
    scen = _scenario()
    m = build_mission(_plan(), spacing=35.0, origin=ORIGIN, scenario=scen)
    assert m.report["inserted"] > 0
    legs = math.ceil(m.report["length"] / 35.0)
    assert m.report["waypoints"] == legs + 1 + m.report["inserted"]
    assert m.report["legs_clear"] and _legs_clear(m, scen)
    # waypoints lie on the path and start/goal are kept
    np.testing.assert_allclose(m.local[0], _plan()["path"][0])
    np.testing.assert_allclose(m.local[-1], _plan()["path"][-1])
    assert np.all(m.local[:, 2] >= scen.terrain.height(m.local[:, 0], m.local[:, 1]) + scen.clearance - 1e-9)
    # without insertion the straight legs would cut the hill
    straight = np.linspace(0, 1, 400)[:, None] * (m.local[-1] - m.local[0]) + m.local[0]
    assert np.any(straight[:, 2] < scen.terrain.height(straight[:, 0], straight[:, 1]))


def test_default_spacing_and_report():
    m = build_mission(_plan(), origin=ORIGIN, scenario=_scenario())
    assert m.report["spacing"] == pytest.approx(m.report["length"] / 40)
    assert m.report["waypoints"] >= 41 and m.report["legs_clear"]
    assert m.report["min_leg_clearance"] >= 2.0 - 1e-9


def test_altitude_modes_and_georef():
    scen = _scenario()
    m = build_mission(_plan(), origin="46.5,7.25,1000", scenario=scen, altitude="amsl")
    np.testing.assert_allclose(m.amsl, m.local[:, 2] + 1000.0)
    assert m.home[2] == pytest.approx(1000.0 + float(scen.terrain.height(0.0, 0.0)))
    lon, lat = enu_georef(*ORIGIN).to_lonlat(m.local[:, 0], m.local[:, 1])
    np.testing.assert_allclose(m.lon, lon)
    np.testing.assert_allclose(m.lat, lat)
    assert m.lat[-1] > m.lat[0] and m.lon[-1] > m.lon[0]  # y north, x east
    rel = build_mission(_plan(), origin=ORIGIN, scenario=scen, altitude="relative")
    np.testing.assert_allclose(rel.alt, m.amsl - m.home[2])
    ter = build_mission(_plan(), origin=ORIGIN, scenario=scen, altitude="terrain")
    np.testing.assert_allclose(ter.alt, m.local[:, 2] - scen.terrain.height(m.local[:, 0], m.local[:, 1]))
    assert np.all(ter.alt >= scen.clearance - 1e-9)


def test_analytic_scenario_needs_an_origin():
    with pytest.raises(ExportError, match="--origin LAT,LON,ALT"):
        build_mission(_plan(), scenario=_scenario())
    with pytest.raises(ExportError, match="LAT,LON,ALT"):
        build_mission(_plan(), scenario=_scenario(), origin="46.5,7.25")


def test_infeasible_plans_are_refused_unless_forced():
    p = _plan(agl=1.0)  # below the 2 m clearance
    with pytest.raises(ExportError, match="break a limit"):
        build_mission(p, origin=ORIGIN, scenario=_scenario())
    m = build_mission(p, origin=ORIGIN, scenario=_scenario(), force=True)
    assert not m.report["legs_clear"] and m.report["min_leg_margin"] < 0
    p2 = dict(_plan(), feasible=False)
    with pytest.raises(ExportError, match="not certified feasible"):
        build_mission(p2, origin=ORIGIN, scenario=_scenario())


def test_threat_cylinders_count_in_the_leg_check():
    # the diagonal passes 1.41 from (25, 27): inside a 1.5 cylinder reaching 100, above one topping out at 3
    tall = types.SimpleNamespace(x=25.0, y=27.0, radius=1.5, top=100.0)
    with pytest.raises(ExportError, match="break a limit"):
        build_mission(_plan(), spacing=50.0, origin=ORIGIN, scenario=_scenario(threats=(tall,)))
    low = types.SimpleNamespace(x=25.0, y=27.0, radius=1.5, top=3.0)
    m = build_mission(_plan(), spacing=50.0, origin=ORIGIN, scenario=_scenario(threats=(low,)))
    assert m.report["legs_clear"]
    assert m.fence["circles"] == [] and m.fence["skipped"][0]["threat"] == 0  # flown over: no 2-D fence circle


def test_bad_options():
    with pytest.raises(ExportError, match="altitude"):
        build_mission(_plan(), origin=ORIGIN, scenario=_scenario(), altitude="agl")
    with pytest.raises(ExportError, match="spacing"):
        build_mission(_plan(), origin=ORIGIN, scenario=_scenario(), spacing=-1.0)
    with pytest.raises(ExportError, match="format"):
        export_plan(_plan(), "gpx", origin=ORIGIN, scenario=_scenario())
    assert parse_formats("all") == list(FORMATS)
    assert parse_formats("kml, wpl,kml") == ["kml", "wpl"]
    with pytest.raises(ExportError, match="unknown"):
        parse_formats(["wpl", "csv"])


# ------------------------------------------------------------------ formats


@pytest.fixture(scope="module")
def mission():
    return build_mission(_plan(), spacing=20.0, origin=ORIGIN, scenario=_scenario())


def _expected_commands(m, end="rtl"):
    """Take-off, speed, waypoints 1.., end item (RTL after a climb item when the return needs one)."""
    climb = [16] if end == "rtl" and m.home_return is not None and m.home_return.climb > 1e-9 else []
    tail = {"rtl": climb + [20], "land": [21], "loiter": [17], "none": []}[end]
    return [22, 178] + [16] * (len(m.local) - 1) + tail


@pytest.mark.parametrize("altitude, frame", [("amsl", 0), ("relative", 3), ("terrain", 10)])
def test_wpl_loads_with_pymavlink(tmp_path, altitude, frame):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    m = build_mission(_plan(), spacing=20.0, origin=ORIGIN, scenario=_scenario(), altitude=altitude)
    text = render(m, "wpl")
    assert text.startswith("QGC WPL 110\n") and all(len(r.split("\t")) == 12 for r in text.splitlines()[1:])
    p = tmp_path / "m.waypoints"
    p.write_text(text)
    loader = mavwp.MAVWPLoader()
    cmds = _expected_commands(m)
    assert loader.load(str(p)) == len(cmds) + 1
    home = loader.wp(0)
    assert (home.seq, home.frame, home.command, home.current) == (0, 0, 16, 1)
    assert (home.x, home.y, home.z) == pytest.approx((m.home[0], m.home[1], m.home[2]), abs=1e-6)
    got = [loader.wp(i) for i in range(1, len(cmds) + 1)]
    assert [w.command for w in got] == cmds and all(w.autocontinue == 1 for w in got)
    assert [w.seq for w in got] == list(range(1, len(cmds) + 1))
    to, speed = got[0], got[1]
    # take-off above the start, to the first waypoint's altitude (not the start's own)
    assert to.frame == frame and (to.x, to.y) == pytest.approx((m.lat[0], m.lon[0]), abs=2e-8)
    assert to.z == pytest.approx(max(m.alt[0], m.alt[1]), abs=1e-3)
    assert (speed.frame, speed.param1, speed.param2) == (2, 1.0, pytest.approx(m.cruise_speed))
    n = len(m.local)
    for i, w in enumerate(got[2:n + 1], start=1):
        assert w.frame == frame
        assert (w.x, w.y) == pytest.approx((m.lat[i], m.lon[i]), abs=2e-8)
        assert w.z == pytest.approx(m.alt[i], abs=1e-3)
    for w in got[n + 1:-1]:  # the climb to the proven return altitude, over the goal
        ret = m.report["return"]
        assert (w.x, w.y) == pytest.approx((m.lat[-1], m.lon[-1]), abs=2e-8)
        assert w.z == pytest.approx(float(m.to_mode(ret["return_alt_amsl"], m.ground[-1])), abs=1e-3)
    assert got[-1].command == 20 and got[-1].frame == 2


def test_takeoff_goes_to_the_first_waypoints_height_and_that_leg_is_checked():
    # the path climbs steeply from 1 m above the start: the take-off must reach waypoint 1's height
    t = np.linspace(0.0, 1.0, 600)
    x = y = 100.0 * t
    z = _Hill().height(x, y) + 5.0 + 20.0 * np.minimum(t / 0.1, 1.0)
    z[0] = 3.0
    plan = {"scenario": "hill", "feasible": True, "path": np.column_stack([x, y, z]).tolist()}
    m = build_mission(plan, spacing=15.0, origin=ORIGIN, scenario=_scenario(), altitude="terrain")
    assert m.takeoff_z == pytest.approx(max(m.local[0, 2], m.local[1, 2]))
    assert m.takeoff_alt == pytest.approx(m.alt[1]) and m.takeoff_alt > 10.0 and m.local[0, 2] == pytest.approx(3.0)
    assert _legs_clear(m, _scenario())
    # with an altitude band, the level leg from the take-off point must stay in the band too
    tight = _scenario(agl_max=26.0)
    mb = build_mission(plan, spacing=15.0, origin=ORIGIN, scenario=tight, end="land")  # RTL would leave the band
    poly = _flown(mb)
    for a, b in zip(poly[:-1], poly[1:], strict=True):
        p = a + np.linspace(0, 1, 200)[:, None] * (b - a)
        assert np.all(p[:, 2] - _Hill().height(p[:, 0], p[:, 1]) <= 26.0 + 1e-9)


@pytest.mark.parametrize("end, cmd", [("rtl", 20), ("land", 21), ("loiter", 17), ("none", None)])
def test_end_items(end, cmd):
    m = build_mission(_plan(), spacing=20.0, origin=ORIGIN, scenario=_scenario(), end=end, altitude="relative")
    items = json.loads(render(m, "qgc-plan"))["mission"]["items"]
    assert [it["command"] for it in items] == _expected_commands(m, end)
    last = items[-1]
    if cmd == 20:
        assert last["frame"] == 2 and "Altitude" not in last
    elif cmd is not None:
        assert last["params"][4:6] == pytest.approx([m.lat[-1], m.lon[-1]], abs=1e-8)  # at the goal
        want = m.ground[-1] - m.home[2] if end == "land" else m.alt[-1]
        assert last["params"][6] == pytest.approx(want, abs=1e-3)
    with pytest.raises(ExportError, match="end item"):
        build_mission(_plan(), origin=ORIGIN, scenario=_scenario(), end="crash")


def test_geofence_from_the_box_and_the_threats():
    far = types.SimpleNamespace(x=80.0, y=20.0, radius=6.0, top=100.0)
    m = build_mission(_plan(), spacing=20.0, origin=ORIGIN, scenario=_scenario(threats=(far,)), cruise_speed=7.5)
    doc = json.loads(render(m, "qgc-plan"))
    fence = doc["geoFence"]
    assert fence["version"] == 2 and len(fence["polygons"]) == 1 and len(fence["circles"]) == 1
    poly = fence["polygons"][0]
    assert poly["inclusion"] is True and poly["version"] == 1 and len(poly["polygon"]) == 4
    geo = enu_georef(*ORIGIN)
    corners = [(0, 100), (100, 100), (100, 0), (0, 0)]  # NW, NE, SE, SW: clockwise on a map
    for (lat, lon), (cx, cy) in zip(poly["polygon"], corners, strict=True):
        x, y = geo.from_lonlat(lon, lat)
        assert (float(x), float(y)) == pytest.approx((cx, cy), abs=1e-3)
    lat, lon = np.array(poly["polygon"]).T
    area2 = np.sum(lon * np.roll(lat, -1) - np.roll(lon, -1) * lat)  # shoelace in (lon, lat): < 0 = clockwise
    assert area2 < 0
    circ = fence["circles"][0]
    assert circ["inclusion"] is False and circ["version"] == 1 and circ["circle"]["radius"] == 6.0
    x, y = geo.from_lonlat(circ["circle"]["center"][1], circ["circle"]["center"][0])
    assert (float(x), float(y)) == pytest.approx((80.0, 20.0), abs=1e-3)
    assert doc["mission"]["cruiseSpeed"] == 7.5 and doc["mission"]["hoverSpeed"] == 7.5
    speed = doc["mission"]["items"][1]
    assert speed["command"] == 178 and speed["params"][:2] == [1, 7.5]


def test_spacings_beyond_the_item_limit_are_refused_before_any_work():
    import time

    from pcaoa.uav.export import MAX_MISSION_ITEMS, preflight

    t0 = time.perf_counter()
    for sp in (1e-9, 1e-6, 100.0 * math.sqrt(2) * 1.1 / MAX_MISSION_ITEMS):
        with pytest.raises(ExportError, match="65535 items"):
            build_mission(_plan(), spacing=sp, origin=ORIGIN, scenario=_scenario())
    assert time.perf_counter() - t0 < 1.0
    scen = types.SimpleNamespace(start=np.zeros(3), goal=np.array([3000.0, 4000.0, 0.0]), geo=None)
    with pytest.raises(ExportError, match="at least 0.0763"):
        preflight(scen, "wpl", origin=ORIGIN, spacing=0.05)
    preflight(scen, "wpl", origin=ORIGIN, spacing=1.0, end="none")  # rtl: its own check needs the terrain
    for bad in ("", " , "):
        with pytest.raises(ExportError, match="no export format"):
            preflight(scen, bad, origin=ORIGIN)
    with pytest.raises(ExportError, match="--origin"):
        preflight(scen, "kml")
    with pytest.raises(ExportError, match="cruise speed"):
        preflight(scen, "kml", origin=ORIGIN, cruise_speed=0.0)


def test_hand_edited_plans_are_rechecked_for_climb_and_turn_limits():
    # a plan that climbs at about 45 degrees over its first 10 m, under a 30 degree climb limit
    t = np.linspace(0.0, 1.0, 800)
    x = y = 100.0 * t
    z = _Hill().height(x, y) + 5.0 + np.minimum(100 * np.sqrt(2) * t, 14.0)
    plan = {"scenario": "hill", "feasible": True, "path": np.column_stack([x, y, z]).tolist()}
    lim = types.SimpleNamespace(max_climb_deg=30.0, max_turn_deg=None)
    with pytest.raises(ExportError, match="steepest climb"):
        build_mission(plan, origin=ORIGIN, scenario=_scenario(limits=lim))
    m = build_mission(plan, origin=ORIGIN, scenario=_scenario(limits=lim), force=True)
    assert not m.report["legs_clear"] and m.report["max_climb_deg"] > 30.0
    # a sharp corner in the ground track under a 30 degree turn limit
    corner = np.array([[0.0, 0.0, 50.0], [50.0, 0.0, 50.0], [50.0, 50.0, 50.0]])
    plan2 = {"scenario": "hill", "feasible": True, "path": corner.tolist()}
    turn = types.SimpleNamespace(max_climb_deg=None, max_turn_deg=30.0)
    with pytest.raises(ExportError, match="sharpest turn 90"):
        build_mission(plan2, origin=ORIGIN, scenario=_scenario(limits=turn))
    assert build_mission(plan2, origin=ORIGIN, scenario=_scenario()).report["legs_clear"]


def test_synthetic_terrain_is_recorded_in_the_files(mission):
    assert mission.synthetic and mission.report["warnings"]
    assert "synthetic" in json.loads(render(mission, "qgc-plan"))["pcaoa"]["warning"]
    assert "synthetic" in json.loads(render(mission, "geojson"))["properties"]["warning"]
    assert "synthetic" in render(mission, "kml")


@pytest.mark.parametrize("altitude", ["amsl", "relative", "terrain"])
def test_qgc_plan_has_the_documented_structure(altitude):
    m = build_mission(_plan(), spacing=20.0, origin=ORIGIN, scenario=_scenario(), altitude=altitude)
    doc = json.loads(render(m, "qgc-plan", firmware="ardupilot", vehicle="fixed-wing"))
    # QGroundControl Developer Guide, "Plan File Format": the top level, mission, geoFence, rallyPoints
    assert doc["fileType"] == "Plan" and doc["version"] == 1 and doc["groundStation"] == "QGroundControl"
    assert doc["geoFence"]["version"] == 2 and doc["rallyPoints"]["version"] == 2
    assert set(doc["geoFence"]) == {"circles", "polygons", "version"}
    mis = doc["mission"]
    for key in ("version", "firmwareType", "globalPlanAltitudeMode", "vehicleType", "cruiseSpeed", "hoverSpeed",
                "items", "plannedHomePosition"):
        assert key in mis
    assert mis["version"] == 2 and mis["firmwareType"] == 3 and mis["vehicleType"] == 1
    assert mis["globalPlanAltitudeMode"] == {"amsl": 2, "relative": 1, "terrain": 4}[altitude]
    assert mis["plannedHomePosition"] == pytest.approx(list(m.home), abs=1e-6)
    items = mis["items"]
    assert [it["command"] for it in items] == _expected_commands(m)
    assert [it["doJumpId"] for it in items] == list(range(1, len(items) + 1))
    frame = {"amsl": 0, "relative": 3, "terrain": 10}[altitude]
    nav = [it for it in items if it["command"] in (16, 22)]
    rlon, rlat, ramsl, rground = m.return_track()
    climb = len(nav) - len(m.lon)  # the climb item over the goal before RTL, when the return needs one
    lats = np.concatenate([[m.lat[0]], m.lat[1:], rlat[:climb]])
    lons = np.concatenate([m.lon, rlon[:climb]])
    alts = np.concatenate([[m.takeoff_alt], m.alt[1:], m.to_mode(ramsl, rground)[:climb]])
    for it, lat, lon, a in zip(nav, lats, lons, alts, strict=True):
        assert it["type"] == "SimpleItem" and it["autoContinue"] is True and it["frame"] == frame
        assert len(it["params"]) == 7 and it["params"][3] is None
        assert it["params"][4:6] == pytest.approx([lat, lon], abs=1e-8)
        assert a <= it["params"][6] <= a + 1e-3 and it["Altitude"] == it["params"][6]  # rounded up to the mm
        assert it["AltitudeMode"] == mis["globalPlanAltitudeMode"]


def test_geojson_is_rfc7946(mission):
    doc = json.loads(render(mission, "geojson"))
    assert doc["type"] == "Feature" and doc["geometry"]["type"] == "LineString"
    everything = np.asarray(doc["geometry"]["coordinates"])
    n = len(mission.local)
    rlon, rlat, ramsl, _ = mission.return_track()  # the way home (RTL: climb top, over home, start) follows
    assert doc["properties"]["return_from"] == n and everything.shape == (n + rlon.size, 3) and rlon.size == 3
    np.testing.assert_allclose(everything[n:, :2], np.column_stack([rlon, rlat]), atol=1e-8)
    assert everything[n, 2] >= everything[n - 1, 2] and everything[n + 1, 2] == everything[n, 2]  # climb, level
    coords = everything[:n]
    lon, lat, amsl = mission.track()
    assert np.all((coords[:, 0] >= -180) & (coords[:, 0] <= 180) & (coords[:, 1] >= -90) & (coords[:, 1] <= 90))
    np.testing.assert_allclose(coords[:, 0], mission.lon, atol=1e-8)  # longitude first
    np.testing.assert_allclose(coords[:, 1], mission.lat, atol=1e-8)
    props = doc["properties"]
    if props["ellipsoidal"]:
        assert "ellipsoid" in props["altitude_reference"]
    else:  # no geoid model: the altitudes are AMSL, and the Feature says so
        np.testing.assert_allclose(coords[:, 2], amsl, atol=1e-3)
        assert "NOT above the WGS 84 ellipsoid" in props["altitude_reference"]
    bb = doc["bbox"]
    assert len(bb) == 6 and bb[0] <= coords[:, 0].min() and bb[3] >= coords[:, 0].max()
    assert isinstance(doc["properties"], dict)
    assert set(doc) <= {"type", "geometry", "properties", "bbox", "id"}


@pytest.mark.parametrize("altitude, mode", [("amsl", "absolute"), ("terrain", "relativeToGround"),
                                            ("relative", "absolute")])
def test_kml_parses_with_matching_altitude_mode(altitude, mode):
    m = build_mission(_plan(), spacing=20.0, origin=ORIGIN, scenario=_scenario(), altitude=altitude)
    root = ET.fromstring(render(m, "kml").encode())
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    ls = root.find("k:Document/k:Placemark/k:LineString", ns)
    assert ls.find("k:altitudeMode", ns).text == mode
    pts = np.array([[float(v) for v in c.split(",")] for c in ls.find("k:coordinates", ns).text.split()])
    np.testing.assert_allclose(pts[:, 0], m.lon, atol=1e-8)
    np.testing.assert_allclose(pts[:, 1], m.lat, atol=1e-8)
    _, _, amsl = m.track()
    expect = amsl if mode == "absolute" else amsl - m.ground
    np.testing.assert_allclose(pts[:, 2], expect, atol=1e-3)


def test_export_files_writes_every_format(tmp_path):
    paths = export_files(_plan(), tmp_path / "out", "all", stem="hill", origin=ORIGIN, scenario=_scenario(),
                         firmware="px4")
    assert [p.name for p in paths] == ["hill.plan", "hill.waypoints", "hill.geojson", "hill.kml"]
    assert all(p.stat().st_size > 100 for p in paths)
    text = export_plan(_plan(), "qgc-plan", origin=ORIGIN, scenario=_scenario(), vehicle="quadrotor")
    assert json.loads(text)["mission"]["vehicleType"] == 2


def test_the_vehicle_turn_radius_is_checked_at_every_waypoint():
    corner = np.array([[0.0, 0.0, 50.0], [25.0, 0.0, 50.0], [50.0, 0.0, 50.0], [50.0, 25.0, 50.0],
                       [50.0, 50.0, 50.0]])  # waypoints every 50: start, the 90 degree corner, end
    plan = {"scenario": "hill", "feasible": True, "path": corner.tolist()}
    tight = _scenario(vehicle=types.SimpleNamespace(min_turn_radius=30.0, cruise_speed=8.0))
    with pytest.raises(ExportError, match="min_turn_radius 30"):  # R tan(45 deg) = 30 > 25, half of each leg
        build_mission(plan, origin=ORIGIN, scenario=tight, spacing=50.0)
    m = build_mission(plan, origin=ORIGIN, scenario=tight, spacing=50.0, force=True)
    assert m.report["tight_turns"] == 1 and not m.report["legs_clear"] and m.cruise_speed == 8.0
    easy = _scenario(vehicle=types.SimpleNamespace(min_turn_radius=20.0, cruise_speed=8.0))
    assert build_mission(plan, origin=ORIGIN, scenario=easy, spacing=50.0).report["tight_turns"] == 0
