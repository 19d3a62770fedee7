"""Reference optimum, cut lower bound and gap (SPEC §9.5) on small duck-typed scenarios."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from _uav_reference_support import Threat, hill_scenario, random_analytic_scenario, random_scenario
from hypothesis import given, settings
from hypothesis import strategies as st

import pcaoa
from pcaoa.uav.planners.reference import attach_reference, compute_reference, scenario_key
from pcaoa.uav.planners.reference import compute as refmod
from pcaoa.uav.planners.reference.bound import CutPlane, _sample_values, cut_lower_bound, plane_lower_bound
from pcaoa.uav.planners.reference.hull import polyline_certificate, track_profile_path, upper_hull
from pcaoa.uav.safety.validity import validity_of

FAST = {"maxfev": 600, "max_vertices": 5, "n_routes": 2, "n_planes": 40}


def _length(path: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


@pytest.fixture(scope="module")
def hill_ref():
    return compute_reference(hill_scenario(), use_cache=False, **FAST)


def test_hill_bracket_is_ordered_tight_and_certified(hill_ref):
    r = hill_ref
    assert r.lb0 <= r.lb1 <= r.ub
    assert r.lb1 > r.lb0 + 0.5  # the hill blocks the straight line: the cut bound sees it
    assert r.feasible and r.certificate["dense_feasible"] and r.certificate["spacing"] <= 0.05
    assert r.bracket <= 0.003
    assert r.ub == pytest.approx(_length(r.path), rel=1e-12)
    np.testing.assert_allclose(r.path[0], hill_scenario().start)
    np.testing.assert_allclose(r.path[-1], hill_scenario().goal)


def test_clear_straight_line_closes_the_bracket():
    r = compute_reference(hill_scenario(2.0), use_cache=False)
    assert r.lb1 == pytest.approx(r.lb0, rel=1e-6) and r.ub == pytest.approx(r.lb0, rel=1e-6)
    assert r.feasible and len(r.path) == 2


def test_cut_bound_alone_equals_lb0_when_the_line_is_clear():
    sc = hill_scenario(2.0)
    lb1, _ = cut_lower_bound(sc, n_t=20, n_theta=5)
    assert lb1 == pytest.approx(float(np.linalg.norm(sc.goal - sc.start)), rel=1e-6)


@settings(max_examples=25, deadline=None)
@given(t=st.floats(0.05, 0.95), theta=st.floats(-1.2, 1.2), seed=st.integers(0, 10), analytic=st.booleans())
def test_plane_lower_bound_is_below_the_finely_sampled_plane_minimum(t, theta, seed, analytic):
    sc = random_analytic_scenario(seed) if analytic else random_scenario(seed)
    d = sc.goal[:2] - sc.start[:2]
    u = d / np.hypot(*d)
    v = math.cos(theta) * np.array([-u[1], u[0]]) + math.sin(theta) * u
    plane = CutPlane(tuple(sc.start[:2] + t * d), tuple(v))
    lo, up = plane_lower_bound(sc, plane, h0=0.5, max_levels=6)
    s = np.linspace(-80, 80, 400_001)
    xy = np.asarray(plane.point) + s[:, None] * v
    inside = np.all((xy >= 0) & (xy <= 40), axis=1)
    fine = float(_sample_values(sc, np.asarray(plane.point), v, s[inside]).min())
    assert lo <= fine + 1e-9
    assert lo <= up + 1e-9


@pytest.mark.parametrize("seed,analytic", [pytest.param(2, False, marks=pytest.mark.slow), (3, True),
                                           pytest.param(5, False, marks=pytest.mark.slow),
                                           pytest.param(7, False, marks=pytest.mark.slow),
                                           pytest.param(4, True, marks=pytest.mark.slow)])
def test_lower_bound_is_valid_against_independent_optimisers(seed, analytic):
    """No certified path found by pcaoa.minimize or by a local polish of ub is shorter than lb1."""
    from scipy.optimize import minimize as sp_minimize

    sc = random_analytic_scenario(seed) if analytic else random_scenario(seed)
    ref = compute_reference(sc, use_cache=False, **FAST)
    assert ref.lb0 <= ref.lb1 <= ref.ub and ref.feasible
    k = 4
    lo = np.tile([0.0, 0.0, 0.0], k)
    hi = np.tile([40.0, 40.0, 40.0], k)
    u = np.linspace(0, 1, 200)

    def paths(X: np.ndarray) -> np.ndarray:
        pts = np.concatenate([np.broadcast_to(sc.start, (len(X), 1, 3)), X.reshape(len(X), k, 3),
                              np.broadcast_to(sc.goal, (len(X), 1, 3))], axis=1)
        return pts

    def cost(X: np.ndarray) -> np.ndarray:
        P = paths(np.atleast_2d(X))
        seg = np.diff(P, axis=1)
        length = np.linalg.norm(seg, axis=2).sum(axis=1)
        samp = P[:, :-1, None, :] + u[None, None, :, None] * seg[:, :, None, :]
        gap = sc.terrain.height(samp[..., 0], samp[..., 1]) + 0.05 - samp[..., 2]
        return length + 1e3 * np.maximum(gap, 0).sum(axis=(1, 2))

    found = []
    box = [(a, b) for a, b in zip(lo, hi, strict=True)]
    res = pcaoa.minimize(cost, box, algorithm="pcaoa", max_iter=300, rng=seed)
    found.append(paths(res.x[None])[0])
    # a local polish started from the reference path resampled to k interior vertices
    idx = np.linspace(0, len(ref.path) - 1, k + 2).round().astype(int)[1:-1]
    x0 = ref.path[idx].ravel()
    pol = sp_minimize(lambda x: float(cost(x[None])[0]), x0, method="Nelder-Mead",
                      options={"maxfev": 1500, "xatol": 1e-6, "fatol": 1e-9})
    found.append(paths(pol.x[None])[0])
    n_cert = 0
    for p in found:
        c = polyline_certificate(sc, p)
        if c["feasible"]:
            n_cert += 1
            assert c["length"] >= ref.lb1 - 1e-9
    assert n_cert >= 1


def test_threat_cylinder_is_an_obstacle_for_ub_and_raises_lb1():
    cyl = Threat(20.0, 20.0, 4.0, 30.0)
    sc = hill_scenario(peaks=(), threats=(cyl,))
    r = compute_reference(sc, use_cache=False, **FAST)
    assert r.feasible and r.lb0 < r.lb1 <= r.ub
    p = r.path
    seg = np.diff(p, axis=0)
    s = np.linspace(0, 1, 200)
    pts = (p[:-1, None, :] + s[None, :, None] * seg[:, None, :]).reshape(-1, 3)
    inside = (np.hypot(pts[:, 0] - 20, pts[:, 1] - 20) < 4) & (pts[:, 2] < 30)
    assert not inside.any()
    # without the threat the straight line is clear
    assert compute_reference(hill_scenario(peaks=()), use_cache=False).ub == pytest.approx(r.lb0)


def test_cache_hit_returns_identical_values_without_recomputing(tmp_path, monkeypatch):
    sc = hill_scenario()
    first = compute_reference(sc, cache_dir=tmp_path, **FAST)
    assert not first.cached
    files = list((tmp_path / "reference").glob("*.json"))
    assert len(files) == 1 and files[0].stem == scenario_key(sc, **{**_defaults(), **FAST})

    def boom(*a, **k):
        raise AssertionError("recomputed")

    monkeypatch.setattr(refmod, "cut_lower_bound", boom)
    monkeypatch.setattr(refmod, "_ub_path", boom)
    again = compute_reference(sc, cache_dir=tmp_path, **FAST)
    assert again.cached
    assert (again.lb0, again.lb1, again.ub, again.feasible) == (first.lb0, first.lb1, first.ub, first.feasible)
    np.testing.assert_array_equal(again.path, first.path)
    with pytest.raises(AssertionError, match="recomputed"):  # --no-cache recomputes
        compute_reference(sc, cache_dir=tmp_path, use_cache=False, **FAST)


def _defaults() -> dict:
    return {"lattice_spacing": 2.0, "opt_step": 0.25, "final_step": 0.02, "max_vertices": 11, "maxfev": 3000,
            "n_routes": 3, "n_planes": 120, "two_planes": True, "chain": 6, "chain_threshold": 0.005}


def test_cache_dir_from_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("PCAOA_CACHE_DIR", str(tmp_path / "env"))
    assert refmod.default_cache_dir() == tmp_path / "env"
    monkeypatch.delenv("PCAOA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert refmod.default_cache_dir() == tmp_path / "xdg" / "pcaoa"
    compute_reference(hill_scenario(2.0))  # goes to $XDG_CACHE_HOME/pcaoa/reference
    assert len(list((tmp_path / "xdg" / "pcaoa" / "reference").glob("*.json"))) == 1


def test_scenario_key_depends_on_content_not_name():
    a, b = hill_scenario(name="a"), hill_scenario(name="b")
    assert scenario_key(a) == scenario_key(b)
    assert scenario_key(a) != scenario_key(hill_scenario(26.0))
    assert scenario_key(a) != scenario_key(hill_scenario(clearance=1.0))


def test_attach_reference_adds_the_gaps(hill_ref):
    plan = {"length": hill_ref.ub * 1.01}
    out = attach_reference(plan, hill_ref)
    assert out is plan
    assert out["reference"] == {"lb0": hill_ref.lb0, "lb1": hill_ref.lb1, "ub": hill_ref.ub}
    assert out["gap_to_ub"] == pytest.approx(0.01)
    assert out["gap_bound"] == pytest.approx((hill_ref.ub * 1.01 - hill_ref.lb1) / hill_ref.lb1)
    assert out["gap_bound"] >= out["gap_to_ub"]
    assert attach_reference({"length": None}, hill_ref)["gap_bound"] is None
    json.dumps(out)


def test_reference_round_trips_through_json(hill_ref):
    back = refmod.Reference.from_dict(json.loads(json.dumps(hill_ref.to_dict())))
    assert (back.lb0, back.lb1, back.ub) == (hill_ref.lb0, hill_ref.lb1, hill_ref.ub)
    np.testing.assert_array_equal(back.path, hill_ref.path)


# ------------------------------------------------------------------------------ geometry kernels
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 1000))
def test_segment_check_is_continuous_safe(seed):
    sc = random_scenario(seed % 11)
    rng = np.random.default_rng(seed)
    p = rng.uniform([0, 0, 0], [40, 40, 40], size=(30, 3))
    q = rng.uniform([0, 0, 0], [40, 40, 40], size=(30, 3))
    ok = validity_of(sc).segments_ok(p, q)
    s = np.linspace(0, 1, 2001)
    pts = p[:, None, :] + s[None, :, None] * (q - p)[:, None, :]
    dense_ok = np.all(pts[..., 2] >= sc.terrain.height(pts[..., 0], pts[..., 1]), axis=1)
    assert not np.any(ok & ~dense_ok)  # certified segments are never below ground


def test_segment_check_cases():
    sc = hill_scenario()
    assert not validity_of(sc).segments_ok([[2, 2, 2]], [[38, 38, 10]])[0]  # through the hill
    assert validity_of(sc).segments_ok([[2, 2, 30]], [[38, 38, 30]])[0]  # above it
    assert not validity_of(sc).segments_ok([[2, 2, 30]], [[38, 38, 41]])[0]  # leaves the box
    thr = hill_scenario(peaks=(), threats=(Threat(20, 20, 4, 30),))
    assert not validity_of(thr).segments_ok([[2, 2, 10]], [[38, 38, 10]])[0]
    assert validity_of(thr).segments_ok([[2, 2, 31]], [[38, 38, 31]])[0]  # over the top
    assert validity_of(thr).segments_ok([[2, 30, 10]], [[38, 30, 10]])[0]  # beside it
    assert not validity_of(thr).segments_ok([[20, 20, 5]], [[20, 20, 25]])[0]  # vertical, inside


@settings(max_examples=50, deadline=None)
@given(z=st.lists(st.floats(-10, 10), min_size=3, max_size=40))
def test_upper_hull_is_concave_and_above_all_points(z):
    z = np.asarray(z)
    s = np.arange(z.size, dtype=float)
    h = upper_hull(s, z)
    assert h[0] == 0 and h[-1] == z.size - 1
    hull_z = np.interp(s, s[h], z[h])
    assert np.all(hull_z >= z - 1e-9)
    slopes = np.diff(z[h]) / np.diff(s[h])
    assert np.all(np.diff(slopes) <= 1e-9)


def test_track_profile_path_is_the_taut_string_over_a_ridge():
    sc = hill_scenario()
    length, path = track_profile_path(sc, np.array([[2.0, 2.0], [38.0, 38.0]]), step=0.01, lift=1e-6)
    assert polyline_certificate(sc, path)["dense_feasible"]
    assert length == pytest.approx(_length(path), rel=1e-9)
    assert length > float(np.linalg.norm(sc.goal - sc.start))
    # lifting the floor only lengthens it
    assert track_profile_path(sc, np.array([[2.0, 2.0], [38.0, 38.0]]), step=0.01, lift=0.5)[0] > length


def test_certificate_reports_flight_angles():
    sc = hill_scenario(2.0)
    path = np.array([[2, 2, 2], [10, 2, 10], [10, 10, 10], [38, 38, 10]], dtype=float)
    c = polyline_certificate(sc, path)
    assert c["max_climb_deg"] == pytest.approx(45.0)
    assert c["max_turn_deg"] == pytest.approx(90.0, abs=1e-6)


@settings(max_examples=10, deadline=None)
@given(t1=st.floats(0.1, 0.45), t2=st.floats(0.55, 0.9), th1=st.floats(-0.5, 0.5), th2=st.floats(-0.5, 0.5),
       seed=st.integers(0, 10), analytic=st.booleans())
def test_pair_lower_bound_is_below_the_sampled_pair_minimum(t1, t2, th1, th2, seed, analytic):
    from pcaoa.uav.planners.reference.bound import _plane, pair_lower_bound, pair_min_estimate, planes_ordered

    sc = random_analytic_scenario(seed) if analytic else random_scenario(seed)
    p1, p2 = _plane(sc, t1, th1), _plane(sc, t2, th2)
    if not planes_ordered(sc, p1, p2):
        with pytest.raises(ValueError):
            pair_lower_bound(sc, p1, p2)
        return
    lo, up = pair_lower_bound(sc, p1, p2, h0=1.0, max_levels=8, max_pairs=100_000)
    assert lo <= pair_min_estimate(sc, p1, p2, 0.1) + 1e-9
    assert lo <= up + 1e-9


def test_planes_ordered():
    from pcaoa.uav.planners.reference.bound import _plane, planes_ordered

    sc = hill_scenario()
    assert planes_ordered(sc, _plane(sc, 0.2, 0.0), _plane(sc, 0.6, 0.0))
    assert not planes_ordered(sc, _plane(sc, 0.6, 0.0), _plane(sc, 0.2, 0.0))
    assert not planes_ordered(sc, _plane(sc, 0.45, 1.0), _plane(sc, 0.55, -1.0))  # they cross in the box


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), radius=st.floats(0.01, 20.0))
def test_local_slope_bound_of_the_analytic_terrain(seed, radius):
    terrain_mod = pytest.importorskip("pcaoa.uav.world.terrain")
    from pcaoa.uav.world.slopes import local_slope_bound

    rng = np.random.default_rng(seed)
    peaks = [terrain_mod.Peak(*rng.uniform(0, 100, 2), float(rng.uniform(-50, 100)), *rng.uniform(2, 12, 2))
             for _ in range(5)]
    base = dict(zip("abcdefg", rng.uniform(-1, 1, 7), strict=True))
    for combine in ("sum", "max"):
        t = terrain_mod.AnalyticTerrain(base, peaks, combine)
        c = rng.uniform(0, 100, 2)
        L = float(local_slope_bound(t, c[0], c[1], radius))
        assert L <= t.slope_bound + 1e-9
        ang = rng.uniform(0, 2 * np.pi, (2000, 2))
        rad = radius * np.sqrt(rng.uniform(0, 1, (2000, 2)))
        px, py = c[0] + rad * np.cos(ang), c[1] + rad * np.sin(ang)
        dh = np.abs(t.height(px[:, 0], py[:, 0]) - t.height(px[:, 1], py[:, 1]))
        dist = np.hypot(px[:, 0] - px[:, 1], py[:, 0] - py[:, 1])
        assert np.all(dh <= L * dist + 1e-9)


def test_a_wall_above_the_box_is_proved_infeasible():
    peaks = tuple((float(x), 40.0 - float(x), 80.0, 3.0) for x in np.arange(-4, 45, 2.0))
    sc = hill_scenario(peaks=peaks)
    r = compute_reference(sc, use_cache=False, maxfev=200, max_vertices=3, n_routes=1, n_planes=20)
    assert r.infeasible and not r.feasible and math.isinf(r.ub)
    doc = json.loads(json.dumps(r.to_dict(), allow_nan=False))  # strict JSON: no inf / NaN
    assert doc["lb1"] is None and doc["ub"] is None
    assert refmod.Reference.from_dict(doc).infeasible
    plan = attach_reference({"length": 60.0}, r)
    assert plan["gap_bound"] is None and plan["gap_to_ub"] is None


def test_gap_table_means_per_algorithm(hill_ref):
    from pcaoa.uav.planners.reference import gap_table

    ub, lb1 = hill_ref.ub, hill_ref.lb1
    tab = gap_table({"a": [ub, ub * 1.02], "b": [None, float("inf")], "c": [ub * 1.1]}, hill_ref)
    assert tab["a"]["n"] == 2 and tab["a"]["n_failed"] == 0
    assert tab["a"]["mean_gap_to_ub"] == pytest.approx(0.01)
    assert tab["a"]["mean_gap_bound"] == pytest.approx(np.mean([(ub - lb1) / lb1, (1.02 * ub - lb1) / lb1]))
    assert tab["b"] == {"n": 2, "n_failed": 2, "mean_length": None, "mean_gap_to_ub": None, "mean_gap_bound": None}
    assert tab["c"]["mean_length"] == pytest.approx(1.1 * ub)
