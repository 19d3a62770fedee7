"""Proof of the vehicle limits on a B-spline path: climb and descent angle, turn radius (SPEC §9.8).

The derivative of the clamped cubic B-spline is a quadratic B-spline whose control vectors
(the *hodograph*, :func:`pcaoa.uav.spline.speed_matrix`) ``Q_s, Q_{s+1}, Q_{s+2}`` hold the
derivative on knot span ``s`` in their convex hull. Per span, with ``e`` the unit horizontal
direction of the span's mean hodograph and ``a_i = Q_i,xy · e``:

* if every ``a_i > 0`` and ``Q_i,z <= tan(max_climb) a_i``, then on the whole span
  ``z' <= tan(max_climb) (x', y') · e <= tan(max_climb) |(x', y')|``: the climb angle never
  exceeds the limit (a half-space holds the hull); descents likewise with ``-Q_i,z``;
* the horizontal curvature is ``κ = |x'y'' - y'x''| / |(x', y')|³``. Writing the horizontal
  ``C' = a e + b e⊥`` and ``C'' = c e + f e⊥``, the cross product is ``a f - b c``, with
  ``|a| <= max_i |Q_i,xy · e|``, ``|b| <= max_i |Q_i,xy · e⊥|`` (convex combinations) and
  ``|c|, |f|`` largest at one of the span's ends (``C''`` is linear on a span); and
  ``|(x', y')| >= min_i a_i``. So ``κ <= (A F + B C) / (min_i a_i)³`` and the turn radius is
  at least its inverse (infinite on a straight ground track, whatever the speed does).

Both are sufficient conditions (a span that fails them is *unproven*, not violated): they
are tight for gentle spans and loose where the path turns or climbs sharply within one span,
so a failing span is bisected (the same bounds on the Bézier form of the derivative on each
half, whose hull shrinks onto the curve) up to :data:`MAX_SPLIT` times before the limit is
reported unproven.
Only the B-spline path model is covered (for ``kind="interp"`` the limits stay sampled).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..spline import control_net, derivative_tools
from ..vehicle import climb_limits

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["prove_limits", "hodograph_rows", "sampled_limits"]


#: deepest bisection of a knot span when its bound fails (2**MAX_SPLIT pieces per span at most)
MAX_SPLIT = 6


def hodograph_rows(d1: Any, u0: NDArray[np.float64], u1: NDArray[np.float64]) -> NDArray[np.float64]:
    """The derivative's Bézier control vectors on pieces ``[u0, u1]`` of knot spans, as rows ``(P, 3, m)``.

    ``rows @ net`` gives ``B0 = C'(u0)``, ``B1 = 2 C'(u_mid) - (B0 + B2) / 2`` and ``B2 = C'(u1)``:
    linear in the control net, so a bound on them is a linear condition on it
    (:mod:`pcaoa.uav.planners.corridor.climb`).
    """
    D0, D2 = np.asarray(d1(u0)), np.asarray(d1(u1))
    D1 = 2.0 * np.asarray(d1(0.5 * (u0 + u1))) - 0.5 * (D0 + D2)
    return np.stack([D0, D1, D2], axis=1)


def hodograph_points(d1: Any, net: NDArray[np.float64], u0: NDArray[np.float64], u1: NDArray[np.float64]
                     ) -> NDArray[np.float64]:
    """``hodograph_rows(d1, u0, u1) @ net`` without the dense rows when ``d1`` can evaluate ``C'`` itself."""
    apply = getattr(d1, "apply", None)
    if apply is None:
        return hodograph_rows(d1, u0, u1) @ net
    k = u0.size
    V = apply(np.concatenate([u0, 0.5 * (u0 + u1), u1]), net)
    D0, Dm, D2 = V[:k], V[k:2 * k], V[2 * k:]
    return np.stack([D0, 2.0 * Dm - 0.5 * (D0 + D2), D2], axis=1)


def _piece_bounds(d1: Any, net: NDArray[np.float64], u0: NDArray[np.float64], u1: NDArray[np.float64]
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Climb / descent tangents (upper bounds) and turn radius (lower bound) on pieces ``[u0, u1]`` of knot spans.

    On a piece inside one knot span the derivative is a quadratic polynomial: its Bézier control
    vectors ``B0 = C'(u0)``, ``B2 = C'(u1)``, ``B1 = 2 C'(u_mid) - (B0 + B2) / 2`` hold it in their
    convex hull, and ``C''`` (linear) is ``2 (B1 - B0) / h`` and ``2 (B2 - B1) / h`` at the ends.
    """
    h = u1 - u0
    q = hodograph_points(d1, net, u0, u1)  # (P, 3, 3): B0, B1, B2
    B0, B1, B2 = q[:, 0], q[:, 1], q[:, 2]
    mean = q[:, :, :2].sum(axis=1)
    norm = np.hypot(mean[:, 0], mean[:, 1])
    ok = norm > 0
    e = np.where(ok[:, None], mean / np.where(ok, norm, 1.0)[:, None], 0.0)
    perp = np.stack([-e[:, 1], e[:, 0]], axis=1)
    a = np.einsum("pic,pc->pi", q[:, :, :2], e)
    amin = a.min(axis=1)
    good = ok & (amin > 0)
    safe = np.where(good, amin, 1.0)[:, None]
    up = np.where(good, np.maximum((q[:, :, 2] / np.where(good[:, None], a, 1.0)).max(axis=1), 0.0), np.inf)
    down = np.where(good, np.maximum((-q[:, :, 2] / np.where(good[:, None], a, 1.0)).max(axis=1), 0.0), np.inf)
    ends = np.stack([B1 - B0, B2 - B1], axis=1)[:, :, :2] * (2.0 / h)[:, None, None]  # (x'', y'') at the ends
    cross = (np.abs(a).max(axis=1) * np.abs(np.einsum("pic,pc->pi", ends, perp)).max(axis=1)
             + np.abs(np.einsum("pic,pc->pi", q[:, :, :2], perp)).max(axis=1)
             * np.abs(np.einsum("pic,pc->pi", ends, e)).max(axis=1))
    with np.errstate(divide="ignore"):
        radius = np.where(cross > 0, safe[:, 0] ** 3 / np.where(cross > 0, cross, 1.0), np.inf)
    return up, down, np.where(good, radius, 0.0)


def prove_limits(scenario: Scenario, control_points: ArrayLike, kind: str = "bspline",
                 max_split: int = MAX_SPLIT) -> dict[str, Any] | None:
    """Rigorous bounds of the climb, descent angle and turn radius of a B-spline path.

    Each knot span is bounded as in the module docstring; a span whose bound breaks a set limit is
    bisected (the Bézier hull of each half is tighter) up to ``max_split`` times.

    Returns
    -------
    dict or None
        ``None`` when the scenario sets none of these limits or the path is not a B-spline;
        else ``max_climb_deg``, ``max_descent_deg`` (upper bounds over the whole curve; ``90``
        where a piece cannot be bounded), ``min_turn_radius`` (a lower bound; ``0`` likewise),
        ``proven`` (every set limit holds by these bounds), ``unproven`` (what does not) and
        ``pieces`` (how many pieces were bounded in the end).
    """
    up_lim, down_lim = climb_limits(scenario)
    radius = getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None)
    if kind != "bspline" or (up_lim is None and down_lim is None and radius is None):
        return None
    ctrl = np.asarray(control_points, dtype=float).reshape(-1, 3)
    net = control_net(ctrl, scenario.start, scenario.goal)
    d1, knots, _ = derivative_tools(ctrl.shape[0], kind)
    tol = 1e-9
    t_up = math.tan(math.radians(up_lim)) if up_lim is not None else math.inf
    t_down = math.tan(math.radians(down_lim)) if down_lim is not None else math.inf
    r_lim = float(radius) if radius is not None else 0.0
    u0, u1 = knots[:-1].copy(), knots[1:].copy()
    done_up: list[NDArray[np.float64]] = []
    done_down: list[NDArray[np.float64]] = []
    done_r: list[NDArray[np.float64]] = []
    pieces = 0
    for level in range(max_split + 1):
        up, down, rad = _piece_bounds(d1, net, u0, u1)
        fail = (up > t_up * (1 + tol) + tol) | (down > t_down * (1 + tol) + tol) | (rad < r_lim * (1 - tol) - tol)
        keep = ~fail if level < max_split else np.ones_like(fail)
        done_up.append(up[keep])
        done_down.append(down[keep])
        done_r.append(rad[keep])
        pieces += int(keep.sum())
        if keep.all():
            break
        mid = 0.5 * (u0[~keep] + u1[~keep])
        u0, u1 = np.concatenate([u0[~keep], mid]), np.concatenate([mid, u1[~keep]])
    climb = math.degrees(math.atan(float(np.concatenate(done_up).max(initial=0.0))))
    descent = math.degrees(math.atan(float(np.concatenate(done_down).max(initial=0.0))))
    rmin = float(np.concatenate(done_r).min(initial=math.inf))
    unproven = []
    if up_lim is not None and climb > up_lim + 1e-7:
        unproven.append(f"climb: bound {climb:.3g} deg > {up_lim:g}")
    if down_lim is not None and descent > down_lim + 1e-7:
        unproven.append(f"descent: bound {descent:.3g} deg > {down_lim:g}")
    if radius is not None and rmin < radius * (1 - 1e-7):
        unproven.append(f"turn radius: bound {rmin:.3g} < {radius:g}")
    return {"max_climb_deg": climb, "max_descent_deg": descent, "min_turn_radius": rmin, "proven": not unproven,
            "unproven": unproven, "pieces": pieces}


def sampled_limits(points: ArrayLike) -> tuple[float, float, float]:
    """Steepest climb, steepest descent (degrees) and smallest turn radius of dense samples ``(m, 3)``.

    A check of a curve at its samples, independent of :func:`prove_limits`: the angle of each
    chord, and the radius of the circle through each three consecutive ground points
    (``inf`` where they are collinear). Sampled densely, these approach the curve's own values.
    """
    p = np.asarray(points, dtype=float)
    d = np.diff(p, axis=0)
    ang = np.degrees(np.arctan2(d[:, 2], np.hypot(d[:, 0], d[:, 1])))
    a, b, c = p[:-2, :2], p[1:-1, :2], p[2:, :2]
    ab, bc, ca = (np.linalg.norm(b - a, axis=1), np.linalg.norm(c - b, axis=1), np.linalg.norm(a - c, axis=1))
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        circum = np.where(cross > 1e-15, ab * bc * ca / (2 * cross), np.inf)  # circumradius of three samples
    return float(ang.max()), float(-ang.min()), float(circum.min(initial=math.inf))
