"""Path model: a smooth curve through the control polygon ``S, c_1..c_n, D`` (SPEC §9.3).

The default curve is a **clamped uniform cubic B-spline** on the polygon (it starts at
``S``, ends at ``D`` and stays in the polygon's convex hull); ``kind="interp"`` gives a
natural cubic spline through the points, uniformly parametrised. Both are linear in
the control points, so a fixed parameter grid gives one basis matrix ``B`` (rows =
samples) and a whole population is smoothed with one matrix product.

Arc spacing. The derivative of the curve is itself a piecewise polynomial whose
Bézier/B-spline control vectors are fixed linear combinations (scaled differences)
of the control points; the speed ``|C'(u)|`` is a convex combination of them, so
``|C'(u)| <= v_max = max_i |Q_i|``. With ``N`` uniformly spaced parameters the arc
between neighbouring samples is at most ``v_max / (N - 1)``, and
``N = ceil(v_max / ds) + 1`` guarantees spacing ``<= ds`` (:func:`sample_count`).

That global bound is loose for clamped splines, whose end spans are traversed fast,
so :func:`smooth` and the cost refine it per sub-interval (:func:`sub_counts`): each
knot span is cut into ``SUBDIV`` pieces ``[a, b]`` of width ``w``; the second
derivative of a cubic is piecewise linear, so its norm on a span is at most
``M2 = max(|C''|)`` at the span's ends, and ``|C'(u)| <= min(|C'(a)| + M2 (u - a),
|C'(b)| + M2 (b - u)) <= (|C'(a)| + |C'(b)| + M2 w) / 2 = v``; ``ceil(v w / ds)``
uniform steps on the piece keep every arc step ``<= ds``. Candidates with similar
counts share one parameter grid, hence one basis matrix (cached per grid).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError, ShapeError
from .spline_local import (
    basis_dense,
    basis_sparse,
    derivative_net,
    distinct_knots,
    evaluate,
    knot_vector,
    span_curvature,
)

__all__ = [
    "sub_counts", "grid_basis", "SUBDIV", "bspline_basis", "basis_at", "smooth", "fit_control_points",
    "sample_count", "sample_counts", "speed_matrix", "control_net", "SplineKind", "MAX_SAMPLES", "grid_params",
    "smooth_params", "derivative_tools", "curve_points", "basis_rows", "span_bounds", "LOCAL_MIN_CONTROL",
]

SplineKind = Literal["bspline", "interp"]

#: hard cap on samples per curve (a speed bound above ``MAX_SAMPLES * ds`` is clamped,
#: so the spacing guarantee holds only for curves up to that length)
MAX_SAMPLES = 20_000


def _check(n_control: int, kind: str) -> None:
    if not isinstance(n_control, (int, np.integer)) or isinstance(n_control, bool) or n_control < 1:
        raise ParameterError(f"n_control must be a positive integer, got {n_control!r}")
    if kind not in ("bspline", "interp"):
        raise ParameterError(f"spline kind must be 'bspline' or 'interp', got {kind!r}")


def _knots(m: int) -> tuple[NDArray[np.float64], int]:
    """Clamped uniform knot vector for ``m`` control points, and the degree."""
    k = min(3, m - 1)
    inner = np.linspace(0.0, 1.0, m - k + 1)
    return np.concatenate([np.zeros(k), inner, np.ones(k)]), k


@lru_cache(maxsize=64)
def _basis_spline(n_control: int, kind: str) -> object:
    """The interpolating spline whose coefficients are the identity (evaluates its basis rows)."""
    from scipy.interpolate import CubicSpline

    m = n_control + 2
    return CubicSpline(np.linspace(0.0, 1.0, m), np.eye(m), bc_type="natural")


def basis_at(u: ArrayLike, n_control: int, kind: SplineKind = "bspline") -> NDArray[np.float64]:
    """Basis functions at parameters ``u`` in ``[0, 1]``, shape ``(len(u), n_control + 2)``.

    Column 0 belongs to the start ``S``, the last column to the goal ``D``. The B-spline's rows
    have at most 4 nonzero entries (:mod:`pcaoa.uav.spline_local`); a long curve is better
    evaluated with :func:`curve_points` than through this dense matrix.
    """
    _check(n_control, kind)
    u = np.clip(np.asarray(u, dtype=float).ravel(), 0.0, 1.0)
    if kind == "bspline":
        return basis_dense(u, int(n_control) + 2)
    return np.ascontiguousarray(_basis_spline(int(n_control), kind)(u))  # type: ignore[operator]


def basis_rows(u: ArrayLike, n_control: int, kind: SplineKind = "bspline") -> Any:
    """:func:`basis_at` as a matrix for linear programmes: ``scipy.sparse`` (CSR) for the B-spline, else dense."""
    _check(n_control, kind)
    if kind == "bspline":
        return basis_sparse(np.clip(np.asarray(u, dtype=float).ravel(), 0.0, 1.0), int(n_control) + 2)
    return basis_at(u, n_control, kind)


def curve_points(net: ArrayLike, u: ArrayLike, kind: SplineKind = "bspline", der: int = 0) -> NDArray[np.float64]:
    """The curve of a full control net ``(m, 3)`` (or a batch ``(N, m, 3)``), or its ``der``-th derivative, at ``u``.

    For the B-spline the work is linear in ``len(u)`` whatever ``m`` (local basis); the
    interpolating spline goes through its dense basis.
    """
    P = np.asarray(net, dtype=float)
    if kind == "bspline":
        return evaluate(P, u, der)
    n = P.shape[-2] - 2
    if der == 0:
        return np.matmul(basis_at(u, n, kind), P)
    d1, _, _ = derivative_tools(n, kind)
    if der == 1:
        return np.matmul(np.asarray(d1(np.clip(np.asarray(u, dtype=float).ravel(), 0, 1))), P)
    raise ParameterError("curve_points: derivatives above the first need kind='bspline'")


@lru_cache(maxsize=512)
def _basis_cached(n_control: int, n_samples: int, kind: str) -> NDArray[np.float64]:
    B = basis_at(np.linspace(0.0, 1.0, n_samples), n_control, kind)  # type: ignore[arg-type]
    B.setflags(write=False)
    return B


def bspline_basis(n_control: int, n_samples: int, kind: SplineKind = "bspline") -> NDArray[np.float64]:
    """Basis matrix at ``n_samples`` uniform parameters, shape ``(n_samples, n_control + 2)``.

    Cached per ``(n_control, n_samples, kind)``; the array is read-only. Each row is
    non-negative and sums to one for ``kind="bspline"`` (so every sample is a convex
    combination of the control polygon's vertices).

    Parameters
    ----------
    n_control
        Interior control points; the basis has ``n_control + 2`` columns (start and goal added).
    n_samples
        Uniform parameter values, at least 2.
    kind
        ``"bspline"`` (cubic, clamped) or ``"interp"`` (interpolating cubic spline).

    Examples
    --------
    >>> B = bspline_basis(5, 11)
    >>> B.shape, float(B[0, 0]), float(B[-1, -1])
    ((11, 7), 1.0, 1.0)
    """
    if n_samples < 2:
        raise ParameterError(f"n_samples must be >= 2, got {n_samples}")
    return _basis_cached(int(n_control), int(n_samples), kind)


@lru_cache(maxsize=64)
def speed_matrix(n_control: int, kind: str = "bspline") -> NDArray[np.float64]:
    """Matrix ``W`` with ``Q = W @ P``: the derivative's control vectors (rows).

    For the B-spline, ``Q_i = k (P_{i+1} - P_i) / (t_{i+k+1} - t_{i+1})`` (the
    derivative of a B-spline is a B-spline of degree ``k - 1`` on the same knots). For
    the interpolating spline, each cubic piece in Bézier form has points
    ``b0 = P_i, b1 = P_i + h m_i / 3, b2 = P_{i+1} - h m_{i+1} / 3, b3 = P_{i+1}`` and its
    derivative has Bézier points ``3 (b_{j+1} - b_j) / h``.
    """
    _check(n_control, kind)
    m = n_control + 2
    I = np.eye(m)
    if kind == "bspline":
        t, k = _knots(m)
        rows = [k * (I[i + 1] - I[i]) / (t[i + k + 1] - t[i + 1]) for i in range(m - 1)]
        W = np.array(rows)
    else:
        from scipy.interpolate import CubicSpline

        grid = np.linspace(0.0, 1.0, m)
        h = grid[1] - grid[0]
        M = CubicSpline(grid, I, bc_type="natural")(grid, 1)  # (m, m): knot derivatives
        rows = []
        for i in range(m - 1):
            b = [I[i], I[i] + h * M[i] / 3, I[i + 1] - h * M[i + 1] / 3, I[i + 1]]
            rows += [3 * (b[j + 1] - b[j]) / h for j in range(3)]
        W = np.array(rows)
    W.setflags(write=False)
    return W


#: sub-intervals per knot span for the refined spacing bound
SUBDIV = 8


#: from this many interior control points on, B-spline curves are evaluated through their local basis
#: (:mod:`pcaoa.uav.spline_local`, linear in the samples) instead of a cached dense basis matrix
LOCAL_MIN_CONTROL = 48


@lru_cache(maxsize=64)
def _sub_ends(n_control: int, kind: str) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Sub-interval ends ``ub`` (``SUBDIV`` per knot span) and the span index of each sub-interval."""
    knots = distinct_knots(n_control + 2) if kind == "bspline" else np.linspace(0.0, 1.0, n_control + 2)
    J = knots.size - 1
    frac = np.arange(SUBDIV) / SUBDIV
    ub = np.append((knots[:-1, None] + (knots[1:] - knots[:-1])[:, None] * frac[None, :]).ravel(), 1.0)
    span = np.repeat(np.arange(J), SUBDIV)
    ub.setflags(write=False)
    span.setflags(write=False)
    return ub, span


class _Derivative1:
    """The first-derivative basis of a spline: ``d1(u)`` gives dense rows ``(k, m)``; ``d1.apply(u, net)``
    evaluates ``C'(u)`` directly (for the B-spline through its local basis, linear in ``len(u)``)."""

    def __init__(self, n_control: int, kind: str, dense: Any = None) -> None:
        self.n_control, self.kind, self._dense = n_control, kind, dense

    def __call__(self, u: ArrayLike) -> NDArray[np.float64]:
        if self.kind == "bspline":
            return basis_dense(u, self.n_control + 2, 1)
        return np.asarray(self._dense(u))

    def apply(self, u: ArrayLike, net: ArrayLike) -> NDArray[np.float64]:
        if self.kind == "bspline":
            return evaluate(np.asarray(net, dtype=float), u, 1)
        return np.matmul(self(u), np.asarray(net, dtype=float))


@lru_cache(maxsize=64)
def derivative_tools(n_control: int, kind: str = "bspline") -> tuple[Any, NDArray[np.float64], NDArray[np.float64]]:
    """``(d1, knots, D2)``: the first-derivative basis (callable on parameters, rows ``(k, m)``; its
    ``apply(u, net)`` evaluates ``C'(u)`` without the dense rows), the distinct knots, and the
    second-derivative basis at the knots, ``(2, J + 1, m)`` (left and right limits; zeros for a
    degree below 2).

    On a knot span a cubic's second derivative is linear, so ``max |C''|`` over the span is at one
    of its ends: the speed bound of :mod:`pcaoa.uav.safety.validity` uses this (through
    :func:`span_bounds`, which needs no dense matrix).
    """
    _check(n_control, kind)
    m = n_control + 2
    eps = 1e-12
    if kind == "bspline":
        knots = distinct_knots(m)
        d1 = _Derivative1(n_control, kind)
        D2 = np.stack([basis_dense(np.clip(knots - eps, 0, 1), m, 2), basis_dense(np.clip(knots + eps, 0, 1), m, 2)])
    else:
        from scipy.interpolate import CubicSpline

        knots = np.linspace(0.0, 1.0, m)
        spl = CubicSpline(knots, np.eye(m), bc_type="natural")
        d1 = _Derivative1(n_control, kind, spl.derivative(1))
        d2 = spl.derivative(2)
        D2 = np.stack([np.asarray(d2(np.clip(knots - eps, 0, 1))), np.asarray(d2(np.clip(knots + eps, 0, 1)))])
    knots.setflags(write=False)
    D2.setflags(write=False)
    return d1, knots, D2


def span_bounds(net: ArrayLike, kind: SplineKind = "bspline") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The distinct knots ``(J + 1,)`` and, per knot span, the largest ``|C''|`` on it (``(J,)`` or ``(N, J)``).

    ``net`` is a full control net ``(m, 3)`` or a batch ``(N, m, 3)``.
    """
    P = np.asarray(net, dtype=float)
    n = P.shape[-2] - 2
    if kind == "bspline":
        return distinct_knots(n + 2), span_curvature(P)
    _, knots, D2 = derivative_tools(n, kind)
    V2 = np.linalg.norm(np.einsum("sqm,...mc->...sqc", D2, P), axis=-1).max(axis=-2)
    return np.asarray(knots), np.maximum(V2[..., :-1], V2[..., 1:])


def sub_counts(net: NDArray[np.float64], ds: float, kind: SplineKind = "bspline") -> NDArray[np.int64]:
    """Steps per sub-interval giving arc spacing ``<= ds``, shape ``(N, n_sub)``.

    ``net`` has shape ``(N, m, 3)`` (``S`` first, ``D`` last). See the module docstring
    for the bound. Linear in the number of control points for the B-spline.
    """
    ub, span = _sub_ends(net.shape[1] - 2, kind)
    w = np.diff(ub)
    V1 = np.linalg.norm(curve_points(net, ub, kind, der=1), axis=2)  # |C'| at sub-interval ends
    M2 = span_bounds(net, kind)[1][:, span]  # max |C''| on the sub-interval's span
    v = 0.5 * (V1[:, :-1] + V1[:, 1:] + M2 * w)
    n = np.ceil(np.minimum(v * w / ds, MAX_SAMPLES))
    n = np.where(np.isfinite(n), n, MAX_SAMPLES)
    return np.maximum(n, 1).astype(np.int64)


def grid_params(n_control: int, counts: ArrayLike, kind: SplineKind = "bspline") -> NDArray[np.float64]:
    """Parameters of the refined grid with ``counts[q]`` uniform steps in sub-interval ``q``.

    Every sub-interval end (hence every knot) is a grid point; shape ``(sum(counts) + 1,)``.
    """
    ub = _sub_ends(int(n_control), kind)[0]
    c = np.asarray(counts, dtype=np.int64).ravel()
    q = np.repeat(np.arange(c.size), c)
    j = np.arange(q.size) - np.repeat(np.cumsum(c) - c, c)  # step index inside its sub-interval
    return np.append(ub[q] + (ub[q + 1] - ub[q]) * j / c[q], 1.0)


def smooth_params(net: NDArray[np.float64], ds: float, kind: SplineKind = "bspline") -> NDArray[np.float64]:
    """The parameters :func:`smooth` samples a control net ``(m, 3)`` (or ``(N, m, 3)``) at, for spacing ``ds``."""
    net = np.asarray(net, dtype=float)
    if net.ndim == 2:
        net = net[None]
    return grid_params(net.shape[1] - 2, sub_counts(net, ds, kind).max(axis=0), kind)


@lru_cache(maxsize=256)
def _grid_basis_cached(n_control: int, kind: str, counts: tuple[int, ...]) -> NDArray[np.float64]:
    u = grid_params(n_control, counts, kind)  # type: ignore[arg-type]
    B = basis_at(u, n_control, kind)  # type: ignore[arg-type]
    B.setflags(write=False)
    return B


def grid_basis(n_control: int, counts: ArrayLike, kind: SplineKind = "bspline") -> NDArray[np.float64]:
    """Basis matrix on the refined grid with ``counts[q]`` steps in sub-interval ``q``.

    Shape ``(sum(counts) + 1, n_control + 2)``; cached per grid, read-only.
    """
    return _grid_basis_cached(int(n_control), kind, tuple(int(c) for c in np.asarray(counts).ravel()))


def _ladder(n: int) -> int:
    """Round ``n`` up to one of about 16 values per octave (bounds the basis cache)."""
    if n <= 32:
        return max(n, 2)
    step = 1 << (int(math.log2(n)) - 4)
    return int(-(-n // step) * step)


def _hodograph(net: NDArray[np.float64], kind: str) -> NDArray[np.float64]:
    """The derivative's control vectors of a batch of nets ``(N, m, 3)`` (local differences for the B-spline)."""
    if kind == "bspline":
        t, k = knot_vector(net.shape[1])
        return derivative_net(net, t, k)
    return np.einsum("km,nmc->nkc", speed_matrix(net.shape[1] - 2, kind), net)


def sample_counts(net: NDArray[np.float64], ds: float, kind: SplineKind = "bspline") -> NDArray[np.int64]:
    """Per-curve sample counts (rounded up on the cache ladder) for spacing ``<= ds``.

    ``net`` has shape ``(N, m, 3)``; returns ``(N,)`` integers in ``[2, MAX_SAMPLES]``.
    """
    Q = _hodograph(net, kind)
    vmax = np.sqrt(np.max(np.einsum("nkc,nkc->nk", Q, Q), axis=1))
    n = np.where(np.isfinite(vmax), np.ceil(np.minimum(vmax, MAX_SAMPLES * ds) / ds) + 1, MAX_SAMPLES)
    n = np.maximum(n, 2).astype(np.int64)
    e = np.floor(np.log2(n)).astype(np.int64)
    step = np.where(n <= 32, 1, np.left_shift(1, np.maximum(e - 4, 0)))
    return np.minimum(-(-n // step) * step, MAX_SAMPLES)


def sample_count(net: NDArray[np.float64], ds: float, kind: SplineKind = "bspline") -> int:
    """Uniform-parameter sample count giving arc spacing ``<= ds`` for every curve in ``net``.

    Parameters
    ----------
    net
        Full control nets (``S`` first, ``D`` last), shape ``(m, 3)`` or ``(N, m, 3)``.
    ds
        Largest allowed arc spacing.
    """
    net = np.asarray(net, dtype=float)
    if net.ndim == 2:
        net = net[None]
    Q = _hodograph(net, kind)
    vmax = float(np.sqrt(np.max(np.einsum("nkc,nkc->nk", Q, Q)))) if Q.size else 0.0
    n = int(math.ceil(vmax / ds)) + 1 if np.isfinite(vmax) else MAX_SAMPLES
    return min(_ladder(max(n, 2)), MAX_SAMPLES)


def control_net(ctrl: ArrayLike, start: ArrayLike, goal: ArrayLike) -> NDArray[np.float64]:
    """``S, c_1..c_n, D`` as one array: ``(n + 2, 3)`` or ``(N, n + 2, 3)``."""
    c = np.asarray(ctrl, dtype=float)
    single = c.ndim == 2
    if single:
        c = c[None]
    if c.ndim != 3 or c.shape[2] != 3:
        raise ShapeError(f"control points must have shape (n, 3) or (N, n, 3), got {np.shape(ctrl)}")
    N = c.shape[0]
    S = np.broadcast_to(np.asarray(start, dtype=float), (N, 1, 3))
    D = np.broadcast_to(np.asarray(goal, dtype=float), (N, 1, 3))
    net = np.concatenate([S, c, D], axis=1)
    return net[0] if single else net


def smooth(ctrl: ArrayLike, start: ArrayLike, goal: ArrayLike, *, ds: float = 0.5,
           kind: SplineKind = "bspline", n_samples: int | None = None) -> NDArray[np.float64]:
    """Sample the smoothed path at arc spacing ``<= ds``.

    Parameters
    ----------
    ctrl
        Interior control points, ``(n, 3)``, or a batch ``(N, n, 3)``.
    start, goal
        The path's end points ``S`` and ``D``.
    ds
        Largest arc spacing between consecutive samples.
    kind
        ``"bspline"`` (clamped uniform cubic B-spline) or ``"interp"`` (natural cubic
        spline through the points).
    n_samples
        Force this many samples (the spacing guarantee is then the caller's).

    Returns
    -------
    ndarray
        ``(S, 3)``, or ``(N, S, 3)`` for a batch (one parameter grid, fine enough for
        every curve of the batch).

    Examples
    --------
    >>> import numpy as np
    >>> c = np.array([[25.0, 0, 0], [50, 0, 0], [75, 0, 0]])
    >>> p = smooth(c, [0, 0, 0], [100, 0, 0], ds=0.5)
    >>> p[0].tolist(), p[-1].tolist()
    ([0.0, 0.0, 0.0], [100.0, 0.0, 0.0])
    """
    if not ds > 0:
        raise ParameterError(f"ds must be > 0, got {ds!r}")
    net = control_net(ctrl, start, goal)
    single = net.ndim == 2
    if single:
        net = net[None]
    n = net.shape[1] - 2
    if kind == "bspline" and n >= LOCAL_MIN_CONTROL:  # a long curve: local basis, linear in its samples
        u = np.linspace(0.0, 1.0, n_samples) if n_samples is not None else grid_params(
            n, sub_counts(net, ds, kind).max(axis=0), kind)
        out = evaluate(net, u)
    elif n_samples is not None:
        out = np.matmul(bspline_basis(n, n_samples, kind), net)
    else:
        out = np.matmul(grid_basis(n, sub_counts(net, ds, kind).max(axis=0), kind), net)  # one product per batch
    return out[0] if single else out


def fit_control_points(path: ArrayLike, n_control: int, start: ArrayLike, goal: ArrayLike, *,
                       kind: SplineKind = "bspline", bounds: ArrayLike | None = None) -> NDArray[np.float64]:
    """Least-squares control points whose curve follows a dense polyline.

    The polyline is parametrised by normalised arc length; the end points are fixed
    to ``start`` and ``goal``; the ``n_control`` interior points minimise the squared
    distance between the curve at those parameters and the polyline's vertices.

    Parameters
    ----------
    path
        ``(m, 3)`` polyline from start to goal (resampled internally).
    n_control
        Number of interior control points.
    start, goal
        End points.
    kind
        Spline kind.
    bounds
        Optional ``(3, 2)`` box the control points are clipped to.

    Returns
    -------
    ndarray of shape ``(n_control, 3)``
    """
    P = np.asarray(path, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
        raise ShapeError(f"path must have shape (m, 3) with m >= 2, got {P.shape}")
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0:
        raise ShapeError("path has zero length")
    n_fit = max(200, 20 * (n_control + 2))
    u = np.linspace(0.0, 1.0, n_fit)
    target = np.column_stack([np.interp(u * s[-1], s, P[:, j]) for j in range(3)])
    if kind == "bspline" and n_control >= LOCAL_MIN_CONTROL:
        c = _fit_banded(u, target, n_control, start, goal)
    else:
        B = basis_at(u, n_control, kind)
        rhs = target - np.outer(B[:, 0], np.asarray(start, dtype=float)) - np.outer(B[:, -1], np.asarray(goal, float))
        c, *_ = np.linalg.lstsq(B[:, 1:-1], rhs, rcond=None)
    if bounds is not None:
        b = np.asarray(bounds, dtype=float)
        c = np.clip(c, b[:, 0], b[:, 1])
    return c


def _fit_banded(u: NDArray[np.float64], target: NDArray[np.float64], n_control: int, start: ArrayLike,
                goal: ArrayLike) -> NDArray[np.float64]:
    """Least squares through the normal equations, whose matrix is banded (7 diagonals): linear in ``n``."""
    from scipy.sparse.linalg import spsolve

    B = basis_sparse(u, n_control + 2).tocsc()
    A = B[:, 1:-1]
    ends = B[:, [0, n_control + 1]] @ np.vstack([np.asarray(start, dtype=float), np.asarray(goal, dtype=float)])
    rhs = A.T @ (target - ends)
    c = spsolve((A.T @ A).tocsc(), rhs)
    return np.asarray(c, dtype=float).reshape(n_control, 3)
