"""Vehicle limits honoured, not only penalised (issue 14, item 2): the reference ``ub`` and ``corridor``."""

from __future__ import annotations

import numpy as np
import pytest

import pcaoa.uav.planners.corridor  # noqa: F401  (registers the corridor planner)
from pcaoa.uav.fillet import fillet_track, track_turn_radius
from pcaoa.uav.planner import plan
from pcaoa.uav.planners.reference import compute_reference
from pcaoa.uav.random_scenarios import random_scenario
from pcaoa.uav.safety.limits import prove_limits
from pcaoa.uav.scenario import scenario_from_dict
from pcaoa.uav.spline import smooth

CLIMB, RADIUS = 60.0, 15.0


def _limited(seed: int) -> object:
    doc = random_scenario(seed, peaks=6, clearance=1.0)
    doc["agl_max"] = 40.0
    doc["vehicle"] = {"max_climb_deg": CLIMB, "max_descent_deg": CLIMB, "min_turn_radius": RADIUS}
    return scenario_from_dict(doc)


def _dense_limits(p: np.ndarray) -> tuple[float, float, float]:
    """Steepest climb, steepest descent (degrees) and smallest three-point turn radius of dense samples."""
    d = np.diff(p, axis=0)
    h = np.hypot(d[:, 0], d[:, 1])
    ang = np.degrees(np.arctan2(d[:, 2], h))
    a, b, c = p[:-2, :2], p[1:-1, :2], p[2:, :2]
    ab, bc, ca = (np.linalg.norm(b - a, axis=1), np.linalg.norm(c - b, axis=1), np.linalg.norm(a - c, axis=1))
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        circum = np.where(cross > 1e-15, ab * bc * ca / (2 * cross), np.inf)  # circumradius of three samples
    return float(ang.max()), float(-ang.min()), float(circum.min())


@pytest.mark.parametrize("seed", [6, pytest.param(1, marks=pytest.mark.slow)])  # about 9 s each
def test_reference_ub_and_corridor_honour_every_vehicle_limit(seed, tmp_path):
    sc = _limited(seed)
    ref = compute_reference(sc, cache_dir=tmp_path, n_planes=30, two_planes=False)
    assert ref.feasible and np.isfinite(ref.ub) and "ignored_terms" not in ref.info
    up, down, _ = _dense_limits(np.asarray(ref.path))
    assert up <= CLIMB + 1e-9 and down <= CLIMB + 1e-9
    r_min, turn = track_turn_radius(ref.path)  # the polyline's corners are sampled fillets
    assert r_min >= RADIUS and turn < 1.0
    cor = plan(sc, "corridor", seed=1)
    assert cor.feasible and cor.certification.limits["proven"]
    curve = smooth(np.asarray(cor.control_points), sc.start, sc.goal, ds=0.01)  # the curve itself, densely
    up, down, radius = _dense_limits(curve)
    assert up <= CLIMB and down <= CLIMB and radius >= RADIUS * (1 - 1e-3)
    assert ref.lb1 <= cor.length and ref.lb1 <= ref.ub


def test_an_unproven_limit_makes_the_curve_infeasible():
    sc = scenario_from_dict(random_scenario(3, peaks=1) | {"vehicle": {"min_turn_radius": 40.0}})
    zig = np.array([[80, 5, 95.0], [5, 80, 95.0], [95, 60, 95.0]])
    from pcaoa.uav.safety.constraints import certify

    cert = certify(sc, smooth(zig, sc.start, sc.goal, ds=0.05), control_points=zig, kind="bspline")
    assert not cert.feasible and "turn radius" in cert.reason


def test_bisection_tightens_the_limit_bound():
    sc = _limited(1)
    ctrl = np.array([[30.0, 10.0, 60.0], [50.0, 40.0, 62.0], [70.0, 50.0, 64.0]])
    coarse = prove_limits(sc, ctrl, max_split=0)
    fine = prove_limits(sc, ctrl)
    assert fine["min_turn_radius"] >= coarse["min_turn_radius"]
    assert fine["max_climb_deg"] <= coarse["max_climb_deg"] + 1e-12
    _, _, radius = _dense_limits(smooth(ctrl, sc.start, sc.goal, ds=0.01))
    assert fine["min_turn_radius"] <= radius * (1 + 1e-3)  # still a lower bound


def test_fillet_rounds_a_corner_to_the_radius():
    corner = np.array([[0.0, 0.0, 0.0], [50.0, 0.0, 10.0], [50.0, 50.0, 20.0], [100.0, 60.0, 0.0]])
    track, smallest = fillet_track(corner, 10.0, step=0.5)
    r, turn = track_turn_radius(track)
    assert smallest == pytest.approx(10.0) and r >= 10.0 * (1 - 1e-3) and turn < 3.0
    assert np.allclose(track[0], corner[0]) and np.allclose(track[-1], corner[-1])
    crowded = np.array([[0.0, 0, 0], [50, 0, 0], [51, 1, 0], [52, 0, 0], [100, 0, 0]])  # corners 1.4 apart
    t2, smallest2 = fillet_track(crowded, 10.0, step=0.5)
    assert smallest2 >= 10.0 * (1 - 1e-9)  # merged, not shrunk
