"""A safe way home: RTL with a proven climb, a planned return, refusal unless --force, in every format."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.cli import main
from pcaoa.uav.export import ExportError, build_mission, render
from pcaoa.uav.export.home import rtl_return
from pcaoa.uav.scenario import scenario_from_dict

ORIGIN = (46.5, 7.5, 500.0)
RIDGE_DOC = {
    "version": 1, "name": "ridge-home",
    "bounds": {"x": [0, 100], "y": [0, 100], "z": [0, 120]},
    "start": [10, 50, 25], "goal": [90, 50, 25],
    "terrain": {"kind": "analytic", "combine": "sum",
                "base": {"a": 0, "b": 0, "c": 0, "d": 0, "e": 0, "f": 0, "g": 0},
                "peaks": [{"x": 50, "y": 50, "height": 60, "sx": 6, "sy": 400}]},  # a ridge along x = 50
    "clearance": 5.0, "threats": [],
}


def _ridge(agl_max=None):
    doc = dict(RIDGE_DOC, agl_max=agl_max) if agl_max is not None else dict(RIDGE_DOC)
    return doc, scenario_from_dict(doc)


def _hugging_plan(doc, sc, agl=20.0, n=801):
    """A path from start to goal at ``agl`` above the ridge (start and goal 25 above the flat ground)."""
    x = np.linspace(10.0, 90.0, n)
    y = np.full(n, 50.0)
    T = np.asarray(sc.terrain.height(x, y))
    z = np.maximum(T + agl, 25.0)  # never below the start/goal height on the flat
    z[0], z[-1] = 25.0, 25.0
    return {"scenario": doc["name"], "scenario_doc": doc, "feasible": True, "seed": 1,
            "path": np.column_stack([x, y, z]).tolist()}


def _line_max_floor(sc, a, b, n=200_001):
    t = np.linspace(0.0, 1.0, n)[:, None]
    p = np.asarray(a)[:2] + t * (np.asarray(b)[:2] - np.asarray(a)[:2])
    return float(np.max(sc.terrain.height(p[:, 0], p[:, 1]))) + sc.clearance


def test_rtl_behind_a_ridge_climbs_to_a_proven_return_altitude():
    doc, sc = _ridge()  # no band: the climb is allowed
    m = build_mission(_hugging_plan(doc, sc), origin=ORIGIN)
    ret = m.report["return"]
    assert ret["safe"] and ret["proven"] and ret["end"] == "rtl"
    R = ret["return_alt_amsl"] - ORIGIN[2]
    need = _line_max_floor(sc, sc.goal, sc.start)
    assert need - 1e-9 <= R <= need + 0.5  # at least terrain + clearance on the line home, and not much more
    assert ret["clearance_lower_bound"] >= sc.clearance - 1e-9
    assert ret["rtl_alt_above_home"] == pytest.approx(ret["return_alt_amsl"] - m.home[2])
    # the climb is a mission item: a waypoint over the goal at R, then RTL
    items = json.loads(render(m, "qgc-plan"))["mission"]["items"]
    climb, rtl = items[-2], items[-1]
    assert rtl["command"] == 20 and climb["command"] == 16
    assert climb["params"][4:6] == pytest.approx([m.lat[-1], m.lon[-1]], abs=1e-8)
    assert climb["params"][6] == pytest.approx(ret["return_alt_amsl"], abs=1e-3)  # amsl frame
    # length and time of the return for an energy model: climb, line home, descent to the ground
    assert ret["horizontal_m"] == pytest.approx(80.0)
    assert ret["length_m"] == pytest.approx(ret["climb_m"] + 80.0 + ret["descent_m"] + 25.0 - float(
        sc.terrain.height(10.0, 50.0)), rel=1e-9)
    assert ret["time_s"] > 80.0 / 10.0


def test_rtl_that_breaks_the_band_is_refused_naming_end_return():
    doc, sc = _ridge(agl_max=40.0)
    plan = _hugging_plan(doc, sc)
    with pytest.raises(ExportError, match="--end return") as exc:
        build_mission(plan, origin=ORIGIN)
    assert "agl_max" in str(exc.value) and "--force" in str(exc.value)
    forced = build_mission(plan, origin=ORIGIN, force=True)
    ret = forced.report["return"]
    assert not ret["safe"] and ret["proven"] and ret["agl_excess"] > 20.0  # 65 above the flat start, band 40
    assert any(w.startswith("unsafe return") for w in forced.report["warnings"])


def test_planned_return_through_the_band_is_proven_and_flown_as_waypoints():
    doc, sc = _ridge(agl_max=40.0)
    m = build_mission(_hugging_plan(doc, sc), origin=ORIGIN, end="return", spacing=8.0)
    ret = m.report["return"]
    assert ret["safe"] and ret["proven"] and ret["end"] == "return"
    assert ret["legs"] and all(r["proven"] for r in ret["legs"])
    assert all(r["agl_max_bound"] <= 40.0 + 1e-6 and r["agl_min_bound"] >= 5.0 - 1e-6 for r in ret["legs"])
    assert ret["length_m"] > 80.0
    items = json.loads(render(m, "qgc-plan"))["mission"]["items"]
    k = len(m.local) + 1  # take-off, speed, waypoints 1..m-1: then the return
    back = items[k:]
    assert back[-1]["command"] == 21 and back[-1]["params"][4:6] == pytest.approx(list(m.home[:2]), abs=1e-8)
    assert [it["command"] for it in back[:-1]] == [16] * (len(back) - 1) and len(back) - 1 == len(m.return_local)
    # the return waypoints go back over the ridge inside the band: proven again by hand-sampled check
    P = m.return_local
    agl = P[:, 2] - sc.terrain.height(P[:, 0], P[:, 1])
    assert np.all(agl >= 5.0 - 1e-9) and np.all(agl <= 40.0 + 1e-9)
    # the other formats carry the return too: GeoJSON after return_from, KML as its own line, WPL then LAND
    gj = json.loads(render(m, "geojson"))
    assert len(gj["geometry"]["coordinates"]) == gj["properties"]["return_from"] + len(P)
    root = ET.fromstring(render(m, "kml").encode())
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    back = [pm for pm in root.findall("k:Document/k:Placemark", ns) if "return" in pm.find("k:name", ns).text]
    assert len(back) == 1 and len(back[0].find("k:LineString/k:coordinates", ns).text.split()) == len(P) + 1
    rows = [r.split("\t") for r in render(m, "wpl").splitlines()[2:]]
    assert [int(r[3]) for r in rows[-len(P) - 1:]] == [16] * len(P) + [21]


def test_every_format_carries_the_return_climb(tmp_path):
    doc, sc = _ridge()
    m = build_mission(_hugging_plan(doc, sc), origin=ORIGIN)
    R = m.report["return"]["return_alt_amsl"]
    qgc = json.loads(render(m, "qgc-plan"))
    assert qgc["pcaoa"]["return"]["return_alt_amsl"] == pytest.approx(R) and qgc["pcaoa"]["return"]["safe"]
    # WPL 110, read back with pymavlink: the climb waypoint at R over the goal, then RTL
    mavwp = pytest.importorskip("pymavlink.mavwp")
    p = tmp_path / "m.waypoints"
    p.write_text(render(m, "wpl"))
    loader = mavwp.MAVWPLoader()
    n = loader.load(str(p))
    climb, rtl = loader.wp(n - 2), loader.wp(n - 1)
    assert (climb.command, rtl.command) == (16, 20)
    assert climb.z == pytest.approx(R, abs=1e-3) and (climb.x, climb.y) == pytest.approx((m.lat[-1], m.lon[-1]))
    gj = json.loads(render(m, "geojson"))
    k = gj["properties"]["return_from"]
    coords = np.asarray(gj["geometry"]["coordinates"])
    if not gj["properties"]["ellipsoidal"]:
        assert coords[k, 2] == pytest.approx(R, abs=1e-3) and coords[k + 1, 2] == pytest.approx(R, abs=1e-3)
    assert gj["properties"]["return"]["return_alt_amsl"] == pytest.approx(R)
    root = ET.fromstring(render(m, "kml").encode())
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    marks = root.findall("k:Document/k:Placemark", ns)
    back = [pm for pm in marks if "return" in pm.find("k:name", ns).text]
    assert len(back) == 1
    pts = [[float(v) for v in c.split(",")] for c in back[0].find("k:LineString/k:coordinates", ns).text.split()]
    assert pts[1][2] == pytest.approx(R, abs=1e-3) and pts[2][2] == pytest.approx(R, abs=1e-3)


def test_relative_and_terrain_frames_state_the_climb_in_their_frame():
    doc, sc = _ridge()
    for altitude in ("relative", "terrain"):
        m = build_mission(_hugging_plan(doc, sc), origin=ORIGIN, altitude=altitude)
        R = m.report["return"]["return_alt_amsl"]
        climb = json.loads(render(m, "qgc-plan"))["mission"]["items"][-2]
        want = R - m.home[2] if altitude == "relative" else R - m.ground[-1]
        assert climb["params"][6] == pytest.approx(want, abs=1e-3)


def test_hand_edited_plan_whose_legs_dip_into_terrain_is_refused(tmp_path, capsys):
    doc, sc = _ridge()
    plan = _hugging_plan(doc, sc)
    P = np.asarray(plan["path"])
    crest = np.abs(P[:, 0] - 50.0) < 3.0
    P[crest, 2] = 40.0  # below the 60 m crest, still marked feasible
    plan["path"] = P.tolist()
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(plan))
    out = tmp_path / "out"
    code = main(["export", str(f), "-f", "all", "--origin", "46.5,7.5,500", "-o", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "break a limit" in err[0] and "--force" in err[0]
    assert not out.exists()  # no files written
    code = main(["export", str(f), "-f", "all", "--origin", "46.5,7.5,500", "-o", str(out), "--force", "-q"])
    err = capsys.readouterr().err
    assert code == 0 and "warning: some legs break a limit" in err
    assert len(list(out.iterdir())) == 4


def test_export_cli_refuses_an_unsafe_return_and_force_writes_it_with_a_warning(tmp_path, capsys):
    doc, sc = _ridge(agl_max=40.0)
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(_hugging_plan(doc, sc)))
    out = tmp_path / "out"
    argv = ["export", str(f), "-f", "qgc-plan,wpl", "--origin", "46.5,7.5,500", "-o", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--end return" in err[0] and not out.exists()
    assert main([*argv, "--force"]) == 0
    cap = capsys.readouterr()
    assert "unsafe return" in cap.err and "NOT SAFE" in cap.out and len(list(out.iterdir())) == 2


def test_return_proof_sees_a_narrow_peak_between_samples():
    # a needle far narrower than the proof's initial spacing: the sampled floor misses it, the proof does not
    needle = {"x": 50.3, "y": 50.0, "height": 70, "sx": 0.2, "sy": 0.2}
    doc = dict(RIDGE_DOC, terrain=dict(RIDGE_DOC["terrain"], peaks=[needle]))
    sc = scenario_from_dict(doc)
    x = np.arange(90.0, 9.0, -2.0)
    assert float(np.max(sc.terrain.height(x, np.full_like(x, 50.0)))) < 20.0  # the samples at spacing 2 miss it
    ret = rtl_return(sc, [90.0, 50.0, 25.0], [10.0, 50.0, 25.0], spacing=2.0)
    assert ret.proven
    assert ret.return_z >= _line_max_floor(sc, [90, 50], [10, 50]) - 1e-9


def test_plan_cli_records_legs_and_return_and_refuses_only_the_mission_files(tmp_path, capsys):
    f = tmp_path / "ridge.json"
    f.write_text(json.dumps(dict(RIDGE_DOC, agl_max=40.0)))
    out = tmp_path / "o"
    assert main(["plan", "-s", str(f), "--no-plots", "-o", str(out), "-q"]) == 0  # no export asked: a report
    doc = json.loads((out / "plan.json").read_text())
    mis = doc["mission"]
    assert mis["legs"] and {"agl_min", "agl_max", "agl_min_bound", "agl_max_bound", "climb_deg", "descent_deg",
                            "climb_deg_bound", "descent_deg_bound", "proven"} <= set(mis["legs"][0])
    assert mis["return"]["end"] == "rtl" and not mis["return"]["safe"] and "--end return" in mis["return"]["reason"]
    assert mis["altitudes"].startswith("local z")  # no --origin: a stand-in anchor
    # asked for mission files: the line home does not depend on the plan, so it is refused before any planning
    out2 = tmp_path / "o2"
    code = main(["plan", "-s", str(f), "--no-plots", "-o", str(out2), "-q", "--export", "wpl",
                 "--origin", "46.5,7.5,500"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "--end return" in err[0] and not out2.exists()
    out3 = tmp_path / "o3"
    assert main(["plan", "-s", str(f), "--no-plots", "-o", str(out3), "-q", "--export", "wpl",
                 "--origin", "46.5,7.5,500", "--end", "return"]) == 0
    ret = json.loads((out3 / "plan.json").read_text())["mission"]["return"]
    assert ret["safe"] and ret["end"] == "return" and (out3 / "plan.waypoints").exists()
    pytest.importorskip("plotly")
    from pcaoa.viz.plan_page import write_plan_html

    doc3 = json.loads((out3 / "plan.json").read_text())
    page = write_plan_html(doc3, tmp_path / "plan.html").read_text()
    table = page[page.index('id="legs"'):]
    table = table[:table.index("</table>")]
    assert table.count("<tr>") == 1 + len(doc3["mission"]["legs"]) + len(ret["legs"])  # header, legs, return
    assert 'id="return"' in page and "proven safe" in page


@settings(max_examples=15, deadline=None)
@given(peaks=st.lists(st.tuples(st.floats(5, 95), st.floats(5, 95), st.floats(5, 80), st.floats(0.5, 12)),
                      min_size=1, max_size=5),
       gx=st.floats(60, 95), gy=st.floats(5, 95))
def test_rtl_return_altitude_clears_a_dense_sampling_of_the_line_home(peaks, gx, gy):
    terrain = dict(RIDGE_DOC["terrain"], peaks=[{"x": x, "y": y, "height": h, "sx": s, "sy": s}
                                                 for x, y, h, s in peaks])
    sc = scenario_from_dict(dict(RIDGE_DOC, terrain=terrain, bounds={"x": [0, 100], "y": [0, 100], "z": [0, 400]},
                                 start=[2, 2, 120], goal=[gx, gy, 120]))
    ret = rtl_return(sc, sc.goal, sc.start, spacing=1.0)
    assert ret.proven
    assert ret.return_z >= _line_max_floor(sc, sc.goal, sc.start, n=50_001) - 1e-9
    assert ret.clearance_lower_bound >= sc.clearance - 1e-9
    assert ret.climb >= 0 and ret.descent >= 0 and ret.horizontal == pytest.approx(np.hypot(gx - 2, gy - 2))


class _Hill:
    """T = 40 exp(-((x - 50)² + (y - 50)²) / 60), with an optional DEM vertical error."""

    slope_bound = 40 * np.sqrt(2 / 60) * np.exp(-0.5) * 1.01

    def __init__(self, vertical_error=0.0):
        self.vertical_error = vertical_error

    def height(self, x, y):
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        return 40.0 * np.exp(-((x - 50.0) ** 2 + (y - 50.0) ** 2) / 60.0)

    def to_dict(self):
        return {"kind": "stand-in"}


def test_vertical_error_raises_the_return_altitude_by_its_value():
    import types

    def sc(ve):
        return types.SimpleNamespace(name="hill", terrain=_Hill(ve), clearance=2.0, threats=(), geo=None,
                                     bounds=np.array([[0.0, 100.0], [0.0, 100.0], [0.0, 200.0]]))

    plain = rtl_return(sc(0.0), [90.0, 90.0, 10.0], [5.0, 5.0, 10.0], spacing=0.05)
    srtm = rtl_return(sc(16.0), [90.0, 90.0, 10.0], [5.0, 5.0, 10.0], spacing=0.05)
    assert plain.proven and srtm.proven and srtm.vertical_error == 16.0
    assert srtm.required_z - plain.required_z == pytest.approx(16.0, abs=0.05)
    assert srtm.required_z >= 40.0 + 2.0 + 16.0 - 1e-9  # the hilltop is on the line home
