"""The space-time index, large fleets (random, depot presets) and the per-vehicle fan-out (local, Dask)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _fleet import flat_fleet
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.fleet import fleet_from_dict, plan_fleet, prove_separation
from pcaoa.uav.fleet.index import candidate_pairs
from pcaoa.uav.fleet.jobs import vehicle_seeds
from pcaoa.uav.fleet.presets import depot_fleet_doc, random_fleet_scenario
from pcaoa.uav.fleet.separation import find_conflicts
from pcaoa.uav.fleet.trajectory import Trajectory


def _straight_fleet(seed: int, n: int, size: float = 60.0) -> list[Trajectory]:
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        a, b = rng.uniform(0, size, 3), rng.uniform(0, size, 3)
        path = np.linspace(a, b, 7)
        out.append(Trajectory.at_cruise(f"v{k}", path, float(rng.uniform(5, 10)), float(rng.uniform(0, 3))))
    return out


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 30))
def test_the_index_finds_the_same_conflicts_and_proofs_as_every_pair(seed: int, n: int) -> None:
    trs = _straight_fleet(seed, n)
    sep = 3.0
    assert find_conflicts(trs, sep, index=True) == find_conflicts(trs, sep, index=False)
    full, fast = prove_separation(trs, sep, index=False), prove_separation(trs, sep, index=True)
    assert full.proven == fast.proven
    assert fast.n_pairs == n * (n - 1) // 2 and len(fast.pairs) <= fast.n_pairs
    # every pair the index clears is at least 2 x separation apart by the full proof
    listed = {(p.a, p.b) for p in fast.pairs}
    for p in full.pairs:
        if (p.a, p.b) not in listed:
            assert p.lower_bound >= 2 * sep - 1e-9
    assert min(full.min_separation, 2 * sep) == pytest.approx(min(fast.min_separation, 2 * sep), rel=1e-9)


def test_the_index_keeps_a_pair_that_meets_and_clears_a_far_one() -> None:
    a = Trajectory.at_cruise("a", np.linspace([0, 0, 10], [100, 0, 10], 5), 10.0)
    b = Trajectory.at_cruise("b", np.linspace([100, 1, 10], [0, 1, 10], 5), 10.0)  # head-on with a
    c = Trajectory.at_cruise("c", np.linspace([0, 80, 10], [100, 80, 10], 5), 10.0)  # 80 away from both
    pairs, cleared = candidate_pairs([a, b, c], 6.0)
    assert pairs.tolist() == [[0, 1]] and cleared == 6.0


def test_large_random_and_depot_fleets_are_valid_documents() -> None:
    doc = random_fleet_scenario(3, 60, separation=3.0)
    fl = fleet_from_dict(doc)
    assert len(fl.vehicles) == 60 and doc["bounds"]["x"][1] == pytest.approx(100 * np.sqrt(3))
    dep = fleet_from_dict(depot_fleet_doc(50))
    starts = np.array([v.start[:2] for v in dep.vehicles])
    # three depots: every start is within a pad of one of three sites
    sites = {v.id.split("-")[0] for v in dep.vehicles}
    assert sites == {"d1", "d2", "d3"} and np.ptp(starts[0::3], axis=0).max() < 6 * 1.5 * 3.0
    with pytest.raises(Exception, match="2 to"):
        random_fleet_scenario(1, 1)


def test_vehicle_seeds_are_spawned_and_do_not_depend_on_the_count_of_others() -> None:
    a, b = vehicle_seeds(7, 3), vehicle_seeds(7, 5)
    assert a == b[:3] and len(set(b)) == 5 and vehicle_seeds(None, 2) == [None, None]


CROSS4 = [{"id": "a", "start": [2, 20, 10], "goal": [38, 20, 10]},
          {"id": "b", "start": [20, 2, 10], "goal": [20, 38, 10], "departure_s": 0.2},
          {"id": "c", "start": [2, 30, 12], "goal": [38, 8, 12]},
          {"id": "d", "start": [38, 34, 8], "goal": [4, 4, 8]}]


def _fleet_section(fp) -> str:
    d = fp.to_dict()
    return json.dumps({k: d[k] for k in ("fleet", "pairs", "total_length", "lower_bound_total", "makespan_s")})


def _dask_equals_local(processes: bool) -> None:
    distributed = pytest.importorskip("distributed")
    fl = fleet_from_dict(flat_fleet(CROSS4, separation=3.0))
    local = plan_fleet(fl, seed=5)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=processes, protocol="tcp://",
                                  host="127.0.0.1", dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster, timeout=60) as client:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        assert len(client.scheduler_info()["workers"]) == 2
        remote = plan_fleet(fl, seed=5, dask_scheduler=cluster.scheduler_address)
    assert _fleet_section(remote) == _fleet_section(local)


def test_a_dask_run_equals_a_local_run_bit_for_bit() -> None:
    """A scheduler and two workers on loopback TCP (worker threads: quick), closed by the context managers."""
    _dask_equals_local(processes=False)


@pytest.mark.slow
def test_a_dask_run_on_worker_processes_equals_a_local_run_bit_for_bit() -> None:
    """The same with two worker processes (about 30 s on a loaded 2-core machine)."""
    _dask_equals_local(processes=True)


@pytest.mark.slow
def test_local_worker_processes_give_the_same_fleet() -> None:
    fl = fleet_from_dict(flat_fleet(CROSS4, separation=3.0))
    assert _fleet_section(plan_fleet(fl, seed=2, workers=2)) == _fleet_section(plan_fleet(fl, seed=2))


def test_the_capped_closest_pair_series_matches_the_full_one_below_the_cap() -> None:
    from pcaoa.uav.fleet.separation import closest_pair_series

    trs = _straight_fleet(11, 25)
    t, full, _ = closest_pair_series(trs, 400)
    t2, capped, _ = closest_pair_series(trs, 400, cap=8.0)
    assert np.array_equal(t, t2)
    below = full < 8.0
    assert below.any() and np.allclose(capped[below], full[below])
    assert np.all(capped[~below] >= full[~below])  # farther than the cap: not measured (inf) or the same pair


def test_progress_lines_go_to_stderr_when_it_is_not_a_terminal(tmp_path, capsys) -> None:
    from pcaoa.cli import main

    f = tmp_path / "cross.json"
    f.write_text(json.dumps(flat_fleet(CROSS4[:2], separation=3.0)))
    assert main(["plan", "--scenario", str(f), "--out", str(tmp_path / "o"), "--no-plots"]) == 0
    err = capsys.readouterr().err
    assert "planned 2/2 vehicles" in err and "deconfliction" in err and "proving separation" in err


def test_missions_built_on_dask_equal_the_local_ones(tmp_path) -> None:
    distributed = pytest.importorskip("distributed")
    from pcaoa.uav.export.fleet import export_fleet

    fp = plan_fleet(fleet_from_dict(flat_fleet(CROSS4[:2], separation=3.0)), bounds="lb0")
    local = export_fleet(fp, tmp_path / "a", "wpl", origin="46.5,7.25,1200")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp://",
                                  host="127.0.0.1", dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster, timeout=60) as client:
        remote = export_fleet(fp, tmp_path / "b", "wpl", origin="46.5,7.25,1200", client=client)
    assert [f.name for f in remote.files] == [f.name for f in local.files]
    for f in local.files:
        assert (tmp_path / "b" / f.name).read_text() == f.read_text()


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 40))
def test_the_slab_restricted_search_finds_the_same_conflicts_as_the_whole_grid(seed: int, n: int) -> None:
    from pcaoa.uav.fleet.index import SlabIndex
    from pcaoa.uav.fleet.separation import conflicts_near, grid_step

    trs = _straight_fleet(seed, n, size=30.0)
    sep, margin = 3.0, 0.05
    dt = grid_step(trs, sep, margin)
    lo, hi = min(t.t_dep for t in trs), max(t.t_arr for t in trs)
    grid = np.linspace(lo, hi, int(np.ceil((hi - lo) / dt)) + 2)
    idx = SlabIndex(grid, 20, (1 + margin) * sep, max(t.cruise_speed for t in trs))
    for i in range(n):
        full = find_conflicts(trs, sep, margin=margin, only=i, grid=grid, index=False)
        assert conflicts_near(trs, i, idx, (1 + margin) * sep) == full
        # every vehicle in conflict with i is among those the index finds near it
        assert {c.b if c.a == i else c.a for c in full} <= set(idx.near(i, trs[i], n).tolist())
