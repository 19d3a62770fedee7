"""Baselines: cmaes (optional extra) and de honour the FE budget exactly and are seeded; quality on a shifted sphere."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pcaoa
from pcaoa.errors import MissingDependencyError
from pcaoa.optimizers.cmaes import cma_default_popsize
from pcaoa.optimizers.de import distinct_others


def _shifted_sphere(dim: int = 10, seed: int = 2024) -> pcaoa.Problem:
    """Sphere on [-100, 100]^dim with its optimum uniform in the inner 80 % of the box."""
    opt = np.random.default_rng(seed).uniform(-80.0, 80.0, dim)
    return pcaoa.Problem(lambda X: np.sum((X - opt) ** 2, axis=1), [(-100.0, 100.0)] * dim,
                         name="shifted-sphere", f_star=0.0, x_star=opt)


needs_cma = pytest.importorskip


# ------------------------------------------------------------------------- cmaes
def test_cmaes_honours_max_evals_exactly_and_is_seeded():
    needs_cma("cma")
    p = _shifted_sphere(5)
    a = pcaoa.minimize(p, algorithm="cmaes", max_evals=777, rng=3)
    b = pcaoa.minimize(p, algorithm="cmaes", max_evals=777, rng=3)
    c = pcaoa.minimize(p, algorithm="cmaes", max_evals=777, rng=4)
    assert a.nfev == 777 and a.message == "max_evals reached"
    assert a.nit == -(-777 // cma_default_popsize(5))  # the last iteration is partial (truncated batch)
    assert a.fun == b.fun and np.array_equal(a.x, b.x)
    assert a.fun != c.fun


def test_cmaes_leaves_the_global_numpy_random_state_alone():
    needs_cma("cma")
    np.random.seed(123)
    expected = np.random.random(3)
    np.random.seed(123)
    pcaoa.minimize(_shifted_sphere(3), algorithm="cmaes", max_evals=200, rng=0)
    np.testing.assert_array_equal(np.random.random(3), expected)


def test_cmaes_runs_past_pycmas_own_stopping_rules():
    needs_cma("cma")
    # a flat objective triggers pycma's tolflatfitness/tolfun rules after a few iterations
    res = pcaoa.minimize(lambda X: np.zeros(len(X)), [(-1, 1)] * 3, algorithm="cmaes", max_evals=1000, rng=0)
    assert res.nfev == 1000


def test_cmaes_popsize_parameter():
    needs_cma("cma")
    res = pcaoa.minimize(_shifted_sphere(4), algorithm="cmaes", max_iter=5, popsize=12, rng=0)
    assert res.nfev == 60
    with pytest.raises(pcaoa.ParameterError):
        pcaoa.minimize(_shifted_sphere(4), algorithm="cmaes", max_iter=5, popsize=1)


def test_missing_cma_names_the_install_command(monkeypatch):
    monkeypatch.setitem(sys.modules, "cma", None)  # makes ``import cma`` raise ImportError
    assert "cmaes" in pcaoa.list_optimizers()
    row = next(r for r in pcaoa.describe_optimizers() if r["name"] == "cmaes")
    assert row["optional"] and "pip install pcaoa[baselines]" in row["description"]
    with pytest.raises(MissingDependencyError, match=r"pip install pcaoa\[baselines\]"):
        pcaoa.get_optimizer("cmaes")
    with pytest.raises(MissingDependencyError):
        pcaoa.minimize(_shifted_sphere(2), algorithm="cmaes", max_iter=2)


# ---------------------------------------------------------------------------- de
def test_de_honours_max_evals_exactly_and_is_seeded():
    p = _shifted_sphere(4)
    a = pcaoa.minimize(p, algorithm="de", max_evals=1001, rng=5)
    b = pcaoa.minimize(p, algorithm="de", max_evals=1001, rng=5)
    c = pcaoa.minimize(p, algorithm="de", max_evals=1001, rng=6)
    assert a.nfev == 1001 and a.message == "max_evals reached"
    assert a.fun == b.fun and np.array_equal(a.x, b.x)
    assert a.fun != c.fun


def test_de_population_follows_scipys_popsize_rule():
    res = pcaoa.minimize(_shifted_sphere(3), algorithm="de", max_iter=2, rng=0)
    assert res.nfev == 3 * 45  # 15 * d members: initial + 2 generations
    res = pcaoa.minimize(_shifted_sphere(3), algorithm="de", max_iter=2, rng=0, pop_size=40)
    assert res.nfev == 120


def test_de_latin_hypercube_has_one_member_per_stratum():
    p = _shifted_sphere(6)
    from pcaoa.optimizers.de import DE

    opt = DE(p, max_iter=3, rng=1, pop_size=20)
    opt.ask()
    strata = np.floor(opt.U * 20).astype(int)
    assert all(sorted(strata[:, j]) == list(range(20)) for j in range(6))


@settings(max_examples=40, deadline=None)
@given(st.integers(4, 40), st.integers(1, 3), st.integers(0, 2**32 - 1))
def test_distinct_others_are_distinct_and_never_the_row_itself(n, k, seed):
    r = distinct_others(np.random.default_rng(seed), n, k)
    assert r.shape == (n, k) and r.min() >= 0 and r.max() < n
    full = np.concatenate([np.arange(n)[:, None], r], axis=1)
    assert all(len(set(row)) == k + 1 for row in full.tolist())


def test_distinct_others_is_uniform():
    r = distinct_others(np.random.default_rng(0), 5, 2)
    counts = np.zeros((5, 5))
    g = np.random.default_rng(1)
    for _ in range(4000):
        r = distinct_others(g, 5, 2)
        np.add.at(counts, (np.arange(5), r[:, 0]), 1)
    off = counts[~np.eye(5, dtype=bool)]
    assert np.all(np.abs(off / 1000 - 1) < 0.12) and np.all(np.diag(counts) == 0)


@pytest.mark.parametrize("bad", [{"mutation": 2.0}, {"mutation": (0.5, 0.5)}, {"recombination": 1.5},
                                 {"strategy": "best2bin"}, {"pop_size": 3}])
def test_de_bad_parameters_raise(bad):
    with pytest.raises(pcaoa.ParameterError):
        pcaoa.minimize(_shifted_sphere(2), algorithm="de", max_iter=2, **bad)


# ------------------------------------------------------------------------ quality
#: Default pso uses Table 2's constant w = 1.2 (> 1): the clamped swarm never contracts and
#: stays far from the optimum (~1e2-1e3 here), so the quality claim is made for the
#: classic linearly decreasing inertia w = 0.9 -> 0.4 that the ``w`` pair offers.
QUALITY = {"pso": {"w": (0.9, 0.4)}, "cmaes": {}, "de": {}}
RECORDED = ("sca", "pcsca", "mvo", "ssa", "pso")


@pytest.mark.parametrize("name", list(QUALITY))  # ~12 s: part of the default run (an issue requirement)
def test_unbiased_baselines_solve_the_shifted_sphere(name, record_property):
    if name == "cmaes":
        needs_cma("cma")
    p = _shifted_sphere(10)
    vals = [pcaoa.minimize(p, algorithm=name, max_evals=20_000, rng=s, **QUALITY[name]).fun for s in range(5)]
    record_property(f"{name}_median", float(np.median(vals)))
    assert np.median(vals) < 1e-3, f"{name}: median {np.median(vals):.3g} on the shifted 10-D sphere"


@pytest.mark.slow
@pytest.mark.parametrize("name", RECORDED)
def test_record_the_paper_algorithms_on_the_shifted_sphere(name, record_property):
    """Recorded, not asserted (see the report in BENCHMARKS / the issue): only that they run."""
    p = _shifted_sphere(10)
    vals = [pcaoa.minimize(p, algorithm=name, max_evals=20_000, rng=s).fun for s in range(5)]
    record_property(f"{name}_median", float(np.median(vals)))
    assert np.all(np.isfinite(vals))
