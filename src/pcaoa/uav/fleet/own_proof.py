"""Each vehicle's own proof of feasibility on the polyline it flies (SPEC §9.7, for polylines).

On a straight piece of length ``ℓ`` with end margins ``g0, g1``, a margin that is ``K``-Lipschitz
along the piece is at least ``(g0 + g1)/2 - K ℓ/2`` on it. Terrain margin ``z - T(x, y) - clearance``:
``K = sqrt(1 + L²)`` with ``L`` the local slope bound of the terrain over the disc of radius ``ℓ/2``
around the piece's midpoint (:func:`pcaoa.uav.slopes.local_slope_bound`), which holds the
piece's ground track. Threat margin ``max(d - r, z - top)`` (``d`` the horizontal distance to the
axis): ``K = 1``. The box holds exactly when every vertex is inside (the box is convex). Pieces are
bisected until every bound is ``>= -tol`` (proven), a sampled margin is ``< -tol`` (violated) or a
work limit is reached (unproven).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..slopes import local_slope_bound

__all__ = ["OwnProof", "prove_path"]

FloatArray = NDArray[np.float64]
TOL = 1e-9


@dataclass(frozen=True)
class OwnProof:
    """Outcome of a vehicle's own proof.

    Attributes
    ----------
    proven
        Every point of the polyline is inside the box, ``clearance`` above the terrain and outside the threats.
    clearance_lower_bound
        Rigorous lower bound of ``z - T(x, y)`` over the polyline (compare with ``clearance``).
    min_clearance
        Smallest sampled ``z - T``.
    reason
        Why it is not proven (``None`` when it is).
    n_evaluated
        Points evaluated.
    """

    proven: bool
    clearance_lower_bound: float
    min_clearance: float
    reason: str | None
    n_evaluated: int

    def to_dict(self) -> dict[str, Any]:
        return {"proven": self.proven, "clearance_lower_bound": self.clearance_lower_bound,
                "min_clearance": self.min_clearance, "reason": self.reason, "n_evaluated": self.n_evaluated}


def _margins(scenario: Any, p: FloatArray, thr: FloatArray) -> tuple[FloatArray, FloatArray]:
    clear = p[:, 2] - np.asarray(scenario.terrain.height(p[:, 0], p[:, 1]), dtype=float)
    if thr.shape[0]:
        d = np.hypot(p[:, 0:1] - thr[:, 0], p[:, 1:2] - thr[:, 1])
        tm = np.maximum(d - thr[:, 2], p[:, 2:3] - thr[:, 3]).min(axis=1)
    else:
        tm = np.full(p.shape[0], np.inf)
    return clear, tm


def prove_path(scenario: Any, path: Any, *, max_evals: int = 400_000, max_depth: int = 40) -> OwnProof:
    """Prove a polyline feasible in ``scenario`` (see the module docstring)."""
    P = np.asarray(path, dtype=float)
    lo, hi = np.asarray(scenario.bounds, dtype=float).T
    outside = (P < lo - TOL) | (P > hi + TOL)
    cl_req = float(scenario.clearance)
    thr = np.array([[t.x, t.y, t.radius, t.top] for t in scenario.threats], dtype=float).reshape(-1, 4)
    c_all, t_all = _margins(scenario, P, thr)
    n_eval = P.shape[0]
    min_clear = float(c_all.min())
    if outside.any():
        k = int(np.argwhere(outside)[0, 0])
        return OwnProof(False, min_clear, min_clear, f"vertex {k} {P[k].round(4).tolist()} is outside the box", n_eval)
    a, b = P[:-1], P[1:]
    ca, cb, ta, tb = c_all[:-1], c_all[1:], t_all[:-1], t_all[1:]
    bound = np.inf
    depth = 0
    while a.shape[0]:
        bad_c = np.minimum(ca, cb) - cl_req < -TOL
        bad_t = np.minimum(ta, tb) < -TOL
        if bad_c.any() or bad_t.any():
            k = int(np.flatnonzero(bad_c | bad_t)[0])
            what = "below terrain + clearance" if bad_c[k] else "inside a threat"
            return OwnProof(False, min(bound, min_clear), min_clear,
                            f"a point near {a[k].round(4).tolist()} is {what}", n_eval)
        ell = np.linalg.norm(b - a, axis=1)
        mid = 0.5 * (a + b)
        L = local_slope_bound(scenario.terrain, mid[:, 0], mid[:, 1], 0.5 * ell)
        lb_c = 0.5 * (ca + cb) - 0.5 * np.sqrt(1 + L * L) * ell
        lb_t = 0.5 * (ta + tb) - 0.5 * ell
        ok = (lb_c - cl_req >= -TOL) & (lb_t >= -TOL)
        if ok.any():
            bound = min(bound, float(lb_c[ok].min()))
        if ok.all():
            break
        depth += 1
        keep = ~ok
        if depth > max_depth or n_eval + int(keep.sum()) > max_evals:
            return OwnProof(False, min(bound, float(lb_c[keep].min())), min_clear,
                            f"unproven: {int(keep.sum())} pieces left after {depth} bisections", n_eval)
        a, b, ca, cb, ta, tb, mid = a[keep], b[keep], ca[keep], cb[keep], ta[keep], tb[keep], mid[keep]
        cm, tm = _margins(scenario, mid, thr)
        n_eval += mid.shape[0]
        min_clear = min(min_clear, float(cm.min()))
        a, b = np.concatenate([a, mid]), np.concatenate([mid, b])
        ca, cb = np.concatenate([ca, cm]), np.concatenate([cm, cb])
        ta, tb = np.concatenate([ta, tm]), np.concatenate([tm, tb])
    return OwnProof(True, min(bound, min_clear), min_clear, None, n_eval)
