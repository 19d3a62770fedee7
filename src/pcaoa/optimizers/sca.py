"""SCA: the Sine Cosine Algorithm (Mirjalili 2016; SPEC §6).

Equation numbers ``Eq. (3.n)`` refer to the original SCA paper [1]_.

References
----------
.. [1] S. Mirjalili, "SCA: A Sine Cosine Algorithm for solving optimization problems",
   Knowledge-Based Systems 96 (2016) 120-133, doi:10.1016/j.knosys.2015.12.022.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..registry import register
from .base import Float, Int, Param, PopulationOptimizer, Step

__all__ = ["SCA", "sca_r1", "sca_move"]


def sca_r1(t: int | NDArray[np.float64], T: int, a: float = 2.0) -> Any:
    """Step amplitude ``r1``, linear from ``a`` (at ``t = 0``) to 0 (at ``t = T``)."""
    return a - t * a / T  # Eq. (3.4)


def sca_move(
    X: NDArray[np.float64],
    dest: NDArray[np.float64],
    r1: float,
    rng: np.random.Generator,
) -> NDArray[np.float64]:
    """Move every row of ``X`` by the sine/cosine rule toward ``dest``.

    Parameters
    ----------
    X
        Current positions, shape ``(n, d)``.
    dest
        Destination point(s), broadcastable against ``X`` (``(d,)`` or ``(n, d)``).
    r1
        Amplitude from :func:`sca_r1`.
    rng
        Source of ``r2 ~ U(0, 2π)``, ``r3 ~ U(0, 2)`` and ``r4 ~ U(0, 1)``, one of
        each per coordinate, drawn in that order as one ``(3, n, d)`` block.

    Returns
    -------
    ndarray
        New (unclipped) positions: the sine branch where ``r4 < 0.5``, else cosine.
    """
    u = rng.random((3, *X.shape))
    r2 = 2.0 * np.pi * u[0]
    r3 = 2.0 * u[1]
    r4 = u[2]
    dist = np.abs(r3 * dest - X)
    wave = np.where(r4 < 0.5, np.sin(r2), np.cos(r2))  # Eq. (3.3)
    return X + r1 * wave * dist  # Eq. (3.1) (sine), Eq. (3.2) (cosine)


@register
class SCA(PopulationOptimizer):
    """Sine Cosine Algorithm.

    Every candidate oscillates around the destination point (the best position
    found so far) with an amplitude ``r1`` that decreases linearly from ``a`` to 0;
    per coordinate, ``r2 ~ U(0, 2π)`` sets the phase, ``r3 ~ U(0, 2)`` weights the
    destination and ``r4 ~ U(0, 1)`` picks the sine (``r4 < 0.5``) or the cosine
    branch. Positions are replaced unconditionally (no greedy selection), clipped to
    the box, and the destination is updated from the evaluated batch.

    Parameters
    ----------
    pop_size : int, default 40
    a : float, default 2
        Initial amplitude of ``r1`` (paper Table 2: ``a = 2``).

    Notes
    -----
    Faithful to Mirjalili's ``SCA.m``: positions move, are clipped to the box
    (``Flag4ub``/``Flag4lb``), evaluated, and the destination is updated after each
    evaluation. As the MATLAB moves the whole population before evaluating any of
    it, updating the destination once per batch is the same algorithm. The MATLAB
    counts the initial evaluation as iteration 1 and uses ``r1 = a - t a / T`` for
    ``t = 2..T``; here iterations ``t = 1..T`` follow the initial evaluation, so
    ``r1`` reaches exactly 0 at the last one (SPEC §1).

    References
    ----------
    .. [1] S. Mirjalili, "SCA: A Sine Cosine Algorithm for solving optimization
       problems", Knowledge-Based Systems 96 (2016) 120-133.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="sca", max_iter=200, rng=0)
    >>> res.nfev
    8040
    """

    name: ClassVar[str] = "sca"
    description: ClassVar[str] = "Sine Cosine Algorithm (population of 40, a = 2)"
    reference: ClassVar[str] = "Mirjalili, Knowl.-Based Syst. 96 (2016) 120-133"
    params: ClassVar[dict[str, Param]] = {
        "pop_size": Int(40, "population size", low=1),
        "a": Float(2.0, "initial amplitude of r1 (decreases linearly to 0)", low=0.0, low_open=True),
    }

    def _initialize(self) -> Step:
        self.X = self.initial_population(self.p["pop_size"])
        f = yield self.X
        i = int(np.argmin(f))
        self.best_x, self.best_f = self.X[i].copy(), float(f[i])

    def _iterate(self, t: int) -> Step:
        r1 = sca_r1(t, self.max_iter, self.p["a"])  # Eq. (3.4)
        self.X = self.clip(sca_move(self.X, self.best_x, r1, self.rng))
        f = yield self.X
        i = int(np.argmin(f))
        if f[i] < self.best_f:  # destination = best so far
            self.best_x, self.best_f = self.X[i].copy(), float(f[i])
