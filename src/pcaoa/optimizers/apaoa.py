"""APAOA: adaptive parallel arithmetic optimization algorithm (SPEC §6).

Wang, Wang, Xu, Pan, Chu (2021) split an AOA population into groups, give every
individual its own MOP exponent ``alpha`` from where its fitness sits between its
group's minimum, mean and maximum, and let the groups exchange their bests every
20 iterations. The paper's formulas are read here from the authors' public code
(``wangweifeng-fight/APAOA``, ``PAAOA.m``); ``variant="authors"`` ports that code
itself (:mod:`pcaoa.optimizers.authors.apaoa`).

References
----------
.. [1] R.-B. Wang, W.-F. Wang, L. Xu, J.-S. Pan, S.-C. Chu, "An adaptive parallel
   arithmetic optimization algorithm for robot path planning", J. Adv. Transp.
   (2021) 3606895.
.. [2] L. Abualigah et al., "The Arithmetic Optimization Algorithm", CMAME 376 (2021).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..registry import register
from .aoa import check_moa, resolve_phase_rule
from .base import Choice, Float, Int, Param, PopulationOptimizer, Step
from .operators import PHASE_RULES, aoa_move, moa, mop

__all__ = ["APAOA", "adaptive_alpha", "APAOA_PARAMS"]

APAOA_PARAMS: dict[str, Param] = {
    "pop_size": Int(40, "total population size N (split evenly into the groups)", low=2),
    "groups": Int(4, "number of groups", low=2),
    "alpha_min": Float(0.1, "smallest adaptive MOP exponent", low=0.0, low_open=True),
    "alpha_max": Float(1.0, "largest adaptive MOP exponent", low=0.0, low_open=True),
    "mu": Float(0.499, "AOA control parameter of the operator step", low=0.0, low_open=True),
    "moa_min": Float(0.2, "MOA at t = 0", low=0.0, high=1.0),
    "moa_max": Float(1.0, "MOA at t = T", low=0.0, high=1.0),
    "t_c": Int(20, "communication period (iterations)", low=1),
    "p_compare": Float(0.5, "probability that a group meets a random group (else: the global best)",
                       low=0.0, high=1.0),
    "phase_rule": Choice(None, "None = 'paper' (explore when r1 > MOA, as both the APAOA paper and "
                         "PAAOA.m do); 'reference-code': explore when r1 < MOA",
                         choices=(None, *PHASE_RULES)),
    "variant": Choice("paper", "'paper': each group follows its own best; 'authors': port of PAAOA.m",
                      choices=("paper", "authors")),
}


def adaptive_alpha(f: NDArray[np.float64], alpha_min: float = 0.1, alpha_max: float = 1.0) -> NDArray[np.float64]:
    """Per-individual MOP exponent from its fitness within its group.

    Parameters
    ----------
    f
        Fitness values, shape ``(..., n)``: the last axis is one group.
    alpha_min, alpha_max
        Range of the result.

    Returns
    -------
    ndarray
        ``alpha`` of the shape of ``f``, in ``[alpha_min, alpha_max]``: with
        ``f_min``, ``f_avg``, ``f_max`` of the group,
        ``alpha_min + (alpha_max - alpha_min)·(f - f_min)/(f_avg - f_min)`` if
        ``f <= f_avg``, else ``alpha_max - (alpha_max - alpha_min)·(f_max - f)/(f_max - f_avg)``
        (the formula of ``PAAOA.m``, where these bounds are called ``Mu_min``/``Mu_max``).
        Note that the second branch restarts at ``alpha_min`` just above the mean, so
        ``alpha`` jumps from ``alpha_max`` to ``alpha_min`` at ``f_avg``. A group whose
        members all have the same fitness (``0/0``) gets ``alpha_min``; non-finite
        values give ``alpha_max``.

    Examples
    --------
    >>> adaptive_alpha(np.array([0.0, 1.0, 2.0, 3.0, 4.0])).round(2)
    array([0.1 , 0.55, 1.  , 0.55, 1.  ])
    """
    f = np.asarray(f, dtype=float)
    fmin = f.min(axis=-1, keepdims=True)
    fmax = f.max(axis=-1, keepdims=True)
    favg = f.mean(axis=-1, keepdims=True)
    span = alpha_max - alpha_min
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        lo = np.divide(f - fmin, favg - fmin, out=np.zeros_like(f), where=favg > fmin)
        hi = np.divide(fmax - f, fmax - favg, out=np.zeros_like(f), where=fmax > favg)
        alpha = np.where(f <= favg, alpha_min + span * lo, alpha_max - span * hi)  # Eq. of [1] (adaptive alpha)
    alpha = np.where(np.isfinite(alpha), alpha, alpha_max)
    return np.clip(alpha, min(alpha_min, alpha_max), max(alpha_min, alpha_max))


@register
class APAOA(PopulationOptimizer):
    """Adaptive parallel Arithmetic Optimization Algorithm.

    ``pop_size`` individuals in ``groups`` equal groups. Every iteration each
    individual gets its own ``alpha`` (:func:`adaptive_alpha`) and so its own
    ``MOP(t) = 1 - (t/T)^(1/alpha)``; its new position is built coordinate-wise by the
    AOA operators around **its group's best** (exploration when ``r1 > MOA``), clipped,
    and kept if better (greedy). Every ``t_c`` iterations each group, in turn, with
    probability ``p_compare`` meets a random other group and the worse of the two
    copies the better's best, otherwise it adopts the global best if that is better.

    Parameters
    ----------
    pop_size : int, default 40
    groups : int, default 4
        ``pop_size`` must be a multiple of ``groups``.
    alpha_min, alpha_max : float, default 0.1, 1
    mu : float, default 0.499
    moa_min, moa_max : float, default 0.2, 1
    t_c : int, default 20
    p_compare : float, default 0.5
    phase_rule : {None, "paper", "reference-code"}
        None means ``"paper"`` for both variants.
    variant : {"paper", "authors"}
        ``"authors"`` runs the port of ``PAAOA.m``
        (:class:`~pcaoa.optimizers.authors.apaoa.APAOAAuthors`): every group follows
        the single global best, individuals are re-evaluated every iteration (2 FEs
        per individual) and the communication has no effect.

    Notes
    -----
    Decisions where the code and the text leave room (SPEC §6):

    - ``alpha`` from :func:`adaptive_alpha` is used directly as the MOP exponent, so it
      lies in ``[alpha_min, alpha_max]`` as the paper's Table 2 parameters say;
      ``PAAOA.m`` uses ``1 - alpha + eps`` instead (in ``(0, 0.9]``).
    - "Copying the best" in a population-based group: the receiving group's worst
      individual is replaced by the donor's best (position and fitness), so the
      received best becomes the group's leader and stays in it.
    - The random group is drawn among the *other* groups (``PAAOA.m`` may draw the
      group itself, which then does nothing).

    FEs: ``pop_size`` initially, then ``pop_size`` per iteration, one batch.

    References
    ----------
    .. [1] R.-B. Wang, W.-F. Wang, L. Xu, J.-S. Pan, S.-C. Chu, "An adaptive parallel
       arithmetic optimization algorithm for robot path planning", J. Adv. Transp.
       (2021) 3606895.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="apaoa", max_iter=50, rng=0)
    >>> res.nfev
    2040
    """

    name: ClassVar[str] = "apaoa"
    description: ClassVar[str] = "adaptive parallel AOA: 4 groups, per-individual adaptive MOP, group exchange"
    reference: ClassVar[str] = "Wang et al., J. Adv. Transp. (2021) 3606895"
    params: ClassVar[dict[str, Param]] = dict(APAOA_PARAMS)
    variant_impls: ClassVar[dict[str, str]] = {"authors": "pcaoa.optimizers.authors.apaoa:APAOAAuthors"}

    @classmethod
    def _check_params(cls, p: dict[str, Any]) -> None:
        if p["pop_size"] % p["groups"]:
            raise ParameterError(
                f"pop_size ({p['pop_size']}) must be a multiple of groups ({p['groups']}); "
                f"e.g. pop_size={p['groups'] * max(1, p['pop_size'] // p['groups'])}"
            )
        if p["alpha_min"] > p["alpha_max"]:
            raise ParameterError(f"alpha_min ({p['alpha_min']}) must not exceed alpha_max ({p['alpha_max']})")
        check_moa(p)

    @property
    def phase_rule(self) -> str:
        return resolve_phase_rule(self.p, authors_default="paper")  # both variants explore when r1 > MOA

    @property
    def n_group(self) -> int:
        """Individuals per group."""
        return int(self.p["pop_size"] // self.p["groups"])

    def _initialize(self) -> Step:
        G, n = self.p["groups"], self.n_group
        self.X = self.initial_population(G * n).reshape(G, n, self.dim)
        self.f = np.asarray((yield self.X.reshape(G * n, self.dim)), dtype=float).reshape(G, n).copy()
        self._update_bests()

    def _update_bests(self) -> None:
        G = self.p["groups"]
        k = np.argmin(self.f, axis=1)
        self.gbest_x = self.X[np.arange(G), k].copy()
        self.gbest_f = self.f[np.arange(G), k].copy()
        g = int(np.argmin(self.gbest_f))
        if not hasattr(self, "best_f") or self.gbest_f[g] < self.best_f:
            self.best_x, self.best_f = self.gbest_x[g].copy(), float(self.gbest_f[g])

    def _iterate(self, t: int) -> Step:
        p, T, G, n = self.p, self.max_iter, self.p["groups"], self.n_group
        self.alpha = adaptive_alpha(self.f, p["alpha_min"], p["alpha_max"])  # (G, n), Eq. of [1]
        mop_t = mop(t, T, self.alpha)[..., None]  # Eq. (8) of [2], one MOP per individual
        moa_t = moa(t, T, p["moa_min"], p["moa_max"])  # Eq. (5) of [2]
        r1, r2, r3 = self.rng.random((3, G, n, self.dim))
        X_new = self.clip(aoa_move(self.gbest_x[:, None, :], self.lower, self.upper, moa_t, mop_t, r1, r2, r3,
                                   mu=p["mu"], phase_rule=self.phase_rule))  # Eq. (6)-(7) of [2], group best
        f_new = np.asarray((yield X_new.reshape(G * n, self.dim)), dtype=float).reshape(G, n)
        better = f_new < self.f  # greedy
        self.X[better], self.f[better] = X_new[better], f_new[better]
        self._update_bests()
        if t % p["t_c"] == 0:
            self._communicate()

    def _receive(self, g: int, x: NDArray[np.float64], fx: float) -> None:
        """Group ``g`` takes ``x`` as its best: it replaces the group's worst individual."""
        w = int(np.argmax(self.f[g]))
        self.X[g, w], self.f[g, w] = x, fx
        self.gbest_x[g], self.gbest_f[g] = x.copy(), fx

    def _communicate(self) -> None:
        G = self.p["groups"]
        for g in range(G):
            if self.rng.random() < self.p["p_compare"]:
                r = int(self.rng.integers(G - 1))
                r += r >= g  # a random group other than g
                if self.gbest_f[g] > self.gbest_f[r]:  # the worse copies the better's best
                    self._receive(g, self.gbest_x[r], float(self.gbest_f[r]))
                elif self.gbest_f[r] > self.gbest_f[g]:
                    self._receive(r, self.gbest_x[g], float(self.gbest_f[g]))
            elif self.gbest_f[g] > self.best_f:  # adopt the global best
                self._receive(g, self.best_x, self.best_f)
