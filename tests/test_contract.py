"""Contract tests run for every registered optimizer and each of its variants.

Every optimizer gets, for free: results inside the bounds, the FE budget never
exceeded, same seed -> same result, different seeds -> different results, and a
comparison with uniform random search on a *shifted* sphere (optimum off the
diagonal), where centre-biased algorithms are exposed instead of hidden.
"""

from __future__ import annotations

import numpy as np
import pytest
from _support import shifted_sphere_problem

import pcaoa
from pcaoa.errors import MissingDependencyError
from pcaoa.optimizers.base import AskTellError


def _cases() -> list[tuple[str, str | None]]:
    cases: list[tuple[str, str | None]] = []
    for name in pcaoa.list_optimizers():
        try:
            cls = pcaoa.get_optimizer(name)
        except MissingDependencyError:
            cases.append((name, None))
            continue
        spec = cls.params.get("variant")
        variants = getattr(spec, "choices", None) or (None,)
        cases.extend((name, v) for v in variants)
    return cases


CASES = _cases()
IDS = [f"{n}-{v}" if v else n for n, v in CASES]


def _params(variant: str | None) -> dict:
    return {} if variant is None else {"variant": variant}


def _get(name: str):
    try:
        return pcaoa.get_optimizer(name)
    except MissingDependencyError as exc:
        pytest.skip(str(exc))


#: (algorithm, variant) pairs observed NOT to beat uniform random search on the shifted
#: 10-D sphere at 5,000 FEs (median of 5 seeds). They are centre-biased: their operators
#: scale the best position toward 0 (AOA's D/M), or the authors' code searches only the
#: diagonal c*1. The test below asserts that they really do not, so the list cannot rot.
#: (apaoa/paper is marginal: 7368 vs 7181 for random search when this list was written.)
CENTRE_BIASED = {
    ("aoa", "paper"), ("aoa", "authors"), ("apaoa", "paper"), ("apaoa", "authors"),
    ("caoa", "authors"), ("pcaoa", "authors"),
}

BUDGET = 5000


def _random_search_median(problem: pcaoa.Problem) -> float:
    vals = []
    for seed in range(5):
        rng = np.random.default_rng(1000 + seed)
        X = rng.uniform(problem.lower, problem.upper, (BUDGET, problem.dim))
        vals.append(float(problem(X).min()))
    return float(np.median(vals))


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_result_inside_bounds_and_budget(name, variant):
    _get(name)
    lo, hi = np.array([-5.0, 0.0, 10.0, -1.0]), np.array([5.0, 2.0, 30.0, 1.0])
    seen = []

    def f(X):
        seen.append(X.copy())
        return np.sum((X - 0.3) ** 2, axis=1)

    res = pcaoa.minimize(f, (lo, hi), algorithm=name, max_evals=777, rng=1, **_params(variant))
    assert res.nfev <= 777
    assert sum(len(X) for X in seen) == res.nfev or res.nfev == 777
    allX = np.concatenate(seen)
    assert np.all(allX >= lo) and np.all(allX <= hi), "candidates left the box"
    assert np.all(res.x >= lo) and np.all(res.x <= hi)
    assert res.fun == pytest.approx(float(f(res.x[None])[0]))
    assert res.algorithm == name


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_same_seed_same_result_different_seed_different(name, variant):
    _get(name)
    p = shifted_sphere_problem(6)
    a = pcaoa.minimize(p, algorithm=name, max_iter=30, rng=7, **_params(variant))
    b = pcaoa.minimize(p, algorithm=name, max_iter=30, rng=7, **_params(variant))
    c = pcaoa.minimize(p, algorithm=name, max_iter=30, rng=8, **_params(variant))
    assert a.fun == b.fun and np.array_equal(a.x, b.x) and a.nfev == b.nfev
    np.testing.assert_array_equal(a.history.best, b.history.best)
    assert not np.array_equal(a.x, c.x)


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_max_iter_is_honoured(name, variant):
    _get(name)
    res = pcaoa.minimize(shifted_sphere_problem(3), algorithm=name, max_iter=7, rng=0, **_params(variant))
    assert res.nit == 7 and res.message == "max_iter reached"
    assert res.history.nit[-1] == 7


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_unknown_parameter_is_refused(name, variant):
    _get(name)
    with pytest.raises(pcaoa.ParameterError):
        pcaoa.minimize(shifted_sphere_problem(3), algorithm=name, max_iter=2, no_such_param=1)


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_every_optimizer_describes_itself(name, variant):
    cls = _get(name)
    assert cls.name == name and cls.description and cls.reference
    for key, spec in cls.params.items():
        assert spec.check(key, spec.default) == spec.default


def _median_on_shifted_sphere(name, variant) -> tuple[float, float]:
    p = shifted_sphere_problem(10)
    vals = [pcaoa.minimize(p, algorithm=name, max_evals=BUDGET, rng=s, **_params(variant)).fun for s in range(5)]
    return float(np.median(vals)), _random_search_median(p)


UNBIASED = [(n, v) for n, v in CASES if (n, v) not in CENTRE_BIASED]
BIASED = [(n, v) for n, v in CASES if (n, v) in CENTRE_BIASED]


@pytest.mark.parametrize("name, variant", UNBIASED, ids=[f"{n}-{v}" if v else n for n, v in UNBIASED])
def test_beats_random_search_on_shifted_sphere(name, variant):
    _get(name)
    ours, rnd = _median_on_shifted_sphere(name, variant)
    assert ours < rnd, f"{name}/{variant}: median {ours:.4g} vs random search {rnd:.4g}"


@pytest.mark.parametrize("name, variant", BIASED, ids=[f"{n}-{v}" if v else n for n, v in BIASED])
def test_centre_biased_does_not_beat_random_search_on_shifted_sphere(name, variant):
    _get(name)
    ours, rnd = _median_on_shifted_sphere(name, variant)
    assert ours >= rnd, (
        f"{name}/{variant} now beats random search ({ours:.4g} < {rnd:.4g}): move it out of CENTRE_BIASED"
    )


# ------------------------------------------------------- termination, x0, ask/tell (issue 11 item 7)
@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_status_codes_and_success(name, variant):
    _get(name)
    p = shifted_sphere_problem(3)
    a = pcaoa.minimize(p, algorithm=name, max_iter=4, rng=0, **_params(variant))
    assert (a.status, a.message, a.success) == (pcaoa.result.STATUS_ITERATIONS, "max_iter reached", True)
    b = pcaoa.minimize(p, algorithm=name, max_iter=10_000, max_evals=150, rng=0, **_params(variant))
    assert (b.status, b.message, b.success) == (pcaoa.result.STATUS_BUDGET, "max_evals reached", True)
    assert a.to_dict()["status"] == 0 and b.to_dict()["success"] is True


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_time_limit_stops_the_run(name, variant):
    _get(name)
    res = pcaoa.minimize(shifted_sphere_problem(3), algorithm=name, max_iter=10_000, time_limit=1e-9, rng=0,
                         **_params(variant))
    assert (res.status, res.message, res.success) == (pcaoa.result.STATUS_TIME_LIMIT, "time limit reached", False)
    assert res.nit <= 1 and np.isfinite(res.fun)


@pytest.mark.parametrize("how", ["return", "raise"])
@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_callback_stops_by_returning_true_or_raising_stop_iteration(name, variant, how):
    _get(name)

    def cb(info):
        if info["nit"] >= 3:
            if how == "raise":
                raise StopIteration
            return True
        return None

    res = pcaoa.minimize(shifted_sphere_problem(3), algorithm=name, max_iter=50, callback=cb, rng=0,
                         **_params(variant))
    assert (res.status, res.nit, res.success) == (pcaoa.result.STATUS_CALLBACK, 3, False)
    assert res.message == "stopped by callback"


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_x0_is_used(name, variant):
    cls = _get(name)
    p = shifted_sphere_problem(5)
    x0 = p.x_star + 0.5  # f(x0) = 1.25, far better than any random start in [-100, 100]^5
    res = pcaoa.minimize(p, algorithm=name, max_iter=3, x0=x0, rng=0, **_params(variant))
    assert cls.x0_use
    if "mean" in cls.x0_use and "elite" not in cls.x0_use:  # cmaes: the search distribution's centre
        opt = cls(p, max_iter=3, rng=0, x0=x0, **_params(variant))
        X = opt.ask()
        assert np.linalg.norm(X.mean(axis=0) - x0) < np.linalg.norm(X.mean(axis=0) - p.x_star) + 100
        assert np.abs(X - x0).max() < np.abs(p.upper - p.lower).max()
    else:  # evaluated first: the run can only be as good or better
        assert res.fun <= float(p(x0[None])[0]) * (1 + 1e-9)


@pytest.mark.parametrize("x0, err", [([0.0, 0.0], pcaoa.errors.ShapeError), ([1e3, 0, 0], pcaoa.errors.BoundsError),
                                     ([np.nan, 0, 0], pcaoa.errors.BoundsError)])
def test_bad_x0_is_refused(x0, err):
    with pytest.raises(err, match="x0"):
        pcaoa.minimize(shifted_sphere_problem(3), algorithm="pso", max_iter=2, x0=x0)


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), "1s", True])
def test_bad_time_limit_is_refused(bad):
    with pytest.raises(pcaoa.BudgetError, match="time_limit"):
        pcaoa.minimize(shifted_sphere_problem(3), algorithm="pso", max_iter=2, time_limit=bad)


@pytest.mark.parametrize("name, variant", CASES, ids=IDS)
def test_ask_tell_stops_after_the_last_iteration(name, variant):
    cls = _get(name)
    p = shifted_sphere_problem(3)
    opt = cls(p, max_iter=4, rng=0, **_params(variant))
    while not opt.stop():
        X = opt.ask()
        opt.tell(X, p(X))
    assert opt.t == 4 and opt.stop()["max_iter"] == 4
    with pytest.raises(AskTellError, match="iterations are done"):
        opt.ask()
    with pytest.raises(AskTellError, match="without a pending ask"):
        opt.tell(np.zeros((1, 3)), [0.0])
