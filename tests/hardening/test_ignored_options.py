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
