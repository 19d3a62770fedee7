"""AOA as the published MATLAB runs it (``variant="authors"`` of :class:`~pcaoa.optimizers.aoa.AOA`).

The reference is the original ``AOA.m`` of Abualigah et al. (2021), the loop that
every AOA-family code of the PCAOA/APAOA authors copies. ``wangweifeng-fight/PCAOA``
ships that file unchanged: its ``AOA.m`` explores when ``r1<MOA`` (line 42, the
scalar-bounds branch; line 62 for per-coordinate bounds), and its ``main.m`` calls
``AOA(Solution_no, ...)`` with ``Solution_no = 2*Dim``. ``wangweifeng-fight/APAOA/AOA.m``
contains the same loop with the phase test flipped to ``r1 > MOA``.

What the MATLAB does, and this port reproduces:

- the phase test: the original ``AOA.m`` explores when ``r1 < MOA`` (the opposite of
  the AOA paper's equations; ``phase_rule="reference-code"``), the authors' copy
  explores when ``r1 > MOA`` (``phase_rule="paper"``, the default here, see below);
- individuals are updated one after the other and the best is updated after every
  individual, so individual ``i`` already moves around a best that individual
  ``i - 1`` may have just improved. Each individual is therefore its own one-row
  batch (40 batches per iteration);
- greedy selection per individual, clipping to the box.

Which test did the paper's AOA column use? The authors' copy of this loop in
``wangweifeng-fight/APAOA/AOA.m`` has ``r1 > MOA``, commented "the original
version is a less-than sign". With ``phase_rule="paper"`` this port reproduces
Table 3 of the seed paper for AOA (30-D, 500 iterations: F1 mean 2.8e-6 vs 2.58e-6
printed, F5 27.7 vs 27.8, F12 0.688 vs 0.692, F13 2.97 vs 2.95); with the original
``r1 < MOA`` (the test of the ``AOA.m`` in the PCAOA repository) F1 reaches a median
of about 1e-140 (10 seeds, 40 individuals; the mean, 4e-49, is one run in ten at
4e-48; with ``main.m``'s ``2*Dim = 60`` individuals the median is about 1e-214),
nowhere near the paper's column. So the default of ``variant="authors"`` is the test
``r1 > MOA``: the variant reproduces the code behind the paper's numbers.
``phase_rule="reference-code"`` runs the loop of the shipped ``AOA.m``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..aoa import AOA, resolve_phase_rule
from ..base import Step
from ..operators import EPS, moa, mop

__all__ = ["AOAAuthors", "affine_operators"]


def affine_operators(
    lower: NDArray[np.float64],
    upper: NDArray[np.float64],
    moa_t: float,
    mop_t: float,
    r1: NDArray[np.float64],
    r2: NDArray[np.float64],
    r3: NDArray[np.float64],
    *,
    mu: float,
    phase_rule: str,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The AOA operators as ``x = a * best + b``, for loops where ``best`` changes between rows.

    Same choices as :func:`pcaoa.optimizers.operators.aoa_move` (D if ``r2 > 0.5`` else M
    when exploring, S if ``r3 > 0.5`` else A otherwise), precomputed for a whole
    iteration so that each sequential row costs one multiply-add.
    """
    s = (upper - lower) * mu + lower
    explore = (r1 > moa_t) if phase_rule == "paper" else (r1 < moa_t)
    a = np.where(explore, np.where(r2 > 0.5, s / (mop_t + EPS), mop_t * s), 1.0)  # Eq. (6) of [1]: D, M
    b = np.where(explore, 0.0, np.where(r3 > 0.5, -mop_t * s, mop_t * s))  # Eq. (7) of [1]: S, A
    return a, b


class AOAAuthors(AOA):
    """The original AOA MATLAB loop: sequential individuals, best updated after each.

    Parameters are those of :class:`~pcaoa.optimizers.aoa.AOA`. ``phase_rule``
    defaults to ``"paper"`` (explore when ``r1 > MOA``, as the authors' ``AOA.m``
    does); ``"reference-code"`` gives the original MATLAB's ``r1 < MOA``.

    Notes
    -----
    FEs: ``pop_size`` for the initial population, then ``pop_size`` per iteration,
    asked one row at a time.

    References
    ----------
    .. [1] L. Abualigah, A. Diabat, S. Mirjalili, M. Abd Elaziz, A. H. Gandomi,
       "The Arithmetic Optimization Algorithm", CMAME 376 (2021) 113609 (and its
       public MATLAB code).
    """

    @property
    def phase_rule(self) -> str:
        # the authors' AOA.m (wangweifeng-fight/APAOA) tests `r1>MOA`, commented "the
        # original version is a less-than sign": that is the loop behind Table 3
        return resolve_phase_rule(self.p, authors_default="paper")

    def _initialize(self) -> Step:
        # X=initialization(N,Dim,UB,LB): uniform in the box; the MATLAB evaluates the
        # rows one by one, but nothing moves in between, so one batch is the same.
        self.X = self.initial_population(self.p["pop_size"])
        self.f = np.asarray((yield self.X), dtype=float).copy()
        i = int(np.argmin(self.f))  # `Ffun(i) < Best_FF`, strict: the first minimum wins, as argmin
        self.best_x, self.best_f = self.X[i].copy(), float(self.f[i])

    def _iterate(self, t: int) -> Step:
        p, T = self.p, self.max_iter
        moa_t = moa(t, T, p["moa_min"], p["moa_max"])  # Eq. (5) of [1] (MATLAB names it MOP_Max/MOP_Min)
        mop_t = mop(t, T, p["alpha"])  # Eq. (8) of [1]
        # one r1, r2, r3 per coordinate of every individual (the MATLAB draws r2 only on
        # the exploration branch and r3 only on the other; drawing all is equivalent)
        R = self.rng.random((3, *self.X.shape))
        # default "reference-code": exploration when r1 < MOA (MATLAB `if r1<MOA`)
        a, b = affine_operators(self.lower, self.upper, moa_t, mop_t, R[0], R[1], R[2], mu=p["mu"],
                                phase_rule=self.phase_rule)  # Eq. (6)-(7) of [1], coefficients of every row
        for i in range(self.X.shape[0]):
            # QUIRK (sequential best): row i is built from the best *as it is now*,
            # after rows 0..i-1 of this iteration were evaluated and may have moved it.
            x = np.clip(a[i] * self.best_x + b[i], self.lower, self.upper)  # Flag_UB/Flag_LB clipping
            fx = float((yield x[None, :])[0])
            if fx < self.f[i]:  # greedy: `if Ffun_new(1,i)<Ffun(1,i)`
                self.X[i], self.f[i] = x, fx
            if self.f[i] < self.best_f:  # `if Ffun(1,i)<Best_FF`: best updated after every individual
                self.best_x, self.best_f = self.X[i].copy(), float(self.f[i])
