"""Constraints, cost and the dense certification."""

import numpy as np
import pytest

from pcaoa.uav.presets import preset_doc
from pcaoa.uav.problem import UAVProblem
from pcaoa.uav.safety.constraints import certify, resample
from pcaoa.uav.scenario import get_preset, scenario_from_dict
from pcaoa.uav.spline import smooth


def flat_doc(**changes):
    d = preset_doc("paper")
    d["terrain"]["base"] = {k: 0.0 for k in "abcdefg"}  # M1 = sin(y) only (b = 0)
    d["terrain"]["peaks"] = []
    d["start"], d["goal"] = [0, 50, 2], [100, 50, 2]
    d.update(changes)
    return d


def test_path_through_a_mountain_is_infeasible_and_lifted_is_feasible():
    sc = get_preset("paper")
    p = UAVProblem(sc)
    # through the 95-high peak at (56, 32): low control points across it
    ctrl = np.array([[20, 12, 10], [40, 24, 10], [56, 32, 10], [75, 55, 30], [90, 85, 60]], dtype=float)
    low = p.certify(ctrl.ravel())
    assert not low.feasible and low.min_clearance < 0 and low.terms["terrain"] > 0
    assert p.details(ctrl.ravel())["violation"][0] > 0
    lifted = ctrl.copy()
    lifted[:, 2] = 100.0
    high = p.certify(lifted.ravel())
    assert high.feasible and high.min_clearance > 0 and high.terms["terrain"] == 0
    d = p.details(lifted.ravel())
    assert d["violation"][0] == 0 and d["cost"][0] == pytest.approx(d["length"][0])


def test_dense_certification_catches_what_coarse_sampling_misses():
    sc0 = scenario_from_dict(flat_doc())
    ctrl = np.linspace(sc0.start, sc0.goal, 7)[1:-1]
    coarse = smooth(ctrl, sc0.start, sc0.goal, ds=0.5)
    # a very narrow, tall spike exactly between two coarse samples
    mid = 0.5 * (coarse[60] + coarse[61])
    d = flat_doc()
    d["terrain"]["peaks"] = [{"x": float(mid[0]), "y": float(mid[1]), "height": 10.0, "sx": 0.04, "sy": 0.04}]
    sc = scenario_from_dict(d)
    p = UAVProblem(sc, margin=0.0)
    assert p.details(ctrl.ravel())["violation"][0] == 0.0  # the ds = 0.5 samples miss the spike
    cert = p.certify(ctrl.ravel())
    assert not cert.feasible and cert.min_clearance < -5
    assert abs(cert.worst[0] - mid[0]) < 0.05


def test_threat_climb_and_turn_terms():
    d = flat_doc(threats=[{"x": 50, "y": 50, "radius": 5, "top": 20}],
                 limits={"max_climb_deg": 10, "max_turn_deg": 30})
    sc = scenario_from_dict(d)
    p = UAVProblem(sc)
    assert p.cost.w["threat"] == 1 and p.cost.w["climb"] == 1 and p.cost.w["turn"] == 1
    straight = np.linspace(sc.start, sc.goal, 7)[1:-1]
    det = p.details(straight.ravel())
    assert det["threat"][0] > 0 and det["climb"][0] == 0 and det["turn"][0] == 0
    over = straight.copy()
    over[:, 2] = [5, 40, 40, 40, 5]  # climbs steeply over the threat
    det = p.details(over.ravel())
    assert det["threat"][0] == 0 and det["climb"][0] > 0
    zig = straight.copy()
    zig[:, 1] = [50, 70, 30, 70, 50]
    assert p.details(zig.ravel())["turn"][0] > 0
    assert not p.certify(zig.ravel()).feasible
    # without threats / limits those terms are off
    assert UAVProblem(scenario_from_dict(flat_doc())).cost.w["threat"] == 0


def test_out_of_box_is_a_violation():
    sc = scenario_from_dict(flat_doc())
    path = np.array([[0, 50, 2], [50, 120, 50], [100, 50, 2]], dtype=float)
    cert = certify(sc, path)
    assert not cert.feasible and cert.terms["box"] > 0
    p = UAVProblem(sc, kind="interp")
    ctrl = np.array([[20, 99, 50], [40, 0.5, 50], [60, 99, 50], [80, 0.5, 50], [90, 99, 50]])
    assert p.details(ctrl.ravel())["box"][0] > 0  # the interpolating spline overshoots


def test_resample_spacing():
    P = np.array([[0, 0, 0], [1, 0, 0], [1, 3, 0]], dtype=float)
    R = resample(P, 0.05)
    assert np.linalg.norm(np.diff(R, axis=0), axis=1).max() <= 0.05 + 1e-12
    assert np.allclose(R[0], P[0]) and np.allclose(R[-1], P[-1])


def test_problem_bounds_and_cost_shape():
    p = UAVProblem("paper", n_control=4)
    assert p.dim == 12 and p.lower.tolist() == [0.0] * 12 and p.upper.tolist() == [100.0] * 12
    X = np.random.default_rng(0).uniform(0, 100, (33, 12))
    y = p(X)
    assert y.shape == (33,) and np.all(np.isfinite(y))
    # batched result equals one-by-one evaluation up to the (finer, shared) sampling grid
    one = np.array([p(x) for x in X[:5]])
    assert np.allclose(one, y[:5], rtol=2e-3)


def test_clearance_lower_bound_is_valid():
    sc = get_preset("paper")
    rng = np.random.default_rng(4)
    for _ in range(5):
        ctrl = rng.uniform(0, 100, (5, 3))
        path = smooth(ctrl, sc.start, sc.goal, ds=0.5)
        cert = certify(sc, path, 0.05)
        fine = resample(path, 0.002)
        true_min = float(np.min(fine[:, 2] - sc.terrain.height(fine[:, 0], fine[:, 1])))
        assert cert.clearance_lower_bound <= true_min + 1e-9
        assert true_min <= cert.min_clearance + 1e-9
