"""The real-DEM preset ``jacksboro`` with the band [30 m, 120 m]: proven plan, band-keeping export (issue 14)."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from pcaoa.cli import main  # noqa: E402
from pcaoa.errors import MissingDependencyError  # noqa: E402
from pcaoa.uav.export import ExportError, build_mission, render  # noqa: E402
from pcaoa.uav.planner import plan  # noqa: E402
from pcaoa.uav.scenario import load_scenario  # noqa: E402


@pytest.fixture(scope="module")
def scen():
    return load_scenario("jacksboro")


@pytest.fixture(scope="module")
def result(scen):
    import pcaoa.uav.planners.corridor  # noqa: F401  (registers the default planner, corridor)

    return plan(scen, "corridor", seed=1)


def test_the_preset_is_real_terrain_with_a_band(scen):
    assert (scen.clearance, scen.agl_max, scen.alt_max) == (30.0, 120.0, None)
    assert scen.terrain.report["min"] > 230 and scen.terrain.report["max"] < 1100  # SRTM heights, metres
    assert scen.geo is not None and scen.geo.kind == "lonlat"
    lon, lat = scen.geo.to_lonlat(scen.start[0], scen.start[1])
    assert (float(lat), float(lon)) == pytest.approx((36.56, -84.32), abs=1e-9)
    assert scen.start[2] - scen.terrain.height(scen.start[0], scen.start[1]) == pytest.approx(60.0)


def test_the_plan_is_proven_inside_the_band_along_the_whole_curve(scen, result):
    cert = result.certification
    assert result.feasible
    # the proof (SPEC 9.7-9.8) covers every point of the curve, not only the samples
    assert cert.proven and cert.clearance_lower_bound >= scen.clearance - 1e-9
    assert scen.agl_max - cert.lower_bounds["agl"] <= scen.agl_max + 1e-9  # z - T <= agl_max everywhere
    assert cert.terms["band"] == 0.0
    assert result.flight.time_s > 0 and result.flight.climb_m > 300  # it follows the terrain over the ridges
    tf = plan(scen, "terrain-follow")  # the deterministic taut string is proven too
    assert tf.certification.proven and tf.certification.lower_bounds["agl"] >= -1e-9


def test_exported_legs_stay_in_the_band_with_takeoff_rtl_and_geofence(scen, result, tmp_path):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    # the autopilot's straight return at one altitude would leave the band over this relief: refused,
    # naming the planned return, which flies home through the band
    with pytest.raises(ExportError, match="--end return"):
        build_mission(result)
    m = build_mission(result, end="return")
    assert m.report["legs_clear"] and not m.synthetic and m.home_return is not None
    poly = np.vstack([m.local, m.home_return.waypoints])
    poly[0, 2] = m.takeoff_z
    for a, b in zip(poly[:-1], poly[1:], strict=True):  # every leg the autopilot flies, sampled every metre
        k = max(2, int(np.linalg.norm(b - a)))
        q = a + np.linspace(0, 1, k)[:, None] * (b - a)
        agl = q[:, 2] - scen.terrain.height(q[:, 0], q[:, 1])
        assert agl.min() >= 30.0 - 1e-9 and agl.max() <= 120.0 + 1e-9
    wpl = tmp_path / "m.waypoints"
    wpl.write_text(render(m, "wpl"))
    loader = mavwp.MAVWPLoader()
    n = loader.load(str(wpl))
    cmds = [loader.wp(i).command for i in range(1, n)]
    assert cmds[0] == 22 and cmds[1] == 178 and cmds[-1] == 21  # take-off, speed, ..., the way home, LAND
    assert loader.wp(1).z == pytest.approx(m.takeoff_amsl, abs=1e-3) and m.takeoff_amsl > m.home[2] + 30
    doc = json.loads(render(m, "qgc-plan"))
    assert doc["fileType"] == "Plan" and doc["mission"]["items"][-1]["command"] == 21
    fence = doc["geoFence"]["polygons"][0]
    assert fence["inclusion"] and len(fence["polygon"]) == 4
    lat, lon = np.array(fence["polygon"]).T
    assert lat.min() <= m.lat.min() and lat.max() >= m.lat.max()  # the mission is inside the fence
    assert lon.min() <= m.lon.min() and lon.max() >= m.lon.max()


def test_cli_plans_and_exports_the_real_preset(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["plan", "-s", "jacksboro", "-a", "terrain-follow", "--no-plots", "-o", str(out), "--export",
                 "qgc-plan,wpl", "--end", "return", "--quiet"]) == 0
    assert "synthetic" not in capsys.readouterr().err
    assert json.loads((out / "plan.json").read_text())["flight"]["energy_wh"] > 0
    assert (out / "plan.plan").exists() and (out / "plan.waypoints").exists()
    # plan.json carries the scenario (band included): pcaoa export rebuilds it and rechecks every leg
    assert main(["export", str(out / "plan.json"), "-f", "kml", "--end", "return", "-o", str(out / "again.kml")]) == 0
    assert "end return" in capsys.readouterr().out and (out / "again.kml").stat().st_size > 0


def test_without_matplotlib_the_error_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(MissingDependencyError, match=r'pip install "pcaoa\[plot\]"'):
        load_scenario("jacksboro")
