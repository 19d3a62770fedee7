"""SSA: the Salp Swarm Algorithm (Mirjalili et al. 2017; SPEC §6).

Equation numbers ``Eq. (3.n)`` refer to the original SSA paper [1]_.

References
----------
.. [1] S. Mirjalili, A. H. Gandomi, S. Z. Mirjalili, S. Saremi, H. Faris, S. M. Mirjalili,
   "Salp Swarm Algorithm: A bio-inspired optimizer for engineering design problems",
   Advances in Engineering Software 114 (2017) 163-191, doi:10.1016/j.advengsoft.2017.07.002.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..registry import register
from .base import Choice, Int, Param, PopulationOptimizer, Step

__all__ = ["SSA", "ssa_c1", "follower_weights"]

C1_SCHEDULES = ("exp", "linear")


def ssa_c1(t: int | NDArray[np.float64], T: int, schedule: str = "exp") -> Any:
    """Leader step coefficient ``c1``.

    ``"exp"``: ``2·exp(−(4t/T)²)``, Eq. (3.2) of the SSA paper (the default);
    ``"linear"``: ``2·(1 − t/T)``, the "linearly reduce from 2 to 0" of the seed
    paper's Table 2.
    """
    if schedule == "linear":
        return 2.0 * (1.0 - t / T)
    return 2.0 * np.exp(-((4.0 * t / T) ** 2))  # Eq. (3.2)


def follower_weights(m: int) -> NDArray[np.float64]:
    """Weights that unroll the follower chain of Eq. (3.4).

    The followers are updated in rank order, each from its predecessor's *new*
    position: ``x_k' = (x_k + x_{k-1}')/2`` for ``k = 1..m``, with ``x_0'`` the last
    (new) leader. Unrolled, ``x_k' = x_0'/2^k + Σ_{i=1..k} x_i/2^(k−i+1)``. The
    returned ``(m, m + 1)`` matrix ``W`` maps the stacked ``[x_0'; x_1; …; x_m]``
    to ``[x_1'; …; x_m']``.
    """
    k = np.arange(1, m + 1)[:, None]
    i = np.arange(m + 1)[None, :]
    W = np.where(i <= k, np.ldexp(1.0, -(k - i + 1)), 0.0)
    W[:, 0] = np.ldexp(1.0, -k[:, 0])
    return W


@register
class SSA(PopulationOptimizer):
    """Salp Swarm Algorithm.

    The chain's first half (the leaders) jumps around the food source (the best
    position found so far) with a step ``c1·((ub − lb)·c2 + lb)``, added where
    ``c3 < 0.5`` and subtracted otherwise; every follower moves to the midpoint of
    itself and its predecessor's new position. There is no greedy selection.

    Parameters
    ----------
    pop_size : int, default 40
        Number of salps (at least 2); the first ``floor(pop_size / 2)`` are leaders.
    c1_schedule : {"exp", "linear"}, default "exp"
        ``"exp"`` is the original ``c1 = 2·exp(−(4t/T)²)``; ``"linear"`` decreases
        ``c1`` linearly from 2 to 0 as the seed paper's Table 2 states.

    Notes
    -----
    Faithful to Mirjalili's ``SSA.m``: the rows are never reordered (the initial sort
    only finds the food source), leaders are rows ``i ≤ N/2``, the leader rule uses
    ``+`` when ``c3 < 0.5``, the follower chain is computed on the *unclipped* new
    positions, and the whole swarm is clipped to the box only afterwards, then
    evaluated; the food source is the best position ever evaluated. The sequential
    follower recurrence is evaluated exactly, as one matrix product
    (:func:`follower_weights`). Iterations ``t = 1..T`` follow the initial
    evaluation (the MATLAB counts that evaluation as iteration 1), so ``c1`` is
    evaluated at ``t/T`` for ``t = 1..T``.

    References
    ----------
    .. [1] S. Mirjalili et al., "Salp Swarm Algorithm: A bio-inspired optimizer for
       engineering design problems", Adv. Eng. Softw. 114 (2017) 163-191.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="ssa", max_iter=100, rng=0)
    >>> res.nit
    100
    """

    name: ClassVar[str] = "ssa"
    description: ClassVar[str] = "Salp Swarm Algorithm (population of 40, c1 = 2 exp(-(4t/T)^2) or linear)"
    reference: ClassVar[str] = "Mirjalili et al., Adv. Eng. Softw. 114 (2017) 163-191"
    params: ClassVar[dict[str, Param]] = {
        "pop_size": Int(40, "number of salps (the first half lead)", low=2),
        "c1_schedule": Choice("exp", "'exp': 2 exp(-(4t/T)^2) (original); 'linear': 2 -> 0 (Table 2)",
                              choices=C1_SCHEDULES),
    }

    def _setup(self) -> None:
        n = self.p["pop_size"]
        self.n_leaders = n // 2  # rows i <= N/2 (1-based) in SSA.m
        self.W = follower_weights(n - self.n_leaders)  # the last leader seeds the chain

    def _initialize(self) -> Step:
        self.X = self.initial_population(self.p["pop_size"])
        f = yield self.X
        i = int(np.argmin(f))
        self.food_x, self.food_f = self.X[i].copy(), float(f[i])

    def _iterate(self, t: int) -> Step:
        self.X = self.clip(self.move(self.X, ssa_c1(t, self.max_iter, self.p["c1_schedule"])))
        f = yield self.X
        i = int(np.argmin(f))
        if f[i] < self.food_f:
            self.food_x, self.food_f = self.X[i].copy(), float(f[i])

    def move(self, X: NDArray[np.float64], c1: float) -> NDArray[np.float64]:
        """New (unclipped) positions: leaders around the food, then the follower chain."""
        L = self.n_leaders
        new = np.empty_like(X)
        c2, c3 = self.rng.random((2, L, self.dim))
        step = c1 * ((self.upper - self.lower) * c2 + self.lower)
        new[:L] = np.where(c3 < 0.5, self.food_x + step, self.food_x - step)  # Eq. (3.1)
        new[L:] = self.W @ np.concatenate([new[L - 1:L], X[L:]])  # Eq. (3.4), unrolled
        return new
