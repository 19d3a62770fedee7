"""PCAOA as ``PCAOA.m`` of ``wangweifeng-fight/PCAOA`` runs it (``variant="authors"``).

This is the code behind the paper's Table 3–5 numbers. What it does, and this port
reproduces (each quirk is commented at the line that reproduces it):

1. **The candidate ignores the group best.** ``aoa()`` draws a PV sample ``X``,
   takes the scalar ``Xmin = min(abs(X))`` and builds ``Best = repmat(Xmin,1,Dim)``:
   every coordinate equal, non-negative, and small (the minimum of ``d`` absolute
   values). The AOA operators are applied to that with **one** ``r1``/``r2``/``r3``
   per vector and the ``r1 < MOA`` rule. The ``best`` argument is never read. So
   every candidate lies on the main diagonal ``c·1`` close to the origin: exact
   zeros on sphere-like functions, collapse on shifted ones.
2. **PV update in problem units.** Winner and loser are passed without mapping to
   ``[-1, 1]``, so the step ``(w - l)/Np`` is in box units; as the candidates stay
   near the origin the steps are moderate, and on 30-D sphere / shifted sphere
   (``[-100, 100]``, 500 iterations) about 40 % of the mean updates are rejected by
   the ``|m'| <= 1`` guard (42 % / 39 %) and 60 % / 42 % of the variance updates by
   theirs. ``updateSicmaPV`` uses the unguarded new mean (see
   :func:`~pcaoa.optimizers.authors.caoa.matlab_pv_update`).
3. **Communication on the constant ``M_Iter``.** The tests are ``rem(M_Iter,10)`` and
   ``rem(M_Iter,20)`` — the maximum iteration, not the counter — so with
   ``M_Iter = 500`` both strategies run at *every* iteration for every group (and
   never, for any iteration, if ``M_Iter`` is not a multiple of 10).
4. **Communication mechanics.** For group ``g`` and random groups ``r1, r2, r3``
   (``randperm(groups,1)``: may equal ``g`` or each other): if ``g`` is worse than
   ``r1`` it copies ``r1``'s best; otherwise the two groups' *current candidates*
   ``xnew`` are compared by their coordinate means, the ``sort`` calls discard their
   result (no-ops), and the second halves of the two candidates are concatenated,
   evaluated (1 FE) and accepted if better than the group best. The reinforced block
   does the same for ``r2``/``r3``, evaluating in both branches.
5. **The "replace the worst group" block is a no-op**: it sorts the scalar
   ``Group(g).fmin``, so worst and best are both index 1, and copies group 1 onto
   itself.
6. The global best (``Best_FF``) is updated only after the module steps, so the
   improvements found by the communication are recorded one iteration late (and
   never for the last iteration). Here the evaluator records every evaluation, so
   ``Result.fun`` includes them.
7. **Exact zeros come from the last iteration.** ``MOP(T) = 0`` and ``MOA(T) = 1``: at
   ``t = T`` every group explores, and the multiplication operator returns exactly
   ``0·1`` (the division one hits a bound), so a run ends at exactly 0 on sphere-like
   functions unless all four groups draw the division (probability 1/16). Before
   that, 30-D sphere is at 1e-12..1e-7.
8. ``randperm(groups,1)`` may return the same group twice: with ``r2 == r3`` the
   reinforced block evaluates the group's own candidate again (1 FE, no change).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..base import Step
from ..compact import sample_pv, to_box
from ..operators import aoa_move, moa, mop
from ..pcaoa import PCAOA
from .caoa import matlab_pv_update

__all__ = ["PCAOAAuthors", "diagonal_candidates", "second_halves"]

#: FEs of the communication per group and iteration (when it runs), observed on 30-D
#: sphere and shifted sphere over 500 iterations (1.35 on both); only used to derive
#: ``T`` from an FE budget.
_COMM_EVALS_PER_GROUP = 1.35


def diagonal_candidates(X: NDArray[np.float64]) -> NDArray[np.float64]:
    """``repmat(min(abs(X)),1,Dim)`` per row: every coordinate equal to the row's smallest ``|x_j|``."""
    return np.broadcast_to(np.min(np.abs(X), axis=-1, keepdims=True), X.shape).copy()


def second_halves(a: NDArray[np.float64], b: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``a((floor(D/2)+1):end)`` and ``b((ceil(D/2)+1):end)``, the pieces the communication concatenates.

    For even ``D`` both have ``D/2`` coordinates; for odd ``D`` the first has
    ``ceil(D/2)`` and the second ``floor(D/2)``, so together they have ``D``.
    """
    d = a.shape[-1]
    return a[d // 2:], b[(d + 1) // 2:]


class PCAOAAuthors(PCAOA):
    """Port of ``PCAOA.m`` (the code behind the paper's tables), quirks included.

    Parameters are those of :class:`~pcaoa.optimizers.pcaoa.PCAOA`: ``modules``
    (``groups = 4``), ``t_c`` (the ``10``; the reinforced test uses ``2 * t_c``),
    ``n_p`` (``Np``), ``lam`` (``lamda``), and the AOA constants. ``s_min`` is not used
    by this code. ``phase_rule`` defaults to ``"reference-code"`` (explore when the
    single ``r1 < MOA``); an explicit ``"paper"`` is honoured.

    Notes
    -----
    FEs: ``modules`` for the initial elites; per iteration ``modules`` (one batch)
    plus 0–2 single evaluations per group in the communication, when
    ``max_iter % t_c == 0`` (about 9.4 per iteration in total, 4,700 per run, on 30-D
    sphere with ``max_iter = 500``).

    With only ``max_evals``, ``T`` is derived assuming the communication runs (about
    9.4 FEs per iteration) and rounded up to a multiple of ``2 * t_c``, so that
    ``rem(M_Iter, 10)`` and ``rem(M_Iter, 20)`` are 0 and the communication does run, as
    in the paper's setting (``T = 500``); the budget then ends the run. (With a ``T``
    that is not a multiple of ``t_c`` the code never communicates.)

    References
    ----------
    .. [1] W. Wang et al., "UAV path planning in mountain areas based on a hybrid
       parallel compact arithmetic optimization algorithm", Neural Comput. Appl.
       (2023); code: GitHub ``wangweifeng-fight/PCAOA``, ``PCAOA.m``.
    """

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        return int(p["modules"])

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        # An estimate: the communication spends data-dependent FEs; T (and so whether
        # rem(M_Iter, t_c) == 0) is not known yet when this is asked.
        return float(p["modules"]) * (1.0 + _COMM_EVALS_PER_GROUP)

    @classmethod
    def iterations_for_budget(cls, max_evals: int, dim: int, p: dict[str, Any]) -> int:
        left = max_evals - cls.initial_evals(dim, p)
        T = max(1, int(np.ceil(left / cls.evals_per_iteration(dim, p))))
        period = 2 * p["t_c"]
        return -(-T // period) * period  # a multiple of 2*t_c: the communication runs

    def _setup(self) -> None:
        super()._setup()  # m = 0, s = lambda per group (Eq. (9))
        self.xnew = np.zeros((self.p["modules"], self.dim))  # `Group(g).xnew=zeros(1,Dim)`
        self.best_f = np.inf

    def _sample(self) -> NDArray[np.float64]:
        r = self.rng.random(self.m.shape)
        return to_box(sample_pv(self.m, self.s, r), self.lower, self.upper)  # Eq. (14)-(15), `*(UB-LB)/2+(UB+LB)/2`

    def _initialize(self) -> Step:
        self.elite = self._sample()  # one PV sample per group, evaluated (the groups do not interact)
        if self.x0 is not None:
            self.elite[0] = self.x0  # x0 (not in the MATLAB): group 1's first elite
        self.elite_f = np.asarray((yield self.elite), dtype=float).copy()

    def _iterate(self, t: int) -> Step:
        p, T, G = self.p, self.max_iter, self.p["modules"]
        moa_t = moa(t, T, p["moa_min"], p["moa_max"])  # Eq. (5) of the AOA paper (`MOA=MOP_Min+...`)
        mop_t = mop(t, T, p["alpha"])  # Eq. (8) of the AOA paper
        # -- 1. module steps: independent across groups, so one batch of G
        X = self._sample()  # `X(i)=generateCDFInv(rand,Group(g).mu(i),Group(g).sicma(i))`, mapped to the box
        best = diagonal_candidates(X)  # QUIRK 1: `Best=repmat(min(abs(X)),1,Dim)`; Group(g).best is never read
        r1, r2, r3 = self.rng.random((3, G, 1))  # QUIRK 1: one r1/r2/r3 per vector, not per coordinate
        self.xnew = self.clip(aoa_move(best, self.lower, self.upper, moa_t, mop_t, r1, r2, r3,
                                       mu=p["mu"], phase_rule=self.phase_rule))  # Eq. (6)-(7); `r1<MOA` default
        fnew = np.asarray((yield self.xnew), dtype=float)
        better = fnew < self.elite_f  # `if Fnew<Group(g).fmin`: ties keep the elite as winner
        win = np.where(better[:, None], self.xnew, self.elite)
        lose = np.where(better[:, None], self.elite, self.xnew)
        # QUIRK 2: winner/loser in problem units (no mapping to [-1, 1]): steps in box units,
        # many updates (about 40 % on 30-D sphere) leave [-1, 1] and are rejected by the guard.
        self.m, self.s = matlab_pv_update(self.m, self.s, win, lose, p["n_p"])  # Eq. (12)-(13)
        self.elite[better], self.elite_f[better] = self.xnew[better], fnew[better]
        # -- 2. global best, only here (QUIRK 6: not after the communication)
        g_best = int(np.argmin(self.elite_f))  # strict `<` in group order = first minimum
        if self.elite_f[g_best] < self.best_f:
            self.best_x, self.best_f = self.elite[g_best].copy(), float(self.elite_f[g_best])
        # -- 3. communication, group after group (each evaluation can change what follows)
        for g in range(G):
            a, b, c = (int(v) for v in self.rng.integers(G, size=3))  # randperm(groups,1) x3: may equal g
            if T % p["t_c"] == 0:  # QUIRK 3: rem(M_Iter,10) on the constant M_Iter: every iteration or never
                yield from self._exchange(g, a, both_ways=False)
                if T % (2 * p["t_c"]) == 0:  # QUIRK 3: rem(M_Iter,20), likewise
                    yield from self._exchange(b, c, both_ways=True)
            # QUIRK 5: `[~,index]=sort(Group(g).fmin,'descend')` sorts a scalar: pos1 = pos2 = 1
            # and group 1 is copied onto itself. The "replace the worst group" block does nothing.

    def _exchange(self, g: int, r: int, *, both_ways: bool) -> Step:
        """One communication between groups ``g`` and ``r`` (QUIRK 4)."""
        if self.elite_f[g] > self.elite_f[r]:  # the worse copies the better's best
            self.elite[g], self.elite_f[g] = self.elite[r].copy(), self.elite_f[r]
            return
        avg_g, avg_r = float(np.mean(self.xnew[g])), float(np.mean(self.xnew[r]))  # means of the *candidates*
        # QUIRK 4: `sort(Group(g).xnew,'descend')` discards its result: the halves below are unsorted.
        cur, rd = second_halves(self.xnew[g], self.xnew[r])  # `sorted_x_cur`, `sorted_x_rd`
        if avg_g > avg_r:  # with g == r the means are equal: nothing happens (first block) ...
            new, target = np.concatenate([cur, rd]), g  # `new_xrd=[sorted_x_cur,sorted_x_rd]`
        elif both_ways:  # ... or the else-branch of the reinforced block runs (1 FE spent)
            new, target = np.concatenate([rd, cur]), r  # `new_xrd=[sorted_x_rd,sorted_x_cur]`
        else:
            return
        # With per-coordinate bounds the halves move coordinates to other positions and may
        # leave the box (the MATLAB assumes scalar bounds); the library clips (SPEC §1).
        new = self.clip(new)
        f_new = float((yield new[None, :])[0])
        if f_new < self.elite_f[target]:  # accepted if better than that group's best
            self.elite[target], self.elite_f[target] = new, f_new
