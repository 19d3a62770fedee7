"""The chain-of-planes lower bound (pcaoa.uav.planners.reference.chain)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _uav_reference_support import Threat, hill_scenario, random_analytic_scenario, random_scenario
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.planners.reference import compute_reference
from pcaoa.uav.planners.reference.bound import (
    _plane,
    _sample_values,
    pair_lower_bound,
    pair_min_estimate,
    plane_lower_bound,
    planes_ordered,
)
from pcaoa.uav.planners.reference.chain import chain_lower_bound, grow_chain, separates


def _cylinder_scenario(r: float = 8.0):
    """Flat ground, start and goal at the same altitude, an impassable cylinder (top above the box) between.

    The shortest path stays at that altitude (lower is not allowed, higher costs) and goes around
    the disc: two tangents and an arc, ``2 sqrt(a^2 - r^2) + r (pi - 2 acos(r / a))`` with ``a`` the
    distance from the centre to the start and to the goal.
    """
    sc = hill_scenario(peaks=(), threats=(Threat(20.0, 20.0, r, 45.0),))
    S, G = np.array([8.0, 20.0, 5.0]), np.array([32.0, 20.0, 5.0])
    sc = type(sc)(sc.name + "-cyl", sc.bounds, S, G, sc.terrain, 0.0, sc.threats)
    a = 12.0
    exact = 2 * math.sqrt(a * a - r * r) + r * (math.pi - 2 * math.acos(r / a))
    return sc, exact


@settings(max_examples=12, deadline=None)
@given(t=st.floats(0.1, 0.9), theta=st.floats(-1.0, 1.0), seed=st.integers(0, 10), analytic=st.booleans())
def test_one_plane_chain_is_below_the_finely_sampled_plane_minimum(t, theta, seed, analytic):
    sc = random_analytic_scenario(seed) if analytic else random_scenario(seed)
    plane = _plane(sc, t, theta)
    lo, up, _ = chain_lower_bound(sc, [plane], w0=1.0, h0=1.0, max_levels=12)
    c, v = np.asarray(plane.point), np.asarray(plane.direction)
    s = np.linspace(-80, 80, 200_001)
    inside = np.all((c + s[:, None] * v >= 0) & (c + s[:, None] * v <= 40), axis=1)
    fine = float(_sample_values(sc, c, v, s[inside]).min())
    assert lo <= fine + 1e-9 <= up + 1e-6
    # the one-plane branch and bound brackets the same minimum
    lo1, up1 = plane_lower_bound(sc, plane, h0=0.5, max_levels=6)
    assert lo <= up1 + 1e-9 and lo1 <= up + 1e-9


@settings(max_examples=8, deadline=None)
@given(t1=st.floats(0.1, 0.45), t2=st.floats(0.55, 0.9), th1=st.floats(-0.5, 0.5), th2=st.floats(-0.5, 0.5),
       seed=st.integers(0, 10))
def test_two_plane_chain_agrees_with_the_pair_bound(t1, t2, th1, th2, seed):
    sc = random_analytic_scenario(seed)
    p1, p2 = _plane(sc, t1, th1), _plane(sc, t2, th2)
    if not planes_ordered(sc, p1, p2):
        with pytest.raises(ValueError, match="not ordered"):
            chain_lower_bound(sc, [p1, p2])
        return
    lo, up, _ = chain_lower_bound(sc, [p1, p2], w0=1.0, h0=1.0, max_levels=16, max_states=20_000)
    assert lo <= pair_min_estimate(sc, p1, p2, 0.1) + 1e-9
    plo, pup = pair_lower_bound(sc, p1, p2, h0=1.0, max_levels=8, max_pairs=100_000)
    assert lo <= pup + 1e-9 and plo <= up + 1e-9


def test_chain_around_a_cylinder_is_valid_and_tight():
    """A hand-computed optimum: the chain's bound never exceeds it and, grown, comes within 1 %."""
    sc, exact = _cylinder_scenario()
    one_lo, _, _ = chain_lower_bound(sc, [_plane(sc, 0.5, 0.0)], w0=0.5, h0=0.5, max_levels=20)
    chain, est = grow_chain(sc, [], upper=exact, n_add=4, n_t=13, n_theta=5)
    assert len(chain) >= 3 and all(separates(sc, p) for p in chain)
    lo, up, info = chain_lower_bound(sc, chain, upper=exact, w0=1.0, h0=1.0, tol=1e-3, max_levels=24,
                                     max_states=6_000)
    assert lo <= exact + 1e-9
    assert lo > one_lo + 0.5  # more planes see more of the detour than one plane across the middle
    assert lo >= 0.99 * exact, (lo, exact, info)


def test_a_plane_without_feasible_points_gives_an_infinite_bound():
    """A wall of terrain higher than the box across the whole width: no chain exists."""
    sc = hill_scenario(peaks=tuple((20.0, y, 200.0, 2.0) for y in np.linspace(-4, 44, 25)))
    wall = type(_plane(sc, 0.5, 0.0))((20.0, 20.0), (0.0, 1.0))  # along the wall's crest
    assert separates(sc, wall)
    lo, up, _ = chain_lower_bound(sc, [wall], w0=1.0, h0=1.0, max_levels=16, max_states=500_000)
    assert lo == math.inf and up == math.inf


def test_planes_that_do_not_separate_are_refused():
    sc = hill_scenario()
    p = _plane(sc, 0.5, 0.0)
    far = type(p)((100.0, 100.0), p.direction)  # a parallel line outside the box, S and G on one side
    assert not separates(sc, far)
    with pytest.raises(ValueError, match="separate"):
        chain_lower_bound(sc, [p, far])


def test_reference_uses_the_chain_when_the_pair_leaves_a_loose_bracket():
    sc, exact = _cylinder_scenario()
    fast = {"maxfev": 600, "max_vertices": 5, "n_routes": 2, "n_planes": 40}
    off = compute_reference(sc, use_cache=False, chain=0, **fast)
    on = compute_reference(sc, use_cache=False, chain=2, **fast)
    assert off.ub == pytest.approx(on.ub) and on.ub >= exact - 1e-6
    assert off.bracket > 0.005  # the pair leaves the bracket open around the disc
    assert on.info["lb1"]["kind"] == "chain" and on.info["lb1"]["chain"]["n_planes"] >= 3
    assert off.lb1 + 0.1 < on.lb1 <= exact + 1e-9
    assert "chain" not in off.info["lb1"]
