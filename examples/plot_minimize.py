"""
Minimise a function
===================

A batch objective takes one candidate per row and returns one value per row. ``minimize`` runs
any registered algorithm on it under a budget of function evaluations.
"""

import matplotlib.pyplot as plt
import numpy as np

import pcaoa


def shifted_sphere(X):
    return np.sum((X - 3.0) ** 2, axis=1)


bounds = [(-10, 10)] * 5
results = {name: pcaoa.minimize(shifted_sphere, bounds, algorithm=name, max_evals=5_000, rng=1)
           for name in ("pso", "de", "pcaoa")}

fig, ax = plt.subplots(figsize=(6, 3.5))
for name, res in results.items():
    ax.semilogy(res.history.nfev, res.history.best, label=f"{name}: {res.fun:.2e}")
    print(f"{name:6s} f = {res.fun:.3e} after {res.nfev} evaluations")
ax.set_xlabel("function evaluations")
ax.set_ylabel("best value")
ax.legend()
fig.tight_layout()
