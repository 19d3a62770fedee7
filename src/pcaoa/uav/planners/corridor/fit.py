"""Path model of a corridor: a B-spline with as many control points as the corridor needs.

:func:`fit_adaptive` fits the project's clamped cubic B-spline
(:func:`pcaoa.uav.spline.fit_control_points`) to a corridor polyline with ``n = 4, 6, 9,
13, ...`` interior control points until the fitted curve stays within ``tol`` of the
corridor (the distance between the curve and the corridor at the fit's arc-length
parameters), capped at ``max_control``. :func:`lift_control_points` then raises the
control points' altitudes by the smallest total lift (a linear programme) that puts every
curve sample at least ``clearance + tol`` above the terrain and above every threat it flies
over: a lift ``δ >= 0`` of the control points raises sample ``k`` by ``B(u_k) · δ`` (the
basis is non-negative) and leaves the ground track unchanged.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...safety.validity import validity_of
from ...spline import basis_rows, control_net, curve_points, fit_control_points, smooth_params

__all__ = ["fit_adaptive", "lift_control_points", "sample_floor", "fit_deviation", "CONTROL_LADDER", "control_ladder",
           "polyline_control_points"]

FloatArray = NDArray[np.float64]

#: numbers of interior control points tried first by :func:`fit_adaptive`, in order (then ``x 1.3`` a step)
CONTROL_LADDER = (4, 6, 9, 13, 18, 24, 32, 40, 50, 64)


def control_ladder(max_control: int | None, n_track: int) -> list[int]:
    """The numbers of control points tried for a track of ``n_track`` vertices: :data:`CONTROL_LADDER`,
    then ``x 1.3`` a step, up to ``max_control`` (kept as the last) or, without a cap, up to twice
    the track's vertices (a spline with more control points than that fits it no closer)."""
    top = max(CONTROL_LADDER[-1], 2 * int(n_track)) if max_control is None else int(max_control)
    out = [n for n in CONTROL_LADDER if n < top]
    while out and out[-1] * 1.3 < top:
        out.append(int(math.ceil(out[-1] * 1.3)))
    return out + [top]


def fit_deviation(path: FloatArray, ctrl: FloatArray, start: FloatArray, goal: FloatArray,
                  n_check: int | None = None) -> float:
    """Largest distance between the curve of ``ctrl`` and ``path`` at equal arc-length parameters
    (``n_check`` of them; default ``max(400, 8 (n + 2))``, so that a long curve is checked as densely)."""
    n_check = max(400, 8 * (ctrl.shape[0] + 2)) if n_check is None else int(n_check)
    P = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    u = np.linspace(0.0, 1.0, n_check)
    target = np.column_stack([np.interp(u * s[-1], s, P[:, j]) for j in range(3)])
    curve = curve_points(control_net(ctrl, start, goal), u)
    return float(np.max(np.linalg.norm(curve - target, axis=1)))


def fit_adaptive(scenario: Any, path: FloatArray, *, tol: float, max_control: int | None = None,
                 n_control: int | None = None) -> tuple[FloatArray, dict[str, Any]]:
    """Fit the corridor with the fewest control points of :data:`CONTROL_LADDER` within ``tol``.

    Parameters
    ----------
    scenario
        Supplies start, goal and the box (control points are clipped to it).
    path
        Corridor polyline ``(m, 3)``.
    tol
        Largest allowed deviation of the fitted curve from the corridor.
    max_control
        Cap on the number of interior control points (``None``: none, see :func:`control_ladder`;
        every fit is linear in the number of control points).
    n_control
        A fixed number instead (no search).

    Returns
    -------
    ctrl : ndarray (n, 3)
    info : dict
        ``n_control``, ``deviation`` and the ladder ``tried``.
    """
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    b = np.asarray(scenario.bounds, dtype=float)
    ladder = [n_control] if n_control is not None else control_ladder(max_control, np.asarray(path).shape[0])
    tried: list[tuple[int, float]] = []
    ctrl = np.empty((0, 3))
    for n in ladder:
        ctrl = fit_control_points(path, int(n), S, G, bounds=b)
        dev = fit_deviation(path, ctrl, S, G)
        tried.append((int(n), dev))
        if dev <= tol:
            break
    return ctrl, {"n_control": int(ctrl.shape[0]), "deviation": tried[-1][1], "tried": tried}


def sample_floor(scenario: Any, X: FloatArray, tol: float) -> FloatArray:
    """The lowest allowed height of curve samples ``X`` (k, 3): ``tol`` above ``terrain + clearance`` and above
    the top of every threat whose disc (widened by ``tol``) they are over.

    The end points are fixed: within reach of one that is less than ``tol`` above the floor (a goal
    just above a summit) the margin asked for shrinks to its own, growing by the distance from it.
    """
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    terrain, clearance = scenario.terrain, float(scenario.clearance)
    own = [max(0.0, float(E[2] - np.asarray(terrain.height(E[0], E[1]), dtype=float)) - clearance) for E in (S, G)]
    gap = np.minimum(own[0] + np.linalg.norm(X - S, axis=1), own[1] + np.linalg.norm(X - G, axis=1))
    need = np.asarray(terrain.height(X[:, 0], X[:, 1]), dtype=float) + clearance + np.minimum(tol, gap)
    for th in tuple(getattr(scenario, "threats", ()) or ()):  # flying over a cylinder clears it
        over = np.hypot(X[:, 0] - th.x, X[:, 1] - th.y) < th.radius + tol
        need = np.where(over, np.maximum(need, th.top + tol), need)
    for c in validity_of(scenario).constraints:  # the others that raise the floor (no-fly zones: their ceiling)
        if c.name not in ("terrain", "threat"):
            raised = c.raised_floor(X[:, 0], X[:, 1], tol)
            if raised is not None:
                need = np.maximum(need, np.asarray(raised) + tol)
    return need


def lift_control_points(scenario: Any, ctrl: FloatArray, *, tol: float, ds: float) -> FloatArray | None:
    """The control points with the smallest total altitude lift that clears the samples.

    Samples of the curve at arc spacing ``<= ds`` must be at least ``clearance + tol`` above
    the terrain, and ``tol`` above the top of any threat whose disc (widened by ``tol``) they
    are over. Near an end point that is itself less than ``tol`` above ``terrain + clearance``
    the terrain margin asked for is that end point's own plus the distance from it (a goal
    just above a summit stays reachable); the end points themselves are not constrained.
    Returns ``ctrl`` itself when no sample needs lifting, ``None`` when no lift inside the
    box clears them (e.g. a horizontal pass through a threat that reaches above
    the box).
    """
    ctrl = np.asarray(ctrl, dtype=float)
    n = ctrl.shape[0]
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    net = control_net(ctrl, S, G)
    u = smooth_params(net, ds)  # arc spacing <= ds however long the curve
    B = basis_rows(u, n)  # sparse: one row per sample, 4 entries
    X = B @ net
    deficit = sample_floor(scenario, X, tol) - X[:, 2]
    rows = deficit > 0
    rows[[0, -1]] = False  # the start and the goal themselves: no lift moves them
    if not np.any(rows):
        return ctrl
    zmax = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    room = np.maximum(zmax - ctrl[:, 2], 0.0)
    A = B[np.flatnonzero(rows)][:, 1:-1]
    if np.any(deficit[rows] > A @ room + 1e-12):
        return None  # even the largest lift leaves some sample low
    from ...safety.lift_lp import smallest_lift  # scipy's HiGHS unless the optimum is certified to raise one point

    x = smallest_lift(A, deficit[rows], room)
    if x is None:
        return None
    out = ctrl.copy()
    out[:, 2] = np.minimum(out[:, 2] + x, zmax)
    return out



def polyline_control_points(path: FloatArray) -> FloatArray:
    """Control points whose B-spline *is* the polyline ``path`` (start to goal): every interior vertex three times.

    Between ``v_i`` and ``v_{i+1}`` the cubic's four control points ``v_i, v_i, v_{i+1}, v_{i+1}`` (or
    ``S, v_1, v_1, v_1`` at the start) are collinear, so the curve runs along the segment and passes
    through every vertex (with speed zero there): a proven polyline is a proven curve. The fallback of
    narrow passages, where no smooth fit stays inside (a gap between threat cylinders); it has corners,
    so turn limits rule it out.
    """
    P = np.asarray(path, dtype=float)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(P, axis=0), axis=1) > 1e-9])
    inner = P[keep][1:-1]
    return np.repeat(inner, 3, axis=0) if inner.shape[0] else 0.5 * (P[:1] + P[-1:])
