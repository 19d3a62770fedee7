"""The compact machinery shared by CAOA, PCAOA and PCSCA (SPEC §3).

A *perturbation vector* ``PV = (m, s)`` describes, per coordinate, a Gaussian
``N(m, s²)`` truncated to the normalised interval ``[-1, 1]``. Everything here is
vectorised: ``m`` and ``s`` may have any leading shape (e.g. ``(G, d)`` for ``G``
modules) and broadcast against the uniform draws.

:class:`ParallelCompact` is the base of the parallel compact optimizers (PCAOA,
PCSCA): ``G`` modules held as one ``(G, d)`` array of means, one of standard
deviations and one of elites, so that a step of every module is a handful of
NumPy calls; :func:`merge_pools` rebuilds many modules from pooled individuals at
once (SPEC §5.3). :func:`compiled_kernels` gives PCAOA the numba versions of these
steps when the optional ``fast`` extra is installed (same values, bit for bit).

References
----------
.. [1] C. Mininno, F. Neri, F. Cupertino, D. Naso, "Compact differential evolution",
   IEEE Trans. Evol. Comput. 15(1), 2011 (the PV update and its guards).
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import warnings
from types import ModuleType
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray
from scipy.special import erf, erfinv

from .base import Optimizer, Step
from .params import Float, Int, Param

__all__ = ["COMPACT_PARAMS", "ParallelCompact", "compiled_kernels", "init_pv", "merge_pools", "sample_pv", "to_box",
           "to_unit", "update_pv"]

#: parameters of the compact machinery (SPEC §3)
COMPACT_PARAMS: dict[str, Param] = {
    "n_p": Int(40, "virtual population size of the PV update", low=2),
    "lam": Float(10.0, "initial standard deviation of the PV (lambda)", low=0.0, low_open=True),
}
#: parameters of a parallel compact optimizer's module layout
PARALLEL_PARAMS: dict[str, Param] = {
    "modules": Int(4, "number of compact modules G", low=2),
    "t_c": Int(10, "communication period (iterations)", low=1),
}

# 0-d arrays, not Python floats: a ufunc takes them as fast as an array of its own shape
# (about 0.15 us less per call on 4 x 30 arrays), with the same values
_SQRT2 = np.array(np.sqrt(2.0))
_LO = np.array(np.nextafter(-1.0, 0.0))
_HI = np.array(np.nextafter(1.0, 0.0))
_ONE, _MINUS_ONE = np.array(1.0), np.array(-1.0)


_KERNELS: ModuleType | bool | None = None  # None: not looked for yet; False: numba is not installed


def compiled_kernels() -> ModuleType | None:
    """The numba kernels (:mod:`pcaoa.optimizers.kernels`), or None for the NumPy path.

    None when numba is not installed (it is the optional ``fast`` extra) or the
    environment variable ``PCAOA_NUMBA`` is ``0``. Both paths give the same results
    bit for bit; the kernels are only faster. numba is imported on the first call,
    not with :mod:`pcaoa`.
    """
    global _KERNELS
    if os.environ.get("PCAOA_NUMBA", "1") == "0":
        return None
    if _KERNELS is None:
        _KERNELS = False
        if importlib.util.find_spec("numba") is not None:
            try:
                _KERNELS = importlib.import_module(".kernels", __package__)
            except Exception as exc:  # a numba/llvmlite that cannot build the kernels: same results on NumPy
                warnings.warn(f"the compiled PCAOA kernels are unavailable ({type(exc).__name__}: {exc}); "
                              "using the NumPy path, which gives the same results (set PCAOA_NUMBA=0 to "
                              "skip the attempt)", RuntimeWarning, stacklevel=2)
    return _KERNELS or None


def init_pv(shape: tuple[int, ...], lam: float = 10.0) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Initial PV: ``m = 0``, ``s = lambda`` (almost uniform sampling).  # Eq. (9)"""
    return np.zeros(shape), np.full(shape, float(lam))  # Eq. (9)


def sample_pv(m: NDArray[np.float64], s: NDArray[np.float64], r: NDArray[np.float64]) -> NDArray[np.float64]:
    """Inverse-CDF sample of ``N(m, s²)`` truncated to ``[-1, 1]``.

    Parameters
    ----------
    m, s
        Means and standard deviations (broadcastable with ``r``).
    r
        Uniform draws in ``[0, 1)``.

    Returns
    -------
    ndarray
        Samples in ``[-1, 1]``.

    Notes
    -----
    The paper prints the factor as ``sqrt(2 sigma)``; the correct inverse CDF of the
    truncated normal uses ``sqrt(2) * sigma`` (SPEC §3). The argument of ``erfinv``
    is clipped inside ``(-1, 1)`` so that ``s`` as small as 1e-8 or as large as 1e3
    never produces ``inf``, and the sample is clipped to ``[-1, 1]``.
    """
    k = _SQRT2 * s
    e_hi = erf((m + _ONE) / k)
    e_lo = erf((m - _ONE) / k)
    u = r * (e_hi - e_lo) - e_hi  # Eq. (14): -erf((m+1)/k) - r erf((m-1)/k) + r erf((m+1)/k)
    u = np.minimum(np.maximum(u, _LO), _HI)
    return np.minimum(np.maximum(m + k * erfinv(u), _MINUS_ONE), _ONE)  # Eq. (14)


def to_box(y: NDArray[np.float64], lower: NDArray[np.float64], upper: NDArray[np.float64]) -> NDArray[np.float64]:
    """Map ``[-1, 1]`` to the box ``[lower, upper]``."""
    return y * (upper - lower) / 2.0 + (upper + lower) / 2.0  # Eq. (15)


def to_unit(x: NDArray[np.float64], lower: NDArray[np.float64], upper: NDArray[np.float64]) -> NDArray[np.float64]:
    """Map the box back to ``[-1, 1]`` (inverse of :func:`to_box`)."""
    return (2.0 * x - (upper + lower)) / (upper - lower)


def update_pv(
    m: NDArray[np.float64],
    s: NDArray[np.float64],
    winner: NDArray[np.float64],
    loser: NDArray[np.float64],
    n_p: float | NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Move the PV toward the winner and away from the loser.

    ``winner`` and ``loser`` are in ``[-1, 1]`` space; ``n_p`` is a number or a 0-d
    array (the faster operand in a loop). A coordinate whose new mean
    would leave ``[-1, 1]`` keeps its mean; a coordinate whose variance change is at
    least as large as the variance itself keeps its variance (so ``s² > 0`` always).

    Returns
    -------
    m_new, s_new
        New arrays (the inputs are not modified).
    """
    m_new = m + (winner - loser) / n_p  # Eq. (12)
    m_new = np.where(np.abs(m_new) > _ONE, m, m_new)
    s2 = s * s
    delta = m * m - m_new * m_new + (winner * winner - loser * loser) / n_p  # Eq. (13)
    s2_new = np.where(np.abs(delta) >= s2, s2, s2 + delta)
    return m_new, np.sqrt(s2_new)


def merge_pools(
    U: NDArray[np.float64], F: NDArray[np.float64], s_min: float, rebuild: str = "mean"
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Build one module from each pool of individuals, all pools at once (SPEC §5.3).

    Parameters
    ----------
    U
        Pools of individuals in ``[-1, 1]`` space, shape ``(B, k, d)``.
    F
        Their objective values, shape ``(B, k)`` (``+inf`` marks individuals that
        were not evaluated).
    s_min
        Floor of the new standard deviations.
    rebuild
        ``"mean"``: a new mean is the kept individuals' mean (SPEC §5.3);
        ``"best"``: it is the best kept individual (SPEC §5.5 option).

    Returns
    -------
    m, s, u_best, f_best
        Shapes ``(B, d)``, ``(B, d)``, ``(B, d)``, ``(B,)``. The kept individuals of a
        pool are those strictly better than the mean of its finite values (at
        least the two best); ``m``/``s`` are their mean (or best) and standard
        deviation (floored at ``s_min``); ``u_best``/``f_best`` the pool's best.

    Notes
    -----
    The pools are sorted by value (stable) and the kept ones form a prefix; their
    sums run in that order, so every module gets exactly the floating-point values
    that a per-pool ``kept.mean(axis=0)`` / ``kept.std(axis=0)`` gives.
    """
    B, k, _ = U.shape
    rows = np.arange(B)[:, None]
    order = F.argsort(axis=1, kind="stable")
    Fs, Us = F[rows, order], U[rows, order]
    if np.isfinite(F).all():
        mean_f = F.sum(axis=1) / k  # the values of F.mean(axis=1), without its Python wrapper
    else:  # rare (a budget cut the pool, or inf values): the mean of each pool's finite values
        finite = np.isfinite(F)
        mean_f = np.array([F[b][finite[b]].mean() if finite[b].any() else np.inf for b in range(B)])
    n_keep = np.maximum((Fs < mean_f[:, None]).sum(axis=1), 2)
    keep = (np.arange(k)[None, :] < n_keep[:, None])[:, :, None]
    n = n_keep[:, None]
    mean = np.where(keep, Us, 0.0).sum(axis=1) / n
    dev = np.where(keep, Us - mean[:, None, :], 0.0)
    s = np.maximum(np.sqrt((dev * dev).sum(axis=1) / n), s_min)
    m = mean if rebuild == "mean" else Us[:, 0, :].copy()
    return m, s, Us[:, 0, :], Fs[:, 0]


class ParallelCompact(Optimizer):
    """Base of the parallel compact optimizers: ``G`` compact modules in lock-step.

    State: ``m``, ``s`` (the modules' PVs) and ``elite`` as ``(G, d)`` arrays,
    ``elite_f`` as ``(G,)``, and the global best ``best_x``, ``best_f``. The elites
    start as one evaluated PV sample per module (``G`` FEs). Subclasses declare
    :data:`PARALLEL_PARAMS` and :data:`COMPACT_PARAMS` among their ``params`` and
    write ``_iterate``.
    """

    params: ClassVar[dict[str, Param]] = {**PARALLEL_PARAMS, **COMPACT_PARAMS}
    x0_use: ClassVar[str] = ("x0 is the mean of every module's PV (in [-1, 1] space) and module 0's "
                             "initial elite (evaluated in the first batch)")

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        return int(p["modules"])

    def _setup(self) -> None:
        self.G = int(self.p["modules"])
        self.m, self.s = init_pv((self.G, self.dim), self.p["lam"])  # Eq. (9)
        self._half, self._mid = (self.upper - self.lower) / 2.0, (self.upper + self.lower) / 2.0
        # the same vectors repeated to the modules' (G, d) shape: ufuncs on equal shapes skip
        # broadcasting, about half the cost of a call on 4 x 30 arrays
        self._shape = (self.G, self.dim)
        self._lower_g, self._upper_g, self._half_g, self._mid_g = (
            np.tile(v, (self.G, 1)) for v in (self.lower, self.upper, self._half, self._mid))
        self.best_x: NDArray[np.float64] | None = None
        self.best_f = np.inf
        if self.x0 is not None:  # every module's PV is centred on x0
            self.m[:] = self._unit(self.x0)

    def _box(self, U: NDArray[np.float64]) -> NDArray[np.float64]:
        """Eq. (15) with the cached half-width and centre (the values of :func:`to_box`)."""
        if U.shape == self._shape:
            return U * self._half_g + self._mid_g  # Eq. (15)
        return U * self._half + self._mid  # Eq. (15)

    def _unit(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """Inverse of Eq. (15) (the values of :func:`to_unit`)."""
        if X.shape == self._shape:
            return (X - self._mid_g) / self._half_g
        return (X - self._mid) / self._half

    def clip(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """:meth:`Optimizer.clip`, with the bounds of the modules' shape at hand."""
        if X.shape == self._shape:
            return np.minimum(np.maximum(X, self._lower_g), self._upper_g)
        return super().clip(X)

    def _samples(self, m: NDArray[np.float64], s: NDArray[np.float64], k: int) -> NDArray[np.float64]:
        """``k`` unit-space samples of every PV in ``m, s`` (shape ``(len(m), k, d)``)."""
        r = self.rng.random((m.shape[0], k, self.dim))
        return sample_pv(m[:, None, :], s[:, None, :], r)  # Eq. (14)

    def _initialize(self) -> Step:
        self.elite = self._box(sample_pv(self.m, self.s, self.rng.random((self.G, self.dim))))  # Eq. (14)-(15)
        if self.x0 is not None:
            self.elite[0] = self.x0  # module 0 starts from x0 (evaluated in the first batch)
        self.elite_f = np.asarray((yield self.elite), dtype=float).copy()
        self._update_global()

    def _update_global(self, g: int | None = None) -> None:
        """Take the best elite as the global best if it is better (``g``: its index, if known)."""
        if g is None:
            g = int(self.elite_f.argmin())
        if self.best_x is None or self.elite_f[g] < self.best_f:
            self.best_x, self.best_f = self.elite[g].copy(), float(self.elite_f[g])
