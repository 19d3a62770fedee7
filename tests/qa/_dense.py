"""An independent dense check of a planned curve (QA): its own spline evaluation, its own margins."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import BSpline, CubicSpline


def curve_points(scenario, ctrl, kind: str = "bspline", n: int = 400_001) -> np.ndarray:
    """Points of the plan's curve at ``n`` uniform parameters, built with scipy directly."""
    net = np.vstack([np.asarray(scenario.start, float), np.asarray(ctrl, float).reshape(-1, 3),
                     np.asarray(scenario.goal, float)])
    m = net.shape[0]
    u = np.linspace(0.0, 1.0, n)
    if kind == "bspline":
        k = min(3, m - 1)
        t = np.concatenate([np.zeros(k), np.linspace(0.0, 1.0, m - k + 1), np.ones(k)])
        return BSpline(t, net, k)(u)
    return CubicSpline(np.linspace(0.0, 1.0, m), net, bc_type="natural")(u)


def margins(scenario, P: np.ndarray) -> dict[str, float]:
    """Smallest terrain (less clearance), box and threat margins over the points ``P``."""
    above = P[:, 2] - scenario.terrain.height(P[:, 0], P[:, 1])
    b = np.asarray(scenario.bounds, float)
    out = {"terrain": float((above - scenario.clearance).min()),
           "box": float(np.minimum(P - b[:, 0], b[:, 1] - P).min()),
           "spacing": float(np.linalg.norm(np.diff(P, axis=0), axis=1).max()),
           "length": float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())}
    thr = np.inf
    for t in scenario.threats:
        d = np.hypot(P[:, 0] - t.x, P[:, 1] - t.y)
        thr = min(thr, float(np.maximum(d - t.radius, P[:, 2] - t.top).min()))
    out["threat"] = thr
    return out
