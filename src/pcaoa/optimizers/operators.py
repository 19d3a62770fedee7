"""The arithmetic operators of AOA, shared by AOA, CAOA, PCAOA and APAOA (SPEC §2).

References
----------
.. [1] L. Abualigah, A. Diabat, S. Mirjalili, M. Abd Elaziz, A. H. Gandomi, "The
   Arithmetic Optimization Algorithm", Comput. Methods Appl. Mech. Engrg. 376 (2021).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["moa", "mop", "aoa_move", "PHASE_RULES"]

PHASE_RULES = ("paper", "reference-code")
EPS = float(np.finfo(float).eps)
_HALF = np.array(0.5)  # a 0-d array: the faster operand of a comparison, same value


def moa(t: int | NDArray[np.float64], T: int, moa_min: float = 0.2, moa_max: float = 1.0) -> Any:
    """Math Optimizer Accelerated, linear from ``moa_min`` to ``moa_max``."""
    return moa_min + t * (moa_max - moa_min) / T  # Eq. (5)


def mop(t: int | NDArray[np.float64], T: int, alpha: float | NDArray[np.float64] = 5.0, *,
        T_root: float | NDArray[np.float64] | None = None) -> NDArray[np.float64] | float:
    """Math Optimizer Probability, from ~1 down to 0 at ``t = T``.

    ``T_root`` is ``np.power(T, 1.0 / alpha)`` if the caller has it already (a loop
    that calls this every iteration keeps it; the same value either way).
    """
    e = 1.0 / alpha
    return 1.0 - np.power(t, e) / (np.power(T, e) if T_root is None else T_root)  # Eq. (8)


def aoa_move(
    best: NDArray[np.float64],
    lower: NDArray[np.float64],
    upper: NDArray[np.float64],
    moa_t: float | NDArray[np.float64],
    mop_t: float | NDArray[np.float64],
    r1: NDArray[np.float64],
    r2: NDArray[np.float64],
    r3: NDArray[np.float64],
    *,
    mu: float = 0.499,
    phase_rule: str = "paper",
    step: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """New positions from the four arithmetic operators applied to ``best``.

    Parameters
    ----------
    best
        Best position(s), broadcastable against ``r1`` (e.g. ``(d,)`` for one
        population best or ``(n, d)`` for per-individual leaders).
    lower, upper
        Box of shape ``(d,)``.
    moa_t, mop_t
        ``MOA(t)`` and ``MOP(t)``; ``mop_t`` may be an array (APAOA's adaptive
        ``alpha`` gives each individual its own MOP).
    r1, r2, r3
        Uniform draws of the output's shape: ``r1`` chooses the phase, ``r2`` the
        exploration operator (D if ``r2 > 0.5`` else M), ``r3`` the exploitation
        operator (S if ``r3 > 0.5`` else A).
    mu
        AOA control parameter.
    phase_rule
        ``"paper"``: exploration when ``r1 > MOA`` (the AOA paper's equations).
        ``"reference-code"``: exploration when ``r1 < MOA`` (the published MATLAB).
    step
        ``(ub - lb) * mu + lb`` if the caller has it already (a loop that calls this
        every iteration keeps it); computed from ``lower``, ``upper``, ``mu`` if None.

    Returns
    -------
    ndarray
        Unclipped new positions.
    """
    s = (upper - lower) * mu + lower if step is None else step
    explore = (r1 > moa_t) if phase_rule == "paper" else (r1 < moa_t)
    ms = mop_t * s
    div = best / (mop_t + EPS) * s  # Eq. (6), division
    mul = best * mop_t * s  # Eq. (6), multiplication
    sub = best - ms  # Eq. (7), subtraction
    add = best + ms  # Eq. (7), addition
    return np.where(explore, np.where(r2 > _HALF, div, mul), np.where(r3 > _HALF, sub, add))
