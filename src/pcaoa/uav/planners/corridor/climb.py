"""Climb and descent limits kept by the fitted curve: an altitude profile the proof accepts (SPEC §9.8).

The corridor's profile is the slope-limited taut string over its ground track
(:func:`pcaoa.uav.planners.band_path.band_profile` with ``slopes``), but the B-spline fitted to it
rounds the string's bends and may overshoot the limit there. With the ground track of the
control points fixed, every condition the limit proof (:func:`pcaoa.uav.safety.limits.prove_limits`)
checks is *linear* in the control points' altitudes: on a piece of a knot span the
derivative's Bézier control vectors ``B_i`` are linear in the control net, the unit
direction ``e`` and ``a_i = B_i,xy · e`` depend on the ground track only, and the climb
bound holds when ``B_i,z <= tan(max_climb) a_i`` (descent: ``-B_i,z <= tan(max_descent)
a_i``). So are the clearance of the curve's samples (``z >= T + clearance + tol``, above
the threats they fly over) and the ceiling of the band (``z <= min(T + agl_max, alt_max) -
tol``). :func:`shape_profile` solves the linear programme that keeps all of them, with a
slope margin, and moves the altitudes as little as possible (the L1 distance to the fitted
ones): the result's climb and descent are proven by construction on the pieces it used
(the knot spans halved, the proof's first bisection), its clearance at the samples.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...spline import basis_rows, control_net, derivative_tools, smooth_params
from ...spline_local import basis_sparse
from ...vehicle import climb_limits
from .fit import sample_floor

__all__ = ["shape_profile", "has_climb_limits", "SLOPE_MARGIN"]

FloatArray = NDArray[np.float64]

#: relative margin kept below the climb / descent tangents by :func:`shape_profile`
SLOPE_MARGIN = 0.02


def has_climb_limits(scenario: Any) -> bool:
    """Whether the scenario limits the climb or the descent angle."""
    return any(v is not None for v in climb_limits(scenario))


def _pieces(n: int, levels: int) -> tuple[FloatArray, FloatArray]:
    """The knot spans of a net with ``n`` interior control points, each cut in ``2**levels`` equal pieces."""
    _, knots, _ = derivative_tools(n, "bspline")
    k = 2 ** levels
    frac = np.linspace(0.0, 1.0, k + 1)
    edges = knots[:-1, None] + (knots[1:] - knots[:-1])[:, None] * frac[None, :]
    return edges[:, :-1].ravel(), edges[:, 1:].ravel()


def _slope_rows(scenario: Any, net: FloatArray, levels: int, margin: float
                ) -> tuple[FloatArray, FloatArray, int]:
    """``A z_net <= b`` rows of the climb / descent conditions on the pieces, and how many pieces cannot hold them.

    A piece whose ground-track hodograph is not inside an open half-plane (``min a_i <= 0``: a
    sharp turn inside it) is cut again, up to two more levels; one that still fails is left
    out (its bound depends on the ground track only, which no altitude fixes).
    """
    up, down = climb_limits(scenario)
    tu = math.tan(math.radians(up)) * (1.0 - margin) if up is not None else None
    td = math.tan(math.radians(down)) * (1.0 - margin) if down is not None else None
    n = net.shape[0] - 2
    u0, u1 = _pieces(n, levels)
    rows_a: list[Any] = []
    rows_b: list[FloatArray] = []
    bad = 0
    for extra in range(3):
        R = _hodograph_sparse(n + 2, u0, u1)  # B0, B1, B2 rows, each (P, m), sparse
        q = np.stack([Ri @ net[:, :2] for Ri in R], axis=1)  # (P, 3, 2)
        mean = q.sum(axis=1)
        norm = np.hypot(mean[:, 0], mean[:, 1])
        e = mean / np.where(norm > 0, norm, 1.0)[:, None]
        a = np.einsum("pic,pc->pi", q, e)
        good = (norm > 0) & (a.min(axis=1) > 0)
        gi = np.flatnonzero(good)
        for i, Ri in enumerate(R):
            Rg, ag = Ri[gi], a[gi, i]
            if tu is not None:
                rows_a.append(Rg)
                rows_b.append(tu * ag)
            if td is not None:
                rows_a.append(-Rg)
                rows_b.append(td * ag)
        if good.all():
            break
        if extra == 2:
            bad = int((~good).sum())
            break
        mid = 0.5 * (u0[~good] + u1[~good])
        u0, u1 = np.concatenate([u0[~good], mid]), np.concatenate([mid, u1[~good]])
    from scipy.sparse import csr_matrix, vstack

    if not rows_a:
        return csr_matrix((0, net.shape[0])), np.zeros(0), bad
    return vstack(rows_a, format="csr"), np.concatenate(rows_b), bad


def _hodograph_sparse(m: int, u0: FloatArray, u1: FloatArray) -> tuple[Any, Any, Any]:
    """:func:`pcaoa.uav.safety.limits.hodograph_rows` as three sparse ``(P, m)`` matrices (4 entries a row)."""
    D0, Dm, D2 = (basis_sparse(u, m, der=1) for u in (u0, 0.5 * (u0 + u1), u1))
    return D0, 2.0 * Dm - 0.5 * (D0 + D2), D2


def _ceiling(scenario: Any, X: FloatArray) -> FloatArray | None:
    """The band's ceiling ``min(T + agl_max, alt_max)`` at points ``X`` (``None`` without a band)."""
    agl_max, alt_max = getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)
    if agl_max is None and alt_max is None:
        return None
    top = np.full(X.shape[0], math.inf)
    if agl_max is not None:
        top = np.minimum(top, np.asarray(scenario.terrain.height(X[:, 0], X[:, 1]), dtype=float) + float(agl_max))
    if alt_max is not None:
        top = np.minimum(top, float(alt_max))
    return top


def shape_profile(scenario: Any, ctrl: FloatArray, *, tol: float, ds: float, slope_margin: float = SLOPE_MARGIN,
                  levels: int = 1) -> tuple[FloatArray | None, dict[str, Any]]:
    """The control points' altitudes moved as little as possible so that the curve keeps the climb limits.

    Parameters
    ----------
    scenario
        The scenario (terrain, clearance, threats, box, band, vehicle).
    ctrl
        Interior control points ``(n, 3)``; their ground coordinates are kept.
    tol
        Height kept above ``terrain + clearance`` (and over the threats flown over) at the curve's
        samples, and below the band's ceiling. Near an end point closer than ``tol`` to the floor
        or the ceiling, the margin asked for is that end point's own plus the distance from it.
    ds
        Largest arc spacing of those samples.
    slope_margin
        Relative margin below the climb and descent tangents (room for the proof's tolerance).
    levels
        Each knot span is cut in ``2**levels`` pieces for the slope conditions (``1``: halves,
        which the proof reaches at its first bisection).

    Returns
    -------
    ctrl : ndarray (n, 3) or None
        ``None`` when no altitudes inside the box satisfy every condition.
    info : dict
        ``status`` (``"kept"``: nothing needed moving, ``"shaped"``, ``"infeasible"``),
        ``moved`` (largest altitude change), ``unbounded_pieces`` (pieces whose turn no altitude
        can fix) and ``rows``.
    """
    ctrl = np.asarray(ctrl, dtype=float)
    n = ctrl.shape[0]
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    net = control_net(ctrl, S, G)
    A_s, b_s, bad = _slope_rows(scenario, net, levels, slope_margin)
    u = smooth_params(net, ds)  # arc spacing <= ds however long the curve
    B = basis_rows(u, n)  # sparse
    X = B @ net
    need = sample_floor(scenario, X, tol)
    top = _ceiling(scenario, X)
    inner = np.ones(u.size, dtype=bool)
    inner[[0, -1]] = False  # the start and the goal themselves: no altitude moves them
    z_net = net[:, 2]
    slope_ok = bool(np.all(A_s @ z_net <= b_s + 1e-12))
    clear_ok = bool(np.all(X[inner, 2] >= need[inner] - 1e-12))
    if top is not None:  # the same room below the ceiling, shrunk near an end point close to it
        d_S, d_G = np.linalg.norm(X - S, axis=1), np.linalg.norm(X - G, axis=1)
        room = [max(0.0, float(_ceiling(scenario, E[None])[0]) - float(E[2])) for E in (S, G)]  # type: ignore[index]
        cap = top - np.minimum(tol, np.minimum(room[0] + d_S, room[1] + d_G))
        clear_ok = clear_ok and bool(np.all(X[inner, 2] <= cap[inner] + 1e-12))
    info: dict[str, Any] = {"unbounded_pieces": bad, "rows": int(A_s.shape[0] + inner.sum())}
    if slope_ok and clear_ok:
        return ctrl, {**info, "status": "kept", "moved": 0.0}
    # variables: z (n), t (n) with t >= |z - z_fit|; minimise sum t
    from scipy.sparse import bmat

    fixed = np.array([net[0, 2], net[-1, 2]])
    ends_s = A_s[:, [0, n + 1]] @ fixed  # the fixed end points' share of each row
    Ai = A_s[:, 1:-1]
    bi = b_s - ends_s
    idx = np.flatnonzero(inner)
    Bin = B[idx]
    Bi = Bin[:, 1:-1]
    base = Bin[:, [0, n + 1]] @ fixed
    blocks_a = [Ai, -Bi]
    blocks_b = [bi, -(need[inner] - base)]
    if top is not None:
        blocks_a.append(Bi)
        blocks_b.append(cap[inner] - base)
    A = bmat([[blk] for blk in blocks_a], format="csr")
    b = np.concatenate(blocks_b)
    zf = ctrl[:, 2]
    zlo, zhi = (float(v) for v in np.asarray(scenario.bounds, dtype=float)[2])
    x, rounds = _solve_active(A, b, zf, (zlo, zhi))
    info["lp_rounds"] = rounds
    if x is None:
        return None, {**info, "status": "infeasible", "moved": math.nan}
    res_x = x
    out = ctrl.copy()
    out[:, 2] = np.clip(np.asarray(res_x[:n]), zlo, zhi)
    return out, {**info, "status": "shaped", "moved": float(np.max(np.abs(out[:, 2] - zf)))}


def _solve_active(A: Any, b: FloatArray, zf: FloatArray, zbox: tuple[float, float], *, rounds: int = 12
                  ) -> tuple[FloatArray | None, int]:
    """``min sum |z - zf|`` subject to ``A z <= b`` and ``z`` in ``zbox``, by an active set of ``A``'s rows.

    The full LP of a 200 km mission (80,000 rows, 13,000 variables) took HiGHS 48 s; most rows are far
    from binding. The LP is solved on the rows that ``zf`` violates or nearly so (slack, in the row's
    norm, below twice the largest violation), then every row is checked at the solution and the
    violated ones are added, until none is (the optimum of the full LP: the cut rows were all
    satisfied). A sub-LP that is infeasible proves the full one infeasible. Each LP is screened by
    HiGHS' interior point first: on an infeasible one the dual simplex took 9-18 s to give up.
    Returns ``(z, t)`` stacked, or ``None``, and the number of LPs solved.
    """
    from scipy.optimize import linprog
    from scipy.sparse import bmat, csr_matrix, hstack, identity, vstack

    n = zf.size
    eye = identity(n, format="csr")
    tail = bmat([[eye, -eye], [-eye, -eye]], format="csr")
    tail_b = np.concatenate([zf, -zf])
    cost = np.r_[np.zeros(n), np.ones(n)]
    bounds = np.vstack([np.tile([zbox[0], zbox[1]], (n, 1)), np.tile([0.0, np.inf], (n, 1))])
    norm = np.sqrt(np.asarray(A.multiply(A).sum(axis=1)).ravel())
    slack = (b - A @ zf) / np.maximum(norm, 1e-300)
    worst = max(0.0, -float(slack.min())) if slack.size else 0.0
    active = slack < max(2.0 * worst, 1e-9)
    tol = 1e-7 * (1.0 + np.abs(b))
    for k in range(1, rounds + 1):
        rows = np.flatnonzero(active)
        A_ub = vstack([hstack([A[rows], csr_matrix((rows.size, n))]), tail], format="csr")
        b_ub = np.concatenate([b[rows], tail_b])
        if linprog(cost, A_ub=A_ub, b_ub=b_ub, bounds=bounds, method="highs-ipm").status == 2:
            return None, k
        res = linprog(cost, A_ub=A_ub, b_ub=b_ub, bounds=bounds, method="highs")
        if res.status != 0:
            return None, k
        x = np.asarray(res.x)
        new = (A @ x[:n] - b > tol) & ~active
        if not np.any(new):
            return x, k
        active |= new
    return None, rounds
