"""The CLI on fleets: plan writes the fleet plan.json, figures and one mission per vehicle; scenario knows fleets."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from _fleet import HEAD_ON, flat_fleet

from pcaoa.cli import main


@pytest.fixture(autouse=True)
def _cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PCAOA_CACHE_DIR", str(tmp_path / "cache"))


def test_plan_on_a_fleet_file_writes_the_fleet_document(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "fleet.json"
    f.write_text(json.dumps(flat_fleet(HEAD_ON)))
    out = tmp_path / "out"
    rc = main(["plan", "--scenario", str(f), "--out", str(out), "--export", "qgc-plan,geojson",
               "--origin", "46.5,8.0,500"])
    assert rc == 0
    doc = json.loads((out / "plan.json").read_text())
    assert doc["kind"] == "fleet" and doc["feasible"] is True
    assert doc["min_separation"] >= doc["separation"] == 2.0
    assert [v["id"] for v in doc["fleet"]] == ["a", "b"]
    assert all(len(v["trajectory"][0]) == 4 for v in doc["fleet"])
    for name in ("fleet3d.png", "fleet_topview.png", "separation.png", "plan-a.plan", "plan-b.plan",
                 "plan-a.geojson", "plan-b.geojson"):
        assert (out / name).is_file(), name
    assert json.loads((out / "plan-a.plan").read_text())["fileType"] == "Plan"
    assert "makespan" in capsys.readouterr().out


def test_scenario_list_and_show_know_the_fleet_presets(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "list"]) == 0
    assert "crossing" in capsys.readouterr().out
    assert main(["scenario", "show", "crossing"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["fleet"]) == 8 and doc["separation"] == 2.5


def test_scenario_random_fleet(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "random", "--seed", "2", "--fleet", "4"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["fleet"]) == 4 and "start" not in doc


def test_an_invalid_fleet_file_is_one_line_and_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = flat_fleet(HEAD_ON)
    bad["fleet"][1]["id"] = "a"
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    assert main(["plan", "--scenario", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "fleet[1].id" in err and "duplicate" in err
