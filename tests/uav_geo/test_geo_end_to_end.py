"""Plan over a synthetic DEM with the real planner, certify against the DEM, export every format."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

planner = pytest.importorskip("pcaoa.uav.planner")
scenario_mod = pytest.importorskip("pcaoa.uav.scenario")
constraints = pytest.importorskip("pcaoa.uav.safety.constraints")


def test_plan_certify_export_on_a_dem(tmp_path, hgt_bump):
    pytest.importorskip("pyproj")
    from pcaoa.uav.export import export_files

    doc = {"version": 1, "name": "dem-e2e", "terrain": {"kind": "dem", "path": str(hgt_bump), "resolution": 200.0},
           "bbox": [7.05, 46.05, 7.15, 46.12], "clearance": 20.0, "z_margin": 100.0,
           "start": {"lat": 46.06, "lon": 7.06, "alt_agl": 80.0}, "goal": {"lat": 46.11, "lon": 7.14, "alt_agl": 80.0}}
    scen = scenario_mod.scenario_from_dict(doc)
    result = planner.plan(scen, "pcaoa", seed=3, max_iter=30, n_control=3)
    plan = result.to_dict()
    assert plan["feasible"] is True
    cert = constraints.certify(scen, np.asarray(plan["path"]), 0.05)  # against the DEM itself
    assert cert.feasible and cert.min_clearance >= 20.0 - 1e-9
    paths = export_files(plan, tmp_path, "all", stem="dem")
    assert [p.suffix for p in paths] == [".plan", ".waypoints", ".geojson", ".kml"]
    qgc = json.loads(paths[0].read_text())
    items = [it for it in qgc["mission"]["items"] if it["command"] in (16, 22)]  # take-off and waypoints
    assert [it["command"] for it in qgc["mission"]["items"]][-1] == 20  # return to launch
    for it in items:  # AMSL waypoint >= terrain + clearance at its position
        lat, lon, alt = it["params"][4:]
        x, y = scen.geo.from_lonlat(lon, lat)
        assert alt >= float(scen.terrain.height(x, y)) + 20.0 - 1e-6
    gj = json.loads(paths[2].read_text())
    # the flown line: take-off and waypoints, then the way home (climb, line home, descent) from return_from on
    assert gj["properties"]["return_from"] == len(items) - (1 if qgc["pcaoa"]["return"]["rtl_alt_above_home"] and
                                                              len(items) > gj["properties"]["return_from"] else 0)
    assert len(gj["geometry"]["coordinates"]) == gj["properties"]["return_from"] + 3
    ET.fromstring(paths[3].read_bytes())
    mavwp = pytest.importorskip("pymavlink.mavwp")
    assert mavwp.MAVWPLoader().load(str(paths[1])) == len(qgc["mission"]["items"]) + 1  # + home


def test_plan_paper_preset_and_export_with_origin(tmp_path):
    from pcaoa.uav.export import build_mission, export_files

    result = planner.plan("paper", "pcaoa", seed=1, max_iter=100)
    plan = result.to_dict()
    if not plan["feasible"]:
        pytest.skip("the short run did not find a feasible path")
    m = build_mission(plan, origin=(46.5, 7.25, 500.0), spacing=10.0)
    assert m.report["legs_clear"]
    scen = result.scenario
    assert np.all(m.local[:, 2] >= scen.terrain.height(m.local[:, 0], m.local[:, 1]) + scen.clearance - 1e-9)
    np.testing.assert_allclose(m.amsl, m.local[:, 2] + 500.0)
    paths = export_files(plan, tmp_path, ["wpl", "kml"], origin="46.5,7.25,500", spacing=10.0)
    mavwp = pytest.importorskip("pymavlink.mavwp")
    assert mavwp.MAVWPLoader().load(str(paths[0])) == len(m.local) + 3  # home, take-off, speed, wps 1.., RTL
    ET.fromstring(paths[1].read_bytes())
