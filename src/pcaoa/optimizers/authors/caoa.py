"""CAOA as ``CAOA.m`` of ``wangweifeng-fight/PCAOA`` runs it (``variant="authors"``).

What the MATLAB does, and this port reproduces (each is commented where it happens):

- the PV sample is mapped to the box with ``y*(UB-LB)/2 + LB`` instead of
  ``+ (UB+LB)/2``, so it lands in ``[LB - (UB-LB)/2, LB + (UB-LB)/2]``: the lower
  half of the box and as far again below it. It matters only for the initial
  elite, which the MATLAB evaluates *outside* the box; here it is clipped (the
  library never evaluates outside the box, SPEC §1), so about half of its
  coordinates start at ``LB``;
- every iteration draws a PV sample ``x`` and then overwrites it (``x = xnew``)
  before using it: **the PV sample is never evaluated**. The candidate comes from
  the elite only, so CAOA is a (1+1) AOA around its elite, 1 FE per iteration
  (not 2), and the PV update, though computed, never influences the search;
- one ``r1`` per coordinate and the ``r1 < MOA`` rule of the original AOA code;
- the PV update receives winner and loser in problem units (not in ``[-1, 1]``),
  and ``updateSicmaPV`` uses the *unguarded* new mean (see :func:`matlab_pv_update`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..base import Step
from ..caoa import CAOA
from ..compact import sample_pv
from ..operators import aoa_move, moa, mop

__all__ = ["CAOAAuthors", "matlab_pv_update"]


def matlab_pv_update(
    m: NDArray[np.float64],
    s: NDArray[np.float64],
    winner: NDArray[np.float64],
    loser: NDArray[np.float64],
    n_p: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``updateMuPV`` and ``updateSicmaPV`` of the authors' MATLAB, vectorised.

    Parameters
    ----------
    m, s
        Mean and standard deviation of the PV.
    winner, loser
        The two candidates *as the MATLAB passes them* (problem units in the
        authors' code).
    n_p
        Virtual population size ``Np``.

    Returns
    -------
    m_new, s_new
        ``m_new = m + (w - l)/Np`` where ``|m + (w - l)/Np| <= 1``, else ``m``
        (Eq. (12) of the seed paper with the guard); ``s_new² = s² + Δ`` where
        ``|Δ| < s²``, else ``s²``, with ``Δ = m² - (m + (w - l)/Np)² + (w² - l²)/Np``
        (Eq. (13)). Note that ``Δ`` uses the new mean *before* the ``|·| <= 1`` guard:
        ``updateSicmaPV`` recomputes ``mmu(k) = mu(k) + dm`` itself and never sees
        the guarded mean (a quirk; :func:`pcaoa.optimizers.compact.update_pv` uses the
        guarded one).
    """
    dm = (winner - loser) / n_p
    moved = m + dm  # Eq. (12)
    m_new = np.where(np.abs(moved) <= 1.0, moved, m)  # updateMuPV: `if (abs(mu(k)+dm)<=1)`
    s2 = s * s
    delta = m * m - moved * moved + (winner * winner - loser * loser) / n_p  # Eq. (13), unguarded mmu
    s2_new = np.where(np.abs(delta) < s2, s2 + delta, s2)  # updateSicmaPV: `if abs(dsicma2)<sicma2(k)`
    return m_new, np.sqrt(s2_new)


class CAOAAuthors(CAOA):
    """Port of ``CAOA.m``: a (1+1) AOA around the elite; the PV is updated but unused.

    Parameters are those of :class:`~pcaoa.optimizers.caoa.CAOA`. ``phase_rule``
    defaults to ``"reference-code"`` (explore when ``r1 < MOA``, per coordinate);
    an explicit ``"paper"`` is honoured.

    Notes
    -----
    FEs: 1 for the initial elite, then 1 per iteration.

    References
    ----------
    .. [1] W. Wang et al., Neural Comput. Appl. (2023); code: GitHub
       ``wangweifeng-fight/PCAOA``, ``CAOA.m``.
    """

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        return 1

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        return 1.0  # QUIRK: the PV sample is never evaluated, only the AOA candidate

    def _misplaced_sample(self) -> NDArray[np.float64]:
        """A PV sample mapped as the MATLAB does: ``y*(UB-LB)/2 + LB``."""
        y = sample_pv(self.m, self.s, self.rng.random(self.dim))  # generateCDFInv, Eq. (14)
        return y * (self.upper - self.lower) / 2.0 + self.lower  # QUIRK: `+LB`, not `+(UB+LB)/2` (Eq. (15))

    def _initialize(self) -> Step:
        # QUIRK: the mis-mapped sample lies in [LB-(UB-LB)/2, LB+(UB-LB)/2]; the MATLAB
        # evaluates it as is (outside the box); we clip it to the box (SPEC §1).
        self.elite = self.clip(self._misplaced_sample()) if self.x0 is None else self.x0.copy()
        self.elite_f = float((yield self.elite[None, :])[0])

    def _iterate(self, t: int) -> Step:
        p, T = self.p, self.max_iter
        moa_t = moa(t, T, p["moa_min"], p["moa_max"])  # Eq. (5) of the AOA paper
        mop_t = mop(t, T, p["alpha"])  # Eq. (8) of the AOA paper
        self.unused_sample = self._misplaced_sample()  # QUIRK: drawn, then overwritten by `x=xnew`, never evaluated
        r1, r2, r3 = self.rng.random((3, self.dim))  # one r1 (and r2/r3) per coordinate, as `for i=1:size(x,2)`
        xnew = self.clip(aoa_move(self.elite, self.lower, self.upper, moa_t, mop_t, r1, r2, r3,
                                  mu=p["mu"], phase_rule=self.phase_rule))  # Eq. (6)-(7) on best(i); clip
        fnew = float((yield xnew[None, :])[0])
        better = fnew < self.elite_f  # `if Fnew<fmin`: ties keep the elite as the winner
        winner, loser = (xnew, self.elite) if better else (self.elite, xnew)
        # QUIRK: winner/loser in problem units, not mapped to [-1, 1]; the PV moves but
        # nothing ever samples it (see above), so this update has no effect on the search.
        self.m, self.s = matlab_pv_update(self.m, self.s, winner, loser, p["n_p"])  # Eq. (12)-(13)
        if better:
            self.elite, self.elite_f = xnew, fnew
