"""The validity model: the proof of SPEC §9.7 is sound (bounds below the true minimum) and catches
what sampling misses."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.safety.constraints import certify
from pcaoa.uav.safety.lift import lift_to_proof
from pcaoa.uav.safety.threats import DENSE_MAX, ThreatIndex
from pcaoa.uav.safety.validity import Validity
from pcaoa.uav.scenario import Scenario, Threat
from pcaoa.uav.spline import basis_at, control_net, smooth
from pcaoa.uav.world.dem import DEMTerrain
from pcaoa.uav.world.slopes import SlopeBound
from pcaoa.uav.world.terrain import AnalyticTerrain, Peak

FLAT = {"a": 0.0, "b": 0.0, "c": 0.0, "d": 1.0, "e": 0.0, "f": 1.0, "g": 0.0}  # T = sin(y) + peaks


def _scenario(terrain, threats=(), clearance=0.0, zmax=20.0):
    return Scenario(name="t", bounds=np.array([[0.0, 20.0], [0.0, 20.0], [0.0, zmax]]),
                    start=np.array([1.0, 1.0, 6.0]), goal=np.array([19.0, 19.0, 6.0]), terrain=terrain,
                    clearance=clearance, threats=tuple(threats))


def _spike_between_samples(ctrl, sc, spacing=0.05):
    """A needle peak halfway between two consecutive dense samples of the spline of ``ctrl``."""
    pts = smooth(ctrl, sc.start, sc.goal, ds=spacing)
    k = len(pts) // 2
    mid = 0.5 * (pts[k] + pts[k + 1])
    return mid


def test_a_curve_that_clears_every_sample_but_dips_between_two_is_not_feasible():
    ctrl = np.column_stack([np.linspace(4, 16, 5), np.linspace(4, 16, 5), np.full(5, 6.0)])
    base = _scenario(AnalyticTerrain(FLAT))
    mid = _spike_between_samples(ctrl, base)
    spike = Peak(float(mid[0]), float(mid[1]), 8.0, 0.004, 0.004)  # 8 high, invisible 0.025 away
    sc = _scenario(AnalyticTerrain(FLAT, [spike]))
    samples = smooth(ctrl, sc.start, sc.goal, ds=0.05)
    assert np.all(samples[:, 2] > sc.terrain.height(samples[:, 0], samples[:, 1]))  # every sample clears
    curve = certify(sc, samples, 0.05, control_points=ctrl, kind="bspline")
    assert not curve.feasible and curve.status == "violated"
    assert curve.clearance_lower_bound < 0 and "terrain" in curve.reason
    poly = certify(sc, samples, 0.05)  # the polyline of those samples dips too
    assert not poly.feasible
    lifted = lift_to_proof(sc, ctrl, kind="bspline", ds=0.5, spacing=0.05)
    assert lifted.proven, lifted.reason
    assert lifted.curve.clearance_lower_bound >= 0 and lifted.lift.max() > 1.0


def test_the_default_plan_ends_proven_feasible():
    from pcaoa.uav.planner import plan

    p = plan("paper", "pcaoa", seed=1)
    d = p.to_dict()
    assert p.feasible and p.certification.proven
    assert d["certification"]["clearance_lower_bound"] >= p.scenario.clearance
    assert d["certification"]["clearance_lower_bound"] <= d["certification"]["min_clearance"]


def _dense_min(v, pts):
    m = v.term_margins(pts)
    return {k: float(m[k].min()) for k in ("terrain", "threat", "box")}


def _random_ctrl(rng, n, lo=-2.0, hi=22.0):
    return np.column_stack([rng.uniform(lo, hi, n), rng.uniform(lo, hi, n), rng.uniform(-1.0, 12.0, n)])


def _random_threats(rng, m):
    return [Threat(float(rng.uniform(0, 20)), float(rng.uniform(0, 20)), float(rng.uniform(0.5, 3)),
                   float(rng.uniform(2, 15))) for _ in range(m)]


def _check_bounds(sc, ctrl, kind):
    v = Validity(sc)
    proof = v.prove_spline(ctrl, kind, spacing=0.5, max_evals=200_000)
    net = control_net(ctrl, sc.start, sc.goal)
    dense = basis_at(np.linspace(0, 1, 40_001), ctrl.shape[0], kind) @ net
    true = _dense_min(v, dense)
    for k, lb in proof.lower.items():
        assert lb <= true[k] + 1e-9, (k, lb, true[k])
    if proof.proven:
        assert min(true.values()) >= -1e-9
    return proof


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from(["bspline", "interp"]), st.integers(0, 6))
def test_proven_bounds_are_below_the_true_minimum_analytic(seed, kind, n_threats):
    rng = np.random.default_rng(seed)
    peaks = [Peak(float(rng.uniform(0, 20)), float(rng.uniform(0, 20)), float(rng.uniform(-3, 8)),
                  float(rng.uniform(0.5, 4)), float(rng.uniform(0.5, 4))) for _ in range(int(rng.integers(0, 6)))]
    base = {"a": float(rng.uniform(0, 1)), "b": 0.0, "c": float(rng.uniform(0, 1)), "d": 0.5, "e": 0.3,
            "f": 0.7, "g": float(rng.uniform(0, 1))}
    sc = _scenario(AnalyticTerrain(base, peaks, str(rng.choice(["sum", "max"]))), _random_threats(rng, n_threats),
                   clearance=float(rng.uniform(0, 1)))
    _check_bounds(sc, _random_ctrl(rng, int(rng.integers(1, 7))), kind)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_proven_bounds_are_below_the_true_minimum_dem(seed):
    rng = np.random.default_rng(seed)
    h = np.cumsum(rng.normal(0, 1.0, (9, 11)), axis=1) + rng.uniform(0, 3)
    sc = _scenario(DEMTerrain(h, dx=2.0, dy=2.5), _random_threats(rng, int(rng.integers(0, 3))))
    _check_bounds(sc, _random_ctrl(rng, int(rng.integers(1, 6))), "bspline")


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_segment_proofs_are_below_the_true_minimum(seed):
    rng = np.random.default_rng(seed)
    peaks = [Peak(float(rng.uniform(0, 20)), float(rng.uniform(0, 20)), float(rng.uniform(0, 8)), 2.0, 3.0)]
    sc = _scenario(AnalyticTerrain(FLAT, peaks), _random_threats(rng, 3))
    v = Validity(sc)
    a, b = _random_ctrl(rng, 6, 0, 20), _random_ctrl(rng, 6, 0, 20)
    proof = v.prove_segments(a, b, spacing=1.0)
    t = np.linspace(0, 1, 20_001)[:, None]
    for i in range(6):
        true = v.margins(a[i] + t * (b[i] - a[i]), box=True).min()
        assert proof.seg_lower[i] <= true + 1e-9
        if v.segment_ok(a[i], b[i]):  # the one-segment fast path is sound too
            assert true >= -1e-9
    ok = v.segments_ok(a, b)
    assert np.array_equal(ok, proof.seg_lower >= -1e-9) or np.all(ok <= (proof.seg_lower >= -1e-9))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.01, 6.0))
def test_dem_local_slope_bound_holds_in_the_disc(seed, radius):
    rng = np.random.default_rng(seed)
    t = DEMTerrain(rng.normal(0, 3, (12, 9)), dx=1.5, dy=1.0)
    c = rng.uniform(-1, 14, 2)
    L = float(SlopeBound(t)(c[0], c[1], radius))
    ang, rr = rng.uniform(0, 2 * np.pi, (2, 400)), radius * np.sqrt(rng.uniform(0, 1, (2, 400)))
    p = c + np.column_stack([rr[0] * np.cos(ang[0]), rr[0] * np.sin(ang[0])])
    q = c + np.column_stack([rr[1] * np.cos(ang[1]), rr[1] * np.sin(ang[1])])
    dh = np.abs(t.height(p[:, 0], p[:, 1]) - t.height(q[:, 0], q[:, 1]))
    assert np.all(dh <= L * np.linalg.norm(p - q, axis=1) + 1e-9)
    assert L <= t.slope_bound + 1e-12


def test_threat_index_tree_matches_brute_force():
    rng = np.random.default_rng(3)
    threats = _random_threats(rng, 4 * DENSE_MAX)
    idx = ThreatIndex(threats)
    assert idx._tree is not None
    P = rng.uniform(-2, 22, (500, 3))
    arr = idx.array
    d = np.hypot(P[:, 0:1] - arr[:, 0], P[:, 1:2] - arr[:, 1])
    brute = np.minimum(np.maximum(d - arr[:, 2], P[:, 2:3] - arr[:, 3]).min(axis=1), 1.5)
    assert np.allclose(idx.margin(P[:, 0], P[:, 1], P[:, 2], 1.5), brute)
    pen = np.maximum(np.minimum(arr[:, 2] - d, arr[:, 3] - P[:, 2:3]), 0).sum(axis=1)
    assert np.allclose(idx.penetration(P[:, 0], P[:, 1], P[:, 2]), pen)
    top = np.where(d < arr[:, 2] + 0.3, arr[:, 3], -np.inf).max(axis=1)
    assert np.array_equal(idx.raised_floor(P[:, 0], P[:, 1], 0.3), top)


def test_many_threats_cost_grows_with_the_threats_near_the_path():
    import time

    from pcaoa.uav.problem import UAVProblem

    rng = np.random.default_rng(0)
    far = [Threat(float(x), float(y), 0.5, 5.0) for x, y in rng.uniform(1000, 5000, (10_000, 2))]
    sc = Scenario(name="many", bounds=np.array([[0.0, 5000], [0.0, 5000], [0.0, 100]]),
                  start=np.array([1.0, 1.0, 50.0]), goal=np.array([99.0, 99.0, 50.0]),
                  terrain=AnalyticTerrain(FLAT), threats=tuple(far))
    prob = UAVProblem(sc)
    X = np.tile(np.linspace([10, 10, 50], [90, 90, 50], 5).ravel(), (30, 1)) + rng.normal(0, 1, (30, 15))
    prob(X)
    t0 = time.perf_counter()
    prob(X)
    assert time.perf_counter() - t0 < 0.5  # was 0.13 s per candidate evaluation with 10,000 threats


@pytest.mark.parametrize("preset", ["paper", "ridge", "pass", "dense"])
def test_presets_straight_line_is_not_proven(preset):
    from pcaoa.uav.scenario import get_preset

    sc = get_preset(preset)
    v = Validity(sc)
    proof = v.prove_polyline(np.vstack([sc.start, sc.goal]))
    assert not proof.proven and proof.reason


def test_altitude_band_is_proven_with_the_sign_reversed():
    from types import SimpleNamespace

    valley = Peak(10.25, 10.0, -6.0, 0.01, 0.01)  # a narrow pit between the samples of a flat leg
    sc = _scenario(AnalyticTerrain(FLAT, [valley]))
    band = SimpleNamespace(**{k: getattr(sc, k) for k in ("bounds", "start", "goal", "terrain", "clearance",
                                                          "threats")}, agl_max=4.0, alt_max=None)
    v = Validity(band)
    leg = np.array([[9.0, 10.0, 3.0], [11.0, 10.0, 3.0]])  # 2 above the flat part, 8 above the pit bottom
    proof = v.prove_polyline(leg, spacing=0.5)
    assert not proof.proven and proof.lower["agl"] < 0
    assert v.leg_margins(leg, 0.5).sampled[0] >= 0  # samples 0.5 apart miss the pit
    high = v.prove_polyline(leg + [0, 0, 1.5], spacing=0.5)  # 4.5 above the flat part: over the band
    assert high.status == "violated"
