"""Regressions on narrow features (issue 22): walls of threat cylinders with offset gaps, a narrow saddle."""

from __future__ import annotations

import numpy as np
import pytest
from narrow_features import GENERATORS, saddle, threat_walls

from pcaoa.uav.planner import plan
from pcaoa.uav.safety.validity import validity_of
from pcaoa.uav.scenario import Scenario, scenario_from_dict


def _gap_path(doc: dict) -> np.ndarray:
    """A hand-made polyline through the gaps: straight across each wall on its gap's centre line."""
    thr = doc["threats"]
    walls = sorted({t["x"] for t in thr})
    r = thr[0]["radius"]
    pts = [doc["start"]]
    for x in walls:
        ys = sorted(t["y"] for t in thr if t["x"] == x)
        gaps = [(b - a, 0.5 * (a + b)) for a, b in zip(ys[:-1], ys[1:], strict=True)]
        centre = max(gaps)[1]  # the widest spacing of centres is the gap
        pts += [[x - r - 0.5, centre, 20.0], [x + r + 0.5, centre, 20.0]]
    return np.array(pts + [doc["goal"]], dtype=float)


@pytest.mark.parametrize("seed", [0, pytest.param(1, marks=pytest.mark.slow)])
def test_walls_of_threats_with_offset_gaps_are_crossed_and_proven(seed):
    doc = threat_walls(seed)
    sc = scenario_from_dict(doc)
    hand = _gap_path(doc)
    proof = validity_of(sc).prove_polyline(hand)
    assert proof.status == "proven"  # a feasible path exists (the case: corridor said infeasible)
    p = plan(sc)
    assert p.feasible and p.certification.proven, p.certification.reason
    assert p.length <= np.linalg.norm(np.diff(hand, axis=0), axis=1).sum()  # no longer than the hand-made one


@pytest.mark.parametrize("seed", [0, 1])
def test_a_narrow_saddle_is_flown_through(seed):
    doc = saddle(seed)
    sc = scenario_from_dict(doc)
    p = plan(sc)
    assert p.feasible and p.certification.proven, p.certification.reason
    at = doc["terrain"]["peaks"][-1]
    # the ridge is above the box top everywhere but in the saddle, 3 wide: the path crosses x = 50 there
    path = np.asarray(p.path)
    k = int(np.argmin(np.abs(path[:, 0] - 50.0)))
    assert abs(path[k, 1] - at["y"]) < 1.5 + 1e-6
    # every path crosses the plane x = 50 at some point (50, y, z) with z above the floor there and below the
    # box top: |S - p| + |p - G| minimised over y is a lower bound (the cut bound lb1 of one plane), sampled
    # every 5e-4 in y; its slope in y is below 2 sqrt(1 + 34.3^2) (the peaks' steepest flank), hence the
    # 0.02 of slack
    S, G = np.asarray(doc["start"]), np.asarray(doc["goal"])
    y = np.linspace(0.0, 100.0, 200001)
    z = np.asarray(sc.terrain.height(np.full_like(y, 50.0), y), dtype=float) + sc.clearance
    P = np.column_stack([np.full_like(y, 50.0), y, z])[z <= sc.bounds[2, 1]]
    lower = float(np.min(np.linalg.norm(P - S, axis=1) + np.linalg.norm(G - P, axis=1))) - 0.02
    # measured 0.33 % (seed 0) and 0.48 % (seed 1) above this bound, the reference's ub 0.47 % and 0.44 %
    # above it (issue 22: within 0.5 % of ub); they were 5.9 % and 10.8 % above it before the re-profiled tracks
    assert lower <= p.length <= 1.01 * lower


def test_every_generator_makes_a_valid_scenario():
    for name, gen in GENERATORS.items():
        sc = gen(3)
        sc = sc if isinstance(sc, Scenario) else scenario_from_dict(sc)
        assert sc.name.startswith(name.replace("_", "-")), name
        v = validity_of(sc)
        assert v.margins(np.vstack([sc.start, sc.goal])).min() >= 0.0
