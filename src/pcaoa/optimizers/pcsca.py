"""PCSCA: parallel compact Sine Cosine Algorithm (Zhang et al. 2021; SPEC §6).

The compact machinery (PV sampling, mapping, update) is SPEC §3
(:mod:`pcaoa.optimizers.compact`); the move is SCA's (:func:`pcaoa.optimizers.sca.sca_move`).
Equation tags: ``Eq. (9)``, ``(12)``-``(15)`` are the seed paper's (the compact
machinery); ``Eq. (3.1)``-``(3.4)`` are those of the SCA paper [2]_.

References
----------
.. [1] S. Zhang, F. Fan, W. Li, S.-C. Chu, J.-S. Pan, "A parallel compact sine cosine
   algorithm for TDOA localization of wireless sensor network", Telecommun. Syst.
   78(2) (2021) 213-223, doi:10.1007/s11235-021-00804-y.
.. [2] S. Mirjalili, "SCA: A Sine Cosine Algorithm for solving optimization problems",
   Knowledge-Based Systems 96 (2016) 120-133.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..registry import register
from .base import Step
from .compact import COMPACT_PARAMS, PARALLEL_PARAMS, ParallelCompact, sample_pv, update_pv
from .params import Float, Param
from .sca import sca_move, sca_r1

__all__ = ["PCSCA"]


@register
class PCSCA(ParallelCompact):
    """Parallel compact Sine Cosine Algorithm.

    ``modules`` compact modules, each a perturbation vector (PV) and an elite,
    advance in lock-step (one batch of ``2·modules`` candidates per iteration). In
    each module a PV sample is moved by the SCA rule toward the module's elite; the
    moved and the unmoved sample compete, the PV moves toward the winner
    (Eq. (12)-(13) of the seed paper, SPEC §3) and the winner replaces the elite if
    strictly better. Every ``t_c`` iterations each module, in turn, meets a random
    other module: with probability ``p_copy`` the one with the worse elite copies the
    better one's elite, otherwise the module's elite does a uniform crossover with
    the global best, which replaces the elite if strictly better.

    Parameters
    ----------
    modules : int, default 4
        Number of compact modules (paper Table 2: ``groups = 4``).
    t_c : int, default 10
        Communication period (iterations).
    p_copy : float, default 0.5
        Probability of the copy strategy (else the crossover with the global best).
    a : float, default 2
        Initial SCA amplitude (Table 2: ``a = 2``).
    n_p : int, default 40
        Virtual population size of the PV update (Table 2: ``Np = 40``).
    lam : float, default 10
        Initial PV standard deviation (Table 2: ``lambda = 10``).

    Notes
    -----
    SPEC §6 fixes the structure, as the original paper gives no code. Decisions:
    the elites start as one evaluated PV sample per module (as for PCAOA); ``r1`` of
    SCA decreases linearly over the run's ``T`` iterations; a copy costs no FE,
    each crossover child costs 1 FE (evaluated as its own one-row batch, so a
    module that meets another later in the same event sees the updated elites);
    copying transfers the elite only, not the PV; crossover takes each coordinate
    from the global best with probability 0.5.

    References
    ----------
    .. [1] S. Zhang et al., "A parallel compact sine cosine algorithm for TDOA
       localization of wireless sensor network", Telecommun. Syst. 78 (2021) 213-223.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="pcsca", max_iter=100, rng=0)
    >>> res.nit
    100
    """

    name: ClassVar[str] = "pcsca"
    description: ClassVar[str] = "parallel compact SCA: 4 compact modules, copy / crossover communication"
    reference: ClassVar[str] = "Zhang et al., Telecommun. Syst. 78 (2021) 213-223"
    params: ClassVar[dict[str, Param]] = {
        **PARALLEL_PARAMS,
        "p_copy": Float(0.5, "probability that a meeting copies the better elite", low=0.0, high=1.0),
        "a": Float(2.0, "initial amplitude of SCA's r1", low=0.0, low_open=True),
        **COMPACT_PARAMS,
    }

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        G = p["modules"]
        return 2.0 * G + G * (1.0 - p["p_copy"]) / p["t_c"]

    def _sample(self) -> NDArray[np.float64]:
        return self._box(sample_pv(self.m, self.s, self.rng.random(self.m.shape)))  # Eq. (14), (15)

    def _iterate(self, t: int) -> Step:
        p, G = self.p, self.p["modules"]
        x1 = self._sample()
        x2 = self.clip(sca_move(x1, self.elite, sca_r1(t, self.max_iter, p["a"]), self.rng))  # Eq. (3.1)-(3.4)
        f = yield np.concatenate([x1, x2])
        f1, f2 = f[:G], f[G:]
        second = (f2 < f1)[:, None]
        win, lose = np.where(second, x2, x1), np.where(second, x1, x2)
        f_win = np.minimum(f1, f2)
        self.m, self.s = update_pv(self.m, self.s, self._unit(win), self._unit(lose), p["n_p"])  # Eq. (12)-(13)
        improved = f_win < self.elite_f
        self.elite[improved] = win[improved]
        self.elite_f[improved] = f_win[improved]
        self._update_global()
        if t % p["t_c"] == 0:
            yield from self._communicate()

    def _communicate(self) -> Step:
        G = self.p["modules"]
        for a in range(G):
            b = int(self.rng.integers(G - 1))
            b += b >= a  # a random module other than a
            if self.rng.random() < self.p["p_copy"]:
                good, bad = (a, b) if self.elite_f[a] <= self.elite_f[b] else (b, a)
                self.elite[bad], self.elite_f[bad] = self.elite[good].copy(), self.elite_f[good]
            else:
                take = self.rng.random(self.dim) < 0.5
                child = np.where(take, self.best_x, self.elite[a])
                fc = float(np.asarray((yield child[None, :]), dtype=float)[0])
                if fc < self.elite_f[a]:
                    self.elite[a], self.elite_f[a] = child, fc
                    self._update_global()
