"""Fleets: several UAVs in one world, deconflicted in space and time, with proven separation (SPEC §9.9).

* :mod:`.scenario`: fleet documents (``fleet``, ``separation``, ``deconfliction``), validated strictly;
* :mod:`.presets`: the ``crossing`` and ``depot-N`` presets and :func:`random_fleet_scenario`;
* :mod:`.trajectory`: a polyline flown at piecewise-constant speed after a departure time;
* :mod:`.separation`: the pairwise proof of separation and the conflict detection;
* :mod:`.index`: the space-time index (time slabs, k-d tree ball queries) that picks the pairs
  to prove and to search in large fleets;
* :mod:`.jobs`: the per-vehicle single plans and lower bounds, inline, on local processes or on Dask;
* :mod:`.deconflict`: local changes (speed, vertical / lateral shifts, undo, delays) by the
  ``prioritized`` and ``negotiate`` methods;
* :mod:`.plan`: :func:`plan_fleet`, the single plans, deconfliction and proofs, ``plan.json``.
"""

from __future__ import annotations

from typing import Any

from .deconflict import DeconflictionLimits, deconflict
from .presets import crossing_doc, fleet_preset_names, random_fleet_scenario
from .scenario import FleetScenario, Vehicle, fleet_from_dict, is_fleet_doc, load_fleet
from .separation import prove_pair, prove_separation
from .trajectory import Trajectory

__all__ = ["FleetScenario", "Vehicle", "fleet_from_dict", "is_fleet_doc", "load_fleet", "crossing_doc",
           "fleet_preset_names", "random_fleet_scenario", "Trajectory", "prove_pair", "prove_separation",
           "DeconflictionLimits", "deconflict", "plan_fleet", "FleetPlan"]


def __getattr__(name: str) -> Any:  # plan.py (and the planners) are imported on first use
    if name in ("plan_fleet", "FleetPlan"):
        from . import plan

        return getattr(plan, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
