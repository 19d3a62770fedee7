import json

import numpy as np
import pytest
from _support import sphere

import pcaoa
from pcaoa.errors import BudgetError, ObjectiveError, ParameterError, ShapeError, UnknownAlgorithmError


def test_result_fields_and_history(sphere_problem):
    res = pcaoa.minimize(sphere_problem, algorithm="aoa", max_iter=20, rng=3)
    for name in ("x", "fun", "nfev", "nit", "time_s", "message", "algorithm", "params", "seed", "history"):
        assert hasattr(res, name)
    assert res.nit == 20 and res.message == "max_iter reached"
    assert res.algorithm == "aoa" and res.params["pop_size"] == 40
    # history: one record after the initial population, then one per iteration
    assert list(res.history.nit) == list(range(0, 21))
    assert np.all(np.diff(res.history.best) <= 0)
    assert res.history.nfev[-1] == res.nfev == 40 * 21
    assert res.fun == pytest.approx(sphere(res.x[None])[0])
    json.loads(res.to_json())


def test_seed_is_recorded_and_repeats_the_run(sphere_problem):
    a = pcaoa.minimize(sphere_problem, algorithm="pcaoa", max_iter=30)
    b = pcaoa.minimize(sphere_problem, algorithm="pcaoa", max_iter=30, rng=a.seed)
    assert a.fun == b.fun and np.array_equal(a.x, b.x)


def test_max_evals_is_never_exceeded_and_derives_iterations(sphere_problem):
    res = pcaoa.minimize(sphere_problem, algorithm="aoa", max_evals=1000, rng=0)
    assert res.nfev == 1000
    assert res.message == "max_evals reached"
    # T derived from the budget: (1000 - 40) / 40 = 24 iterations
    assert res.nit == 24


def test_partial_final_batch_is_truncated(sphere_problem):
    res = pcaoa.minimize(sphere_problem, algorithm="aoa", max_evals=1010, max_iter=100, rng=0)
    # the 25th iteration's batch is cut after 10 of its 40 candidates; the rest count as not
    # evaluated (+inf), so the iteration still completes and is recorded once
    assert res.nfev == 1010 and res.nit == 25
    assert res.history.nit[-1] == 25 and res.history.nfev[-1] == 1010
    assert res.message == "max_evals reached"


def test_callback_can_stop(sphere_problem):
    seen = []

    def cb(info):
        seen.append(info["nit"])
        return info["nit"] == 5

    res = pcaoa.minimize(sphere_problem, algorithm="caoa", max_iter=50, rng=0, callback=cb)
    assert res.nit == 5 and seen == [1, 2, 3, 4, 5] and res.message == "stopped by callback"


def test_unknown_algorithm_suggests_names(sphere_problem):
    with pytest.raises(UnknownAlgorithmError, match="Did you mean 'pcaoa'"):
        pcaoa.minimize(sphere_problem, algorithm="pcao")


def test_unknown_parameter_lists_valid_ones(sphere_problem):
    with pytest.raises(ParameterError, match="unknown parameter.*'popsize'.*pop_size"):
        pcaoa.minimize(sphere_problem, algorithm="aoa", popsize=10)


@pytest.mark.parametrize("kw", [{"pop_size": 0}, {"pop_size": 2.5}, {"alpha": -1.0}, {"phase_rule": "x"},
                                {"moa_min": 0.9, "moa_max": 0.2}, {"variant": "matlab"}])
def test_out_of_range_parameters_raise(sphere_problem, kw):
    with pytest.raises(ParameterError):
        pcaoa.minimize(sphere_problem, algorithm="aoa", max_iter=2, **kw)


@pytest.mark.parametrize("kw", [{"max_iter": 0}, {"max_iter": -3}, {"max_evals": 0}, {"max_iter": 1.5},
                                {"max_evals": "10"}])
def test_bad_budgets_raise(sphere_problem, kw):
    with pytest.raises(BudgetError):
        pcaoa.minimize(sphere_problem, algorithm="aoa", **kw)


def test_nan_objective_raises_by_default_and_names_the_candidate():
    def f(X):
        y = np.sum(X**2, axis=1)
        y[0] = np.nan
        return y

    with pytest.raises(ObjectiveError, match="NaN.*nan_policy='inf'"):
        pcaoa.minimize(f, [(-1, 1)] * 2, algorithm="aoa", max_iter=2, rng=0)


def test_nan_policy_inf_treats_nan_as_worst():
    def f(X):
        y = np.sum(X**2, axis=1)
        return np.where(X[:, 0] > 0, np.nan, y)

    res = pcaoa.minimize(f, [(-1, 1)] * 2, algorithm="aoa", max_iter=5, rng=0, nan_policy="inf")
    assert np.isfinite(res.fun) and res.x[0] <= 0


def test_wrong_output_shape_raises():
    with pytest.raises(ShapeError):
        pcaoa.minimize(lambda X: np.ones((len(X), 2)), [(-1, 1)] * 2, algorithm="aoa", max_iter=2)


def test_bad_rng_raises(sphere_problem):
    with pytest.raises(ParameterError, match="rng"):
        pcaoa.minimize(sphere_problem, algorithm="aoa", max_iter=2, rng="seed")


def test_ask_tell_protocol_by_hand(sphere_problem):
    opt = pcaoa.get_optimizer("caoa")(sphere_problem, max_iter=10, rng=0)
    events = []
    while opt.t < 10:
        X = opt.ask()
        events.append(opt.tell(X, sphere(X)))
    assert events[0] == "init" and events.count("iteration") == 10
    fresh = pcaoa.get_optimizer("caoa")(sphere_problem, max_iter=10, rng=0)
    with pytest.raises(ShapeError):
        X = fresh.ask()
        fresh.tell(X, [1.0, 2.0, 3.0])
