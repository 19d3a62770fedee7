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

__all__ = ["PSO", "FloatOrPair", "inertia"]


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
