"""Reference optimum, certified lower bound and optimality gap of a scenario (SPEC §9.5).

* :mod:`.bound`: the cut lower bound ``lb1`` (one plane, ordered pairs);
* :mod:`.chain`: longer ordered chains of planes, grown where the pair bound leaves a loose bracket;
* :mod:`.path`: lattice routes, shortcuts and ground-track refinement of ``ub``;
* :mod:`.hull`: the altitude profile over a ground track (upper convex hull) and the polyline report;
* :mod:`.compute`: :func:`compute_reference` with its cache, and the gap helpers;
* :mod:`.planner`: the ``reference`` planner built on it (registered when that module is imported,
  through :data:`pcaoa.registries.BUILTIN`; importing this package does not register it).
"""

from __future__ import annotations

from .compute import (
    ALGORITHM_VERSION,
    Reference,
    attach_reference,
    compute_reference,
    default_cache_dir,
    gap_table,
    scenario_key,
)

__all__ = ["ALGORITHM_VERSION", "Reference", "attach_reference", "compute_reference", "default_cache_dir",
           "gap_table", "scenario_key"]
