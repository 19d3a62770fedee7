"""The smallest total lift: the certified one-column optimum is HiGHS's optimum (pcaoa.uav.safety.lift_lp)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.sparse import csr_matrix

from pcaoa.uav.safety.lift_lp import _one_column, smallest_lift
from pcaoa.uav.spline import basis_rows


def _highs(A, need, room):
    n = room.size
    res = linprog(np.ones(n), A_ub=-A, b_ub=-need, bounds=np.column_stack([np.zeros(n), room]), method="highs")
    return None if res.status != 0 else np.asarray(res.x)


@st.composite
def lift_lps(draw):
    """A B-spline basis at random parameters (the lifts' matrices), random deficits and rooms."""
    n = draw(st.integers(4, 30))
    m = draw(st.integers(1, 12))
    u = np.array(draw(st.lists(st.floats(0.0, 1.0), min_size=m, max_size=m)))
    A = basis_rows(u, n)[:, 1:-1]
    A = A.toarray() if hasattr(A, "toarray") else np.asarray(A)
    need = np.array(draw(st.lists(st.floats(-1.0, 5.0), min_size=m, max_size=m)))
    room = np.array(draw(st.lists(st.floats(0.0, 100.0), min_size=n, max_size=n)))
    return A, need, room


@settings(max_examples=150, deadline=None)
@given(lift_lps())
def test_same_optimum_as_highs(lp):
    A, need, room = lp
    ref = _highs(A, need, room)
    got = smallest_lift(A, need, room)
    if ref is None:
        assert got is None
        return
    assert got is not None
    assert np.all(got >= -1e-12) and np.all(got <= room + 1e-9)
    assert np.all(A @ got >= need - 1e-7 * (1.0 + np.abs(need)))
    assert got.sum() == pytest.approx(ref.sum(), rel=1e-9, abs=1e-12)
    single = _one_column(A, need, room)
    if single is not None:  # certified unique: the very same point as HiGHS's
        np.testing.assert_allclose(single, ref, rtol=1e-9, atol=1e-12)


def test_one_point_lift_is_certified_and_sparse_input_accepted():
    A = np.array([[0.1, 0.6, 0.3, 0.0], [0.0, 0.5, 0.4, 0.1]])  # column 1 alone, row 0 binding, its largest entry
    need, room = np.array([0.6, 0.2]), np.full(4, 50.0)
    x = _one_column(csr_matrix(A), need, room)
    assert x is not None
    np.testing.assert_allclose(x, [0.0, 1.0, 0.0, 0.0], rtol=1e-12)
    np.testing.assert_allclose(x, _highs(A, need, room), rtol=1e-9, atol=1e-12)


def test_two_equal_columns_are_left_to_highs():
    A = np.array([[0.5, 0.5, 0.0]])  # the lift can be split any way between two columns: not unique
    assert _one_column(A, np.array([1.0]), np.full(3, 10.0)) is None
    x = smallest_lift(A, np.array([1.0]), np.full(3, 10.0))
    assert x is not None and x.sum() == pytest.approx(2.0)


def test_no_room_is_infeasible_and_nothing_needed_is_zero():
    A = np.array([[0.2, 0.8]])
    assert smallest_lift(A, np.array([1.0]), np.array([0.1, 0.1])) is None
    np.testing.assert_array_equal(smallest_lift(A, np.array([-1.0]), np.array([1.0, 1.0])), [0.0, 0.0])
