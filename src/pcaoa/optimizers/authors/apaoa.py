"""APAOA as ``PAAOA.m`` of ``wangweifeng-fight/APAOA`` runs it (``variant="authors"``).

What the MATLAB does, and this port reproduces (each quirk is commented at its line):

1. **Every group follows the single global best** ``Best_P``, which is updated after
   every individual (across groups), so the individuals are evaluated one at a time.
   The group bests are computed but never used by the operators.
2. **Doubled evaluations.** At the start of each group's turn, every individual of the
   group is evaluated again (``group(g).Ffun(1,i)=F_obj(group(g).X(i,:))``) although
   it has not moved: ``2·N`` FEs per iteration instead of ``N``.
3. **One MOP per group, from its last individual.** The adaptive exponent is computed
   in a loop over the individuals, but only the value of the *last* one survives the
   loop, and it is ``Alpha = 1 - Mu_1 + eps`` with ``Mu_1`` in ``[Mu_min, Mu_max] =
   [0.1, 1]`` (so ``Alpha`` in ``(0, 0.9]``). Which individual is last is arbitrary (the
   rows are not sorted). ``MOP`` is NaN — every candidate of the group is NaN, is
   evaluated and rejected, so the group does nothing that iteration — whenever
   ``Alpha`` is so small that ``t^(1/Alpha)`` overflows (``Alpha < 1/114`` at
   ``T = 500``): in particular whenever the last member is the group's worst
   (``Mu_1 = 1``, ``Alpha = eps``, ``Inf/Inf``), and when all members have the same
   fitness (``Mu_1 = 0/0``). A frozen group does not change, so its last member stays
   the worst and it stays frozen for the rest of the run: on 30-D sphere (500
   iterations, 10 seeds) 54 % of all group turns were void (from 1 % to 98 % per run).
4. **The communication has no effect.** It only edits ``gbest``/``Ffungbest``, which the
   operators never read and which are recomputed from the population before the next
   use; its ``else`` branch also writes to a misspelt field (``Ffungnest``), so there
   only the position is copied. It runs on ``rem(C_Iter,20)``, the counter (correctly).
5. Exploration when ``r1 > MOA`` (the authors' choice; the original AOA code has
   ``r1 < MOA``), ``r1``/``r2``/``r3`` per coordinate, clipping, greedy selection.

``main1.m`` runs ``PAAOA`` with ``Solution_no = 160`` (four groups of 40) against
``AOA`` with ``N = 40``; the defaults here are the paper's ``N = 40``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..apaoa import APAOA
from ..base import Step
from ..operators import EPS, moa, mop
from .aoa import affine_operators

__all__ = ["APAOAAuthors", "paaoa_alpha"]


def paaoa_alpha(f: np.ndarray, mu_min: float = 0.1, mu_max: float = 1.0) -> float:
    """``Alpha`` as ``PAAOA.m`` leaves it after its loop: from the group's *last* member.

    Parameters
    ----------
    f
        The group's fitness values, in row order.
    mu_min, mu_max
        ``Mu_min``, ``Mu_max`` of the code (``alpha_min``/``alpha_max`` of the paper).

    Returns
    -------
    float
        ``1 - Mu_1 + eps`` for the last member; NaN when the code divides ``0/0``.
    """
    f = np.asarray(f, dtype=float)
    x, fmin, fmax, favg = float(f[-1]), float(f.min()), float(f.max()), float(np.sum(f) / f.size)
    with np.errstate(invalid="ignore", divide="ignore"):
        if x <= favg:
            mu_1 = mu_min + (mu_max - mu_min) * np.float64(x - fmin) / np.float64(favg - fmin)
        else:
            mu_1 = mu_max - (mu_max - mu_min) * np.float64(fmax - x) / np.float64(fmax - favg)
    return float(1.0 - mu_1 + EPS)  # QUIRK 3: `Alpha=1-Mu_1+eps`, not Mu_1 itself


class APAOAAuthors(APAOA):
    """Port of ``PAAOA.m``: one global leader, re-evaluation every iteration, inert communication.

    Parameters are those of :class:`~pcaoa.optimizers.apaoa.APAOA` (``alpha_min`` and
    ``alpha_max`` are the code's ``Mu_min``/``Mu_max``; ``t_c`` is its ``20``;
    ``p_compare`` its ``0.5``). An explicit ``phase_rule`` is honoured.

    Notes
    -----
    FEs: ``pop_size`` initially, then ``2 * pop_size`` per iteration (QUIRK 2), asked
    as one batch per group (the re-evaluation) and one row per individual.

    The communication draws its random numbers from a generator of its own (derived
    from the run's) so that its inertness can be checked: changing ``t_c`` or
    ``p_compare`` does not change the run.

    References
    ----------
    .. [1] R.-B. Wang, W.-F. Wang, L. Xu, J.-S. Pan, S.-C. Chu, J. Adv. Transp. (2021)
       3606895; code: GitHub ``wangweifeng-fight/APAOA``, ``PAAOA.m``.
    """

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        return 2.0 * p["pop_size"]  # QUIRK 2: every individual is evaluated twice per iteration

    def _setup(self) -> None:
        super()._setup()
        self.comm_rng = np.random.default_rng(self.rng.integers(2**63))
        self.stale_groups = 0  # group turns spent with a NaN MOP (QUIRK 3), for inspection

    def _initialize(self) -> Step:
        G, n = self.p["groups"], self.n_group
        self.X = self.initial_population(G * n).reshape(G, n, self.dim)  # initialization(sizepop,...) per group
        self.f = np.asarray((yield self.X.reshape(G * n, self.dim)), dtype=float).reshape(G, n).copy()
        k = np.argmin(self.f, axis=1)
        self.gbest_x, self.gbest_f = self.X[np.arange(G), k].copy(), self.f[np.arange(G), k].copy()
        g = int(np.argmin(self.gbest_f))  # `if group(g).Ffungbest<Best_FF` in group order: first minimum
        self.best_x, self.best_f = self.gbest_x[g].copy(), float(self.gbest_f[g])

    def _iterate(self, t: int) -> Step:
        p, T, G, n = self.p, self.max_iter, self.p["groups"], self.n_group
        moa_t = moa(t, T, p["moa_min"], p["moa_max"])  # Eq. (5) of the AOA paper
        for g in range(G):
            # QUIRK 2: the group is evaluated again although nothing moved (n extra FEs);
            # the fresh values replace the stored ones (they differ only for noisy objectives).
            self.f[g] = np.asarray((yield self.X[g].copy()), dtype=float)
            # QUIRK 3: `Alpha`/`MOP` are overwritten for every i of the loop: the last member decides.
            with np.errstate(over="ignore", invalid="ignore"):
                # QUIRK 3: when the last member is the group's worst, Mu_1 = 1, Alpha = eps and
                # t^(1/eps)/T^(1/eps) = Inf/Inf: MOP is NaN (for t >= 2) and the group's turn is void.
                mop_g = mop(t, T, paaoa_alpha(self.f[g], p["alpha_min"], p["alpha_max"]))  # Eq. (8) of the AOA paper
            stale = not np.isfinite(mop_g)
            self.stale_groups += stale
            R = self.rng.random((3, n, self.dim))
            with np.errstate(invalid="ignore"):
                a, b = affine_operators(self.lower, self.upper, moa_t, mop_g, R[0], R[1], R[2], mu=p["mu"],
                                        phase_rule=self.phase_rule)  # Eq. (6)-(7); `r1>MOA` by default
            for i in range(n):
                if stale:
                    yield self.X[g, i][None, :].copy()  # value discarded: `NaN < Ffun` is false
                    continue
                # QUIRK 1: the leader is the global best, updated after every individual.
                x = np.clip(a[i] * self.best_x + b[i], self.lower, self.upper)
                fx = float((yield x[None, :])[0])
                if fx < self.f[g, i]:  # greedy
                    self.X[g, i], self.f[g, i] = x, fx
                if self.f[g, i] < self.best_f:  # `if group(g).Ffun(1,i)<Best_FF`
                    self.best_x, self.best_f = self.X[g, i].copy(), float(self.f[g, i])
            self._communicate_inert(g, t)

    def _communicate_inert(self, g: int, t: int) -> None:
        """The ``%%交流策略`` block: edits group-best records nothing reads (QUIRK 4)."""
        G = self.p["groups"]
        k = int(np.argmin(self.f[g]))
        self.gbest_x[g], self.gbest_f[g] = self.X[g, k].copy(), self.f[g, k]  # recomputed every iteration
        if t % self.p["t_c"] != 0:  # `rem(C_Iter,20)==0`
            return
        if self.comm_rng.random() < self.p["p_compare"]:
            r = int(self.comm_rng.integers(G))  # `randperm(groups,1)`: may be g itself
            if self.gbest_f[g] > self.gbest_f[r]:
                self.gbest_x[g], self.gbest_f[g] = self.gbest_x[r].copy(), self.gbest_f[r]
            else:
                self.gbest_x[r] = self.gbest_x[g].copy()  # QUIRK 4: `group(RG).Ffungnest=...` typo: fitness not copied
        elif self.gbest_f[g] > self.best_f:
            self.gbest_x[g], self.gbest_f[g] = self.best_x.copy(), self.best_f
        # QUIRK 4: the operators use Best_P only, so none of the above affects the search.
