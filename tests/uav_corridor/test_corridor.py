"""The corridor planner (issue 12): presets, infeasible wall, auto control points, parameters."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pcaoa.cli import main
from pcaoa.errors import ParameterError, UnknownAlgorithmError
from pcaoa.uav import random_scenario, scenario_from_dict
from pcaoa.uav.planner import DEFAULT_ALGORITHM, plan
from pcaoa.uav.planners.corridor import auto_control_points, prove
from pcaoa.uav.planners.reference.bound import cut_lower_bound
from pcaoa.uav.scenario import get_preset, list_presets


def _proven(p: object) -> bool:
    """Proven feasible: the plan's proof (SPEC 9.7) says so, with a bound of z - T at least the clearance."""
    cert = p.certification  # type: ignore[attr-defined]
    ok, _, info = prove(p.scenario, p.control_points, spacing=0.05, ds=0.5)  # type: ignore[attr-defined]
    return bool(cert.proven) and cert.clearance_lower_bound >= p.scenario.clearance and ok  # type: ignore[attr-defined]


@pytest.mark.parametrize("name", list_presets())
def test_corridor_on_each_preset_is_proven_feasible(name: str) -> None:
    p = plan(name, seed=1)
    assert p.algorithm == DEFAULT_ALGORITHM == "corridor"
    assert p.feasible and _proven(p)
    stages = p.params["stages"]
    assert {"global", "fit", "polish", "proof"} <= set(stages)
    assert all(v["time_s"] >= 0 for v in stages.values())
    assert stages["global"]["lengths"] and p.params["n_control_used"] == p.control_points.shape[0]


def test_wall_higher_than_the_box_is_infeasible_with_lb1_inf() -> None:
    sc = scenario_from_dict(random_scenario(0, wall=True))
    t0 = time.perf_counter()
    p = plan(sc, seed=0)
    assert time.perf_counter() - t0 < 60
    assert not p.feasible
    assert p.extra["reason"].startswith("lb1 = inf")
    assert math.isinf(p.params["lb1"])
    assert p.to_dict()["extra"]["reason"].startswith("lb1 = inf")


def test_auto_control_points_for_an_optimizer_and_a_fixed_number_for_corridor() -> None:
    sc = get_preset("ridge")
    n = auto_control_points(sc)
    p = plan(sc, "pcaoa", seed=0, max_iter=3, n_control="auto")
    assert p.control_points.shape == (n, 3) and p.extra["n_control_auto"] == n and n > 5
    q = plan(sc, seed=0, n_control=7)
    assert q.control_points.shape == (7, 3)
    with pytest.raises(ParameterError):
        plan(sc, "pcaoa", n_control="many")


def test_refine_runs_any_optimizer_and_bad_parameters_are_named() -> None:
    p = plan("paper", seed=2, refine="pcaoa", refine_evals=200)
    run = p.params["stages"]["polish"]["runs"][0]
    assert run["optimizer"] == "pcaoa" and 0 < run["nfev"] <= 200
    assert p.feasible
    with pytest.raises(UnknownAlgorithmError, match="refine"):
        plan("paper", refine="nope")
    with pytest.raises(ParameterError, match="unknown corridor parameter"):
        plan("paper", colour="red")


def test_cli_control_points_auto(tmp_path: object, capsys: pytest.CaptureFixture[str]) -> None:
    out = str(tmp_path)
    assert main(["plan", "-s", "ridge", "-a", "pcaoa", "-n", "2", "-c", "auto", "--no-plots", "-o", out, "-q"]) == 0
    with pytest.raises(SystemExit) as exc:
        main(["plan", "-c", "zero", "--no-plots", "-o", out])
    assert exc.value.code == 2
    assert "positive integer or 'auto'" in capsys.readouterr().err


def _check_plan_against_lb1(seed: int) -> None:
    sc = scenario_from_dict(random_scenario(seed, peaks=4, threats=seed % 2))
    p = plan(sc, seed=seed)
    if not p.feasible:
        return
    assert _proven(p)
    lb1, _ = cut_lower_bound(sc, n_t=24, two_planes=False)  # a valid (if loose) lower bound
    assert p.length >= lb1 * (1 - 1e-12)
    assert p.length >= float(np.linalg.norm(sc.goal - sc.start))


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10**6))
def test_feasible_plans_are_proven_and_not_shorter_than_lb1(seed: int) -> None:
    _check_plan_against_lb1(seed)


@pytest.mark.slow
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10**6))
def test_feasible_plans_are_proven_and_not_shorter_than_lb1_many(seed: int) -> None:
    _check_plan_against_lb1(seed)
