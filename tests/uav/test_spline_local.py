"""The local cubic B-spline basis (issue 22) against scipy's B-spline, and its sparsity."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.spline import basis_at, control_net, curve_points, smooth, span_bounds
from pcaoa.uav.spline_local import basis_dense, basis_sparse, evaluate, knot_vector


@settings(max_examples=40, deadline=None)
@given(m=st.integers(3, 60), seed=st.integers(0, 2**31 - 1), der=st.integers(0, 3))
def test_local_evaluation_matches_scipy(m, seed, der):
    from scipy.interpolate import BSpline

    rng = np.random.default_rng(seed)
    t, k = knot_vector(m)
    P = rng.normal(size=(m, 3))
    u = np.concatenate([rng.uniform(size=30), [0.0, 1.0]])
    ref = BSpline(t, P, k).derivative(der)(u) if der <= k else np.zeros((u.size, 3))
    np.testing.assert_allclose(evaluate(P, u, der), ref, atol=1e-8)
    np.testing.assert_allclose(basis_dense(u, m, der) @ P, ref, atol=1e-8)
    np.testing.assert_allclose(basis_sparse(u, m, der) @ P, ref, atol=1e-8)


def test_sparse_rows_hold_four_entries_and_sum_to_one():
    u = np.linspace(0.0, 1.0, 1001)
    B = basis_sparse(u, 5000)
    assert B.shape == (1001, 5000)
    assert np.diff(B.indptr).max() <= 4
    np.testing.assert_allclose(np.asarray(B.sum(axis=1)).ravel(), 1.0, atol=1e-12)


@pytest.mark.parametrize("n", [5, 47, 48, 300])
def test_smooth_is_the_same_curve_through_either_basis(n):
    rng = np.random.default_rng(n)
    ctrl = np.cumsum(rng.uniform(0.0, 1.0, size=(n, 3)), axis=0)
    S, G = np.zeros(3), ctrl[-1] + 1.0
    path = smooth(ctrl, S, G, ds=0.3)
    net = control_net(ctrl, S, G)
    assert np.all(np.linalg.norm(np.diff(path, axis=0), axis=1) <= 0.3 + 1e-9)  # the spacing guarantee
    u = np.linspace(0.0, 1.0, 257)
    np.testing.assert_allclose(curve_points(net, u), basis_at(u, n) @ net, atol=1e-9)
    knots, M2 = span_bounds(net)
    assert M2.shape == (knots.size - 1,) and np.all(M2 >= 0)
