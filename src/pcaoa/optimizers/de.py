"""DE: differential evolution with scipy's ``differential_evolution`` defaults (SPEC §6).

A strong baseline not in the seed paper: an own vectorised implementation (pure
NumPy), so it needs no extra package.

References
----------
.. [1] R. Storn, K. Price, "Differential Evolution - a simple and efficient heuristic
   for global optimization over continuous spaces", J. Global Optim. 11 (1997)
   341-359.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..registry import register
from .base import Optimizer, Step
from .params import Choice, Float, FloatOrPair, Int, OptionalInt, Param

__all__ = ["DE", "STRATEGIES", "distinct_others"]


STRATEGIES = ("best1bin", "rand1bin")


def distinct_others(rng: np.random.Generator, n: int, k: int) -> NDArray[np.intp]:
    """For every row ``i < n``, ``k`` distinct random indices in ``range(n)`` other than ``i``.

    Each column is drawn uniformly from the indices not yet used in its row (row
    ``i`` itself excluded), so every ordered ``k``-tuple is equally likely, as with
    scipy's ``_select_samples``.
    """
    excluded = np.arange(n)[:, None]
    out = np.empty((n, k), dtype=np.intp)
    for j in range(k):  # k <= 3: a loop over sample slots, not over individuals
        r = rng.integers(n - 1 - j, size=n)
        for c in range(excluded.shape[1]):  # excluded values, ascending
            r += r >= excluded[:, c]
        out[:, j] = r
        excluded = np.sort(np.concatenate([excluded, r[:, None]], axis=1), axis=1)
    return out


@register
class DE(Optimizer):
    """Differential evolution with scipy's ``differential_evolution`` defaults.

    Parameters
    ----------
    strategy : {"best1bin", "rand1bin"}, default "best1bin"
        scipy's default ``best1bin`` (mutant ``x_best + F·(x_r0 − x_r1)``) or the
        classic DE/rand/1/bin (``x_r0 + F·(x_r1 − x_r2)``).
    popsize : int, default 15
        Population multiplier, as scipy: ``max(5, popsize·d)`` members (150 for
        ``d = 10``; not the paper's 40).
    pop_size : int or None, default None
        Absolute population size overriding ``popsize`` (e.g. 40 to match Table 2).
    mutation : float or (float, float), default (0.5, 1.0)
        Differential weight ``F`` in ``[0, 2)``; a pair means dithering: ``F`` is drawn
        from ``U(min, max)`` once per generation, as scipy does.
    recombination : float, default 0.7
        Binomial crossover probability ``CR``; one random coordinate per trial always
        comes from the mutant.
    init : {"latinhypercube", "random"}, default "latinhypercube"

    Notes
    -----
    Reimplements scipy's solver (``scipy/optimize/_differentialevolution.py``)
    rather than driving its private class, so that every candidate goes through
    pcaoa's evaluator and FEs are counted exactly. Faithful to scipy with
    ``polish=False``: the population lives in the unit cube; trial coordinates that
    leave ``[0, 1]`` are replaced by uniform random values; a trial replaces its
    parent if it is *not worse* (``<=``). scipy's default ``updating="immediate"``
    is a sequential loop over the members; this is scipy's vectorised
    ``updating="deferred"`` mode (the one scipy itself uses with ``workers`` or
    ``vectorized=True``): the best member is updated once per generation. scipy's
    own ``tol``/``atol`` convergence stop is not used; the run ends at pcaoa's
    budget. ``Eq. (n)`` tags are those of Storn & Price (1997).

    References
    ----------
    .. [1] R. Storn, K. Price, "Differential Evolution", J. Global Optim. 11 (1997)
       341-359.
    .. [2] P. Virtanen et al., "SciPy 1.0", Nat. Methods 17 (2020) 261-272
       (``scipy.optimize.differential_evolution``).

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-5, 5)] * 4,
    ...                      algorithm="de", max_evals=3000, rng=0)
    >>> res.nfev
    3000
    """

    name: ClassVar[str] = "de"
    description: ClassVar[str] = "differential evolution with scipy's defaults (best1bin, 15*d members); needs no extra"
    reference: ClassVar[str] = "Storn & Price, J. Global Optim. 11 (1997) 341-359; scipy differential_evolution"
    params: ClassVar[dict[str, Param]] = {
        "strategy": Choice("best1bin", "mutation/crossover strategy", choices=STRATEGIES),
        "popsize": Int(15, "population multiplier: max(5, popsize * d) members", low=1),
        "pop_size": OptionalInt(None, "absolute population size (overrides popsize)", low=5),
        "mutation": FloatOrPair((0.5, 1.0), "differential weight F, or a (min, max) dithering range",
                                low=0.0, high=2.0, high_open=True),
        "recombination": Float(0.7, "binomial crossover probability CR", low=0.0, high=1.0),
        "init": Choice("latinhypercube", "initial population", choices=("latinhypercube", "random")),
    }

    @classmethod
    def _check_params(cls, p: dict[str, Any]) -> None:
        m = p["mutation"]
        if isinstance(m, tuple):
            if m[0] == m[1]:
                raise ParameterError(f"mutation range {m} is empty: give min < max, or a single number")
            p["mutation"] = (min(m), max(m))

    @classmethod
    def _n(cls, dim: int, p: dict[str, Any]) -> int:
        return int(p["pop_size"]) if p["pop_size"] is not None else max(5, int(p["popsize"]) * dim)

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        return cls._n(dim, p)

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        return float(cls._n(dim, p))

    def _box(self, U: NDArray[np.float64]) -> NDArray[np.float64]:
        mid, width = 0.5 * (self.lower + self.upper), self.upper - self.lower
        return self.clip(mid + (U - 0.5) * width)

    def _initialize(self) -> Step:
        n, d = self._n(self.dim, self.p), self.dim
        if self.p["init"] == "latinhypercube":
            samples = (self.rng.random((n, d)) + np.arange(n)[:, None]) / n
            order = self.rng.permuted(np.tile(np.arange(n)[:, None], (1, d)), axis=0)
            self.U = np.take_along_axis(samples, order, axis=0)
        else:
            self.U = self.rng.random((n, d))
        if self.x0 is not None:  # the first member, in the unit cube (its image is x0 up to rounding)
            self.U[0] = (self.x0 - self.lower) / (self.upper - self.lower)
        self.f = np.asarray((yield self._box(self.U)), dtype=float).copy()

    def _iterate(self, t: int) -> Step:
        p, (n, d) = self.p, self.U.shape
        m = p["mutation"]
        F = self.rng.uniform(m[0], m[1]) if isinstance(m, tuple) else m  # dithering, once per generation
        if p["strategy"] == "best1bin":
            r = distinct_others(self.rng, n, 2)
            best = int(np.argmin(self.f))
            mutant = self.U[best] + F * (self.U[r[:, 0]] - self.U[r[:, 1]])  # Eq. (1) with x_best as base
        else:
            r = distinct_others(self.rng, n, 3)
            mutant = self.U[r[:, 0]] + F * (self.U[r[:, 1]] - self.U[r[:, 2]])  # Eq. (1)
        fill = self.rng.integers(d, size=n)
        cross = self.rng.random((n, d)) < p["recombination"]
        cross[np.arange(n), fill] = True
        trial = np.where(cross, mutant, self.U)  # Eq. (2): binomial crossover
        out = (trial < 0.0) | (trial > 1.0)
        trial[out] = self.rng.random(int(out.sum()))  # scipy's _ensure_constraint
        f = np.asarray((yield self._box(trial)), dtype=float)
        keep = f <= self.f
        self.U[keep] = trial[keep]
        self.f[keep] = f[keep]
