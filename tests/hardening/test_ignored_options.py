"""Options a one-vehicle plan cannot use are refused before planning, naming the flag to drop."""

from __future__ import annotations

import pytest
from _support import assert_one_line, run_cli


@pytest.mark.parametrize(("extra", "flag"), [
    (["--force"], "--force only applies with --export"),
    (["--workers", "2"], "--workers applies to fleet scenarios"),
    (["--dask-scheduler", "tcp://127.0.0.1:8786"], "--dask-scheduler applies to fleet scenarios"),
])
def test_fleet_or_export_only_options_are_refused_on_a_single_plan(extra, flag, tmp_path, capsys, monkeypatch):
    import pcaoa.uav.planner as planner

    def never(*a, **k):
        raise AssertionError("planned although the options are refused")

    monkeypatch.setattr(planner, "plan", never)
    code, err = run_cli(["plan", "-s", "paper", "-o", str(tmp_path / "out"), "--no-plots", *extra], capsys)
    assert_one_line(code, err, flag)
    assert not (tmp_path / "out").exists()


def test_a_southern_origin_is_taken_as_a_value(tmp_path, capsys):
    """QA: argparse read ``--origin -33.9,151.2,50`` as an option and refused it."""
    out = tmp_path / "south"
    code, err = run_cli(["plan", "-s", "paper", "-o", str(out), "--no-plots", "-q", "--export", "qgc-plan",
                         "--origin", "-33.9,151.2,50"], capsys)
    assert code == 0, err
    import json

    items = json.loads((out / "plan.plan").read_text())["mission"]["items"]
    lats = [it["params"][4] for it in items if it.get("command") == 16]
    assert lats and all(-34.0 < lat < -33.8 for lat in lats)


def test_an_origin_altitude_out_of_range_is_refused_before_planning(tmp_path, capsys, monkeypatch):
    import pcaoa.uav.planner as planner

    monkeypatch.setattr(planner, "plan", lambda *a, **k: (_ for _ in ()).throw(AssertionError("planned")))
    code, err = run_cli(["plan", "-s", "paper", "-o", str(tmp_path / "o"), "--no-plots", "--export", "qgc-plan",
                         "--origin", "46.5,7.5,-600"], capsys)
    assert_one_line(code, err, "--origin altitude -600 m is outside")
    assert not (tmp_path / "o").exists()


def test_iterations_without_corridor_polish_are_named_as_without_effect(tmp_path, capsys):
    code, err = run_cli(["plan", "-s", "paper", "-o", str(tmp_path / "o"), "--no-plots", "-n", "10"], capsys)
    assert code == 0 and "warning: --iterations only bounds corridor's optional polish" in err
    code, _ = run_cli(["plan", "-s", "paper", "-o", str(tmp_path / "p"), "--no-plots", "-q", "-n", "2",
                       "-p", "refine=pcaoa"], capsys)
    assert code == 0
