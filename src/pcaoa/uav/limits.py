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
are tight for gentle spans and loose where the path turns or climbs sharply within one span.
Only the B-spline path model is covered (for ``kind="interp"`` the limits stay sampled).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .spline import control_net, derivative_tools, speed_matrix
from .vehicle import climb_limits

if TYPE_CHECKING:
    from .scenario import Scenario

__all__ = ["prove_limits"]


def prove_limits(scenario: Scenario, control_points: ArrayLike, kind: str = "bspline") -> dict[str, Any] | None:
    """Rigorous bounds of the climb, descent angle and turn radius of a B-spline path.

    Returns
    -------
    dict or None
        ``None`` when the scenario sets none of these limits or the path is not a B-spline;
        else ``max_climb_deg``, ``max_descent_deg`` (upper bounds over the whole curve; ``90``
        where a span cannot be bounded), ``min_turn_radius`` (a lower bound; ``0`` likewise),
        ``proven`` (every set limit holds by these bounds) and ``unproven`` (what does not).
    """
    up, down = climb_limits(scenario)
    radius = getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None)
    if kind != "bspline" or (up is None and down is None and radius is None):
        return None
    ctrl = np.asarray(control_points, dtype=float).reshape(-1, 3)
    net = control_net(ctrl, scenario.start, scenario.goal)
    n = ctrl.shape[0]
    Q = speed_matrix(n, kind) @ net  # hodograph control vectors
    _, knots, D2 = derivative_tools(n, kind)
    C2 = np.einsum("sqm,mc->sqc", D2, net)[..., :2]  # (x'', y'') at the knots, left and right
    spans = knots.size - 1
    climb = descent = 0.0
    rmin = math.inf
    for s in range(spans):
        q = Q[s:s + 3]
        mean = q[:, :2].sum(axis=0)
        norm = float(np.hypot(*mean))
        a = q[:, :2] @ (mean / norm) if norm > 0 else np.zeros(3)
        amin = float(a.min())
        if amin <= 0:  # the ground track may stop or turn back on this span: nothing can be bounded
            climb, descent, rmin = 90.0, 90.0, 0.0
            continue
        climb = max(climb, math.degrees(math.atan(max(float((q[:, 2] / a).max()), 0.0))))
        descent = max(descent, math.degrees(math.atan(max(float((-q[:, 2] / a).max()), 0.0))))
        e = mean / norm
        perp = np.array([-e[1], e[0]])
        ends = np.vstack([C2[1, s], C2[0, s + 1]])  # (x'', y'') at the span's two ends
        cross = (float(np.abs(a).max()) * float(np.abs(ends @ perp).max())
                 + float(np.abs(q[:, :2] @ perp).max()) * float(np.abs(ends @ e).max()))
        rmin = min(rmin, amin**3 / cross if cross > 0 else math.inf)
    unproven = []
    if up is not None and climb > up + 1e-9:
        unproven.append(f"climb: bound {climb:.3g} deg > {up:g}")
    if down is not None and descent > down + 1e-9:
        unproven.append(f"descent: bound {descent:.3g} deg > {down:g}")
    if radius is not None and rmin < radius - 1e-9:
        unproven.append(f"turn radius: bound {rmin:.3g} < {radius:g}")
    return {"max_climb_deg": climb, "max_descent_deg": descent, "min_turn_radius": rmin, "proven": not unproven,
            "unproven": unproven}
