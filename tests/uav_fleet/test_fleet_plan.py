"""Fleet planning end to end on a flat world: head-on deconflicted and proven, impossible fleets named."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
from _fleet import HEAD_ON, flat_fleet

from pcaoa.uav.fleet.plan import plan_fleet
from pcaoa.uav.fleet.scenario import fleet_from_dict


@pytest.fixture(autouse=True)
def _cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PCAOA_CACHE_DIR", str(tmp_path / "cache"))


def _interp_ok(traj: list[list[float]], tr) -> bool:
    a = np.asarray(traj)
    t = np.linspace(a[0, 0], a[-1, 0], 997)
    lin = np.column_stack([np.interp(t, a[:, 0], a[:, k]) for k in (1, 2, 3)])
    return bool(np.abs(lin - tr.position(t)).max() < 1e-6)


@pytest.mark.parametrize("method", ["prioritized", "negotiate"])
def test_two_vehicles_head_on_are_deconflicted_and_proven(method: str) -> None:
    fl = fleet_from_dict(flat_fleet(HEAD_ON))
    undone = plan_fleet(fl, method="none")
    assert not undone.feasible and not undone.proof.proven  # on a collision course as planned alone
    fp = plan_fleet(fl, method=method)
    assert fp.feasible and fp.proof.proven and fp.proof.min_separation >= fl.separation
    assert all(v.proven for v in fp.vehicles)
    d = fp.to_dict()
    assert d["feasible"] and d["min_separation"] >= d["separation"] == 2.0
    assert d["lower_bound_total"] == pytest.approx(72.0, rel=1e-6)  # two straight lines of 36
    assert d["total_length"] <= 1.03 * d["lower_bound_total"]
    for v, vp in zip(d["fleet"], fp.vehicles, strict=True):
        assert set(v) >= {"id", "feasible", "length", "flight_time_s", "delay_s", "trajectory"}
        assert v["length"] == pytest.approx(vp.trajectory.length)
        assert _interp_ok(v["trajectory"], vp.trajectory)  # exact under linear interpolation


def test_an_impossible_fleet_is_infeasible_and_names_the_pair() -> None:
    doc = flat_fleet(HEAD_ON)
    doc["bounds"] = {"x": [0, 40], "y": [19, 21.5], "z": [8, 12]}  # a tube too thin to pass each other
    doc["deconfliction"] = {"max_delay_s": 0, "min_speed_ratio": 1.0}  # and no change of timing allowed
    fp = plan_fleet(fleet_from_dict(doc))
    assert not fp.feasible
    reason = fp.to_dict()["reason"]
    assert "'a' and 'b'" in reason and "no allowed change" in reason
    assert all(v.proven for v in fp.vehicles)  # each one alone is fine


@pytest.mark.parametrize("method", ["prioritized", "negotiate"])
def test_crossing_traffic_is_resolved_within_the_budgets(method: str) -> None:
    v = [{"id": "a", "start": [2, 10, 10], "goal": [38, 30, 10]},
         {"id": "b", "start": [2, 30, 10], "goal": [38, 10, 10]},  # an X: both at its centre at once
         {"id": "c", "start": [2, 20, 10], "goal": [38, 20.5, 10], "departure_s": 0.3}]  # and one through it
    fp = plan_fleet(fleet_from_dict(flat_fleet(v)), method=method)
    assert fp.feasible and fp.proof.min_separation >= 2.0
    assert fp.total_length <= fp.lower_bound_total * 1.03
    assert fp.makespan_s <= 1.25 * fp.longest_single_flight_s + 0.3


def test_same_seed_same_fleet_plan() -> None:
    fl = fleet_from_dict(flat_fleet(copy.deepcopy(HEAD_ON)))
    a, b = plan_fleet(fl, seed=4).to_dict(), plan_fleet(fl, seed=4).to_dict()
    for d in (a, b):
        d.pop("timings")
    assert a == b


@pytest.mark.slow
@pytest.mark.parametrize("method", ["negotiate", "prioritized"])
def test_the_crossing_preset_meets_the_issue(method: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 15 on ``crossing`` (8 vehicles): proven separation, every vehicle proven, length within 3 %.

    The time goal (under 10 s) is measured by benchmarks/fleet_deconfliction.py, not here. Uses the
    user's reference cache (the vehicles' lb1 take about a minute to compute once).
    """
    monkeypatch.delenv("PCAOA_CACHE_DIR", raising=False)
    fp = plan_fleet("crossing", method=method)
    assert fp.proof.proven and fp.proof.min_separation >= fp.fleet.separation
    assert all(v.proven for v in fp.vehicles) and fp.feasible
    assert fp.total_length <= 1.03 * fp.lower_bound_total
    assert plan_fleet("crossing", method="none").proof.proven is False  # the conflict is real
