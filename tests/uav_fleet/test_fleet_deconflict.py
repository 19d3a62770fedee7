"""Deconfliction on fixed trajectories (no planner): what it claims is checked independently."""

from __future__ import annotations

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from pcaoa.uav.fleet.deconflict import DeconflictionLimits, deconflict
from pcaoa.uav.fleet.separation import prove_separation
from pcaoa.uav.fleet.trajectory import Trajectory


def _fleet(pts: list[float], n: int) -> list[Trajectory]:
    p = np.asarray(pts, dtype=float).reshape(n, 2, 3)
    p[:, :, 2] = 10.0 + p[:, :, 2] / 4  # altitudes 5-15 in a 0-20 high box
    return [Trajectory.at_cruise(f"v{k}", np.linspace(p[k, 0], p[k, 1], 30), 10.0) for k in range(n)]


def _dense_min(trs: list[Trajectory]) -> float:
    best = np.inf
    for i in range(len(trs)):
        for j in range(i + 1, len(trs)):
            a, b = trs[i], trs[j]
            lo, hi = max(a.t_dep, b.t_dep), min(a.t_arr, b.t_arr)
            if lo <= hi:
                t = np.linspace(lo, hi, 4001)
                best = min(best, float(np.linalg.norm(a.position(t) - b.position(t), axis=1).min()))
    return best


@settings(max_examples=12, deadline=None)
@given(st.lists(st.floats(0, 20), min_size=18, max_size=18), st.sampled_from(["prioritized", "negotiate"]))
@example([0, 10, 0, 20, 10, 0, 20, 10.5, 0, 0, 10.5, 0, 10, 0, 0, 10, 20, 0], "negotiate")  # head-on + crossing
@example([0, 10, 0, 20, 10, 0, 20, 10.5, 0, 0, 10.5, 0, 10, 0, 0, 10, 20, 0], "prioritized")
def test_a_conflict_free_result_is_proven_and_really_separated(pts: list[float], method: str) -> None:
    trs = _fleet(pts, 3)
    if min(np.linalg.norm(t.path[-1] - t.path[0]) for t in trs) < 3:
        return
    res = deconflict(trs, 2.0, method=method, rng=0, max_rounds=30, max_orders=2)
    proof = prove_separation(res.trajectories, 2.0)
    conflicted = bool(deconflict(trs, 2.0, method="none").conflicts_left)
    if conflicted and pts[0] == 0 and pts[1] == 10:  # the explicit examples are resolved
        assert not res.conflicts_left
    if not res.conflicts_left:  # no conflict on the grid: the proof must agree, and dense sampling too
        assert proof.proven
        assert _dense_min(res.trajectories) >= 2.0 - 1e-9
    for tr, base in zip(res.trajectories, trs, strict=True):  # within the default limits
        assert tr.speeds.min() >= 0.6 * tr.cruise_speed - 1e-9
        moved = tr.path - base.path
        assert np.abs(moved[:, 2]).max() <= 2.5 * 2.0 + 1e-9
        assert np.array_equal(tr.path[[0, -1]], base.path[[0, -1]])


def test_limits_forbidding_every_change_leave_the_conflict() -> None:
    a = Trajectory.at_cruise("a", np.linspace([0, 0, 10], [40, 0, 10], 30), 10.0)
    b = Trajectory.at_cruise("b", np.linspace([40, 0.5, 10], [0, 0.5, 10], 30), 10.0)
    lim = DeconflictionLimits(min_speed_ratio=1.0, max_offset=0.0, max_delay_s=0.0)
    res = deconflict([a, b], 2.0, limits=lim)
    assert res.conflicts_left and (res.conflicts_left[0].a, res.conflicts_left[0].b) == (0, 1)
    for t, s in zip(res.trajectories, [a, b], strict=True):
        assert np.array_equal(t.path, s.path) and t.t_dep == s.t_dep


def test_a_fleet_deconflicted_with_the_index_and_incremental_searches_is_proven_when_nothing_is_left() -> None:
    """30 vehicles (above the index's threshold): after each round only the moved vehicles are searched again."""
    from pcaoa.uav.fleet.separation import INDEX_FROM, find_conflicts

    rng = np.random.default_rng(4)
    trs = []
    for k in range(30):
        a, b = rng.uniform(0, 80, 3), rng.uniform(0, 80, 3)
        a[2], b[2] = 10 + a[2] / 16, 10 + b[2] / 16
        trs.append(Trajectory.at_cruise(f"v{k}", np.linspace(a, b, 25), 10.0, float(rng.uniform(0, 2))))
    assert len(trs) > INDEX_FROM and find_conflicts(trs, 2.0)  # there is something to resolve
    res = deconflict(trs, 2.0, rng=0, max_rounds=40)
    assert not res.conflicts_left and res.moves
    assert not find_conflicts(res.trajectories, 2.0, index=False)  # the whole fleet searched again, every pair
    assert prove_separation(res.trajectories, 2.0, index=False).proven
    assert _dense_min(res.trajectories) >= 2.0 - 1e-9


def test_the_sweep_resolves_what_the_rounds_leave_by_later_departures_only() -> None:
    """With no negotiation round at all (``max_rounds=0``), the sweep alone must leave a proven fleet."""
    rng = np.random.default_rng(9)
    trs = []
    for k in range(24):
        a, b = rng.uniform(0, 60, 3), rng.uniform(0, 60, 3)
        a[2], b[2] = 10.0, 10.0 + rng.uniform(-1, 1)
        trs.append(Trajectory.at_cruise(f"v{k}", np.linspace(a, b, 20), 10.0))
    res = deconflict(trs, 2.0, rng=0, max_rounds=0)
    assert res.moves and all("(sweep)" in m["move"] for m in res.moves)
    assert not res.conflicts_left and prove_separation(res.trajectories, 2.0, index=False).proven
    for tr, base in zip(res.trajectories, trs, strict=True):
        assert np.array_equal(tr.path, base.path) and np.array_equal(tr.speeds, base.speeds) and tr.t_dep >= 0
    assert _dense_min(res.trajectories) >= 2.0 - 1e-9
