"""
A shifted-function bias check
=============================

F1 (the sphere) has its optimum at the origin, the centre of its box. Moving the optimum
(``bias_transform``: shift, sign flip and rotation) shows whether an algorithm finds optima or
only the centre. The AOA family is biased toward the origin; PSO and DE are not.
"""

import matplotlib.pyplot as plt
import numpy as np

import pcaoa
from pcaoa.benchmarks import bias_transform, get_function

algorithms = ["pcaoa", "aoa", "pso", "de"]
plain = get_function("F1", 10)
moved = bias_transform(plain, rng=0)

rows = {}
for name in algorithms:
    a = [pcaoa.minimize(plain, algorithm=name, max_evals=5_000, rng=s).fun for s in range(3)]
    b = [pcaoa.minimize(moved, algorithm=name, max_evals=5_000, rng=s).fun - moved.f_star for s in range(3)]
    rows[name] = (np.median(a), np.median(b))
    print(f"{name:6s} plain F1 {rows[name][0]:.2e}   moved optimum {rows[name][1]:.2e}")

fig, ax = plt.subplots(figsize=(6, 3.5))
x = np.arange(len(algorithms))
ax.bar(x - 0.2, [max(rows[n][0], 1e-300) for n in algorithms], 0.4, label="optimum at the origin")
ax.bar(x + 0.2, [max(rows[n][1], 1e-300) for n in algorithms], 0.4, label="optimum moved")
ax.set_yscale("log")
ax.set_xticks(x, algorithms)
ax.set_ylabel("median error, 5,000 evaluations")
ax.legend()
fig.tight_layout()
