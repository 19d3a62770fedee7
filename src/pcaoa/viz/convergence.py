"""Convergence plots like the paper's Fig. 4–5: best-so-far vs iteration or FEs, log scale.

Each panel's y range starts one decade above what the runs reach after their first 2 %
of iterations, so the initial population's values do not flatten the curves; the points
cut off are marked on the top edge with how far they go.

matplotlib is imported inside the functions only (``pip install pcaoa[plot]``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import MissingDependencyError
from .html import display_range
from .uav import mark_off_scale

__all__ = ["plot_convergence"]


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingDependencyError("convergence plots need matplotlib: pip install pcaoa[plot]") from None
    return plt


def plot_convergence(
    curves: Mapping[str, Mapping[str, Mapping[str, Any]]],
    path: str | Path,
    *,
    xaxis: str = "nit",
    title: str | None = None,
    ncols: int = 4,
) -> Path:
    """One panel per function, one line per algorithm; written as PNG.

    Parameters
    ----------
    curves
        ``{function: {label: {"nit", "nfev", "value", "is_error"}}}`` as made by
        :func:`pcaoa.experiments.report.convergence_curves`.
    path
        Output file (``.png``).
    xaxis
        ``"nit"`` (iterations) or ``"nfev"`` (function evaluations).
    title
        Figure title.
    ncols
        Panels per row.

    Returns
    -------
    Path
        The file written.
    """
    if xaxis not in ("nit", "nfev"):
        raise ValueError(f"xaxis must be 'nit' or 'nfev', got {xaxis!r}")
    plt = _pyplot()
    from matplotlib.ticker import LogLocator, MaxNLocator, NullLocator

    fns = list(curves)
    n = max(1, len(fns))
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.2 * ncols, 2.6 * nrows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    for ax, fn in zip(axes.ravel(), fns, strict=False):
        is_error = True
        drawn = []
        for label, c in curves[fn].items():
            x = np.asarray(c[xaxis], dtype=float)
            y = np.asarray(c["value"], dtype=float)
            is_error = bool(np.asarray(c.get("is_error", True)))
            (line,) = ax.plot(x, y, label=label, linewidth=1.2)
            drawn.append((x, y, line.get_color()))
        ys = np.concatenate([d[1] for d in drawn]) if drawn else np.zeros(0)
        fin = ys[np.isfinite(ys)]
        positive = bool(fin.size) and bool(np.all(fin > 0))
        if positive:
            ax.set_yscale("log")
            ax.yaxis.set_major_locator(LogLocator(base=10, numticks=5))
        # the initial population's values (1e8 on F5) would flatten the rest: show one decade above
        # what the runs reach after their first 2 % of iterations, and mark what is cut off
        rng = display_range([d[1] for d in drawn], headroom=10.0 if positive else 1.6)
        if rng is not None:
            lo, hi = rng
            ax.set_ylim(lo / 2 if positive else lo - 0.05 * (hi - lo), hi)
            mark_off_scale(ax, drawn, hi, fontsize=6)
        ax.yaxis.set_minor_locator(NullLocator())  # minor log ticks cost most of the drawing time
        ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.set_title(fn, fontsize=9)
        ax.set_xlabel("iteration" if xaxis == "nit" else "function evaluations", fontsize=8)
        ax.set_ylabel("mean best error f − f*" if is_error else "mean best f", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", alpha=0.3)
    handles, labels = axes.ravel()[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 6), fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.06 + 0.25 / nrows, top=1 - 0.45 / (nrows + 1),
                        wspace=0.45, hspace=0.6)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
