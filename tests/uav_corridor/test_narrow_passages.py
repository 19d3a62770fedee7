"""Narrow passages (issue 22): re-profiled ground tracks, the track simplification, and what an infeasible plan says."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.planner import plan
from pcaoa.uav.planners.corridor.band import polyline_length
from pcaoa.uav.planners.corridor.reprofile import PROFILE_GAP, profiled_tracks, simplify_track
from pcaoa.uav.planners.corridor.search import find_corridors
from pcaoa.uav.safety.validity import validity_of
from pcaoa.uav.scenario import scenario_from_dict

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from narrow_features import saddle, threat_walls  # noqa: E402


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50)), min_size=2, max_size=30,
                unique=True),
       st.floats(0.01, 5.0))
def test_a_simplified_track_keeps_its_ends_and_stays_within_the_tolerance(points, tol):
    P = np.asarray(points, dtype=float)
    Q = simplify_track(P, tol)
    assert np.array_equal(Q[0], P[0]) and np.array_equal(Q[-1], P[-1])
    assert all(any(np.array_equal(q, p) for p in P) for q in Q)  # a subset of the vertices, in order
    # every vertex dropped between two kept ones is within tol of the line through them (the vertices are distinct)
    idx = [int(np.flatnonzero((P == q).all(axis=1))[0]) for q in Q]
    for i, j in zip(idx[:-1], idx[1:], strict=True):
        for m in range(i + 1, j):
            line = P[j] - P[i]
            n = float(np.hypot(*line))
            dist = abs((P[m, 0] - P[i, 0]) * line[1] - (P[m, 1] - P[i, 1]) * line[0]) / n if n else \
                float(np.linalg.norm(P[m] - P[i]))
            assert dist <= tol + 1e-9


def test_a_saddle_corridor_gets_a_shorter_profile_on_its_ground_track_above_the_floor():
    sc = scenario_from_dict(saddle(0))
    corridors, _ = find_corridors(sc, margin=0.02, threat_margin=0.245, normal_margin=0.15, max_corridors=3)
    out = profiled_tracks(sc, corridors, scale=1.0, lift=0.02, threat_margin=0.245)
    assert out, "the tightened corridor climbs the pass's walls: a re-profiled track is shorter"
    k, path, length = out[0]
    assert length == polyline_length(path) < (1.0 - PROFILE_GAP) * corridors[k].length
    assert np.allclose(path[0], sc.start) and np.allclose(path[-1], sc.goal)
    v = validity_of(sc)
    assert np.all(path[1:-1, 2] >= v.floor(path[1:-1, 0], path[1:-1, 1]) + 0.02 - 1e-9)  # its vertices above it


@pytest.mark.slow  # tests/benchmarks plans saddles 0 and 1 in the default run
def test_a_saddle_plan_takes_the_re_profiled_track_and_is_proven():
    p = plan(scenario_from_dict(saddle(3)), seed=1)
    assert p.feasible and p.certification.proven, p.certification.reason
    assert p.params["chosen"].endswith("p")  # fit or polyline of a re-profiled track
    # the reference's ub on this world is 102.378 (benchmarks/narrow_features.py): 5 % above it before
    assert p.length <= 1.005 * 102.378


def test_no_route_through_a_gap_narrower_than_the_finest_lattice_names_the_lattices_and_lb1():
    p = plan(scenario_from_dict(threat_walls(0, walls=1, gap=0.4)), seed=0)
    assert not p.feasible
    reason = p.extra["reason"]
    assert "lattices of horizontal spacing 4, 3, 2, 1 (the finest last)" in reason
    assert math.isfinite(p.params["lb1"]) and f"lb1 = {p.params['lb1']:.6g} is finite" in reason


def test_a_plan_no_candidate_of_which_proves_names_the_searches_that_ran():
    flat = {k: 0.0 for k in "abcdefg"}
    doc = {"version": 1, "name": "steep", "bounds": {"x": [0.0, 100.0], "y": [0.0, 100.0], "z": [0.0, 100.0]},
           "start": [10.0, 50.0, 5.0], "goal": [80.0, 50.0, 72.0], "clearance": 1.0,
           "terrain": {"kind": "analytic", "combine": "max", "base": flat,
                       "peaks": [{"x": 80.0, "y": 50.0, "height": 70.0, "sx": 12.0, "sy": 12.0}]},
           "vehicle": {"max_climb_deg": 20.0, "max_descent_deg": 20.0}}
    p = plan(scenario_from_dict(doc), seed=0)  # 67 up over 70 across: 44 degrees straight, so a detour or nothing
    assert not p.feasible
    assert "corridor searched the lattices of horizontal spacing 4, 3" in p.certification.reason
    assert "slope-limited lattice (spacing 4, vertical 2)" in p.certification.reason
