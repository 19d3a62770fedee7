"""The separation proof: rigorous, refuses conflicting trajectories, tight near the closest approach."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.fleet.separation import find_conflicts, prove_pair, prove_separation
from pcaoa.uav.fleet.trajectory import Trajectory


def _line(vid: str, a: list[float], b: list[float], v: float = 10.0, dep: float = 0.0, n: int = 20) -> Trajectory:
    return Trajectory.at_cruise(vid, np.linspace(a, b, n), v, dep)


def test_a_conflicting_pair_of_fixed_trajectories_is_refused() -> None:
    a = _line("a", [0, 0, 10], [40, 0, 10])
    b = _line("b", [40, 1, 10], [0, 1, 10])  # head-on, 1 apart sideways, separation 2
    p = prove_pair(a, b, 2.0)
    assert not p.proven and p.violated
    assert p.min_sampled < 2.0 and abs(p.t_min - 2.0) < 0.05  # they meet half-way, at t = 2 s
    proof = prove_separation([a, b], 2.0)
    assert not proof.proven and proof.failures()[0].a == "a"


def test_a_separated_pair_is_proven_with_a_tight_bound() -> None:
    a = _line("a", [0, 0, 10], [40, 0, 10])
    b = _line("b", [40, 3, 10], [0, 3, 10])  # closest approach exactly 3
    p = prove_pair(a, b, 2.0)
    assert p.proven and not p.violated
    assert 3.0 - 3e-3 <= p.lower_bound <= 3.0 + 1e-9


def test_vehicles_on_the_ground_do_not_count() -> None:
    a = _line("a", [0, 0, 10], [40, 0, 10])  # airborne 0 .. 4 s
    b = _line("b", [40, 0, 10], [0, 0, 10], dep=4.5)  # departs after a has landed
    p = prove_pair(a, b, 2.0)
    assert p.proven and p.lower_bound == float("inf")


def test_slower_segments_and_delays_move_the_closest_approach() -> None:
    a = _line("a", [0, 0, 10], [40, 0, 10])
    b = _line("b", [20, -20, 10], [20, 20, 10])  # crossing at (20, 0) at t = 2 s for both
    assert not prove_pair(a, b, 2.0).proven
    assert prove_pair(a, b.with_delay(1.0), 2.0).proven
    slow = b.with_slowdown(0, 10, 0.6, 0.6)  # first half at 6 instead of 10
    assert slow.t_arr > b.t_arr and prove_pair(a, slow, 2.0).proven


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-20, 20), min_size=12, max_size=12), st.floats(0, 2), st.floats(1, 5))
def test_the_bound_never_exceeds_the_true_minimum(c: list[float], dep: float, sep: float) -> None:
    a = _line("a", c[0:3], c[3:6], v=7.0)
    b = _line("b", c[6:9], c[9:12], v=5.0, dep=dep)
    p = prove_pair(a, b, sep)
    t = np.linspace(max(a.t_dep, b.t_dep), min(a.t_arr, b.t_arr), 20001)
    if t.size and t[0] <= t[-1]:
        true_min = float(np.linalg.norm(a.position(t) - b.position(t), axis=1).min())
        assert p.lower_bound <= true_min + 1e-9
        assert p.proven == (p.lower_bound >= sep)
        if true_min >= sep * 1.01:
            assert p.proven
        if true_min < sep * 0.99:
            assert not p.proven


def test_no_conflict_on_the_detection_grid_implies_a_proof() -> None:
    rng = np.random.default_rng(3)
    for _ in range(30):
        trs = [_line(str(k), *rng.uniform(0, 30, (2, 3)).tolist(), v=rng.uniform(3, 10), dep=rng.uniform(0, 2))
               for k in range(3)]
        if not find_conflicts(trs, 2.0):
            assert prove_separation(trs, 2.0).proven
