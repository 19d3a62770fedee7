"""The constraint protocol: one description of "safe", read by the cost, the proof, the lift and the planners.

A *point constraint* says how far a point is from breaking it (its **margin**, ``>= 0`` when
satisfied), how fast that margin can change along a curve (its **Lipschitz rule**, which is what
the proof of SPEC §9.7 needs), whether raising a curve can repair it (its **lift rule**) and, for
planners that search above a floor, how it raises that floor. A *constraint kind* groups the
point constraints of one cost term (the band gives two proof terms, ``agl`` and ``alt``, and one
cost term, ``band``) and gives the cost's sampled violation.

One ordered list, :data:`KINDS` (built in :mod:`pcaoa.uav.safety.builtin`, plus the zones of
:mod:`pcaoa.uav.safety.zones`), drives:

* the cost terms, :data:`pcaoa.uav.safety.constraints.TERMS` (with the flight-limit terms
  ``climb``, ``turn``, ``radius``, which are not point constraints), in ``rank`` order;
* the cost's default weights (:func:`pcaoa.uav.cost.default_weights`: a kind's weight is 1
  when it is active in the scenario);
* the proof's term names and Lipschitz constants (:class:`pcaoa.uav.safety.validity.Validity`);
* the lift (:data:`pcaoa.uav.safety.lift.LIFTABLE`);
* the floor of the lattice planners (:meth:`pcaoa.uav.safety.validity.Validity.floor`: terrain +
  clearance, :func:`pcaoa.uav.safety.builtin.terrain_floor`, raised by each ``raised_floor``),
  the certified floor of the reference's lower bound (:meth:`~pcaoa.uav.safety.validity.Validity.piece_floor`)
  and the viewer's marks of bad samples.

Adding a constraint is one module with a kind (see CONTRIBUTING.md).
"""

from __future__ import annotations

from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = ["Constraint", "ConstraintKind", "Ground", "LIMIT_TERMS", "register_kind", "kinds", "terms", "liftable_terms"]

FloatArray = NDArray[np.float64]

#: flight-limit cost terms (not point constraints) and their report ranks
LIMIT_TERMS: dict[str, float] = {"climb": 3.0, "turn": 4.0, "radius": 6.0}


class Ground(NamedTuple):
    """The ground under points, as the proof sees it (SPEC §9.10).

    ``low``/``high``: the lower and upper envelopes of the terrain (the terrain itself without a
    source-raster bound); ``above``: ``z`` minus the source terrain (the reported clearance).
    """

    low: FloatArray
    high: FloatArray
    above: FloatArray


@runtime_checkable
class Constraint(Protocol):
    """One proof term: a margin of points and the rules the proof, the lift and the floor need.

    Attributes
    ----------
    name
        Proof term name (``Proof.lower`` / ``Proof.sampled`` keys).
    slope
        ``True``: the margin is ``sqrt(1 + L²)``-Lipschitz in arc length, ``L`` the terrain's slope
        bound there (terms that contain ``T(x, y)``); ``False``: 1-Lipschitz.
    liftable
        Raising the curve can repair a failing piece of this term.
    offset
        The margin takes the proof's ``offset`` (an extra distance demanded by a planner's check).
    """

    name: str
    slope: bool
    liftable: bool
    offset: bool

    def margin(self, P: FloatArray, ground: Ground | None) -> FloatArray:
        """Margin of points ``P`` ``(k, 3)`` (``ground``: the terrain under them, already computed; a
        constraint that does not read the terrain accepts ``None``)."""
        ...

    def raised_floor(self, x: FloatArray, y: FloatArray, pad: float) -> FloatArray | None:
        """The floor this constraint imposes at ``(x, y)`` (``None``: none beyond the terrain's)."""
        ...

    def piece_floor(self, e0: FloatArray, e1: FloatArray, low: FloatArray) -> FloatArray | None:
        """A floor this constraint imposes *everywhere* over each ground segment ``e0[i] -> e1[i]``.

        ``low`` is a lower bound of every feasible altitude above each segment (terrain + clearance,
        raised by the constraints before this one). The result must be one too (``-inf`` where this
        constraint adds nothing; ``None``: nowhere): the reference's lower bound ``lb1`` reads it.
        """
        ...


class ConstraintKind(Protocol):
    """A family of point constraints with one cost term.

    Attributes
    ----------
    term
        Cost term name (a key of ``Plan.terms``).
    rank
        Position in :data:`~pcaoa.uav.safety.constraints.TERMS` (report order).
    liftable
        Whether a lift can repair it (:data:`pcaoa.uav.safety.lift.LIFTABLE`).
    proof_terms
        The names of its proof terms (:attr:`Constraint.name`).
    """

    term: str
    rank: float
    liftable: bool
    proof_terms: tuple[str, ...]

    def active(self, scenario: Any) -> bool:
        """Whether the scenario has this constraint (its default cost weight is then 1)."""
        ...

    def violation(self, x: FloatArray, y: FloatArray, z: FloatArray, above: FloatArray, scenario: Any,
                  margin: float) -> FloatArray:
        """Pointwise violation of samples ``(S, N)`` (0 when satisfied), integrated by the cost."""
        ...

    def constraints(self, validity: Any) -> list[Constraint]:
        """The proof terms of this kind for a :class:`~pcaoa.uav.safety.validity.Validity` (empty if inactive)."""
        ...


_KINDS: list[ConstraintKind] = []


def register_kind(kind: ConstraintKind) -> ConstraintKind:
    """Add a constraint kind to the list (its term must be new)."""
    if any(k.term == kind.term for k in _KINDS) or kind.term in LIMIT_TERMS:
        from ...errors import RegistryError

        raise RegistryError(f"constraint term {kind.term!r} is already registered")
    _KINDS.append(kind)
    _KINDS.sort(key=lambda k: k.rank)
    return kind


def kinds() -> tuple[ConstraintKind, ...]:
    """Every registered constraint kind, in rank order."""
    return tuple(_KINDS)


def terms() -> tuple[str, ...]:
    """Cost term names (constraint kinds and flight limits) in report order."""
    ranked = [(k.rank, k.term) for k in _KINDS] + [(r, t) for t, r in LIMIT_TERMS.items()]
    return tuple(t for _, t in sorted(ranked))


def liftable_terms() -> tuple[str, ...]:
    """Proof terms a lift can repair (those of the liftable kinds)."""
    return tuple(n for k in _KINDS if k.liftable for n in k.proof_terms)
