"""MVO: the Multi-Verse Optimizer (Mirjalili, Mirjalili & Hatamlou 2016; SPEC §6).

Equation numbers ``Eq. (3.n)`` refer to the original MVO paper [1]_.

References
----------
.. [1] S. Mirjalili, S. M. Mirjalili, A. Hatamlou, "Multi-Verse Optimizer: a
   nature-inspired algorithm for global optimization", Neural Comput. Appl. 27(2)
   (2016) 495-513, doi:10.1007/s00521-015-1870-7.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..registry import register
from .base import Float, Int, Param, PopulationOptimizer, Step

__all__ = ["MVO", "wep", "tdr", "roulette_wheel"]


def wep(t: int | NDArray[np.float64], T: int, wep_min: float = 0.2, wep_max: float = 1.0) -> Any:
    """Wormhole Existence Probability, linear from ``wep_min`` to ``wep_max``."""
    return wep_min + t * (wep_max - wep_min) / T  # Eq. (3.3)


def tdr(t: int | NDArray[np.float64], T: int, p: float = 6.0) -> Any:
    """Travelling Distance Rate, from ~1 down to 0 at ``t = T``."""
    return 1.0 - np.power(t, 1.0 / p) / np.power(T, 1.0 / p)  # Eq. (3.4)


def roulette_wheel(weights: NDArray[np.float64], r: NDArray[np.float64]) -> NDArray[np.intp]:
    """The MATLAB ``RouletteWheelSelection`` of ``MVO.m``, for many draws at once.

    With ``acc = cumsum(weights)`` and ``p = r * acc[-1]``, each draw selects the
    first index whose ``acc`` exceeds ``p``; when there is none the MATLAB returns
    -1, which ``MVO.m`` replaces by the first (best) universe: index 0 here.

    Parameters
    ----------
    weights
        Wheel weights, shape ``(n,)`` (``MVO.m`` passes the negated sorted
        inflation rates, so these may be negative).
    r
        Uniform draws, any shape.

    Returns
    -------
    ndarray of int
        Selected indices, the shape of ``r``.
    """
    acc = np.cumsum(weights)
    p = r * acc[-1]
    # the first acc[i] > p is the first running maximum > p, and the running maximum is sorted
    k = np.searchsorted(np.maximum.accumulate(acc), p, side="right")
    return np.where(k < acc.size, k, 0)


@register
class MVO(PopulationOptimizer):
    """Multi-Verse Optimizer.

    Universes (candidates) exchange objects through white/black-hole tunnels chosen
    by a roulette wheel on the (normalised) inflation rates, and wormholes teleport
    coordinates to the neighbourhood of the best universe with probability ``WEP``
    (linear 0.2 → 1) and spread ``TDR = 1 − t^(1/p)/T^(1/p)``.

    Parameters
    ----------
    pop_size : int, default 40
    wep_min, wep_max : float, default 0.2, 1.0
        Range of the Wormhole Existence Probability (paper Table 2).
    p : float, default 6
        Exploitation accuracy exponent of ``TDR`` (paper Table 2).

    Notes
    -----
    A faithful, vectorised port of Mirjalili's ``MVO.m``, quirks included:

    - the inflation rates are sorted ascending and normalised to unit Euclidean norm
      (MATLAB ``normr``, ``NI`` of Eq. (3.1)); a universe receives a white-hole
      coordinate where ``r1 < NI``. ``MVO.m`` indexes ``NI`` by the universe's
      *row* (``normalized_sorted_Inflation_rates(i)``) although the rows are not
      reordered, so row ``i`` uses the ``i``-th smallest rate, not its own;
      reproduced. With negative fitness values ``NI`` can be negative and no
      white hole opens in that row.
    - the white hole is drawn by ``RouletteWheelSelection(-sorted_Inflation_rates)``
      (:func:`roulette_wheel`; scaling the weights does not change the draw, so
      this equals a wheel on the normalised rates); the source coordinate is taken
      from the sorted snapshot of the universes. When every rate is positive, the
      MATLAB wheel always returns the best universe.
    - the wormhole step is ``best_j ± TDR·((ub_j − lb_j)·r + lb_j)`` (Eq. (3.2) as
      printed and coded: a random point of the box scaled by ``TDR``, not a step
      proportional to the range), ``+`` where ``r3 < 0.5``, ``−`` where
      ``r3 > 0.5``; it overwrites a white-hole copy of the same coordinate.
    - the first row is replaced by the best universe of the current population
      and is not moved (it is re-evaluated each iteration, as in the MATLAB);
      there is no greedy selection; positions are clipped before evaluation; the
      best universe ever evaluated is kept (elitism).

    The MATLAB evaluates at the start of each of its ``T`` iterations and updates at
    the end, so its last update is never evaluated; here the initial population is
    evaluated first and iteration ``t = 1..T`` updates with ``WEP(t)``, ``TDR(t)`` and
    then evaluates (``N + T·N`` FEs instead of ``T·N``).

    References
    ----------
    .. [1] S. Mirjalili, S. M. Mirjalili, A. Hatamlou, "Multi-Verse Optimizer: a
       nature-inspired algorithm for global optimization", Neural Comput. Appl. 27
       (2016) 495-513.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="mvo", max_iter=100, rng=0)
    >>> res.nit
    100
    """

    name: ClassVar[str] = "mvo"
    description: ClassVar[str] = "Multi-Verse Optimizer (population of 40, WEP 0.2 -> 1, p = 6)"
    reference: ClassVar[str] = "Mirjalili, Mirjalili & Hatamlou, Neural Comput. Appl. 27 (2016) 495-513"
    params: ClassVar[dict[str, Param]] = {
        "pop_size": Int(40, "number of universes", low=1),
        "wep_min": Float(0.2, "Wormhole Existence Probability at t = 0", low=0.0, high=1.0),
        "wep_max": Float(1.0, "Wormhole Existence Probability at t = T", low=0.0, high=1.0),
        "p": Float(6.0, "exploitation accuracy exponent of TDR", low=0.0, low_open=True),
    }

    @classmethod
    def _check_params(cls, p: dict[str, Any]) -> None:
        if p["wep_min"] > p["wep_max"]:
            raise ParameterError(f"wep_min ({p['wep_min']}) must not exceed wep_max ({p['wep_max']})")

    def _initialize(self) -> Step:
        self.X = self.initial_population(self.p["pop_size"])
        self.f = np.asarray((yield self.X), dtype=float).copy()
        i = int(np.argmin(self.f))
        self.best_x, self.best_f = self.X[i].copy(), float(self.f[i])

    def _iterate(self, t: int) -> Step:
        p, T = self.p, self.max_iter
        wep_t = wep(t, T, p["wep_min"], p["wep_max"])  # Eq. (3.3)
        tdr_t = tdr(t, T, p["p"])  # Eq. (3.4)
        self.X = self.move(self.X, self.f, self.best_x, wep_t, tdr_t)
        self.f = np.asarray((yield self.X), dtype=float).copy()
        i = int(np.argmin(self.f))
        if self.f[i] < self.best_f:  # elitism
            self.best_x, self.best_f = self.X[i].copy(), float(self.f[i])

    def move(
        self,
        X: NDArray[np.float64],
        f: NDArray[np.float64],
        best: NDArray[np.float64],
        wep_t: float,
        tdr_t: float,
    ) -> NDArray[np.float64]:
        """One MVO update of the universes ``X`` with inflation rates ``f`` (clipped)."""
        n, d = X.shape
        order = np.argsort(f, kind="stable")
        f_sorted = f[order]
        sorted_X = X[order]
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            ni = f_sorted / np.sqrt(np.sum(f_sorted * f_sorted))  # normr, NI of Eq. (3.1)
        ni = np.nan_to_num(ni, nan=0.0)
        u = self.rng.random((5, n - 1, d))
        # white holes: row i (i >= 1) uses the i-th sorted rate, as MVO.m does
        with np.errstate(invalid="ignore", over="ignore"):
            k = roulette_wheel(-f_sorted, u[1])
        rows = np.where(u[0] < ni[1:, None], np.take_along_axis(sorted_X, k, axis=0), X[1:])  # Eq. (3.1)
        # wormholes around the best universe (r3 == 0.5 exactly leaves the coordinate, as in MVO.m)
        step = tdr_t * ((self.upper - self.lower) * u[4] + self.lower)
        hole = np.where(u[3] < 0.5, best + step, np.where(u[3] > 0.5, best - step, rows))  # Eq. (3.2)
        rows = np.where(u[2] < wep_t, hole, rows)
        new = np.concatenate([sorted_X[:1], rows])  # row 0: the population's best, not moved
        return self.clip(new)
