"""PCAOA's two paths (NumPy, and the numba kernels of the ``fast`` extra) give the same results bit for bit.

Bit for bit means both paths run here, on one machine. Values stored from another machine are compared with a
tolerance (the last bit of a libm result may differ between CPUs). Without numba only the NumPy path and its
stored regression values are checked.
"""

from __future__ import annotations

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


#: results of the NumPy code before the kernels were added (commit 3a35109): shifted sphere, 8-D, [-10, 10],
#: 80 iterations; the best value (stored as float.hex on the machine of that commit) and the best point (12
#: significant digits). Compared with a tolerance: another CPU (e.g. AMD EPYC instead of Intel) may round the
#: last bit of a libm result differently (``paper/mean/0`` ends ``...eb730p+1`` there, not ``...eb740p+1``).
#: That the two paths agree bit for bit is checked on one machine, by running both.
REGRESSION = {
    ("paper", "mean", 0): ("0x1.3325a3d7eb740p+1", [4.06428109059, 3.8617375655, 4.11502402353, 4.31517791122,
                                                   4.18333524927, 3.41645334242, 3.04299005762, 4.67178387095]),
    ("paper", "mean", 1): ("0x1.96c9a4f88f2c2p-1", [3.37512681894, 4.07732726013, 3.53279536038, 4.07988114036,
                                                   4.12518214356, 3.90489685182, 4.0587037926, 3.54870336561]),
    ("paper", "best", 0): ("0x1.7047bcaf9087ep+1", [3.10770847114, 3.21871185804, 3.60377609684, 3.8833312337,
                                                   3.35205074088, 4.25767291157, 4.00481292799, 5.01411325437]),
    ("paper", "best", 1): ("0x1.e1d26f7f7d9b4p-1", [4.10759838164, 4.04690465135, 3.95824356049, 3.8133635759,
                                                   3.41297545777, 4.09327280341, 4.20767890144, 3.98329111056]),
    ("elitist", "mean", 0): ("0x1.609a5a896185cp-3", [3.77166376853, 3.78513849658, 3.97359196609, 3.46134629412,
                                                     3.62356672294, 3.72521291506, 3.77824786449, 3.82400212279]),
    ("elitist", "mean", 1): ("0x1.2cdd40dad57b4p-3", [3.73535968837, 3.91259222155, 3.64915804094, 3.71182176132,
                                                     3.79044503213, 3.56140639868, 3.9526347676, 3.78076600289]),
    ("elitist", "best", 0): ("0x1.24064704d6065p-2", [3.83722140048, 3.44326489349, 3.55836071014, 3.96846341408,
                                                     3.59185304099, 3.9934795556, 3.61543104359, 3.75766587347]),
    ("elitist", "best", 1): ("0x1.c26378f0ca726p-3", [3.62316273782, 3.70597142059, 3.74929398469, 3.56415697631,
                                                     3.80669245512, 3.45644909206, 4.01492095698, 3.85237424479]),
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
    fun_hex, x = REGRESSION[key]
    assert res.fun == pytest.approx(float.fromhex(fun_hex), rel=1e-9)
    np.testing.assert_allclose(res.x, x, rtol=1e-9, atol=1e-10)
    assert (res.nit, res.nfev, len(res.history.best)) == (80, 1004, 81)
    assert res.history.best[-1] == res.fun and np.all(np.diff(res.history.best) <= 0)


@needs_numba
@pytest.mark.parametrize("key", sorted(REGRESSION))
def test_both_paths_give_the_regression_runs_bit_for_bit_on_this_machine(key, monkeypatch):
    variant, rebuild, seed = key
    kw = dict(max_iter=80, rng=seed, variant=variant, rebuild=rebuild)
    a = _run(monkeypatch, False, shifted, [(-10, 10)] * 8, **kw)
    b = _run(monkeypatch, True, shifted, [(-10, 10)] * 8, **kw)
    assert a.x.tobytes() == b.x.tobytes() and float(a.fun).hex() == float(b.fun).hex()
    assert a.history.best.tobytes() == b.history.best.tobytes()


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
    pcaoa.list_optimizers()  # the registry imports its modules now, before import_module is broken below
    monkeypatch.delenv("PCAOA_NUMBA", raising=False)
    monkeypatch.setattr(compact, "_KERNELS", None)
    monkeypatch.setattr(compact.importlib.util, "find_spec", lambda name: object())

    real = compact.importlib.import_module

    def broken(name, package=None):
        if "kernels" in name or name.startswith("numba"):
            raise RuntimeError("LLVM cannot link erfinv")
        return real(name, package)  # the registry imports the optimizer modules with it too

    monkeypatch.setattr(compact.importlib, "import_module", broken)
    with pytest.warns(RuntimeWarning, match="NumPy path"):
        assert compiled_kernels() is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # decided once: no second attempt, no second warning
        assert compiled_kernels() is None
    monkeypatch.setenv("PCAOA_NUMBA", "0")
    p = pcaoa.Problem(shifted, [(-1, 1)] * 3)
    assert pcaoa.get_optimizer("pcaoa")(p, max_iter=5, rng=0)._kernels is None
