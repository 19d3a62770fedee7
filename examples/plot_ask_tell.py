"""
Ask and tell
============

Every optimizer follows pycma's protocol: ``ask`` for a batch, evaluate it yourself, ``tell`` the
values. This is how an objective that lives elsewhere (a simulator, a remote job) is optimised.
"""

import matplotlib.pyplot as plt
import numpy as np

import pcaoa


def rastrigin(X):
    return 10 * X.shape[1] + np.sum(X**2 - 10 * np.cos(2 * np.pi * X), axis=1)


problem = pcaoa.Problem(rastrigin, [(-5.12, 5.12)] * 4, name="rastrigin")
opt = pcaoa.get_optimizer("pso")(problem, max_iter=200, rng=3)

best = []
while opt.t < opt.max_iter:
    X = opt.ask()                 # shape (n, d): one candidate per row
    y = rastrigin(X)              # evaluate wherever the objective lives
    event = opt.tell(X, y)
    if event == "iteration":      # one full iteration done: record the best value so far
        best.append(min(float(y.min()), best[-1] if best else np.inf))

print(f"best value after {opt.t} iterations: {best[-1]:.4f}")
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.semilogy(np.arange(1, len(best) + 1), np.maximum(best, 1e-12))
ax.set_xlabel("iteration")
ax.set_ylabel("best value in the batches told")
fig.tight_layout()
