"""Safety: what "safe" means, said once (the constraint issue).

* :mod:`.constraint`: the :class:`Constraint` protocol and the ordered list of constraint kinds;
* :mod:`.builtin`: terrain + clearance, the box, the threat cylinders, the altitude band;
* :mod:`.zones`: no-fly zones (SPEC §9.11), the first constraint added through the protocol;
* :mod:`.settings`: :class:`ProofSettings`, the proof's and the cost's default spacings;
* :mod:`.feasible`: :func:`decide`, the one function that says feasible (and why not);
* :mod:`.turns`: :func:`~.turns.heading_change`, the heading change between two legs;
* :mod:`.validity`: :class:`~.validity.Validity`, the one prover (SPEC §9.7), which reads the
  constraints of its scenario from this list; :mod:`.threats` indexes the threat cylinders for it;
* :mod:`.constraints`: the cost's sampled terms (``TERMS``) and :func:`~.constraints.certify`;
* :mod:`.limits`: the proof of the climb / descent and turn-radius limits (SPEC §9.8);
* :mod:`.lift`: raising a curve by what its proof lacks, and proving it again (:mod:`.lift_lp`:
  its linear programme).

Terrain + clearance is :func:`.builtin.terrain_floor`; the threat cylinders' tests are the
methods of :class:`pcaoa.uav.safety.threats.ThreatIndex`.

This room imports the world model (:mod:`pcaoa.uav.world`) and the path model, never a planner
(tests/test_source_layout.py). Importing the package loads the constraint kinds only; the prover
and the rest are imported by name.
"""

from __future__ import annotations

from . import builtin as _builtin  # noqa: F401  (registers the built-in kinds, in rank order)
from . import zones as _zones  # noqa: F401
from .constraint import LIMIT_TERMS, Constraint, ConstraintKind, kinds, liftable_terms, register_kind, terms
from .feasible import Verdict, decide
from .settings import ProofSettings, proof_settings
from .zones import NoFlyZone, NoFlyZones, zone_index_of

__all__ = ["Constraint", "ConstraintKind", "LIMIT_TERMS", "kinds", "terms", "liftable_terms", "register_kind",
           "ProofSettings", "proof_settings", "Verdict", "decide", "NoFlyZone", "NoFlyZones", "zone_index_of"]
