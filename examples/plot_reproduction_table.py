"""
A small reproduction table
==========================

The experiment runner takes a grid (algorithms × functions × dimensions × runs), seeds every run
from the master seed and the run's key, stores each finished run, and the report lays the cells
out like the paper's tables. Here: three algorithms, three functions, 5 runs each.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from pcaoa.experiments import ResultStore, build_grid, parse_algorithms, run_experiment
from pcaoa.experiments.report import summarize_rows

algorithms = parse_algorithms(["aoa", "caoa", "pcaoa"])
grid = build_grid(algorithms, ["F1", "F9", "F10"], [10], runs=5, protocol="paper", iterations=100)
store = ResultStore(Path(tempfile.mkdtemp()) / "runs.sqlite")
run_experiment(grid, store, workers=1, quiet=True)
cells = summarize_rows(store.rows())

labels = sorted({key[0] for key in cells})
functions = ["F1", "F9", "F10"]
print("function  " + "  ".join(f"{lab:>12s}" for lab in labels))
means = np.zeros((len(functions), len(labels)))
for i, fn in enumerate(functions):
    for j, lab in enumerate(labels):
        cell = next(c for k, c in cells.items() if k[0] == lab and k[1] == fn)
        means[i, j] = cell.error["mean"]
    print(f"{fn:8s}  " + "  ".join(f"{v:12.3e}" for v in means[i]))

fig, ax = plt.subplots(figsize=(6, 3.5))
im = ax.imshow(np.log10(np.maximum(means, 1e-300)), cmap="viridis_r")
ax.set_xticks(range(len(labels)), labels)
ax.set_yticks(range(len(functions)), functions)
fig.colorbar(im, ax=ax, label="log10 mean error")
fig.tight_layout()
