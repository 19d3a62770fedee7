"""PCAOA's two paths (NumPy, and the numba kernels of the ``fast`` extra) give the same results bit for bit.

Without numba only the NumPy path and its stored regression values are checked.
"""

from __future__ import annotations

import hashlib
import warnings

import numpy as np
import pytest
from scipy.special import erf

import pcaoa
from pcaoa.optimizers import compact
from pcaoa.optimizers.compact import compiled_kernels, merge_pools, sample_pv

HAS_NUMBA = compact.importlib.util.find_spec("numba") is not None
needs_numba = pytest.mark.skipif(not HAS_NUMBA, reason="numba (the 'fast' extra) is not installed")


def shifted(X: np.ndarray) -> np.ndarray:
    return np.sum((X - 3.7) ** 2, axis=1)


def rastrigin(X: np.ndarray) -> np.ndarray:
    return 10 * X.shape[1] + np.sum(X * X - 10 * np.cos(2 * np.pi * X), axis=1)


def part_inf(X: np.ndarray) -> np.ndarray:
    """+inf on part of the box: the merges' branch for pools with non-finite values."""
    y = np.sum(X * X, axis=1)
    y[X[:, 0] > 2.0] = np.inf
    return y


def plateau(X: np.ndarray) -> np.ndarray:
    """Many equal values: ties in every competition and sort."""
    return np.floor(np.sum(np.abs(X), axis=1))


def _fingerprint(res: pcaoa.Result) -> str:
    h = hashlib.sha256(np.ascontiguousarray(res.x).tobytes() + np.ascontiguousarray(res.history.best).tobytes())
    return h.hexdigest()[:16]


#: results of the NumPy code before the kernels were added (commit 3a35109): shifted sphere,
#: 8-D, [-10, 10], 80 iterations; value as float.hex and a hash of x and the best-value history
REGRESSION = {
    ("paper", "mean", 0): ("0x1.3325a3d7eb740p+1", "8c566c5e31cc6072"),
    ("paper", "mean", 1): ("0x1.96c9a4f88f2c2p-1", "ced0415a1cc1a877"),
    ("paper", "best", 0): ("0x1.7047bcaf9087ep+1", "a127fbc99615c59f"),
    ("paper", "best", 1): ("0x1.e1d26f7f7d9b4p-1", "716691547b9962fe"),
    ("elitist", "mean", 0): ("0x1.609a5a896185cp-3", "63e602311ab6875f"),
    ("elitist", "mean", 1): ("0x1.2cdd40dad57b4p-3", "9bb8c27260be0c08"),
    ("elitist", "best", 0): ("0x1.24064704d6065p-2", "2720c913b7d82c8b"),
    ("elitist", "best", 1): ("0x1.c26378f0ca726p-3", "e83505c64f856f55"),
}


@pytest.fixture(params=["numpy", "numba"])
def path(request, monkeypatch):
    if request.param == "numba":
        if not HAS_NUMBA:
            pytest.skip("numba (the 'fast' extra) is not installed")
        monkeypatch.delenv("PCAOA_NUMBA", raising=False)
    else:
        monkeypatch.setenv("PCAOA_NUMBA", "0")
    return request.param


@pytest.mark.parametrize("key", sorted(REGRESSION))
def test_results_equal_the_stored_regression_values(key, path):
    variant, rebuild, seed = key
    res = pcaoa.minimize(shifted, [(-10, 10)] * 8, algorithm="pcaoa", max_iter=80, rng=seed,
                         variant=variant, rebuild=rebuild)
    assert (float(res.fun).hex(), _fingerprint(res)) == REGRESSION[key]


def _run(monkeypatch, numba: bool, fun, bounds, **kw) -> pcaoa.Result:
    if numba:
        monkeypatch.delenv("PCAOA_NUMBA", raising=False)
    else:
        monkeypatch.setenv("PCAOA_NUMBA", "0")
    return pcaoa.minimize(fun, bounds, algorithm="pcaoa", nan_policy="inf", **kw)


CASES = [
    (rastrigin, [(-5.12, 5.12)] * 6, dict(max_iter=70, rng=3)),
    (rastrigin, [(-5.12, 5.12)] * 6, dict(max_iter=70, rng=3, variant="elitist", rebuild="best")),
    (part_inf, [(-5, 5)] * 4, dict(max_iter=60, rng=4)),
    (part_inf, [(-5, 5)] * 4, dict(max_iter=60, rng=5, variant="elitist")),
    (plateau, [(-3, 3)] * 5, dict(max_iter=60, rng=6)),
    (shifted, [(0, 10), (-1, 5), (2, 3)], dict(max_iter=50, rng=7, phase_rule="reference-code")),
    (shifted, [(-10, 10)] * 5, dict(max_evals=777, rng=8)),  # the budget cuts a batch
    (shifted, [(-10, 10)] * 4, dict(max_iter=40, rng=9, x0=[0.5, -1.0, 2.0, 0.0])),
    (rastrigin, [(-5.12, 5.12)] * 3, dict(max_iter=45, rng=10, modules=5, n_p=60, t_c=3)),
    (rastrigin, [(-5.12, 5.12)] * 3, dict(max_iter=45, rng=11, modules=2, n_p=17, t_c=1, s_min=0.05)),
]


@needs_numba
@pytest.mark.parametrize("i", range(len(CASES)))
def test_numba_and_numpy_paths_give_the_same_run(i, monkeypatch):
    fun, bounds, kw = CASES[i]
    a = _run(monkeypatch, False, fun, bounds, **kw)
    b = _run(monkeypatch, True, fun, bounds, **kw)
    assert a.x.tobytes() == b.x.tobytes()
    assert float(a.fun).hex() == float(b.fun).hex()
    assert (a.nfev, a.nit, a.status) == (b.nfev, b.nit, b.status)
    assert a.history.best.tobytes() == b.history.best.tobytes()


@needs_numba
def test_kernels_are_used_when_numba_is_installed_and_not_disabled(monkeypatch):
    p = pcaoa.Problem(shifted, [(-1, 1)] * 3)
    monkeypatch.delenv("PCAOA_NUMBA", raising=False)
    assert pcaoa.get_optimizer("pcaoa")(p, max_iter=5, rng=0)._kernels is compiled_kernels() is not None
    # pools larger than one pairwise block take the NumPy path
    assert pcaoa.get_optimizer("pcaoa")(p, max_iter=5, rng=0, modules=2, n_p=200)._kernels is None
    monkeypatch.setenv("PCAOA_NUMBA", "0")
    assert compiled_kernels() is None
    assert pcaoa.get_optimizer("pcaoa")(p, max_iter=5, rng=0)._kernels is None


@needs_numba
def test_large_pools_on_the_numpy_path_still_run(monkeypatch):
    res = _run(monkeypatch, True, shifted, [(-10, 10)] * 3, max_iter=20, rng=0, modules=2, n_p=200)
    assert res.nit == 20 and np.isfinite(res.fun)


def test_erf_is_exactly_one_beyond_the_kernels_cut_off():
    pytest.importorskip("numba")
    from pcaoa.optimizers.kernels import ERF_ONE

    x = np.concatenate([np.linspace(ERF_ONE, 40.0, 200_001), np.geomspace(40.0, 1e308, 2001), [np.inf]])
    assert np.all(erf(x) == 1.0) and np.all(erf(-x) == -1.0)


@needs_numba
@pytest.mark.parametrize("n", [1, 2, 7, 8, 9, 15, 16, 17, 20, 63, 64, 127, 128])
def test_np_sum_is_numpys_sum(n):
    from pcaoa.optimizers.kernels import _np_sum

    rng = np.random.default_rng(n)
    for _ in range(20):
        a = rng.standard_cauchy(n) * 10.0 ** rng.integers(-8, 8)
        assert _np_sum(a, n) == np.sum(a)
        assert _np_sum(a, n) == a[None, :].sum(axis=1)[0]


@needs_numba
def test_pool_merge_is_merge_pools_with_ties_and_infinities():
    from pcaoa.optimizers.kernels import pool_merge

    rng = np.random.default_rng(0)
    G, K, d = 4, 6, 5
    half, mid = rng.uniform(1, 3, d), rng.uniform(-1, 1, d)
    for trial in range(30):
        S = rng.uniform(-1, 1, (G, K, d))
        fs = np.round(rng.normal(size=(G, K)), 1)  # ties
        if trial % 3 == 0:
            fs[rng.random((G, K)) < 0.3] = np.inf
        elite = S[:, 0, :] * half + mid + 0.1
        elite_f = np.round(rng.normal(size=G), 1)
        modules = np.arange(G)
        b = rng.integers(G - 1, size=G)
        b += b >= modules
        U = np.concatenate([((elite - mid) / half)[:, None, :], S], axis=1)
        F = np.concatenate([elite_f[:, None], fs], axis=1)
        for best in (False, True):
            m, s, u, fu = merge_pools(np.concatenate([U, U[b]], axis=1), np.concatenate([F, F[b]], axis=1),
                                      1e-3, "best" if best else "mean")
            km, ks, ke, kf = pool_merge(S, fs, elite, elite_f, modules, modules, b, half, mid, 1e-3, best)
            assert km.tobytes() == m.tobytes() and ks.tobytes() == s.tobytes()
            assert ke.tobytes() == (u * half + mid).tobytes() and kf.tobytes() == fu.tobytes()


@needs_numba
def test_pool_sample_is_sample_pv():
    from pcaoa.optimizers.kernels import pool_sample

    rng = np.random.default_rng(1)
    G, K, d = 4, 9, 7
    m = rng.uniform(-1, 1, (G, d))
    s = 10.0 ** rng.uniform(-8, 3, (G, d))
    half, mid = rng.uniform(1, 3, d), rng.uniform(-1, 1, d)
    rows = np.array([2, 0])
    r = rng.random((2, K, d))
    S, X = pool_sample(m, s, rows, r, half, mid)
    expected = sample_pv(m[rows][:, None, :], s[rows][:, None, :], r)
    assert S.tobytes() == expected.tobytes()
    assert X.tobytes() == (expected * half + mid).reshape(-1, d).tobytes()


def test_an_optimizer_not_yet_started_pickles_and_runs_the_same():
    import pickle

    p = pcaoa.Problem(shifted, [(-10, 10)] * 4)
    a = pcaoa.get_optimizer("pcaoa")(p, max_iter=30, rng=2)
    b = pickle.loads(pickle.dumps(a))
    assert (b._kernels is None) == (a._kernels is None)
    for opt in (a, b):
        while not opt.stop():
            X = opt.ask()
            opt.tell(X, p(X))
    assert a.best_x.tobytes() == b.best_x.tobytes() and a.best_f == b.best_f


def test_kernels_that_cannot_be_built_fall_back_to_numpy_with_a_warning(monkeypatch):
    """A numba that is installed but cannot build the kernels must not break PCAOA (same results on NumPy)."""
    monkeypatch.delenv("PCAOA_NUMBA", raising=False)
    monkeypatch.setattr(compact, "_KERNELS", None)
    monkeypatch.setattr(compact.importlib.util, "find_spec", lambda name: object())

    def broken(name, package=None):
        raise RuntimeError("LLVM cannot link erfinv")

    monkeypatch.setattr(compact.importlib, "import_module", broken)
    with pytest.warns(RuntimeWarning, match="NumPy path"):
        assert compiled_kernels() is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # decided once: no second attempt, no second warning
        assert compiled_kernels() is None
    monkeypatch.setenv("PCAOA_NUMBA", "0")
    p = pcaoa.Problem(shifted, [(-1, 1)] * 3)
    assert pcaoa.get_optimizer("pcaoa")(p, max_iter=5, rng=0)._kernels is None
