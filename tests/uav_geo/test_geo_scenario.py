"""Geographic scenarios over a DEM: lat/lon start/goal, bbox, z bounds, errors."""

from __future__ import annotations

import numpy as np
import pytest
from _geo_synth import bump_lonlat, scenario_module

from pcaoa.errors import PcaoaError
from pcaoa.uav.scenario import scenario_from_dict as scenario_from_geo_dict
from pcaoa.uav.world.dem import DEFAULT_Z_MARGIN, DEMTerrain

pytest.importorskip("pyproj")


@pytest.fixture
def scen_mod():
    return scenario_module()


def _doc(hgt, **kw):
    doc = {
        "version": 1, "name": "alps-synthetic",
        "terrain": {"kind": "dem", "path": hgt.name, "resolution": 300.0},
        "bbox": [7.3, 46.35, 7.7, 46.65],
        "start": {"lat": 46.4, "lon": 7.35, "alt_agl": 60.0},
        "goal": {"lat": 46.6, "lon": 7.65, "alt_amsl": 2100.0},
        "clearance": 30.0,
    }
    doc.update(kw)
    return doc


def test_geo_scenario_from_lat_lon(hgt_bump, scen_mod):
    s = scenario_from_geo_dict(_doc(hgt_bump), hgt_bump.parent)
    assert isinstance(s, scen_mod.Scenario) and isinstance(s.terrain, DEMTerrain)
    g = s.geo
    assert g.kind == "lonlat"  # the tile's own grid (SPEC 9.10)
    lon, lat = g.to_lonlat(s.start[0], s.start[1])
    assert float(lon) == pytest.approx(7.35, abs=1e-9) and float(lat) == pytest.approx(46.4, abs=1e-9)
    assert s.start[2] == pytest.approx(float(s.terrain.height(s.start[0], s.start[1])) + 60.0)
    assert s.goal[2] == pytest.approx(2100.0)
    # the box contains the bbox and lies inside the DEM
    b = s.bounds
    cx, cy = g.from_lonlat([7.3, 7.7, 7.3, 7.7], [46.35, 46.35, 46.65, 46.65])
    assert np.all((cx >= b[0, 0] - 1e-6) & (cx <= b[0, 1] + 1e-6) & (cy >= b[1, 0] - 1e-6) & (cy <= b[1, 1] + 1e-6))
    assert b[0, 0] >= 0 and b[0, 1] <= s.terrain.x_max and b[1, 1] <= s.terrain.y_max
    # z bounds: lowest terrain in the box .. highest + clearance + margin
    xs, ys = np.meshgrid(np.linspace(*b[0], 80), np.linspace(*b[1], 80))
    h = s.terrain.height(xs, ys)
    assert b[2, 0] <= h.min() and b[2, 1] >= h.max() + 30.0 + DEFAULT_Z_MARGIN - 1
    assert s.clearance == 30.0 and s.name == "alps-synthetic"


def test_geo_scenario_round_trips_through_to_dict(hgt_bump, scen_mod):
    s = scenario_from_geo_dict(_doc(hgt_bump), hgt_bump.parent)
    if not hasattr(s, "to_dict"):
        pytest.skip("stand-in Scenario has no to_dict")
    doc = s.to_dict()
    s2 = scenario_from_geo_dict(doc, None)  # local [x, y, z] points, local bounds, absolute DEM path
    np.testing.assert_allclose(s2.start, s.start)
    np.testing.assert_allclose(s2.goal, s.goal)
    np.testing.assert_allclose(s2.bounds, s.bounds)
    assert s2.geo == s.geo


def test_default_box_is_the_dem_extent(hgt_bump, scen_mod):
    doc = _doc(hgt_bump, z_margin=10.0, goal={"lat": 46.6, "lon": 7.65, "alt_agl": 40.0})
    del doc["bbox"]
    s = scenario_from_geo_dict(doc, hgt_bump.parent)
    assert s.bounds[0].tolist() == [0.0, s.terrain.x_max] and s.bounds[1].tolist() == [0.0, s.terrain.y_max]
    assert s.bounds[2, 1] == np.ceil(s.terrain.heights.max() + 30.0 + 10.0)
    doc["goal"] = {"lat": 46.6, "lon": 7.65, "alt_amsl": 2500.0}  # above that: the box grows to include it
    assert scenario_from_geo_dict(doc, hgt_bump.parent).bounds[2, 1] == 2500.0


def test_start_outside_the_dem(hgt_bump, scen_mod):
    doc = _doc(hgt_bump, start={"lat": 45.5, "lon": 7.35, "alt_agl": 50.0})
    with pytest.raises(scen_mod.ScenarioError, match="outside the DEM") as info:
        scenario_from_geo_dict(doc, hgt_bump.parent)
    assert isinstance(info.value, PcaoaError)


def test_start_outside_the_bbox_and_below_ground(hgt_bump, scen_mod):
    with pytest.raises(scen_mod.ScenarioError, match="outside the box"):
        scenario_from_geo_dict(_doc(hgt_bump, start={"lat": 46.2, "lon": 7.35, "alt_agl": 50.0}), hgt_bump.parent)
    low = float(bump_lonlat(7.35, 46.4)) - 100.0
    with pytest.raises(scen_mod.ScenarioError, match="below terrain"):
        scenario_from_geo_dict(_doc(hgt_bump, start={"lat": 46.4, "lon": 7.35, "alt_amsl": low}), hgt_bump.parent)


@pytest.mark.parametrize("bad, match", [
    ({"start": {"lat": 46.4, "lon": 7.35}}, "exactly one of alt_agl"),
    ({"start": {"lat": 46.4, "lon": 7.35, "alt_agl": 1, "alt_amsl": 2}}, "exactly one of alt_agl"),
    ({"bbox": [7.7, 46.3, 7.3, 46.6]}, "empty"),
    ({"bbox": [6.5, 46.3, 7.7, 46.6]}, "leaves the DEM"),
    ({"colour": "red"}, "unknown key"),
    ({"clearance": -1}, ">= 0"),
    ({"limits": {"max_turn_deg": 400}}, "max_turn_deg"),
])
def test_geo_scenario_field_errors(hgt_bump, scen_mod, bad, match):
    with pytest.raises(scen_mod.ScenarioError, match=match):
        scenario_from_geo_dict(_doc(hgt_bump, **bad), hgt_bump.parent)


def test_threats_in_lat_lon(hgt_bump, scen_mod):
    doc = _doc(hgt_bump, threats=[{"lat": 46.5, "lon": 7.5, "radius": 800.0, "top": 3000.0}])
    s = scenario_from_geo_dict(doc, hgt_bump.parent)
    (t,) = s.threats
    lon, lat = s.geo.to_lonlat(t.x, t.y)
    assert float(lon) == pytest.approx(7.5) and float(lat) == pytest.approx(46.5) and t.top == 3000.0


def test_core_loader_delegates(hgt_bump, scen_mod):
    s = scen_mod.scenario_from_dict(_doc(hgt_bump), hgt_bump.parent)
    assert isinstance(s.terrain, DEMTerrain) and s.geo is not None


def test_lat_lon_points_need_a_dem(scen_mod):
    doc = {"version": 1, "terrain": {"kind": "analytic", "base": {}}, "bounds": {"x": [0, 1], "y": [0, 1], "z": [0, 1]},
           "start": {"lat": 46.4, "lon": 7.35, "alt_agl": 60.0}, "goal": [1, 1, 1]}
    with pytest.raises(scen_mod.ScenarioError, match="--origin"):
        scenario_from_geo_dict(doc, None)
