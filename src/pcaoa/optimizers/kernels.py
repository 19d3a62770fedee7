"""Compiled kernels of the parallel compact loop (optional: needs numba, the ``fast`` extra).

Each kernel fuses what :mod:`pcaoa.optimizers.compact` and :mod:`pcaoa.optimizers.pcaoa`
do in a dozen NumPy calls on ``(G, d)`` arrays into one loop, and computes every value
with the same floating-point operations in the same order, so a seeded run gives the
same result bit for bit with or without numba (``tests/test_kernels.py`` checks it):

- ``erf`` and ``erfinv`` are SciPy's own (the ``scipy.special.cython_special``
  functions that the ufuncs wrap), called through their C addresses, not libm's;
- ``np.maximum`` / ``np.minimum`` are reproduced with their NaN and tie rules
  (:func:`_max`, :func:`_min`: NaN wins, a tie returns the second operand);
- a reduction over the contiguous last axis (``F.sum(axis=1)``) is NumPy's pairwise
  summation started from ``0.0`` (:func:`_np_sum`); sums over another axis run in
  index order from ``0.0``, as NumPy's do;
- ``argsort(kind="stable")`` is an insertion sort with a strict ``<`` (the same
  order, ties by position);
- nothing is compiled with ``fastmath`` (no reassociation, no FMA contraction).

The random draws stay in :class:`numpy.random.Generator` calls made by the optimizer
in the same order as before; the kernels only consume them. The objective is never
called here: batches are yielded to the one evaluator as before.

Compiled functions are cached on disk (``cache=True``): the first use in a new
environment compiles them (a few seconds), later processes load them (see
BENCHMARKS.md, *Optimizers*).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from llvmlite import binding as _llvm
from numba import types
from numba.extending import get_cython_function_address

__all__ = ["ERF_ONE", "MAX_POOL", "pcaoa_ask", "pcaoa_tell", "pool_sample", "pool_merge"]

# SciPy's erf / erfinv (double versions of the fused cython_special functions), linked by name
# so that the cached machine code finds them again in a new process
_llvm.add_symbol("pcaoa_scipy_erf", get_cython_function_address("scipy.special.cython_special", "__pyx_fuse_1erf"))
_llvm.add_symbol("pcaoa_scipy_erfinv",
                 get_cython_function_address("scipy.special.cython_special", "__pyx_fuse_0erfinv"))
_erf = types.ExternalFunction("pcaoa_scipy_erf", types.float64(types.float64, types.intc))
_erfinv = types.ExternalFunction("pcaoa_scipy_erfinv", types.float64(types.float64, types.intc))

_SQRT2 = math.sqrt(2.0)  # the value of np.sqrt(2.0)
_LO = float(np.nextafter(-1.0, 0.0))
_HI = float(np.nextafter(1.0, 0.0))
_EPS = float(np.finfo(float).eps)

_jit = numba.njit(cache=True, nogil=True)
#: ``erf(x)`` is exactly ``1.0`` for every ``x >= 6`` (and ``-1.0`` for ``x <= -6``): SciPy's
#: value there is ``1 - erfc(x)`` with ``erfc(x) < 2**-54``, checked on a dense grid in the tests
ERF_ONE = 6.0


@_jit
def _erf_d(x: float) -> float:
    """SciPy's ``erf(x)``, without the call where its value is exactly ``±1.0``."""
    if x >= ERF_ONE:
        return 1.0
    if x <= -ERF_ONE:
        return -1.0
    return _erf(x, 0)


@_jit
def _max(a: float, b: float) -> float:
    """``np.maximum(a, b)``: NaN propagates, a tie (``-0.0`` vs ``0.0``) returns ``b``."""
    return a if (a > b or a != a) else b


@_jit
def _min(a: float, b: float) -> float:
    """``np.minimum(a, b)``: NaN propagates, a tie returns ``b``."""
    return a if (a < b or a != a) else b


#: the largest pool that :func:`pool_merge` sums as NumPy does (one pairwise block, no recursion:
#: numba does not cache recursive functions reliably)
MAX_POOL = 128


@_jit
def _np_sum(a: np.ndarray, n: int) -> float:
    """``np.add.reduce(a[:n])`` bit for bit for ``n <= MAX_POOL``: ``0.0 +`` NumPy's pairwise sum."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[i]
        return 0.0 + res
    r0, r1, r2, r3, r4, r5, r6, r7 = a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]
    i = 8
    while i < n - (n % 8):
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[i]
        i += 1
    return 0.0 + res


@_jit
def _pv_sample(m: float, s: float, r: float) -> float:
    """:func:`pcaoa.optimizers.compact.sample_pv` for one coordinate.  # Eq. (14)"""
    k = _SQRT2 * s
    return _pv_invert(m, k, _erf_d((m + 1.0) / k), _erf_d((m - 1.0) / k), r)


@_jit
def _pv_invert(m: float, k: float, e_hi: float, e_lo: float, r: float) -> float:
    """The inverse-CDF step of :func:`_pv_sample`, given ``k = sqrt(2) s`` and the two ``erf``."""
    u = r * (e_hi - e_lo) - e_hi  # Eq. (14)
    u = _min(_max(u, _LO), _HI)
    return _min(_max(m + k * _erfinv(u, 0), -1.0), 1.0)  # Eq. (14)


@_jit
def pcaoa_ask(m, s, R, elite, half, mid, lower, upper, step, moa_t, mop_t, paper_rule):  # noqa: ANN001, ANN201
    """One PCAOA batch: rows ``0..G-1`` the PV samples, ``G..2G-1`` the AOA moves of the elites.

    ``R`` is the iteration's ``(4, G, d)`` block of uniforms (the samples' draws, then
    ``r1``, ``r2``, ``r3``); the other arrays are ``(G, d)``. The values are those of
    ``_box(sample_pv(m, s, R[0]))`` and ``clip(aoa_move(elite, ..., step=step))``.
    """
    G, d = m.shape
    X = np.empty((2 * G, d))
    div_by = mop_t + _EPS
    for g in range(G):
        for j in range(d):
            X[g, j] = _pv_sample(m[g, j], s[g, j], R[0, g, j]) * half[g, j] + mid[g, j]  # Eq. (14)-(15)
            b, st = elite[g, j], step[g, j]
            explore = R[1, g, j] > moa_t if paper_rule else R[1, g, j] < moa_t
            if explore:
                x = b / div_by * st if R[2, g, j] > 0.5 else b * mop_t * st  # Eq. (6)
            else:
                ms = mop_t * st
                x = b - ms if R[3, g, j] > 0.5 else b + ms  # Eq. (7)
            X[G + g, j] = _min(_max(x, lower[g, j]), upper[g, j])
    return X


@_jit
def pcaoa_tell(X, f, m, s, elite, elite_f, half, mid, n_p, elitist):  # noqa: ANN001, ANN201
    """Compete, update every module's PV and elite in place; return ``argmin(elite_f)``.

    The values are those of PCAOA's NumPy step: winner/loser of each module's two
    candidates (the PV sample keeps ties), with ``elitist`` the SPEC §5.5 pair against
    the elite, :func:`~pcaoa.optimizers.compact.update_pv` on their unit-space
    images, and the elite replaced by a strictly better winner.
    """
    G, d = m.shape
    for g in range(G):
        f1, f2 = f[g], f[G + g]
        iw, il = (g, G + g) if f1 <= f2 else (G + g, g)
        f_win = _min(f1, f2)
        win, lose = X[iw], X[il]
        if elitist:  # SPEC §5.5: compete(w, elite), the elite keeps ties
            if f_win < elite_f[g]:
                lose = elite[g]
            else:
                win, lose, f_win = elite[g], win, elite_f[g]
        for j in range(d):
            w = (win[j] - mid[g, j]) / half[g, j]
            lo = (lose[j] - mid[g, j]) / half[g, j]
            mo = m[g, j]
            mn = mo + (w - lo) / n_p  # Eq. (12)
            if abs(mn) > 1.0:
                mn = mo
            s2 = s[g, j] * s[g, j]
            delta = mo * mo - mn * mn + (w * w - lo * lo) / n_p  # Eq. (13)
            m[g, j] = mn
            s[g, j] = math.sqrt(s2 if abs(delta) >= s2 else s2 + delta)
        if f_win < elite_f[g]:
            elite[g, :] = win
            elite_f[g] = f_win
    best = 0
    for g in range(1, G):
        if elite_f[g] < elite_f[best]:
            best = g
    return best


@_jit
def pool_sample(m, s, rows, r, half, mid):  # noqa: ANN001, ANN201
    """``K`` PV samples of each listed module: unit-space ``(n, K, d)`` and box ``(n * K, d)``.

    ``r`` is the ``(n, K, d)`` block of uniforms; ``half``, ``mid`` are ``(d,)``.
    """
    n, K, d = r.shape
    S = np.empty((n, K, d))
    Xb = np.empty((n * K, d))
    for i in range(n):
        g = rows[i]
        for j in range(d):  # a module's samples share m, s and so the two erf values
            mu, kk = m[g, j], _SQRT2 * s[g, j]
            e_hi, e_lo = _erf_d((mu + 1.0) / kk), _erf_d((mu - 1.0) / kk)
            for k in range(K):
                u = _pv_invert(mu, kk, e_hi, e_lo, r[i, k, j])  # Eq. (14)
                S[i, k, j] = u
                Xb[i * K + k, j] = u * half[j] + mid[j]  # Eq. (15)
    return S, Xb


@_jit
def pool_merge(S, fs, elite, elite_f, rows, first, second, half, mid, s_min, best):  # noqa: ANN001, ANN201
    """:func:`~pcaoa.optimizers.compact.merge_pools` of pools built from two module pools each.

    Module pool ``i`` is ``[unit(elite[rows[i]]), S[i, 0], ..., S[i, K-1]]`` with values
    ``[elite_f[rows[i]], fs[i, 0], ...]``; merged pool ``p`` is module pool
    ``first[p]`` followed by module pool ``second[p]``. Returns ``m, s`` (``(B, d)``),
    the pools' best in the box (``(B, d)``) and its value (``(B,)``). Pools hold at most
    :data:`MAX_POOL` individuals (``2 * (K + 1)``).
    """
    n, K, d = S.shape
    B = first.shape[0]
    k = 2 * (K + 1)
    m_out, s_out, e_out = np.empty((B, d)), np.empty((B, d)), np.empty((B, d))
    f_out = np.empty(B)
    U = np.empty((k, d))
    F = np.empty(k)
    Fin = np.empty(k)
    order = np.empty(k, dtype=np.int64)
    for p in range(B):
        for h in range(2):
            i = first[p] if h == 0 else second[p]
            g, base = rows[i], h * (K + 1)
            for j in range(d):
                U[base, j] = (elite[g, j] - mid[j]) / half[j]
            F[base] = elite_f[g]
            for kk in range(K):
                U[base + 1 + kk, :] = S[i, kk, :]
                F[base + 1 + kk] = fs[i, kk]
        # stable argsort (insertion sort; ties keep their order)
        for a in range(k):
            order[a] = a
        for a in range(1, k):
            o = order[a]
            b = a - 1
            while b >= 0 and F[o] < F[order[b]]:
                order[b + 1] = order[b]
                b -= 1
            order[b + 1] = o
        # mean of the pool's finite values (all of them, in the usual case)
        nf = 0
        for a in range(k):
            if math.isfinite(F[a]):
                Fin[nf] = F[a]
                nf += 1
        mean_f = _np_sum(Fin, nf) / nf if nf > 0 else math.inf
        n_keep = 0
        for a in range(k):
            if F[order[a]] < mean_f:
                n_keep += 1
        n_keep = max(n_keep, 2)
        for j in range(d):
            acc = 0.0
            for a in range(k):
                acc += U[order[a], j] if a < n_keep else 0.0
            mean = acc / n_keep
            acc2 = 0.0
            for a in range(k):
                dv = U[order[a], j] - mean if a < n_keep else 0.0
                acc2 += dv * dv
            s_out[p, j] = _max(math.sqrt(acc2 / n_keep), s_min)
            u0 = U[order[0], j]
            m_out[p, j] = u0 if best else mean
            e_out[p, j] = u0 * half[j] + mid[j]  # Eq. (15)
        f_out[p] = F[order[0]]
    return m_out, s_out, e_out, f_out
