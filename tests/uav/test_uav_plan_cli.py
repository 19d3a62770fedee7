"""plan(), the ACA planner, and the `pcaoa plan` / `pcaoa scenario` commands."""

import json
import struct

import numpy as np
import pytest

from pcaoa.cli import main
from pcaoa.uav.planner import PlannerOutput, list_planners, plan, register_planner
from pcaoa.uav.presets import preset_doc


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_plan_fields_and_certification():
    p = plan("paper", "pcaoa", seed=3, max_iter=40)
    d = json.loads(p.to_json())
    for key in ("scenario", "scenario_doc", "algorithm", "params", "seed", "nfev", "time_s", "length", "feasible",
                "min_clearance", "terms", "control_points", "path", "history"):
        assert key in d
    assert d["scenario"] == "paper" and d["algorithm"] == "pcaoa" and d["seed"] == 3
    assert np.asarray(d["control_points"]).shape == (5, 3)
    path = np.asarray(d["path"])
    assert np.allclose(path[0], [1, 1, 1]) and np.allclose(path[-1], [100, 100, 80])
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).max() <= 0.5 + 1e-9
    assert d["length"] >= 160.758
    assert set(d["history"]) == {"nit", "nfev", "best"} and d["history"]["nit"][-1] == 40
    again = plan("paper", "pcaoa", seed=3, max_iter=40)
    assert again.length == p.length  # same seed, same plan


def test_aca_planner_is_registered_and_scored_by_the_same_cost():
    assert "aca" in list_planners() and "pcaoa" in list_planners()
    p = plan("paper", "aca", seed=2, max_iter=8)
    assert p.nfev == 40 * 8 and p.params["alpha"] == 10 and p.params["rho"] == 0.1
    assert p.control_points.shape == (5, 3)
    assert p.history.nit[-1] == 8


def test_polyline_planner_is_fitted():
    def line_up(scenario, *, n_control, rng, max_iter, time_limit, **kw):
        S, D = scenario.start, scenario.goal
        pts = np.array([S, [S[0], S[1], 100.0], [D[0], D[1], 100.0], D])
        return PlannerOutput(control_points=None, path=pts, params={"kind": "up-over-down"})

    register_planner("test-up-over", line_up, "test", "none")
    p = plan("paper", "test-up-over", seed=0, n_control=6)
    assert p.control_points.shape == (6, 3) and "polyline" in p.extra
    assert p.feasible


def test_unknown_algorithm_lists_names():
    from pcaoa.errors import UnknownAlgorithmError

    with pytest.raises(UnknownAlgorithmError, match="aca"):
        plan("paper", "nosuch")


def test_cli_plan_without_arguments(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["plan", "--iterations", "20"]) == 0
    out = tmp_path / "pcaoa-out"
    names = ["plan.json", "plan.png", "topview.png", "profile.png"]  # corridor has no cost history to plot
    assert sorted(f.name for f in out.iterdir()) == sorted([*names, "plan.html", "run.json"])
    assert 1_000_000 < (out / "plan.html").stat().st_size < 10_000_000  # plotly inlined, decimated terrain
    for n in names[1:]:
        assert (out / n).stat().st_size > 5000
        assert png_size(out / n) == (800, 600)
    doc = json.loads((out / "plan.json").read_text())
    assert doc["scenario"] == "paper" and doc["algorithm"] == "corridor" and doc["seed"] == 1  # issue 12
    assert doc["feasible"] and doc["certification"]["proven"]
    text = capsys.readouterr().out
    assert "length" in text and "feasible" in text and "plan.json" in text


def test_cli_plan_json_and_options(tmp_path, capsys):
    assert main(["plan", "-s", "ridge", "-a", "aca", "-n", "3", "-c", "4", "--seed", "7", "--json", "--no-plots",
                 "--out", str(tmp_path / "o")]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["scenario"] == "ridge" and doc["algorithm"] == "aca" and len(doc["control_points"]) == 4
    assert (tmp_path / "o" / "plan.json").is_file()


def test_cli_invalid_scenario_file(tmp_path, capsys):
    bad = preset_doc("paper")
    bad["start"] = [1, 1, -5]
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    assert main(["plan", "--scenario", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "start[2]" in err[0] and "below the box" in err[0]
    f.write_text("{")
    assert main(["plan", "--scenario", str(f)]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_cli_scenario_list_and_show(capsys):
    assert main(["scenario", "list"]) == 0
    assert "dense" in capsys.readouterr().out
    assert main(["scenario", "show", "paper"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc == preset_doc("paper") | {"description": doc["description"]}
    assert main(["scenario", "show", "nosuch"]) == 2


def test_time_limit_and_interp_spline(tmp_path, capsys):
    import time

    t0 = time.perf_counter()
    p = plan("paper", "aoa", seed=1, max_iter=100000, time_limit=0.3)
    assert time.perf_counter() - t0 < 5 and p.extra["message"] == "stopped by callback"
    assert main(["plan", "--spline", "interp", "-n", "5", "--no-plots", "-q", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "plan.json").read_text())
    assert doc["problem"]["kind"] == "interp" and capsys.readouterr().out == ""


@pytest.mark.parametrize("algorithm", [a for a in __import__("pcaoa").list_optimizers() if a != "cmaes"])
def test_every_registered_optimizer_plans(algorithm):
    from pcaoa.errors import MissingDependencyError

    try:
        p = plan("paper", algorithm, seed=1, max_iter=2, n_control=3)
    except MissingDependencyError:
        pytest.skip(f"{algorithm} needs an optional extra")
    assert p.control_points.shape == (3, 3) and p.nfev > 0 and p.length >= 160.758
    assert p.history is not None and p.history.nit[-1] == 2
