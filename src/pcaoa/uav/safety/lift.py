"""Lift a spline by what its proof lacks, and prove it again (SPEC §9.7, issue 12).

A curve whose dense samples all pass may still fail its proof: it dips between two samples, or
it touches the terrain so closely that the bound cannot reach zero within the proof's limits.
Raising the interior control points' altitudes by ``δ >= 0`` leaves the ground track unchanged
and raises the curve at parameter ``u`` by ``B(u) @ δ`` (the basis is non-negative). For every
piece the proof left with a negative bound (deficit ``d`` at parameter ``u``) we ask
``B(u) @ δ >= f d + η`` and take the smallest total lift (a linear programme,
:func:`pcaoa.uav.safety.lift_lp.smallest_lift`: scipy's HiGHS, or the certified one-point optimum),
then prove the lifted curve again; ``f`` doubles on each of a bounded number of attempts.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..spline import SplineKind, basis_rows, control_net, smooth, smooth_params
from . import kinds, liftable_terms
from .constraints import Certification, certify
from .lift_lp import smallest_lift
from .validity import FEAS_TOL, validity_of

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["LiftResult", "prove_curve", "lift_to_proof", "LIFTABLE"]

FloatArray = NDArray[np.float64]

#: proof terms a lift can repair (raising the curve does not bring it back into the box): the liftable
#: constraint kinds of :mod:`pcaoa.uav.safety`
LIFTABLE = liftable_terms()
#: cost terms whose dense samples must pass before a lift is tried
_DENSE = tuple(k.term for k in kinds() if k.liftable or k.term == "box")


@dataclass
class LiftResult:
    """The (possibly lifted) control points and the certifications of their curve and polyline."""

    control_points: FloatArray
    curve: Certification
    polyline: Certification
    attempts: int = 0
    lift: FloatArray = field(default_factory=lambda: np.zeros(0))
    reason: str | None = None

    @property
    def proven(self) -> bool:
        return self.curve.proven and self.polyline.proven

    def info(self) -> dict[str, Any]:
        return {"attempts": self.attempts, "lift": self.lift.tolist(),
                "max_lift": float(self.lift.max()) if self.lift.size else 0.0, "reason": self.reason}


def prove_curve(scenario: Scenario, ctrl: FloatArray, *, kind: SplineKind, ds: float,
                spacing: float) -> tuple[Certification, Certification, FloatArray]:
    """Certify the spline of ``ctrl`` itself and its output polyline (samples at ``ds``); return both and it."""
    path = smooth(ctrl, scenario.start, scenario.goal, ds=ds, kind=kind)
    cert = certify(scenario, path, spacing, control_points=ctrl, kind=kind)
    poly = certify(scenario, path, spacing, control_points=ctrl)
    return cert, poly, path


def _requirements(scenario: Scenario, ctrl: FloatArray, kind: SplineKind, ds: float,
                  curve_fail: tuple[FloatArray, FloatArray], poly_fail: tuple[FloatArray, FloatArray, FloatArray]
                  ) -> tuple[FloatArray, FloatArray]:
    """Parameters ``u`` and deficits of the failing pieces of the curve's and the polyline's proofs."""
    u_c, d_c = curve_fail
    seg, t, d_p = poly_fail
    net = control_net(ctrl, scenario.start, scenario.goal)
    ug = smooth_params(net, ds, kind)  # the polyline's vertices, by parameter
    u_p = ug[seg] + t * (ug[np.minimum(seg + 1, ug.size - 1)] - ug[seg])
    return np.concatenate([u_c, u_p]), np.concatenate([d_c, d_p])


def lift_to_proof(scenario: Scenario, ctrl: FloatArray, *, kind: SplineKind, ds: float, spacing: float,
                  attempts: int = 5) -> LiftResult:
    """Prove the curve of ``ctrl``; if it fails only where a lift can help, lift and prove again.

    Parameters
    ----------
    scenario
        The scenario.
    ctrl
        Interior control points ``(n, 3)``.
    kind, ds, spacing
        Spline kind, the output polyline's sample spacing and the proof's initial spacing.
    attempts
        Lifts tried before giving up (0: prove only).

    Returns
    -------
    LiftResult
        ``reason`` says why no lift was tried or why it failed.
    """
    v = validity_of(scenario)
    ctrl = np.asarray(ctrl, dtype=float).reshape(-1, 3)
    n = ctrl.shape[0]
    zmax = float(np.asarray(scenario.bounds, dtype=float)[2, 1])
    cur = ctrl.copy()
    cert, poly, path = prove_curve(scenario, cur, kind=kind, ds=ds, spacing=spacing)
    first_cert, first_poly = cert, poly
    total = np.zeros(n)
    if not (cert.proven and poly.proven) and not all(
            c.terms.get(t, 0.0) <= FEAS_TOL for c in (cert, poly) for t in _DENSE):
        return LiftResult(ctrl, cert, poly, 0, total, "not lifted: the dense samples themselves are invalid; "
                          f"{cert.reason or poly.reason}")
    reason = None
    factor, eta = 1.5, 1e-6 * v.scale
    k = 0
    for k in range(1, attempts + 1):
        if cert.proven and poly.proven:
            return LiftResult(cur, cert, poly, k - 1, total, None)
        pc, pp = cert.proof, poly.proof
        terms = set(pc.fail_term) | set(pp.fail_term)
        if not terms <= set(LIFTABLE) or (pc.fail_t.size + pp.fail_t.size) == 0:
            reason = (f"not liftable: the proof fails on {sorted(terms - set(LIFTABLE)) or 'no piece'}; "
                      f"{cert.reason or poly.reason}")
            break
        u, d = _requirements(scenario, cur, kind, ds, (pc.fail_t, pc.fail_deficit),
                             (pp.fail_seg, pp.fail_t, pp.fail_deficit))
        key = np.round(u, 4)  # one row per parameter bin, the largest deficit
        order = np.lexsort((-d, key))
        first = np.concatenate([[True], np.diff(key[order]) != 0])
        u, d = u[order[first]], d[order[first]]
        B = basis_rows(u, n, kind)[:, 1:-1]  # sparse for the B-spline: the LP grows with the curve's length
        room = np.maximum(zmax - cur[:, 2], 0.0)
        x = smallest_lift(B, factor * d + eta, room)  # HiGHS unless one point's lift is the certified optimum
        if x is None:
            reason = (f"no lift of the interior control points within the box proves the curve "
                      f"(largest deficit {float(d.max()):.3g}, near parameter {float(u[np.argmax(d)]):.3f})")
            break
        cur = cur.copy()
        cur[:, 2] += x
        total += x
        factor *= 2.0
        cert, poly, path = prove_curve(scenario, cur, kind=kind, ds=ds, spacing=spacing)
    else:
        if cert.proven and poly.proven:
            return LiftResult(cur, cert, poly, k, total, None)
        reason = f"still not proven after {attempts} lift(s): {cert.reason or poly.reason}"
    return LiftResult(ctrl, first_cert, first_poly, k, np.zeros(n), reason)  # the unlifted curve, not proven
