"""The reference on real scenarios (pcaoa.uav.scenario) and the ``pcaoa reference`` command."""

from __future__ import annotations

import json

import numpy as np
import pytest

scenario_mod = pytest.importorskip("pcaoa.uav.scenario")

from pcaoa.cli import main  # noqa: E402
from pcaoa.uav.planners.reference import compute_reference  # noqa: E402

FAST = {"maxfev": 600, "max_vertices": 5, "n_routes": 2, "n_planes": 40}


def _hill_doc() -> dict:
    return {"version": 1, "name": "one-hill", "bounds": {"x": [0, 40], "y": [0, 40], "z": [0, 40]},
            "start": [2, 2, 2], "goal": [38, 38, 10],
            "terrain": {"kind": "analytic", "combine": "sum",
                        "base": {"a": 0, "b": 0, "c": 0, "d": 0, "e": 0, "f": 0, "g": 0},
                        "peaks": [{"x": 20, "y": 20, "height": 25, "sx": 5, "sy": 5}]},
            "clearance": 0.5, "threats": [], "limits": {"max_climb_deg": None, "max_turn_deg": None}}


def test_paper_preset_bracket_within_0_3_percent():  # ~10 s: part of the default run (an issue requirement)
    sc = scenario_mod.get_preset("paper")
    r = compute_reference(sc, use_cache=False)
    assert r.lb0 == pytest.approx(160.7575814697397)
    assert r.lb0 <= r.lb1 <= r.ub
    assert r.feasible and r.certificate["dense_feasible"] and r.certificate["min_clearance"] >= 0
    assert r.bracket <= 0.003
    assert r.ub == pytest.approx(161.8, abs=0.2)


def test_reference_on_a_scenario_file_with_clearance(tmp_path, capsys):
    f = tmp_path / "hill.json"
    f.write_text(json.dumps(_hill_doc()))
    sc = scenario_mod.load_scenario(f)
    r = compute_reference(sc, cache_dir=tmp_path, maxfev=600, max_vertices=5, n_routes=2)
    assert r.lb0 < r.lb1 <= r.ub and r.feasible
    assert r.certificate["min_clearance"] >= 0.5  # clearance honoured
    assert r.bracket <= 0.003


def test_cli_reference_text_and_json(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PCAOA_CACHE_DIR", str(tmp_path / "cache"))
    doc = _hill_doc()
    doc["start"], doc["goal"] = [2, 2, 30], [38, 38, 30]  # straight line clear: instant
    f = tmp_path / "clear.json"
    f.write_text(json.dumps(doc))
    assert main(["reference", "--scenario", str(f)]) == 0
    out = capsys.readouterr().out
    for word in ("lb0", "lb1", "ub", "bracket", "time"):
        assert word in out
    assert main(["reference", "--scenario", str(f), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["cached"] is True
    assert data["lb0"] == data["lb1"] == data["ub"] == pytest.approx(float(np.hypot(36, 36)))
    assert main(["reference", "--scenario", str(f), "--json", "--no-cache"]) == 0
    assert json.loads(capsys.readouterr().out)["cached"] is False


def test_cli_reference_unknown_scenario_is_a_one_line_error(capsys):
    assert main(["reference", "--scenario", "no-such-preset"]) == 2
    assert "no-such-preset" in capsys.readouterr().err


def test_reference_planner_gives_a_certified_spline_no_shorter_than_lb1(tmp_path, monkeypatch):
    from pcaoa.uav.planner import list_planners, plan

    monkeypatch.setenv("PCAOA_CACHE_DIR", str(tmp_path))
    assert "reference" in list_planners()
    sc = scenario_mod.scenario_from_dict(_hill_doc())
    p = plan(sc, "reference", n_control=5, max_iter=1, polish_fev=600, **FAST)
    ref = compute_reference(sc, **FAST)
    assert ref.cached  # the planner computed and cached it
    assert p.feasible and p.control_points.shape == (5, 3)
    assert ref.lb1 <= p.length
    assert p.params["fit"]["length"] == pytest.approx(p.length, rel=1e-6)
    np.testing.assert_allclose(p.extra["polyline"], ref.path)
    doc = p.to_dict()
    assert doc["params"]["ub"] == ref.ub


def test_plan_cli_reference_flag_adds_the_gaps(tmp_path, monkeypatch):
    monkeypatch.setenv("PCAOA_CACHE_DIR", str(tmp_path / "cache"))
    doc = _hill_doc()
    doc["start"], doc["goal"] = [2, 2, 30], [38, 38, 30]  # straight line clear: the reference is instant
    f = tmp_path / "clear.json"
    f.write_text(json.dumps(doc))
    out = tmp_path / "out"
    assert main(["plan", "-s", str(f), "-a", "pcaoa", "-n", "20", "--reference", "--no-plots", "-o", str(out),
                 "--quiet"]) == 0
    plan_doc = json.loads((out / "plan.json").read_text())
    ref = plan_doc["reference"]
    assert ref["lb0"] == ref["lb1"] == ref["ub"]
    assert plan_doc["gap_to_ub"] == pytest.approx((plan_doc["length"] - ref["ub"]) / ref["ub"])
    assert plan_doc["gap_bound"] == pytest.approx((plan_doc["length"] - ref["lb1"]) / ref["lb1"])
    assert plan_doc["gap_bound"] >= 0


def _dem_scenario(height: float = 900.0):
    dem = pytest.importorskip("pcaoa.uav.world.dem")
    x = np.arange(41) * 50.0
    X, Y = np.meshgrid(x, x)
    H = 200 + height * np.exp(-((X - 1000) ** 2 + (Y - 1000) ** 2) / 300**2)
    terrain = dem.DEMTerrain(H, 50.0, 50.0)
    return scenario_mod.Scenario("dem-hill", np.array([[0, 2000.0], [0, 2000.0], [0, 1500.0]]),
                                 np.array([100, 100, 400.0]), np.array([1900, 1900, 500.0]), terrain, clearance=20.0)


@pytest.mark.slow
def test_reference_on_a_dem_terrain_in_metres():
    sc = _dem_scenario()
    r = compute_reference(sc, use_cache=False, **FAST)
    assert r.lb0 < r.lb1 <= r.ub and r.feasible
    assert r.certificate["min_clearance"] >= 20.0
    assert r.bracket <= 0.003
    assert r.certificate["spacing"] == pytest.approx(0.05 * 2000 * np.sqrt(2) / (100 * np.sqrt(2)))


def test_dem_grids_with_the_same_document_have_different_keys():
    from pcaoa.uav.planners.reference import scenario_key

    a, b = _dem_scenario(900.0), _dem_scenario(800.0)
    assert a.to_dict()["terrain"] == b.to_dict()["terrain"]
    assert scenario_key(a) != scenario_key(b)
