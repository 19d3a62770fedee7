"""Critical-difference diagrams (Demšar 2006): mean Friedman ranks on an axis, bars over ties.

matplotlib is imported inside the function only (``pip install pcaoa[plot]``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from .convergence import _pyplot

__all__ = ["plot_cd_diagram"]


def plot_cd_diagram(
    mean_ranks: Mapping[str, float],
    cd: float,
    groups: Sequence[Sequence[str]],
    path: str | Path,
    *,
    title: str | None = None,
) -> Path:
    """Draw a critical-difference diagram and write it as PNG.

    Parameters
    ----------
    mean_ranks
        Mean Friedman rank of each algorithm (1 = best).
    cd
        Nemenyi's critical difference (see :func:`pcaoa.experiments.stats.nemenyi_cd`).
    groups
        Algorithms joined by a bar: not significantly different (see
        :func:`pcaoa.experiments.stats.cd_groups`).
    path
        Output file (``.png``).
    title
        Figure title.

    Returns
    -------
    Path
        The file written.
    """
    plt = _pyplot()
    items = sorted(mean_ranks.items(), key=lambda kv: (kv[1], kv[0]))
    k = len(items)
    lo, hi = 1, max(k, 2)
    half = (k + 1) // 2
    height = 1.2 + 0.28 * max(half, k - half) + 0.18 * len(groups)
    fig, ax = plt.subplots(figsize=(8.0, height))
    ax.set_xlim(lo - 0.6, hi + 0.6)
    ax.set_ylim(-height, 0.9)
    ax.axis("off")
    ax.hlines(0, lo, hi, color="k", lw=1)
    for t in range(lo, hi + 1):
        ax.vlines(t, 0, 0.12, color="k", lw=1)
        ax.text(t, 0.2, str(t), ha="center", va="bottom", fontsize=9)
    # the CD bar above the axis, from rank 1
    ax.hlines(0.6, lo, lo + cd, color="k", lw=2)
    ax.vlines([lo, lo + cd], 0.52, 0.68, color="k", lw=1)
    ax.text(lo + cd / 2, 0.72, f"CD = {cd:.2f}", ha="center", va="bottom", fontsize=9)
    bar_space = 0.18 * len(groups)
    for i, (name, r) in enumerate(items):
        left = i < half
        depth = -(0.35 + bar_space + 0.28 * (i if left else k - 1 - i))
        x_text = lo - 0.5 if left else hi + 0.5
        ax.plot([r, r, x_text], [0, depth, depth], color="k", lw=0.8)
        ax.text(x_text + (-0.05 if left else 0.05), depth, f"{name} ({r:.2f})", ha="right" if left else "left",
                va="center", fontsize=9)
    for j, g in enumerate(groups):
        rs = [mean_ranks[name] for name in g]
        y = -(0.15 + 0.18 * j)
        ax.hlines(y, min(rs) - 0.03, max(rs) + 0.03, color="tab:red", lw=3)
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out
