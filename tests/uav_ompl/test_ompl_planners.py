"""OMPL planners: validity, budget, reproducibility, missing extra, the plan() route."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from dataclasses import dataclass

import numpy as np
import pytest

from pcaoa.errors import BudgetError, MissingDependencyError, ParameterError
from pcaoa.uav.planners import ompl as om

PLANNERS = ["RRTstar", "InformedRRTstar", "BITstar"]


@dataclass
class _Flat:
    """Stand-in terrain: flat ground at height 0."""

    slope_bound: float = 0.0

    def height(self, x, y):
        return np.zeros(np.broadcast(np.asarray(x), np.asarray(y)).shape)


@dataclass(frozen=True)
class _Threat:
    x: float
    y: float
    radius: float
    top: float


@dataclass(frozen=True)
class _Limits:
    max_climb_deg: float | None = None
    max_turn_deg: float | None = None


@dataclass
class _Scen:
    """Stand-in scenario: a 10 x 10 x 5 box over flat ground with one tall threat in the middle."""

    bounds: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    terrain: object
    clearance: float = 0.5
    threats: tuple = ()
    limits: _Limits = _Limits()
    name: str = "standin"


def _standin() -> _Scen:
    return _Scen(bounds=np.array([[0.0, 10], [0, 10], [0, 5]]), start=np.array([1.0, 5, 1]),
                 goal=np.array([9.0, 5, 1]), terrain=_Flat(), threats=(_Threat(5.0, 5.0, 2.0, 10.0),))


def test_missing_ompl_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ompl", None)
    with pytest.raises(MissingDependencyError, match=r"pip install pcaoa\[ompl\]"):
        om._import_ompl()


def test_validity_standin_threat_and_ground():
    v = om._Validity(_standin(), margin=0.1)
    assert v.points_ok(np.array([[3.0, 1.0, 2.0]]))
    assert not v.points_ok(np.array([[5.0, 5.0, 2.0]]))  # inside the threat
    assert not v.points_ok(np.array([[3.0, 1.0, 0.55]]))  # below clearance + margin
    assert not v.points_ok(np.array([[3.0, 1.0, 6.0]]))  # above the box
    assert not v.motion(np.array([1.0, 5, 1]), np.array([9.0, 5, 1]))  # straight through the threat
    assert v.motion(np.array([1.0, 1, 1]), np.array([9.0, 1, 1]))


ompl = pytest.importorskip("ompl")


def _vertices_ok(scen, V, clearance_slack=1e-9):
    P = om._densify(V, 0.01)
    horiz = np.hypot(P[:, 0] - 5.0, P[:, 1] - 5.0)
    return bool(np.all(horiz >= 2.0 - clearance_slack) and np.all(P[:, 2] >= scen.clearance - clearance_slack))


@pytest.mark.parametrize("planner", PLANNERS)
def test_standin_path_avoids_threat(planner):
    scen = _standin()
    sol = om.solve_ompl(scen, planner, seed=3, max_iter=400, time_limit=5.0)
    assert sol.exact
    assert _vertices_ok(scen, sol.vertices)
    assert np.allclose(sol.path[0], scen.start) and np.allclose(sol.path[-1], scen.goal)
    assert 8.0 < sol.length < 12.0  # around the cylinder: a bit more than the 8 of the blocked line
    assert np.max(np.linalg.norm(np.diff(sol.path, axis=0), axis=1)) <= 0.5 + 1e-9


def test_bad_parameters_and_budgets():
    scen = _standin()
    with pytest.raises(ParameterError, match="unknown parameter"):
        om.solve_ompl(scen, "RRTstar", seed=1, max_iter=10, samples_per_batch=5)
    with pytest.raises(ParameterError, match="goal_bias"):
        om.solve_ompl(scen, "RRTstar", seed=1, max_iter=10, goal_bias=2.0)
    with pytest.raises(ParameterError, match="unknown OMPL planner"):
        om.solve_ompl(scen, "PRM", seed=1, max_iter=10)
    with pytest.raises(BudgetError):
        om.solve_ompl(scen, "RRTstar", seed=1, max_iter=0)
    with pytest.raises(BudgetError):
        om.solve_ompl(scen, "RRTstar", seed=1, time_limit=-1.0)
    with pytest.raises(ParameterError, match="seeds"):
        om.solve_ompl(scen, "RRTstar", seed=0, max_iter=10)


def _paper():
    from pcaoa.uav.scenario import get_preset

    return get_preset("paper")


@pytest.mark.parametrize("name", sorted(om.OMPL_PLANNERS))
def test_paper_plan_certified_within_time_limit(name):
    from pcaoa.uav.planner import plan

    plan("paper", name, seed=0, max_iter=5)  # warm the lazy imports (scipy's LP, the spline code)
    t0 = time.perf_counter()
    p = plan("paper", name, seed=11, time_limit=1.0)
    elapsed = time.perf_counter() - t0
    assert p.feasible
    assert elapsed < 1.0 + 0.5
    assert p.params["exact"] and p.params["lift_certified"]
    assert 160.758 < p.length < 200.0  # above the straight line, below a wild detour
    assert p.nfev == p.params["state_checks"] + p.params["motion_checks"] > 0


@pytest.mark.parametrize("name", sorted(om.OMPL_PLANNERS))
def test_plan_same_seed_same_path(name):
    from pcaoa.uav.planner import plan

    a = plan("paper", name, seed=4, max_iter=120)
    b = plan("paper", name, seed=4, max_iter=120)
    np.testing.assert_array_equal(a.control_points, b.control_points)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.params["ompl_seed"] == b.params["ompl_seed"]


def test_plan_registry_lists_ompl():
    from pcaoa.uav.planner import describe_planners, list_planners

    assert set(om.OMPL_PLANNERS) <= set(list_planners())
    desc = {d["name"]: d for d in describe_planners()}
    assert "Gammell" in desc["ompl-bitstar"]["reference"]


@pytest.mark.parametrize("planner", PLANNERS)
def test_same_seed_same_path_in_process(planner):
    sc = _paper()
    a = om.solve_ompl(sc, planner, seed=5, max_iter=150)
    other = om.solve_ompl(sc, planner, seed=6, max_iter=150)
    b = om.solve_ompl(sc, planner, seed=5, max_iter=150)
    assert a.iterations == b.iterations == 150
    np.testing.assert_array_equal(a.path, b.path)
    assert not np.array_equal(a.vertices, other.vertices) or a.length != other.length


_CHILD = """
import json, sys
from pcaoa.uav.scenario import get_preset
from pcaoa.uav.planners.ompl import solve_ompl
s = solve_ompl(get_preset("paper"), sys.argv[1], seed=5, max_iter=150)
print(json.dumps(s.vertices.tolist()))
"""


def test_same_seed_same_path_fresh_process():
    sc = _paper()
    here = om.solve_ompl(sc, "InformedRRTstar", seed=5, max_iter=150)
    out = subprocess.run([sys.executable, "-c", _CHILD, "InformedRRTstar"], capture_output=True, text=True,
                         check=True, timeout=120)
    there = np.array(json.loads(out.stdout.strip().splitlines()[-1]))
    np.testing.assert_array_equal(here.vertices, there)


def test_fit_and_lift_clears_the_ground_on_a_hugging_polyline():
    from pcaoa.uav.spline import fit_control_points, smooth

    sc = _paper()
    sol = om.solve_ompl(sc, "InformedRRTstar", seed=2, max_iter=300, extra_clearance=0.2)
    plain = smooth(fit_control_points(sol.path, 5, sc.start, sc.goal, bounds=sc.bounds), sc.start, sc.goal,
                   n_samples=2000)
    ctrl, ok = om.fit_and_lift(sc, sol.path, 5)
    lifted = smooth(ctrl, sc.start, sc.goal, n_samples=2000)
    assert ok
    assert np.allclose(lifted[:, :2], plain[:, :2], atol=1e-6)  # same ground track
    assert np.all(lifted[:, 2] >= plain[:, 2] - 1e-9)  # only raised
