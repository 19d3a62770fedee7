"""The one place that calls objectives and counts function evaluations (SPEC §1)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .errors import ObjectiveError
from .problem import Problem

__all__ = ["Evaluator"]

NanPolicy = Literal["raise", "inf"]


class Evaluator:
    """Evaluate batches for one run, enforce the FE budget and track the best point.

    Parameters
    ----------
    problem
        The problem whose objective is called.
    max_evals
        Budget in function evaluations, or ``None`` for no limit. A batch larger
        than what is left is truncated: its extra rows are *not evaluated* and get
        the value ``+inf`` so that no algorithm selects them.
    nan_policy
        ``"raise"`` (default): a NaN objective value raises :class:`ObjectiveError`.
        ``"inf"``: NaN is treated as ``+inf`` for selection.
    rng
        Generator handed to stochastic objectives (``problem.needs_rng``).

    Attributes
    ----------
    nfev : int
        Evaluations used so far.
    best_x, best_f
        Best evaluated candidate and its value.
    """

    def __init__(
        self,
        problem: Problem,
        max_evals: int | None = None,
        *,
        nan_policy: NanPolicy = "raise",
        rng: np.random.Generator | None = None,
    ) -> None:
        if nan_policy not in ("raise", "inf"):
            raise ValueError(f"nan_policy must be 'raise' or 'inf', got {nan_policy!r}")
        self.problem = problem
        self.max_evals = max_evals
        self.nan_policy = nan_policy
        self.rng = rng
        self.nfev = 0
        self.best_x: NDArray[np.float64] = np.full(problem.dim, np.nan)
        self.best_f = np.inf

    @property
    def remaining(self) -> float:
        """Evaluations left (``inf`` without a budget)."""
        return np.inf if self.max_evals is None else self.max_evals - self.nfev

    @property
    def exhausted(self) -> bool:
        return self.max_evals is not None and self.nfev >= self.max_evals

    def __call__(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """Evaluate a batch, counting one FE per evaluated row.

        Returns
        -------
        ndarray of shape ``(n,)``
            Objective values; rows beyond the budget are ``+inf``.
        """
        X = np.asarray(X, dtype=float)
        n = X.shape[0]
        k = n if self.max_evals is None else int(max(0, min(n, self.max_evals - self.nfev)))
        if k == 0:
            return np.full(n, np.inf)
        vals = self.problem.evaluate(X if k == n else X[:k], self.rng)
        self.nfev += k
        i = int(vals.argmin())  # the first NaN if there is one (argmin propagates NaN)
        if np.isnan(vals[i]):
            if self.nan_policy == "raise":
                i = int(np.flatnonzero(np.isnan(vals))[0])
                raise ObjectiveError(
                    f"{self.problem.name}: the objective returned NaN for candidate "
                    f"{X[i].tolist()!r}; fix the objective or pass nan_policy='inf' to "
                    "treat NaN as +inf"
                )
            vals = np.where(np.isnan(vals), np.inf, vals)
            i = int(vals.argmin())
        if vals[i] == -np.inf:  # argmin finds a -inf if there is one
            raise ObjectiveError(
                f"{self.problem.name}: the objective returned -inf for candidate {X[i].tolist()!r}; a minimum "
                "cannot be -inf: the objective is unbounded below or overflowed there"
            )
        if k == n:
            y = vals.copy()  # never hand an objective's own buffer to an optimizer
        else:  # the budget cut this batch: the rows not evaluated are +inf
            y = np.full(n, np.inf)
            y[:k] = vals
        if vals[i] < self.best_f:
            self.best_f = float(vals[i])
            self.best_x = X[i].copy()
        return y
