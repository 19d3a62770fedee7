"""Issue 25: reader bounds, inputs that used to hang, library errors, and output folders that never mix runs."""

from __future__ import annotations

import copy
import json
import os
import threading

import numpy as np
import pytest
from _support import assert_one_line, run_cli

import pcaoa
from pcaoa.cli import main
from pcaoa.cli._outdir import LOCK_NAME, MANIFEST_NAME, RunFolder
from pcaoa.errors import ObjectiveError, ParameterError, ScenarioError
from pcaoa.uav.fleet.presets import FLEET_PRESETS
from pcaoa.uav.fleet.scenario import fleet_from_dict
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import scenario_from_dict


# ------------------------------------------------------------------ reader bounds
def _fleet(**vehicle0):
    doc = copy.deepcopy(FLEET_PRESETS["crossing-4"])
    doc["fleet"][0].update(vehicle0)
    return doc


FLEET_CASES = [
    ("departure-1e308", _fleet(departure_s=1e308), "fleet[0].departure_s"),
    ("speed-1e-300", _fleet(cruise_speed=1e-300), "fleet[0].cruise_speed"),
    ("speed-1e300", _fleet(cruise_speed=1e300), "fleet[0].cruise_speed"),
    ("separation-1e-300", dict(_fleet(), separation=1e-300), "'separation'"),
    ("id-nul", _fleet(id="a\x00b"), "fleet[0].id"),
    ("id-newline", _fleet(id="a\nb"), "fleet[0].id"),
    ("id-tab", _fleet(id="a\tb"), "fleet[0].id"),
    ("id-long", _fleet(id="v" * 65), "fleet[0].id"),
    ("departures-spread", _fleet(departure_s=9e5), "fleet[0].departure_s"),
]


@pytest.mark.parametrize("case", FLEET_CASES, ids=[c[0] for c in FLEET_CASES])
def test_fleet_timing_fields_and_ids_are_bounded_by_the_reader(case):
    _, doc, fragment = case
    with pytest.raises(ScenarioError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        fleet_from_dict(doc)


def test_the_fleet_presets_still_read():
    for doc in FLEET_PRESETS.values():
        fleet_from_dict(copy.deepcopy(doc))


@pytest.mark.parametrize(("key", "value"), [("mass", 1e300), ("cruise_speed", 1e300), ("rotor_area", 1e300),
                                            ("drag_area", 1e300), ("climb_rate", 1e300)])
def test_vehicle_fields_have_finite_upper_bounds(key, value):
    doc = preset_doc("paper")
    doc["vehicle"] = {key: value}
    with pytest.raises(ScenarioError, match=f"vehicle.{key}"):
        scenario_from_dict(doc)


# ------------------------------------------------------------------ hangs: refused up front
@pytest.mark.parametrize(("argv", "fragment"), [
    (["scenario", "random", "--seed", "1", "--peaks", "1000000"], "at most 500"),
    (["scenario", "random", "--seed", "1", "--threats", "100000"], "at most 100"),
    (["scenario", "random", "--seed", "1", "--size", "1e13"], "at most 1e+09"),
    (["scenario", "random", "--seed", "1", "--fleet", "3", "--separation", "0"], "--separation"),
    (["scenario", "random", "--seed", "1", "--fleet", "3", "--separation", "-1"], "--separation"),
    (["scenario", "random", "--seed", "1", "--fleet", "3", "--separation", "1e-300"], "'separation'"),
    (["scenario", "random", "--seed", "1", "--separation", "2"], "add --fleet"),
    (["optimize", "-d", "1000000"], "10,000"),
    (["optimize", "-d", "100000000"], "10,000"),
    (["bench", "--dims", "2,,5", "-a", "de", "--functions", "F1", "--out", "b"], "empty items"),
    (["bench", "--dims", "2,20000", "-a", "de", "--functions", "F1", "--out", "b"], "10,000"),
    (["plan", "--deconfliction", "none", "-n", "2"], "fleet scenarios"),
    (["plan", "--deconfliction", "negotiate", "-n", "2"], "fleet scenarios"),
])
def test_inputs_that_could_not_finish_are_refused_with_the_limit(argv, fragment, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, err = run_cli(argv, capsys)
    assert_one_line(code, err, fragment)
    assert not (tmp_path / "pcaoa-out").exists()


def test_random_scenarios_print_only_what_the_reader_accepts(capsys):
    assert main(["scenario", "random", "--seed", "2", "--fleet", "3", "--separation", "2"]) == 0
    fleet_from_dict(json.loads(capsys.readouterr().out))


# ------------------------------------------------------------------ library
@pytest.mark.parametrize("seed", ["x", -1, 1.5, True])
def test_plan_refuses_bad_seeds_with_a_typed_error(seed):
    from pcaoa.uav import plan

    with pytest.raises(ParameterError, match="seed must be a non-negative integer"):
        plan("paper", "pcaoa", seed=seed, max_iter=2)


def test_tell_refuses_nan():
    p = pcaoa.Problem(lambda X: np.sum(X * X, axis=1), [(-1, 1)] * 3)
    opt = pcaoa.get_optimizer("de")(p, max_iter=3, rng=0)
    X = opt.ask()
    y = p(X)
    y[2] = np.nan
    with pytest.raises(ObjectiveError, match="candidate 2"):
        opt.tell(X, y)
    y[2] = np.inf  # the batch is still pending: +inf is accepted
    opt.tell(X, y)


# ------------------------------------------------------------------ output folders
def test_a_plan_folder_has_one_run_id_in_plan_json_plan_html_and_the_manifest(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["plan", "-a", "pcaoa", "-n", "5", "-q", "--out", str(out)]) == 0
    run_id = json.loads((out / "plan.json").read_text())["run_id"]
    assert json.loads((out / MANIFEST_NAME).read_text())["run_id"] == run_id
    assert run_id in (out / "plan.html").read_text(encoding="utf-8")
    assert not (out / LOCK_NAME).exists() and not list(out.glob(".pcaoa-run-*"))


def test_a_refused_export_leaves_no_previous_mission_beside_the_new_plan(tmp_path, capsys):
    out = tmp_path / "o"
    export = ["--no-plots", "-q", "--out", str(out), "--export", "wpl", "--origin", "46.5,7.5,1000"]
    assert main(["plan", "-a", "pcaoa", "-n", "10", *export]) == 0
    assert (out / "plan.waypoints").exists()
    capsys.readouterr()
    wall = tmp_path / "wall.json"
    assert main(["scenario", "random", "--seed", "3", "--wall"]) == 0
    wall.write_text(capsys.readouterr().out, encoding="utf-8")
    # --end land: an RTL over the wall would be refused before planning (its line home clears nothing)
    code, err = run_cli(["plan", "-s", str(wall), "-a", "pcaoa", "-n", "5", *export, "--end", "land"], capsys)
    assert_one_line(code, err, "not certified feasible")
    assert sorted(p.name for p in out.iterdir()) == ["plan.json", MANIFEST_NAME]
    assert json.loads((out / "plan.json").read_text())["feasible"] is False


def test_a_second_run_on_a_locked_folder_is_refused_and_a_stale_lock_is_taken_over(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    (out / LOCK_NAME).write_text("1 someone\n")  # PID 1 is always alive
    code, err = run_cli(["plan", "-a", "pcaoa", "-n", "2", "--no-plots", "-q", "--out", str(out)], capsys)
    assert_one_line(code, err, "being written by another pcaoa run (PID 1")
    assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME]
    (out / LOCK_NAME).write_text(f"{2**22 + 12345} gone\n")  # above the kernel's PID limit: not running
    (out / ".pcaoa-run-dead").mkdir()  # the staging folder of a killed run
    assert main(["plan", "-a", "pcaoa", "-n", "2", "--no-plots", "-q", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["plan.json", MANIFEST_NAME]


def test_two_runs_into_one_folder_at_once_do_not_mix(tmp_path):
    out = tmp_path / "o"
    first = RunFolder(out)
    with first:
        (first.stage / "plan.json").write_text(json.dumps({"run_id": first.run_id}))
        errors = []

        def second():
            try:
                with RunFolder(out):
                    pass
            except pcaoa.errors.PcaoaError as exc:
                errors.append(str(exc))

        t = threading.Thread(target=second)
        t.start()
        t.join()
        first.commit()
    assert len(errors) == 1 and f"PID {os.getpid()}" in errors[0]
    assert json.loads((out / "plan.json").read_text())["run_id"] == json.loads((out / MANIFEST_NAME).read_text())[
        "run_id"]


def test_view_warns_when_plan_json_is_not_the_folders_last_run(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["plan", "-a", "pcaoa", "-n", "2", "--no-plots", "-q", "--out", str(out)]) == 0
    (out / MANIFEST_NAME).write_text('{"run_id": "other"}')
    assert main(["view", str(out / "plan.json"), "-q"]) == 0
    err = capsys.readouterr().err
    assert "holds files of different runs" in err


def _head_on(tmp_path):
    doc = preset_doc("paper")
    doc.pop("start")
    doc.pop("goal")
    doc.update(name="head-on", separation=3.0,
               fleet=[{"id": "a", "start": [10, 10, 95], "goal": [90, 90, 95]},
                      {"id": "b", "start": [90, 90, 95], "goal": [10, 10, 95]}])
    f = tmp_path / "head-on.json"
    f.write_text(json.dumps(doc), encoding="utf-8")
    return f


@pytest.mark.slow
def test_two_vehicles_head_on_without_deconfliction_finish_and_say_infeasible(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["plan", "-s", str(_head_on(tmp_path)), "--deconfliction", "none", "--no-plots", "-q",
                 "--out", str(out)]) == 0
    doc = json.loads((out / "plan.json").read_text())
    assert doc["feasible"] is False and doc["separation_proven"] is False


def test_a_fleet_whose_separation_is_not_proven_is_not_exported(tmp_path, capsys):
    out = tmp_path / "o"
    code, err = run_cli(["plan", "-s", str(_head_on(tmp_path)), "--deconfliction", "none", "--no-plots", "-q",
                         "--out", str(out), "--export", "wpl", "--origin", "46.5,7.5,1000"], capsys)
    assert code == 2 and "separation" in err
    assert not list(out.glob("plan-*.waypoints"))


def test_a_run_refused_before_any_work_leaves_no_new_output_folder(tmp_path, capsys):
    """QA: a fleet export refused up front (an unsafe straight return home) left an empty --out folder."""
    argv = ["plan", "-s", "crossing", "--no-plots", "--export", "wpl", "--origin", "46.5,7.6,500", "--out"]
    out = tmp_path / "new"
    code, err = run_cli([*argv, str(out)], capsys)
    assert code == 2 and "--end return" in err
    assert not out.exists()
    kept = tmp_path / "kept"
    kept.mkdir()
    (kept / "mine.txt").write_text("x")
    code, _ = run_cli([*argv, str(kept)], capsys)
    assert code == 2 and sorted(p.name for p in kept.iterdir()) == ["mine.txt"]  # a folder that was there stays
