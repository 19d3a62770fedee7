"""PSO: particle swarm optimization with inertia weight (SPEC §6).

Equation numbers ``Eq. (2a)``/``(2b)`` refer to Shi & Eberhart (1998) [2]_, which
added the inertia weight ``w`` to Kennedy & Eberhart's velocity rule [1]_ (the 1995
paper numbers no equations).

References
----------
.. [1] J. Kennedy, R. Eberhart, "Particle swarm optimization", Proc. ICNN'95, vol. 4,
   pp. 1942-1948, doi:10.1109/ICNN.1995.488968.
.. [2] Y. Shi, R. Eberhart, "A modified particle swarm optimizer", Proc. IEEE ICEC
   1998, pp. 69-73, doi:10.1109/ICEC.1998.699146.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from ..registry import register
from .base import PopulationOptimizer, Step
from .params import Float, FloatOrPair, Int, Param

__all__ = ["PSO", "SPSO2011", "FloatOrPair", "inertia", "SPSO_W", "SPSO_C"]


def inertia(w: float | tuple[float, float], t: int, T: int) -> float:
    """Inertia weight at iteration ``t``: constant, or linear from ``w[0]`` to ``w[1]``."""
    if isinstance(w, tuple):
        return w[0] - t * (w[0] - w[1]) / T
    return float(w)


@register
class PSO(PopulationOptimizer):
    """Particle swarm optimization (global-best topology, inertia weight, velocity clamp).

    Parameters
    ----------
    pop_size : int, default 40
    w : float or (float, float), default 1.2
        Inertia weight (paper Table 2: ``w = 1.2``), or a ``(w_start, w_end)`` pair
        for a weight that changes linearly with ``t`` (e.g. ``(0.9, 0.4)``).
    c1, c2 : float, default 2, 2
        Cognitive and social coefficients (paper Table 2).
    v_max : float, default 0.2
        Velocity clamp as a fraction of the box width: ``|v_j| ≤ v_max·(ub_j − lb_j)``.
        Table 2 gives no clamp; with ``w > 1`` one is needed or the swarm diverges
        (SPEC §6).

    Notes
    -----
    Follows the MATLAB ``PSO.m`` distributed with Mirjalili's comparison codes:
    velocities start at zero; after each evaluation the personal bests (replaced
    only by strictly better values) and the global best are updated; then every
    coordinate's velocity gets fresh ``r1, r2 ~ U(0, 1)``, is clamped to
    ``±v_max``, and the position moves by it; positions are clipped to the box before
    evaluation while velocities are left unchanged. The clamp is ``0.2·(ub − lb)``
    instead of that file's constant ``Vmax = 6``, which has no meaning for other
    boxes.

    References
    ----------
    .. [1] J. Kennedy, R. Eberhart, "Particle swarm optimization", Proc. ICNN'95.
    .. [2] Y. Shi, R. Eberhart, "A modified particle swarm optimizer", Proc. ICEC 1998.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="pso", max_iter=100, rng=0, w=(0.9, 0.4))
    >>> res.params["w"]
    (0.9, 0.4)
    """

    name: ClassVar[str] = "pso"
    description: ClassVar[str] = "particle swarm optimization (40 particles, w = 1.2, c1 = c2 = 2, clamp 0.2 range)"
    reference: ClassVar[str] = "Kennedy & Eberhart, Proc. ICNN'95 (1995) 1942-1948; Shi & Eberhart, ICEC 1998"
    params: ClassVar[dict[str, Param]] = {
        "pop_size": Int(40, "number of particles", low=1),
        "w": FloatOrPair(1.2, "inertia weight, or a (start, end) pair changing linearly", low=0.0),
        "c1": Float(2.0, "cognitive coefficient", low=0.0),
        "c2": Float(2.0, "social coefficient", low=0.0),
        "v_max": Float(0.2, "velocity clamp as a fraction of the box width", low=0.0, low_open=True),
    }

    def _setup(self) -> None:
        self.vmax = self.p["v_max"] * (self.upper - self.lower)

    def _initialize(self) -> Step:
        n = self.p["pop_size"]
        self.X = self.initial_population(n)
        self.V = np.zeros_like(self.X)
        f = np.asarray((yield self.X), dtype=float)
        self.pbest_x, self.pbest_f = self.X.copy(), f.copy()
        i = int(np.argmin(f))
        self.gbest_x, self.gbest_f = self.X[i].copy(), float(f[i])

    def _iterate(self, t: int) -> Step:
        p = self.p
        self.V = self.velocity(self.V, self.X, self.pbest_x, self.gbest_x, inertia(p["w"], t, self.max_iter))
        self.X = self.clip(self.X + self.V)  # Eq. (2b), then clipped to the box
        f = yield self.X
        better = f < self.pbest_f
        self.pbest_x[better] = self.X[better]
        self.pbest_f[better] = f[better]
        i = int(np.argmin(f))
        if f[i] < self.gbest_f:
            self.gbest_x, self.gbest_f = self.X[i].copy(), float(f[i])

    def velocity(
        self,
        V: NDArray[np.float64],
        X: NDArray[np.float64],
        pbest: NDArray[np.float64],
        gbest: NDArray[np.float64],
        w: float,
    ) -> NDArray[np.float64]:
        """New velocities, clamped to ``±v_max·(ub − lb)``."""
        r1, r2 = self.rng.random((2, *X.shape))
        V = w * V + self.p["c1"] * r1 * (pbest - X) + self.p["c2"] * r2 * (gbest - X)  # Eq. (2a)
        return np.clip(V, -self.vmax, self.vmax)


#: SPSO-2011's inertia weight ``w = 1 / (2 ln 2)`` and acceleration ``c = 1/2 + ln 2`` (Clerc [3]_, from the
#: constriction analysis of Clerc & Kennedy [4]_)
SPSO_W = 1.0 / (2.0 * np.log(2.0))
SPSO_C = 0.5 + np.log(2.0)


@register
class SPSO2011(PopulationOptimizer):
    """Standard PSO 2011 (SPSO-2011): constriction coefficients, adaptive random topology, hypersphere sampling.

    A well-tuned PSO to use beside the paper's :class:`PSO` (``w = 1.2``, which the paper's comparison
    needs but which converges poorly).

    Parameters
    ----------
    pop_size : int, default 40
        Swarm size (SPSO-2011: 40).
    w : float, default 1 / (2 ln 2) ≈ 0.7213
        Inertia weight.
    c : float, default 1/2 + ln 2 ≈ 1.1931
        Acceleration coefficient.
    informants : int, default 3
        ``K``: each particle informs itself and ``K`` random others; the links are drawn anew after an
        iteration that did not improve the swarm's best.

    Notes
    -----
    Following Clerc's description of SPSO-2011 [3]_: positions start uniform in the box and velocities
    uniform in ``[lb − x, ub − x]``. Per iteration and particle ``i`` with personal best ``p`` and best
    informant ``l``, the centre of gravity is ``G = x + c (p + l − 2x) / 3`` (``G = x + c (p − x) / 2``
    when ``l`` is ``p``, i.e. ``i`` is its own best informant); a point ``x'`` is drawn in the hypersphere
    of centre ``G`` and radius ``R = ‖G − x‖``, along a uniform direction at a distance uniform in
    ``[0, R]`` (as in Clerc and Omran's SPSO-2011 code; a radius ``R U^(1/d)``, uniform in volume, stalls
    on a 30-D sphere); then ``v ← w v + x' − x`` and ``x ← x + v``. A
    coordinate that leaves the box is put on the bound and its velocity is multiplied by ``−0.5``.
    Personal bests are replaced by strictly better values.

    References
    ----------
    .. [3] M. Clerc, "Standard Particle Swarm Optimisation", HAL hal-00764996, 2012 (SPSO-2011).
    .. [4] M. Clerc, J. Kennedy, "The particle swarm: explosion, stability, and convergence in a
       multidimensional complex space", IEEE Trans. Evol. Comput. 6(1), 2002, pp. 58-73.
    .. [5] M. Zambrano-Bigiarini, M. Clerc, R. Rojas, "Standard Particle Swarm Optimisation 2011 at
       CEC-2013: A baseline for future PSO improvements", IEEE CEC 2013, pp. 2337-2344.

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum((X - 3) ** 2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="spso", max_evals=10_000, rng=1)
    >>> bool(res.fun < 1e-6)
    True
    """

    name: ClassVar[str] = "spso"
    description: ClassVar[str] = ("standard PSO 2011: 40 particles, w = 1/(2 ln 2), c = 1/2 + ln 2, adaptive random "
                                  "topology (K = 3), hypersphere sampling")
    reference: ClassVar[str] = "Clerc, Standard Particle Swarm Optimisation, hal-00764996 (2012); Zambrano-Bigiarini "\
        "et al., IEEE CEC 2013"
    params: ClassVar[dict[str, Param]] = {
        "pop_size": Int(40, "number of particles", low=2),
        "w": Float(float(SPSO_W), "inertia weight", low=0.0),
        "c": Float(float(SPSO_C), "acceleration coefficient", low=0.0),
        "informants": Int(3, "random informants per particle (K)", low=1),
    }

    def _initialize(self) -> Step:
        n = self.p["pop_size"]
        self.X = self.initial_population(n)
        self.V = self.lower + self.rng.random(self.X.shape) * (self.upper - self.lower) - self.X  # U(lb-x, ub-x)
        f = np.asarray((yield self.X), dtype=float)
        self.pbest_x, self.pbest_f = self.X.copy(), f.copy()
        self.best_seen = float(np.min(f))
        self._links()

    def _links(self) -> None:
        """``L[j, i]``: particle ``j`` informs ``i`` (each informs itself and K random particles)."""
        n = self.p["pop_size"]
        L = np.zeros((n, n), dtype=bool)
        L[np.arange(n)[:, None], self.rng.integers(n, size=(n, self.p["informants"]))] = True
        L[np.arange(n), np.arange(n)] = True
        self.L = L

    def _iterate(self, t: int) -> Step:
        n, d = self.X.shape
        masked = np.where(self.L, self.pbest_f[:, None], np.inf)  # informants' bests, column i
        best = np.argmin(masked, axis=0)
        lbest = self.pbest_x[best]
        own = best == np.arange(n)
        c = self.p["c"]
        G = np.where(own[:, None], self.X + c * (self.pbest_x - self.X) / 2,
                     self.X + c * (self.pbest_x + lbest - 2 * self.X) / 3)
        radius = np.linalg.norm(G - self.X, axis=1)
        u = self.rng.standard_normal((n, d))
        u /= np.maximum(np.linalg.norm(u, axis=1, keepdims=True), 1e-300)
        r = radius * self.rng.random(n)  # radius uniform in [0, R], as in Clerc and Omran's code (not U^(1/d))
        Xp = G + r[:, None] * u
        self.V = self.p["w"] * self.V + Xp - self.X
        X = self.X + self.V
        out = (X < self.lower) | (X > self.upper)
        self.X = self.clip(X)
        self.V[out] *= -0.5
        f = np.asarray((yield self.X), dtype=float)
        better = f < self.pbest_f
        self.pbest_x[better] = self.X[better]
        self.pbest_f[better] = f[better]
        if not float(np.min(f)) < self.best_seen:
            self._links()  # no improvement of the swarm's best: new random links
        self.best_seen = min(self.best_seen, float(np.min(f)))
