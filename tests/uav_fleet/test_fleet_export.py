"""Fleet missions exported as flown: speed changes, start times, proven again on the replayed items."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from _fleet import HEAD_ON, flat_fleet

from pcaoa.cli import main
from pcaoa.uav.export.fleet import TIMING_TOL_S, replay_items, waypoint_arcs
from pcaoa.uav.export.formats import MAV_CMD
from pcaoa.uav.fleet import fleet_from_dict, plan_fleet, prove_separation
from pcaoa.uav.fleet.trajectory import Trajectory

ORIGIN = "46.5,7.25,1200"
#: two vehicles crossing at right angles, same height, same time: only a slowdown may resolve it
CROSS = [{"id": "a", "start": [2, 20, 10], "goal": [38, 20, 10]},
         {"id": "b", "start": [20, 2, 10], "goal": [20, 38, 10], "departure_s": 0.2}]
ONLY_SLOW = {"max_offset": 0, "max_delay_s": 0}


def _items(plan_file: Path) -> list[dict]:
    return json.loads(plan_file.read_text())["mission"]["items"]


def _replay_file(plan_file: Path, export, vid: str, tr: Trajectory) -> Trajectory:
    return replay_items(_items(plan_file), export.missions[vid], vid, tr.cruise_speed, tr.departure_s)


@pytest.fixture(scope="module")
def slowed(tmp_path_factory: pytest.TempPathFactory):
    from pcaoa.uav.export.fleet import export_fleet

    fl = fleet_from_dict(flat_fleet(CROSS, separation=3.0, deconfliction=ONLY_SLOW))
    fp = plan_fleet(fl, bounds="lb0")
    out = tmp_path_factory.mktemp("slowed")
    return fp, export_fleet(fp, out, "qgc-plan,wpl", origin=ORIGIN), out


def test_the_slowed_vehicle_mission_replayed_from_its_items_matches_and_keeps_separation(slowed) -> None:
    fp, ex, out = slowed
    assert fp.feasible
    slow = [v for v in fp.vehicles if v.trajectory.slow_segments()]
    assert slow, "the crossing must be resolved by slowing a vehicle (offsets and delays are forbidden)"
    replays = []
    for v in fp.vehicles:
        f = out / f"plan-{v.id}.plan"
        items = _items(f)
        speeds = [it["params"][1] for it in items if it["command"] == MAV_CMD["speed"]]
        if v in slow:
            assert min(speeds) < v.trajectory.cruise_speed * 0.99  # the slowdown is in the file
            assert len(speeds) >= 2  # ... and the return to cruise speed
        timing = ex.missions[v.id].report["timing"]
        climb, lead = timing["climb_s"], timing["time_zero_offset_s"]
        assert climb > 0.0 and lead >= climb - v.trajectory.t_dep - 1e-9
        assert items[0]["command"] == MAV_CMD["delay"]
        assert items[0]["params"][0] == pytest.approx(v.trajectory.t_dep - climb + lead, abs=1e-3)
        assert items[1]["command"] == MAV_CMD["speed"] and items[1]["params"][:2] == [2, timing["climb_rate"]]
        rp = _replay_file(f, ex, v.id, v.trajectory)
        # the replay climbs straight up from the ground and reaches the take-off point at the departure time,
        # then every waypoint when the plan's trajectory does (within 1 s; here far less)
        tr = v.trajectory
        assert rp.path[0, :2] == pytest.approx(rp.path[1, :2]) and rp.path[0, 2] < rp.path[1, 2]
        assert rp.times[1] == pytest.approx(tr.t_dep, abs=1e-3)
        want = np.interp(waypoint_arcs(tr.path, rp.path[1:]), tr.arc, tr.times)  # the plan's times there
        want = np.concatenate([[tr.t_dep - climb], want])
        assert np.max(np.abs(rp.times - want)) <= TIMING_TOL_S
        # and is where the trajectory is at those instants (the chords stay close to the path)
        assert np.max(np.linalg.norm(v.trajectory.position(rp.times[1:]) - rp.path[1:], axis=1)) < 0.5
        replays.append(rp)
    proof = prove_separation(replays, fp.fleet.separation)
    assert proof.proven and proof.min_separation >= fp.fleet.separation
    assert ex.report["separation_proven"] and ex.report["timing_ok"]


def test_the_replay_of_a_cruise_speed_mission_without_the_slowdown_would_not_match(slowed) -> None:
    """The check above can fail: the slowed vehicle flown at cruise speed arrives early."""
    fp, ex, out = slowed
    v = next(v for v in fp.vehicles if v.trajectory.slow_segments())
    items = [it for it in _items(out / f"plan-{v.id}.plan") if it["command"] != MAV_CMD["speed"]]
    rp = replay_items(items, ex.missions[v.id], v.id, v.trajectory.cruise_speed)
    want = np.asarray(ex.missions[v.id].report["timing"]["waypoint_times_s"])
    assert np.max(np.abs(rp.times - want)) > 0.1


def test_the_start_time_is_in_plan_json_and_the_mission_files(tmp_path: Path) -> None:
    f = tmp_path / "cross.json"
    f.write_text(json.dumps(flat_fleet(CROSS, separation=3.0, deconfliction=ONLY_SLOW)))
    out = tmp_path / "out"
    assert main(["plan", "--scenario", str(f), "--out", str(out), "--no-plots", "-q", "--export", "qgc-plan,wpl",
                 "--origin", ORIGIN]) == 0
    d = json.loads((out / "plan.json").read_text())
    b = next(v for v in d["fleet"] if v["id"] == "b")
    assert b["start_time_s"] == pytest.approx(b["departure_s"]) and b["departure_s"] >= 0.2
    notes = json.loads((out / "plan-b.plan").read_text())["pcaoa"]["timing"]
    assert notes["start_time_s"] == pytest.approx(b["departure_s"])
    assert notes["start_delay_s"] == pytest.approx(b["departure_s"] - notes["climb_s"] + notes["time_zero_offset_s"])
    rows = (out / "plan-b.waypoints").read_text().splitlines()
    assert rows[2].split("\t")[3] == str(MAV_CMD["delay"]) and float(rows[2].split("\t")[4]) == pytest.approx(
        notes["start_delay_s"], abs=1e-3)
    assert d["export"]["separation_proven"] is True


def test_the_head_on_impossible_fleet_exits_2_and_writes_no_mission(tmp_path: Path,
                                                                     capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "ho.json"
    f.write_text(json.dumps(flat_fleet(HEAD_ON, separation=30.0, deconfliction={"max_delay_s": 0})))
    out = tmp_path / "out"
    rc = main(["plan", "--scenario", str(f), "--out", str(out), "--no-plots", "-q", "--export", "all",
               "--origin", ORIGIN])
    err = capsys.readouterr().err
    assert rc == 2
    assert "not proven" in err and "--force" in err and len(err.strip().splitlines()) == 1
    names = {p.name for p in out.iterdir()}
    assert "plan.json" in names and not [n for n in names if n.startswith("plan-")]  # kept; no mission
    d = json.loads((out / "plan.json").read_text())
    assert d["separation_proven"] is False and d["min_separation"] < 30
    rc = main(["plan", "--scenario", str(f), "--out", str(out), "--no-plots", "-q", "--export", "qgc-plan",
               "--origin", ORIGIN, "--force"])
    assert rc == 0 and {"plan-a.plan", "plan-b.plan"} <= {p.name for p in out.iterdir()}
    assert "--force" in capsys.readouterr().err


@pytest.mark.parametrize("extra, words", [
    (["--export", "qgc-plan"], "--origin"),
    (["--origin", ORIGIN], "--export"),
    (["--evals", "100"], "--evals"),
    (["--force"], "--export"),
    (["--export", "nope", "--origin", ORIGIN], "nope"),
])
def test_options_are_refused_before_any_vehicle_is_planned(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                           capsys: pytest.CaptureFixture[str], extra: list[str],
                                                           words: str) -> None:
    import pcaoa.uav.fleet.plan as fplan

    def boom(*a: object, **k: object) -> None:
        raise AssertionError("a vehicle was planned before the options were checked")

    monkeypatch.setattr(fplan, "plan_fleet", boom)
    f = tmp_path / "cross.json"
    f.write_text(json.dumps(flat_fleet(CROSS, separation=3.0)))
    rc = main(["plan", "--scenario", str(f), "--out", str(tmp_path / "o"), "--no-plots", "-q", *extra])
    assert rc == 2 and words in capsys.readouterr().err


def test_evals_are_honoured_by_an_optimizer(tmp_path: Path) -> None:
    fl = fleet_from_dict(flat_fleet(CROSS, separation=3.0))
    fp = plan_fleet(fl, "pcaoa", bounds="lb0", max_evals=200)
    assert all(0 < p.nfev <= 200 + 60 for p in fp.singles)  # the budget, give or take one population
    f = tmp_path / "cross.json"
    f.write_text(json.dumps(flat_fleet(CROSS, separation=3.0)))
    out = tmp_path / "o"
    assert main(["plan", "--scenario", str(f), "--out", str(out), "--no-plots", "-q", "--algorithm", "pcaoa",
                 "--evals", "200"]) == 0
    assert json.loads((out / "plan.json").read_text())["algorithm"] == "pcaoa"


def test_take_off_climbs_of_different_heights_keep_the_planned_relative_timing(tmp_path: Path) -> None:
    """QA: the timing began at the end of each take-off climb, so vehicles climbing 14 and 19 m were seconds
    apart from the plan and a proven 5.3 separation became 0.8 as flown. Now each climb starts early by its
    own duration, at the climb rate the mission sets, and the replay (climbs included) keeps the plan's timing."""
    from pcaoa.uav.export.fleet import export_fleet

    low_high = [{"id": "low", "start": [2, 10, 2], "goal": [38, 30, 10]},
                {"id": "high", "start": [2, 30, 18], "goal": [38, 10, 10]}]
    fl = fleet_from_dict(flat_fleet(low_high, separation=2.0))
    fp = plan_fleet(fl, bounds="lb0")
    assert fp.feasible
    ex = export_fleet(fp, tmp_path, "qgc-plan", origin=ORIGIN)
    t = {vid: ex.missions[vid].report["timing"] for vid in ("low", "high")}
    assert t["high"]["climb_s"] > t["low"]["climb_s"] + 1.0  # 18 m against 2 m at the default 5 m/s: 3.2 s apart
    lead = t["high"]["time_zero_offset_s"]
    assert lead == pytest.approx(max(t[v.id]["climb_s"] - v.trajectory.t_dep for v in fp.vehicles), abs=1e-9)
    assert t["low"]["time_zero_offset_s"] == lead  # one clock for the whole fleet
    for v in fp.vehicles:
        rp = _replay_file(tmp_path / f"plan-{v.id}.plan", ex, v.id, v.trajectory)
        assert rp.times[1] == pytest.approx(v.trajectory.t_dep, abs=1e-3)  # at the take-off point on time
        assert rp.times[0] == pytest.approx(v.trajectory.t_dep - t[v.id]["climb_s"], abs=1e-3)
    assert ex.report["separation_proven"] and ex.report["timing_ok"]
    # the take-off climbs to the first waypoint's height, so the first leg starts there, not at the start's z
    assert ex.report["max_timing_error_s"] < 0.01


def test_replayed_waypoint_times_follow_the_trajectory_to_the_speed_rounding(slowed) -> None:
    """Each leg's speed is its chord over the trajectory's time: the replay reaches every waypoint on time
    (before, arc length over time made every replay early by the chords' shortfall, 0.6 s at 200 vehicles)."""
    fp, ex, _ = slowed
    for v in fp.vehicles:
        t = ex.missions[v.id].report["timing"]
        n = len(t["leg_speeds"])
        # speeds rounded to 1 mm/s, positions to about 1 mm (latitude / longitude to 1e-8 degrees, heights up)
        bound = sum(0.0005 * dt / s + 0.003 / s
                    for dt, s in zip(np.diff(t["waypoint_times_s"]), t["leg_speeds"], strict=True))
        assert ex.report["vehicles"][v.id]["max_timing_error_s"] <= bound and n >= 2


def test_the_first_leg_starts_where_the_take_off_climb_ends() -> None:
    """The take-off climbs to the first waypoint's height: the first leg's speed is timed from there
    (timed from the start's own height it was 0.3 s early on depot-50)."""
    from pcaoa.uav.export.fleet import replay_items, timed_mission
    from pcaoa.uav.export.formats import mission_items
    from pcaoa.uav.fleet.trajectory import Trajectory

    sc = fleet_from_dict(flat_fleet([{"id": "a", "start": [2, 10, 2], "goal": [38, 10, 8]},
                                     {"id": "b", "start": [2, 30, 2], "goal": [38, 30, 8]}])).vehicles[0].scenario
    tr = Trajectory.at_cruise("a", np.array([[2.0, 10.0, 2.0], [3.0, 10.0, 8.0], [38.0, 10.0, 8.0]]), 10.0)
    m = timed_mission(tr, sc, origin=ORIGIN, spacing=5.0)
    assert m.takeoff_z > tr.path[0, 2] + 1.0  # the climb goes above the start's own height
    rp = replay_items(mission_items(m), m, "a", tr.cruise_speed, tr.departure_s)
    want = np.asarray(m.report["timing"]["waypoint_times_s"])
    assert np.max(np.abs(rp.times[rp.times.size - want.size:] - want)) < 0.01
