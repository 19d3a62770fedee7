"""CAOA: compact AOA (paper Algorithm 1, SPEC §4)."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..registry import register
from .aoa import AOA_PARAMS, check_moa, resolve_phase_rule
from .base import Optimizer, Step
from .compact import COMPACT_PARAMS, init_pv, sample_pv, to_box, to_unit, update_pv
from .operators import aoa_move, moa, mop
from .params import Choice, Param

__all__ = ["CAOA", "COMPACT_PARAMS", "COMPACT_VARIANT", "elitist_pair"]

#: the ``variant`` of CAOA and PCAOA: the AOA family's two plus ``elitist`` (SPEC §5.5)
COMPACT_VARIANT = Choice("paper", "'paper' follows the text; 'authors' ports the public code; "
                         "'elitist' (beyond the paper, SPEC §5.5) compares the better candidate "
                         "with the elite before the PV update", choices=("paper", "authors", "elitist"))


def elitist_pair(
    win: np.ndarray, lose: np.ndarray, f_win: np.ndarray, elite: np.ndarray, elite_f: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SPEC §5.5 step 2: ``w', l' = compete(w, elite)`` (the elite keeps ties).

    Works row-wise on ``(G, d)`` arrays with ``(G,)`` values, or on one ``(d,)``
    vector with a scalar value. Returns the new winner, loser and winner value.
    """
    better = np.asarray(f_win < elite_f)
    col = better[..., None]
    return np.where(col, win, elite), np.where(col, elite, win), np.where(better, f_win, elite_f)


@register
class CAOA(Optimizer):
    """Compact Arithmetic Optimization Algorithm.

    The population is replaced by a perturbation vector (PV): one truncated Gaussian
    per coordinate in ``[-1, 1]``, plus a single elite. Each iteration evaluates two
    candidates (2 FEs): a PV sample and the AOA operators applied coordinate-wise to
    the elite. They compete; the PV moves toward the winner (Eq. 12–13) and the
    winner replaces the elite if it is strictly better (persistent elitism).
    Memory is O(d).

    Parameters
    ----------
    n_p : int, default 40
        Virtual population size.
    lam : float, default 10
        Initial PV standard deviation.
    moa_min, moa_max, alpha, mu, phase_rule
        As for :class:`~pcaoa.optimizers.aoa.AOA`.
    variant : {"paper", "authors", "elitist"}, default "paper"
        ``"authors"`` ports ``CAOA.m``; ``"elitist"`` (beyond the paper, SPEC §5.5)
        lets the better of the two candidates compete with the elite and updates the
        PV with that winner/loser pair, the persistent elitism of compact DE.

    Notes
    -----
    The paper's Algorithm 1 starts from ``best = ub``; here, as in the authors' code,
    the elite starts as an evaluated PV sample (SPEC §4).

    References
    ----------
    .. [1] W. Wang et al., "UAV path planning in mountain areas based on a hybrid
       parallel compact arithmetic optimization algorithm", Neural Comput. Appl. (2023).
    """

    name: ClassVar[str] = "caoa"
    description: ClassVar[str] = "compact AOA: one perturbation vector and one elite, 2 FEs per iteration"
    reference: ClassVar[str] = "Wang et al., Neural Comput. Appl. (2023), Algorithm 1"
    params: ClassVar[dict[str, Param]] = {**COMPACT_PARAMS, **AOA_PARAMS, "variant": COMPACT_VARIANT}
    x0_use: ClassVar[str] = "x0 is the mean of the PV (in [-1, 1] space) and the initial elite (evaluated first)"
    variant_impls: ClassVar[dict[str, str]] = {"authors": "pcaoa.optimizers.authors.caoa:CAOAAuthors"}

    @classmethod
    def _check_params(cls, p: dict[str, Any]) -> None:
        check_moa(p)

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        return 1

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        return 2.0

    @property
    def phase_rule(self) -> str:
        return resolve_phase_rule(self.p)

    def _setup(self) -> None:
        self.m, self.s = init_pv((self.dim,), self.p["lam"])  # Eq. (9)
        if self.x0 is not None:  # the PV is centred on x0
            self.m[:] = to_unit(self.x0, self.lower, self.upper)

    def _sample(self) -> np.ndarray:
        return to_box(sample_pv(self.m, self.s, self.rng.random(self.dim)), self.lower, self.upper)

    def _initialize(self) -> Step:
        self.elite = self._sample() if self.x0 is None else self.x0.copy()
        self.elite_f = float((yield self.elite[None, :])[0])

    def _iterate(self, t: int) -> Step:
        p, T = self.p, self.max_iter
        x1 = self._sample()  # Eq. (14)-(15)
        r1, r2, r3 = self.rng.random((3, self.dim))
        x2 = self.clip(aoa_move(self.elite, self.lower, self.upper, moa(t, T, p["moa_min"], p["moa_max"]),
                                mop(t, T, p["alpha"]), r1, r2, r3, mu=p["mu"], phase_rule=self.phase_rule))
        X = np.stack([x1, x2])
        f = yield X
        w, l = (0, 1) if f[0] <= f[1] else (1, 0)
        win, lose, f_win = X[w], X[l], float(f[w])
        if p["variant"] == "elitist":  # SPEC §5.5: the PV learns from (better of the two, elite)
            win, lose, _ = elitist_pair(win, lose, f_win, self.elite, self.elite_f)
        self.m, self.s = update_pv(self.m, self.s, to_unit(win, self.lower, self.upper),
                                   to_unit(lose, self.lower, self.upper), p["n_p"])  # Eq. (12)-(13)
        if f_win < self.elite_f:
            self.elite, self.elite_f = X[w].copy(), f_win
