"""``pcaoa export`` end to end on an analytic scenario (with --origin) and a DEM scenario."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pcaoa.cli import main

scenario_mod = pytest.importorskip("pcaoa.uav.scenario")


def _analytic_doc():
    return {
        "version": 1, "name": "one-hill",
        "bounds": {"x": [0, 100], "y": [0, 100], "z": [0, 60]},
        "start": [5, 5, 5], "goal": [95, 95, 5],
        "terrain": {"kind": "analytic", "combine": "sum",
                    "base": {"a": 0, "b": 0, "c": 0, "d": 0, "e": 0, "f": 0, "g": 0},
                    "peaks": [{"x": 50, "y": 50, "height": 30, "sx": 10, "sy": 10}]},
        "clearance": 1.0,
    }


def _hugging_plan(scen, agl, n=800):
    t = np.linspace(0.0, 1.0, n)[:, None]
    p = scen.start + t * (scen.goal - scen.start)
    ground = scen.terrain.height(p[:, 0], p[:, 1])
    p[:, 2] = np.maximum(p[:, 2], ground + agl)
    p[0], p[-1] = scen.start, scen.goal
    return {"scenario": scen.name, "algorithm": "hand", "feasible": True, "scenario_doc": scen.to_dict(),
            "path": p.tolist()}


def test_cli_exports_an_analytic_plan_with_origin(tmp_path, capsys):
    scen = scenario_mod.scenario_from_dict(_analytic_doc())
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(_hugging_plan(scen, agl=3.0)))
    assert main(["export", str(plan), "--format", "wpl"]) == 2
    assert "--origin LAT,LON,ALT" in capsys.readouterr().err
    assert main(["export", str(plan), "--format", "all", "--origin", "46.5,7.25,500", "--spacing", "30"]) == 0
    cap = capsys.readouterr()
    assert "inserted" in cap.out
    assert "synthetic terrain" in cap.err  # an analytic terrain at a real origin: warned
    for ext in (".plan", ".waypoints", ".geojson", ".kml"):
        assert (tmp_path / f"plan{ext}").stat().st_size > 0
    doc = json.loads((tmp_path / "plan.plan").read_text())
    alts = [it["params"][6] for it in doc["mission"]["items"] if it["command"] in (16, 22)]
    assert min(alts) >= 500.0 + 5.0 - 1e-9  # AMSL = z + ALT
    assert main(["export", str(plan), "-f", "geojson", "--origin", "46.5,7.25,500", "--out", "-"]) == 0
    assert json.loads(capsys.readouterr().out)["geometry"]["type"] == "LineString"
    assert main(["export", str(plan), "-f", "gpx", "--origin", "46.5,7.25,500"]) == 2
    assert "unknown" in capsys.readouterr().err


def test_cli_refuses_non_plans(tmp_path, capsys):
    bad = tmp_path / "x.json"
    bad.write_text("{not json")
    assert main(["export", str(bad), "-f", "wpl"]) == 2
    assert "not JSON" in capsys.readouterr().err


def test_cli_exports_a_dem_plan(tmp_path, hgt_bump, capsys):
    pytest.importorskip("pyproj")
    mavwp = pytest.importorskip("pymavlink.mavwp")
    from pcaoa.uav.world.dem import DEMTerrain

    doc = {"version": 1, "name": "dem", "terrain": {"kind": "dem", "path": str(hgt_bump), "resolution": 300.0},
           "bbox": [7.3, 46.35, 7.7, 46.65], "clearance": 40.0,
           "start": {"lat": 46.4, "lon": 7.35, "alt_agl": 60.0}, "goal": {"lat": 46.6, "lon": 7.65, "alt_agl": 60.0}}
    scen = scenario_mod.scenario_from_dict(doc)
    plan = tmp_path / "dem_plan.json"
    plan.write_text(json.dumps(_hugging_plan(scen, agl=60.0, n=2000)))
    assert main(["export", str(plan), "-f", "wpl", "--spacing", "3000", "-o", str(tmp_path / "m.waypoints")]) == 0
    capsys.readouterr()
    loader = mavwp.MAVWPLoader()
    n = loader.load(str(tmp_path / "m.waypoints"))
    assert n >= 2 + 1
    dem = DEMTerrain.from_file(hgt_bump, resolution=300.0)
    cmds = [loader.wp(i).command for i in range(1, n)]
    assert cmds[:2] == [22, 178] and set(cmds[2:-1]) == {16} and cmds[-1] == 20
    for i in [1, *range(3, n - 1)]:
        w = loader.wp(i)
        assert w.frame == 0
        x, y = scen.geo.from_lonlat(w.y, w.x)
        assert w.z >= float(dem.height(x, y)) + 40.0 - 1e-6  # AMSL >= terrain + clearance
    lon, lat = scen.geo.to_lonlat(scen.goal[0], scen.goal[1])
    last = loader.wp(n - 2)
    assert (last.x, last.y) == pytest.approx((float(lat), float(lon)), abs=1e-7)
    assert main(["export", str(plan), "-f", "wpl", "--origin", "1,2,3"]) == 2
    assert "already georeferenced" in capsys.readouterr().err


def test_cli_refuses_huge_item_counts_and_empty_formats_before_work(tmp_path, capsys):
    scen = scenario_mod.scenario_from_dict(_analytic_doc())
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(_hugging_plan(scen, agl=3.0)))
    for sp in ("1e-9", "1e-6"):
        assert main(["export", str(plan), "-f", "wpl", "--origin", "46.5,7.25,500", "--spacing", sp]) == 2
        err = capsys.readouterr().err
        assert "65535 items" in err and len(err.strip().splitlines()) == 1
    assert main(["export", str(plan), "-f", "", "--origin", "46.5,7.25,500"]) == 2
    assert "no export format" in capsys.readouterr().err
    assert not list(tmp_path.glob("plan.*[!n]"))  # nothing but plan.json
    assert main(["export", str(plan), "-f", "qgc-plan", "--origin", "46.5,7.25,500", "--end", "loiter",
                 "--cruise-speed", "6"]) == 0
    doc = json.loads((tmp_path / "plan.plan").read_text())
    assert doc["mission"]["items"][-1]["command"] == 17 and doc["mission"]["cruiseSpeed"] == 6.0
