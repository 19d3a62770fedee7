"""The one function that says whether a path is feasible, and why not (the constraint issue).

A certification is feasible when its proof (SPEC §9.7: every point-constraint term over the
whole curve) holds and the flight limits hold: the sampled ``climb``, ``turn`` and ``radius``
terms are within :data:`FEAS_TOL` and, where one was made, the proof of the limits on the curve
(:func:`pcaoa.uav.safety.limits.prove_limits`) holds. A plan is feasible when its curve's certification
and every other part (its output polyline) are, and no planner refused the scenario (e.g.
``lb1 = inf``, no path exists).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["Verdict", "decide", "FEAS_TOL", "LIMIT_TERMS"]

#: absolute tolerance of the proof and of the sampled limit terms (length units)
FEAS_TOL = 1e-9
#: the sampled flight-limit terms a feasible path keeps within :data:`FEAS_TOL`
LIMIT_TERMS = ("climb", "turn", "radius")


@dataclass(frozen=True)
class Verdict:
    """``feasible`` and, when not, ``reason`` (the first cause, as reported in ``plan.json``)."""

    feasible: bool
    reason: str | None


def decide(proven: bool, proof_reason: str | None, terms: Mapping[str, float], limits: Mapping[str, Any] | None = None,
           *, parts: Sequence[Any] = (), refused: str | None = None, lift_reason: str | None = None,
           cannot_fly: str | None = None) -> Verdict:
    """Feasible or not, and why.

    Parameters
    ----------
    proven, proof_reason
        Outcome of the proof of the point constraints (``Proof.proven``, ``Proof.reason``).
    terms
        Sampled violation terms; those of :data:`LIMIT_TERMS` must be ``<= FEAS_TOL``.
    limits
        The proof of the vehicle limits on the curve (``{"proven": bool, "unproven": [...]}``), or
        ``None`` when none was made.
    parts
        Other certifications that must be feasible too (a plan's output polyline); each has
        ``feasible`` and ``reason``.
    refused
        A planner's reason that no feasible path exists (makes the verdict infeasible).
    lift_reason
        Why a lift failed; reported first when the verdict is infeasible.
    cannot_fly
        Why the vehicle cannot fly a proven path (SPEC §9.12: a leg against the wind, the energy
        reserve, an unproven loiter); makes an otherwise feasible verdict infeasible.
    """
    limits_ok = all(terms.get(k, 0.0) <= FEAS_TOL for k in LIMIT_TERMS)
    feasible, reason = bool(proven and limits_ok), proof_reason
    if proven and not limits_ok:
        reason = "flight limits exceeded: " + ", ".join(f"{k} {terms[k]:.3g}" for k in LIMIT_TERMS
                                                        if terms.get(k, 0.0) > FEAS_TOL)
    if limits is not None and not limits["proven"]:
        why = f"vehicle limit not proven on the curve ({'; '.join(limits['unproven'])})"
        if feasible:  # proven clear of terrain, threats, box and band, but a vehicle limit is not proven
            reason = why[:-1] + "; the dense samples pass)"
        else:
            reason = f"{reason}; {why}" if reason else why
        feasible = False
    if cannot_fly is not None and feasible and all(bool(p.feasible) for p in parts) and refused is None:
        return Verdict(False, cannot_fly)
    if not parts and refused is None:
        return Verdict(feasible, reason)
    whole = feasible and all(bool(p.feasible) for p in parts) and refused is None
    if refused is not None:
        return Verdict(False, refused)
    if whole:
        return Verdict(True, reason)
    return Verdict(False, lift_reason or reason or next((p.reason for p in parts if p.reason), None))
