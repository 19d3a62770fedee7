"""Every planner that is not an optimizer, and their registry (:mod:`.registry`).

* :mod:`.corridor`: the default planner (lattice corridors, adaptive B-spline, polish, proof);
* :mod:`.band_path`: the taut string inside the altitude band, and the ``terrain-follow`` planner
  on it (:mod:`.terrain_follow`);
* :mod:`.reference`: the reference optimum (the bounds ``lb1`` / ``ub``) and the ``reference``
  planner (:mod:`.reference.planner`);
* :mod:`.aca`: ant colony; :mod:`.ompl`: OMPL's sampling planners.

The planners import the safety room and the world model, never the edges (``cli``, ``viz``).
"""

from __future__ import annotations

from .registry import (
    PLANNER_MODULES,
    PlannerOutput,
    PlannerSpec,
    check_planner_params,
    describe_planners,
    get_planner,
    planner_names,
    planner_spec,
    register_planner,
)

__all__ = ["PLANNER_MODULES", "PlannerOutput", "PlannerSpec", "check_planner_params", "describe_planners",
           "get_planner", "planner_names", "planner_spec", "register_planner"]
