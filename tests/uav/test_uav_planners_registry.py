"""One planner registry: explicit modules, duplicates refused, parameters declared with Param specs."""

from __future__ import annotations

import pytest

from pcaoa.errors import ParameterError, RegistryError
from pcaoa.optimizers.params import Param
from pcaoa.uav.planner import describe_planners, list_planners, plan, register_planner
from pcaoa.uav.planners.registry import PLANNER_MODULES, check_planner_params, planner_names


def test_builtin_planners_come_from_the_explicit_module_list():
    names = planner_names()
    assert PLANNER_MODULES == ("aca", "reference", "ompl", "terrain_follow")
    assert {"aca", "reference", "ompl-rrtstar", "ompl-informed-rrtstar", "ompl-bitstar"} <= set(names)
    assert set(names) <= set(list_planners()) and "pcaoa" in list_planners()


def test_a_taken_name_is_refused():
    with pytest.raises(RegistryError, match="already registered"):
        register_planner("aca", lambda *a, **k: None, "x", "y")


def test_parameters_are_declared_with_param_specs_and_checked_before_planning():
    rows = {r["name"]: r for r in describe_planners()}
    assert rows["aca"]["params"]["ants"]["default"] == 40
    assert rows["ompl-bitstar"]["params"]["samples_per_batch"]["doc"]
    with pytest.raises(ParameterError, match="ants"):
        plan("paper", "aca", ants=0, max_iter=1)
    with pytest.raises(ParameterError, match="unknown parameter"):
        plan("paper", "aca", nosuch=1, max_iter=1)
    assert check_planner_params("aca", {"rho": 0.5}) == {"rho": 0.5}
    with pytest.raises(ParameterError, match="rho"):
        check_planner_params("aca", {"rho": 1.0})
    with pytest.raises(ParameterError, match="polish_fev"):
        check_planner_params("reference", {"polish_fev": 0})


def test_a_planner_with_specs_gets_normalised_values():
    seen = {}

    def fn(scenario, *, n_control, rng, max_iter, time_limit, width=3):
        from pcaoa.uav.planner import PlannerOutput
        from pcaoa.uav.spline import fit_control_points

        seen["width"] = width
        import numpy as np

        line = np.linspace(scenario.start, scenario.goal, 50)
        line[1:-1, 2] = 99.0
        return PlannerOutput(control_points=fit_control_points(line, n_control, scenario.start, scenario.goal))

    from pcaoa.optimizers.params import Int

    register_planner("test-specs", fn, "test", "none", {"width": Int(3, "a width", low=1)})
    plan("paper", "test-specs", width=5.0)
    assert seen["width"] == 5 and isinstance(seen["width"], int)
    assert isinstance(Int(3), Param)
