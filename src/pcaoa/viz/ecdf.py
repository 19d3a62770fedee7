"""Runtime ECDF plots of BBOB experiments (the aggregated plot COCO and IOHanalyzer show).

matplotlib is imported inside the function only (``pip install pcaoa[plot]``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .convergence import _pyplot

__all__ = ["plot_ecdf"]


def plot_ecdf(
    curves: Mapping[int, Mapping[str, Mapping[str, Any]]],
    path: str | Path,
    *,
    title: str | None = None,
    ncols: int = 2,
) -> Path:
    """One panel per dimension, one step line per algorithm; written as PNG.

    Parameters
    ----------
    curves
        ``{dim: {label: {"budget", "fraction"}}}`` as made by
        :func:`pcaoa.experiments.bbob_report.ecdf_curves`.
    path
        Output file (``.png``).
    title
        Figure title.
    ncols
        Panels per row.

    Returns
    -------
    Path
        The file written.
    """
    plt = _pyplot()
    dims = sorted(curves)
    ncols = max(1, min(ncols, len(dims)))
    nrows = max(1, math.ceil(len(dims) / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 3.8 * nrows), squeeze=False)
    labels = list(dict.fromkeys(lb for d in dims for lb in curves[d]))
    cmap = plt.get_cmap("tab20" if len(labels) > 10 else "tab10")
    colours = {lb: cmap(i % cmap.N) for i, lb in enumerate(labels)}
    for k, d in enumerate(dims):
        ax = axes[k // ncols][k % ncols]
        for lb, c in curves[d].items():
            ax.step(c["budget"], c["fraction"], where="post", label=lb, color=colours[lb], lw=1.4)
        ax.set_xscale("log")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("FEs / dimension")
        ax.set_ylabel("fraction of (run, target) pairs")
        ax.set_title(f"{d}-D")
        ax.grid(True, which="major", alpha=0.3)
    for k in range(len(dims), nrows * ncols):
        axes[k // ncols][k % ncols].axis("off")
    handles, names = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncol=min(len(names), 6), fontsize=8, frameon=False)
    if title:
        fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.07 + 0.03 * (len(names) > 6), 1, 0.95 if title else 1))
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out
