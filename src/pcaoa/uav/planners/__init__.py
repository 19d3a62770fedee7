"""Planners that are not optimizers: ACA (:mod:`.aca`), the reference planner (:mod:`.reference`),
OMPL's sampling planners (:mod:`.ompl`), and their registry (:mod:`.registry`)."""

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
