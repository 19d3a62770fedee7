"""AOA: the Arithmetic Optimization Algorithm (SPEC §2)."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..registry import register
from .base import Choice, Float, Int, Param, PopulationOptimizer, Step
from .operators import PHASE_RULES, aoa_move, moa, mop

__all__ = ["AOA", "AOA_PARAMS"]

VARIANTS = ("paper", "authors")

#: parameters shared by every AOA-family optimizer
AOA_PARAMS: dict[str, Param] = {
    "moa_min": Float(0.2, "MOA at t = 0", low=0.0, high=1.0),
    "moa_max": Float(1.0, "MOA at t = T", low=0.0, high=1.0),
    "alpha": Float(5.0, "exploitation accuracy exponent of MOP", low=0.0, low_open=True),
    "mu": Float(0.499, "AOA control parameter of the operator step", low=0.0, low_open=True),
    "phase_rule": Choice(None, "None = the variant's own rule; 'paper': explore when "
                         "r1 > MOA; 'reference-code': explore when r1 < MOA",
                         choices=(None, *PHASE_RULES)),
    "variant": Choice("paper", "'paper' follows the text; 'authors' ports the public code",
                      choices=VARIANTS),
}


def resolve_phase_rule(p: dict[str, Any], authors_default: str = "reference-code") -> str:
    """The phase rule a run uses: the explicit ``phase_rule``, else the variant's own rule."""
    rule = p["phase_rule"]
    if rule is None:
        return "paper" if p["variant"] == "paper" else authors_default
    return str(rule)


def check_moa(p: dict[str, Any]) -> None:
    from ..errors import ParameterError

    if p["moa_min"] > p["moa_max"]:
        raise ParameterError(f"moa_min ({p['moa_min']}) must not exceed moa_max ({p['moa_max']})")


@register
class AOA(PopulationOptimizer):
    """Arithmetic Optimization Algorithm.

    A population of ``pop_size`` candidates; each iteration every coordinate of
    every candidate is rebuilt from the best position by one of four arithmetic
    operators (division, multiplication: exploration; subtraction, addition:
    exploitation), then kept only if it improves its candidate (greedy).

    Parameters
    ----------
    pop_size : int, default 40
    moa_min, moa_max : float, default 0.2, 1.0
        Range of the Math Optimizer Accelerated schedule, Eq. (5).
    alpha : float, default 5
        Exponent of the Math Optimizer Probability, Eq. (8).
    mu : float, default 0.499
    phase_rule : {None, "paper", "reference-code"}
        ``"paper"`` (the default of ``variant="paper"``) explores when ``r1 > MOA``
        as the AOA paper's equations say; ``"reference-code"`` (the default of
        ``variant="authors"``) explores when ``r1 < MOA`` as the published MATLAB
        does. On 30-D sphere the two differ by many orders of magnitude.
    variant : {"paper", "authors"}
        ``"paper"`` updates the best once per iteration (synchronous, one batch per
        iteration). ``"authors"`` reproduces the MATLAB loop: the best is updated
        after every individual, so each individual is its own batch.

    Notes
    -----
    A new position never depends on the candidate's own old position: every
    candidate is a random arithmetic perturbation of the best.

    References
    ----------
    .. [1] L. Abualigah, A. Diabat, S. Mirjalili, M. Abd Elaziz, A. H. Gandomi,
       "The Arithmetic Optimization Algorithm", CMAME 376 (2021) 113609.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="aoa", max_iter=100, rng=0)
    >>> bool(res.fun < 1e-6)
    True
    """

    name: ClassVar[str] = "aoa"
    description: ClassVar[str] = "Arithmetic Optimization Algorithm (population of 40)"
    reference: ClassVar[str] = "Abualigah et al., CMAME 376 (2021) 113609"
    params: ClassVar[dict[str, Param]] = {
        "pop_size": Int(40, "population size", low=1),
        **AOA_PARAMS,
    }
    variant_impls: ClassVar[dict[str, str]] = {"authors": "pcaoa.optimizers.authors.aoa:AOAAuthors"}

    @classmethod
    def _check_params(cls, p: dict[str, Any]) -> None:
        check_moa(p)

    @property
    def phase_rule(self) -> str:
        return resolve_phase_rule(self.p)

    def _initialize(self) -> Step:
        self.X = self.initial_population(self.p["pop_size"])
        self.f = (yield self.X).copy()
        i = int(np.argmin(self.f))
        self.best_x, self.best_f = self.X[i].copy(), float(self.f[i])

    def _iterate(self, t: int) -> Step:
        p, T = self.p, self.max_iter
        moa_t = moa(t, T, p["moa_min"], p["moa_max"])  # Eq. (5)
        mop_t = mop(t, T, p["alpha"])  # Eq. (8)
        r1, r2, r3 = self.rng.random((3, *self.X.shape))
        X_new = self.clip(aoa_move(self.best_x, self.lower, self.upper, moa_t, mop_t, r1, r2, r3,
                                   mu=p["mu"], phase_rule=self.phase_rule))
        f_new = yield X_new
        better = f_new < self.f  # greedy selection
        self.X[better] = X_new[better]
        self.f[better] = f_new[better]
        i = int(np.argmin(self.f))
        if self.f[i] < self.best_f:
            self.best_x, self.best_f = self.X[i].copy(), float(self.f[i])
