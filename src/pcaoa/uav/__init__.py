"""UAV path planning in mountain areas (SPEC §9): terrain, scenarios, path model, cost, planners.

The parts compose like OMPL's: a :class:`~pcaoa.uav.world.terrain.Terrain` and a
:class:`~pcaoa.uav.scenario.Scenario` describe the world; :mod:`~pcaoa.uav.spline`
turns control points into a smooth path; :mod:`~pcaoa.uav.safety.constraints` and
:mod:`~pcaoa.uav.cost` score it; :class:`~pcaoa.uav.problem.UAVProblem` makes it a
:class:`pcaoa.Problem` any registered optimizer minimises; :func:`plan` runs a planner
and certifies the result.
"""

from __future__ import annotations

from typing import Any

from .problem import UAVProblem
from .random_scenarios import random_scenario
from .safety.constraints import Certification, certify
from .scenario import (
    Limits,
    Scenario,
    ScenarioError,
    Threat,
    get_preset,
    list_presets,
    load_scenario,
    scenario_from_dict,
    terrain_from_dict,
)
from .spline import bspline_basis, fit_control_points, smooth
from .world.terrain import AnalyticTerrain, Peak, Terrain

__all__ = [
    "AnalyticTerrain", "Peak", "Terrain", "terrain_from_dict", "Scenario", "Threat", "Limits", "ScenarioError",
    "scenario_from_dict", "load_scenario", "list_presets", "get_preset", "bspline_basis", "smooth",
    "fit_control_points", "certify", "Certification", "UAVProblem", "plan", "Plan", "PlannerOutput",
    "register_planner", "list_planners", "random_scenario",
]

_LAZY = {"plan", "Plan", "PlannerOutput", "register_planner", "list_planners"}


def __getattr__(name: str) -> Any:  # planner.py is imported on first use
    if name in _LAZY:
        from . import planner

        return getattr(planner, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
