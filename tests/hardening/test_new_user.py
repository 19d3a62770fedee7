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
