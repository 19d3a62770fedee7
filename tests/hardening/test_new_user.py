"""Issue 25, "what a new user hit": messages, summaries and warnings that say what is true."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from pcaoa.cli import main
from pcaoa.uav.fleet.presets import FLEET_PRESETS
from pcaoa.uav.presets import REAL_PRESETS, preset_names

DOCS = Path(__file__).resolve().parents[2] / "docs" / "guide"


def test_unknown_preset_lists_every_preset_that_scenario_list_shows(capsys):
    assert main(["plan", "-s", "no-such-preset"]) == 2
    err = capsys.readouterr().err
    for name in [*preset_names(), *REAL_PRESETS, *FLEET_PRESETS]:
        assert re.search(rf"\b{re.escape(name)}\b", err), name
    assert main(["scenario", "list"]) == 0
    listed = {line.split()[0] for line in capsys.readouterr().out.splitlines() if line.strip()}
    assert listed <= set(re.findall(r"[\w-]+", err))


def test_pcaoa_list_cites_no_issue_numbers(capsys):
    assert main(["list"]) == 0
    assert not re.search(r"issue \d+", capsys.readouterr().out)


def test_the_dem_guide_names_the_shipped_dem():
    text = (DOCS / "dem-and-export.md").read_text(encoding="utf-8")
    assert "No DEM ships" not in text and "jacksboro" in text


@pytest.fixture(scope="module")
def plan_json(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("plan")
    assert main(["plan", "-a", "pcaoa", "-n", "10", "--no-plots", "-q", "--out", str(out)]) == 0
    return out / "plan.json"


@pytest.mark.parametrize(("mode", "words"), [("amsl", "m AMSL"), ("relative", "m above home"),
                                              ("terrain", "m above ground")])
def test_export_summary_prints_the_take_off_altitude_in_the_chosen_frame(mode, words, plan_json, tmp_path, capsys):
    code = main(["export", str(plan_json), "-f", "wpl", "--origin", "46.5,7.5,1000", "--altitude", mode,
                 "-o", str(tmp_path / "m.wpl"), "--json"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)["report"]
    assert main(["export", str(plan_json), "-f", "wpl", "--origin", "46.5,7.5,1000", "--altitude", mode,
                 "-o", str(tmp_path / "n.wpl")]) == 0
    out = capsys.readouterr().out
    alt = report["takeoff_alt"]
    if mode == "amsl":
        assert alt == pytest.approx(1000 + report["takeoff_z"])
    assert f"take-off to {alt:.2f} {words}" in out


def test_export_warns_when_the_clearance_is_too_small_for_real_flight(plan_json, tmp_path, capsys):
    assert json.loads(plan_json.read_text())["scenario_doc"]["clearance"] == 0
    assert main(["export", str(plan_json), "-f", "wpl", "--origin", "46.5,7.5,1000", "-o",
                 str(tmp_path / "m.wpl"), "-q"]) == 0
    err = capsys.readouterr().err
    assert "clearance is 0 m, below the 10 m" in err


def test_optimize_says_when_a_tiny_error_is_counted_as_zero(capsys):
    assert main(["optimize", "-a", "cmaes", "-d", "5", "-i", "300"]) == 0
    line = [ln for ln in capsys.readouterr().out.splitlines() if "best f" in ln][0]
    assert "error f - f*: 0 (f - f* = " in line and "counted as 0" in line


def test_the_readme_example_reaches_the_optimum_with_the_standard_pso_and_not_with_the_papers():
    import numpy as np

    import pcaoa

    def sphere(X):
        return np.sum((X - 3.0) ** 2, axis=1)

    spso = [pcaoa.minimize(sphere, [(-10, 10)] * 5, algorithm="spso", max_evals=10_000, rng=s) for s in range(3)]
    paper = pcaoa.minimize(sphere, [(-10, 10)] * 5, algorithm="pso", max_evals=10_000, rng=1)
    assert all(r.fun < 1e-10 and r.nfev <= 10_000 for r in spso)
    assert paper.fun > 1e-3  # w = 1.2 (the paper's Table 2) does not converge: why the README shows spso
    np.testing.assert_allclose(spso[0].x, 3.0, atol=1e-4)
    p = pcaoa.get_optimizer("spso").validate_params({})
    assert p["w"] == pytest.approx(1 / (2 * np.log(2))) and p["c"] == pytest.approx(0.5 + np.log(2))


def test_spso_stays_in_the_box_on_an_asymmetric_one():
    import numpy as np

    import pcaoa

    res = pcaoa.minimize(lambda X: np.sum((X - 9.5) ** 2, axis=1), [(-1, 10), (0, 3), (5, 100)], algorithm="spso",
                         max_iter=200, rng=4)
    np.testing.assert_allclose(res.x, [9.5, 3.0, 9.5], atol=1e-6)


def test_the_default_planner_writes_no_empty_convergence_figure_and_prints_its_stages(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "o"
    assert main(["plan", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "FEs            0" not in text and "stages         global" in text
    assert not (out / "convergence.png").exists() and (out / "plan.png").exists()
    page = (out / "plan.html").read_text(encoding="utf-8")
    assert "planner stages" in page and 'id="figconv"' not in page


def test_the_scenario_guide_says_threats_need_top_and_its_frame(tmp_path, capsys):
    text = (DOCS / "scenario-file.md").read_text(encoding="utf-8")
    assert '"radius", "top"}' in text and "AMSL" in text
    from pcaoa.uav.presets import preset_doc

    doc = preset_doc("paper")
    doc["threats"] = [{"x": 50, "y": 50, "radius": 5}]
    f = tmp_path / "s.json"
    f.write_text(json.dumps(doc), encoding="utf-8")
    assert main(["scenario", "show", str(f)]) == 2
    assert "threats[0].top" in capsys.readouterr().err


def test_bbob_names_say_what_ran():
    from pcaoa.experiments.bbob_report import _safe, fid_text

    assert fid_text([1, 2, 3, 4, 5, 6]) == "f1–f6" and fid_text([1, 5]) == "f1, f5" and fid_text([7]) == "f7"
    assert _safe("pcaoa (elitist)") == "pcaoa-elitist" and _safe("pcaoa:elitist") == "pcaoa-elitist"
    assert _safe("de") == "de"


@pytest.mark.slow
def test_bench_bbob_writes_report_html_and_clean_folder_names(tmp_path):
    pytest.importorskip("ioh")
    pytest.importorskip("plotly")
    out = tmp_path / "bbob"
    assert main(["bench", "--suite", "bbob", "-a", "pcaoa:elitist,de", "--functions", "F1-F3", "--dims", "2",
                 "--instances", "1", "--evals-per-dim", "50", "-o", str(out), "-q"]) == 0
    assert (out / "report.html").exists()
    assert sorted(p.name for p in (out / "iohprofiler").iterdir()) == ["de", "pcaoa-elitist"]


def test_plots_of_geographic_plans_label_their_axes_in_metres():
    from pcaoa.uav.scenario import load_scenario
    from pcaoa.viz.uav import axis_titles

    geo = axis_titles(load_scenario("jacksboro"))
    assert geo["x"].startswith("x east (m") and geo["y"].startswith("y north (m") and "AMSL" in geo["z"]
    assert axis_titles(load_scenario("paper"))["x"] == "x"  # analytic: the scenario's own units
