"""
Add an optimizer to the registry
================================

An optimizer is one class: declare its parameters, yield batches from ``_initialize`` and
``_iterate`` (each ``yield`` receives the batch's values), and register it under a name. From then
on ``minimize``, ``pcaoa bench`` and the planner accept it, and the contract tests cover it.
"""

import matplotlib.pyplot as plt
import numpy as np

import pcaoa
from pcaoa.optimizers.base import Float, Int, PopulationOptimizer
from pcaoa.registry import list_optimizers, register


class LocalRandomSearch(PopulationOptimizer):
    """Sample around the best point found so far, with a step that shrinks over the iterations."""

    name = "local-random-search"
    description = "random search around the incumbent with a shrinking step"
    reference = "gallery example"
    params = {
        "pop_size": Int(20, "candidates per iteration", low=1),
        "step": Float(0.3, "initial step as a fraction of the box width", low=0.0, low_open=True),
    }

    def _initialize(self):
        X = self.uniform(self.p["pop_size"])
        y = yield X
        i = int(np.argmin(y))
        self.best_x, self.best_f = X[i].copy(), float(y[i])

    def _iterate(self, t):
        width = (self.upper - self.lower) * self.p["step"] * (1 - t / (self.max_iter + 1))
        X = self.clip(self.best_x + width * self.rng.standard_normal((self.p["pop_size"], self.dim)))
        y = yield X
        i = int(np.argmin(y))
        if y[i] < self.best_f:
            self.best_x, self.best_f = X[i].copy(), float(y[i])


if "local-random-search" not in list_optimizers():   # the gallery may run this file twice
    register(LocalRandomSearch)

f = lambda X: np.sum((X - 1.5) ** 2, axis=1)  # noqa: E731
res = pcaoa.minimize(f, [(-5, 5)] * 3, algorithm="local-random-search", max_evals=2_000, rng=0)
print(res.message, res.fun, res.nfev)

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.semilogy(res.history.nfev, res.history.best)
ax.set_xlabel("function evaluations")
ax.set_ylabel("best value")
fig.tight_layout()
