"""The clamped uniform cubic B-spline evaluated locally: 4 basis functions per parameter (SPEC §9.3).

A B-spline of degree ``k`` is a combination of ``k + 1`` consecutive control points at any
parameter (the basis functions have local support), so a curve with ``m`` control points is
evaluated at ``N`` parameters in ``O(N k²)`` work and memory, whatever ``m``: the cost of a path
grows with its length only, not with its length squared as a dense ``(N, m)`` basis matrix
would. The basis values come from the Cox-de Boor recurrence (Piegl & Tiller, *The NURBS Book*,
algorithm A2.2), vectorised over the parameters; derivatives are B-splines of degree ``k - 1``
on the inner knots with control vectors ``Q_i = k (P_{i+1} - P_i) / (t_{i+k+1} - t_{i+1})``
(the same recurrence again). Everything here is pure numpy (no ``scipy.interpolate``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["knot_vector", "local_basis", "evaluate", "derivative_net", "basis_dense", "basis_sparse",
           "span_curvature", "distinct_knots"]

FloatArray = NDArray[np.float64]


def knot_vector(m: int) -> tuple[FloatArray, int]:
    """Clamped uniform knot vector for ``m >= 2`` control points, and the degree ``min(3, m - 1)``."""
    k = min(3, m - 1)
    inner = np.linspace(0.0, 1.0, m - k + 1)
    return np.concatenate([np.zeros(k), inner, np.ones(k)]), k


def distinct_knots(m: int) -> FloatArray:
    """The distinct knots (span ends) of :func:`knot_vector`: ``m - k + 1`` values from 0 to 1."""
    k = min(3, m - 1)
    return np.linspace(0.0, 1.0, m - k + 1)


def local_basis(u: ArrayLike, t: FloatArray, k: int, m: int) -> tuple[NDArray[np.intp], FloatArray]:
    """Nonzero basis functions at ``u``: first control index ``i0`` ``(N,)`` and values ``(N, k + 1)``.

    The curve at ``u[j]`` is ``sum_r W[j, r] P[i0[j] + r]``. ``t`` is a clamped knot vector with
    uniform inner knots (as :func:`knot_vector` makes; ``t[1:-1]`` for a derivative), ``m`` the
    number of control points. Parameters are clipped to ``[0, 1]``.
    """
    x = np.clip(np.asarray(u, dtype=float).ravel(), 0.0, 1.0)
    spans = m - k  # number of knot spans
    j = np.minimum((x * spans).astype(np.intp), spans - 1)
    i = j + k  # t[i] <= x < t[i + 1]
    N = np.zeros((x.size, k + 1))
    N[:, 0] = 1.0
    left = np.empty((x.size, k + 1))
    right = np.empty((x.size, k + 1))
    for d in range(1, k + 1):  # Cox-de Boor (Piegl & Tiller A2.2)
        left[:, d] = x - t[i + 1 - d]
        right[:, d] = t[i + d] - x
        saved = np.zeros(x.size)
        for r in range(d):
            den = right[:, r + 1] + left[:, d - r]
            temp = np.divide(N[:, r], den, out=np.zeros(x.size), where=den > 0)
            N[:, r] = saved + right[:, r + 1] * temp
            saved = left[:, d - r] * temp
        N[:, d] = saved
    return i - k, N


def derivative_net(net: FloatArray, t: FloatArray, k: int) -> FloatArray:
    """Control vectors of the derivative (degree ``k - 1`` on ``t[1:-1]``); ``net`` is ``(..., m, c)``."""
    m = net.shape[-2]
    den = (t[k + 1:k + m] - t[1:m])  # t_{i+k+1} - t_{i+1}, i = 0..m-2
    scale = np.divide(k, den, out=np.zeros_like(den), where=den > 0)
    return np.diff(net, axis=-2) * scale[:, None]


def evaluate(net: ArrayLike, u: ArrayLike, der: int = 0) -> FloatArray:
    """The curve (``der = 0``) or its ``der``-th derivative at parameters ``u``.

    ``net`` is the full control net ``(m, c)`` or a batch ``(B, m, c)``; returns ``(N, c)`` or
    ``(B, N, c)``. A derivative of order above the degree is zero.
    """
    P = np.asarray(net, dtype=float)
    m = P.shape[-2]
    t, k = knot_vector(m)
    for _ in range(der):
        if k == 0:
            return np.zeros(P.shape[:-2] + (np.asarray(u).size, P.shape[-1]))
        P = derivative_net(P, t, k)
        t, k, m = t[1:-1], k - 1, m - 1
    i0, W = local_basis(u, t, k, m)
    idx = i0[:, None] + np.arange(k + 1)  # (N, k + 1)
    if P.ndim == 2:
        return np.einsum("nr,nrc->nc", W, P[idx])
    return np.einsum("nr,bnrc->bnc", W, P[:, idx])


def basis_dense(u: ArrayLike, m: int, der: int = 0) -> FloatArray:
    """The dense basis matrix ``(N, m)`` (rows: parameters) of the curve or of its ``der``-th derivative."""
    return _rows(u, m, der, dense=True)  # type: ignore[return-value]


def basis_sparse(u: ArrayLike, m: int, der: int = 0) -> Any:
    """:func:`basis_dense` as a ``scipy.sparse.csr_matrix`` (``k + 1`` entries a row)."""
    return _rows(u, m, der, dense=False)


def _rows(u: ArrayLike, m: int, der: int, *, dense: bool) -> Any:
    """Basis rows over the ``m`` control points: the derivative's rows are differences of the curve's."""
    t, k = knot_vector(m)
    x = np.asarray(u, dtype=float).ravel()
    if der > k:
        if dense:
            return np.zeros((x.size, m))
        from scipy.sparse import csr_matrix

        return csr_matrix((x.size, m))
    tt, kk, mm = t, k, m
    for _ in range(der):
        tt, kk, mm = tt[1:-1], kk - 1, mm - 1
    i0, W = local_basis(x, tt, kk, mm)
    # express the derivative's basis over the original control points: each derivative level maps
    # coefficient c_i on Q_i = s_i (P_{i+1} - P_i) to -c_i s_i on P_i and +c_i s_i on P_{i+1}
    cols = i0[:, None] + np.arange(kk + 1)
    vals = W
    for level in range(der, 0, -1):  # from the level's coefficients to the level below's
        lv = level - 1
        t_l, k_l, m_l = t[lv:t.size - lv], k - lv, m - lv
        den = t_l[k_l + 1:k_l + m_l] - t_l[1:m_l]
        s = np.divide(k_l, den, out=np.zeros_like(den), where=den > 0)
        cs = vals * s[cols]
        vals = np.concatenate([-cs, np.zeros((x.size, 1))], axis=1) + np.concatenate([np.zeros((x.size, 1)), cs],
                                                                                        axis=1)
        cols = np.concatenate([cols, cols[:, -1:] + 1], axis=1)
    rows = np.repeat(np.arange(x.size), cols.shape[1])
    if dense:
        out = np.zeros((x.size, m))
        np.add.at(out, (rows, cols.ravel()), vals.ravel())
        return out
    from scipy.sparse import csr_matrix

    return csr_matrix((vals.ravel(), (rows, cols.ravel())), shape=(x.size, m))


def span_curvature(net: ArrayLike) -> FloatArray:
    """Per knot span, the largest ``|C''|`` on it (``(J,)``, or ``(B, J)`` for a batch ``(B, m, c)``).

    For a cubic ``C''`` is linear on a span (its largest norm is at an end); for degree 2 it is
    constant on a span; left and right limits at every knot are both taken.
    """
    P = np.asarray(net, dtype=float)
    m = P.shape[-2]
    knots = distinct_knots(m)
    eps = 1e-12
    V = np.maximum(np.linalg.norm(evaluate(P, np.clip(knots - eps, 0, 1), 2), axis=-1),
                   np.linalg.norm(evaluate(P, np.clip(knots + eps, 0, 1), 2), axis=-1))
    return np.maximum(V[..., :-1], V[..., 1:])
