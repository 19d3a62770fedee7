"""The static PNG figures stay readable: zoomed convergence axes, infeasible curves and paths marked."""

from __future__ import annotations

import numpy as np
import pytest

import pcaoa.viz.uav as vu
from pcaoa.uav.scenario import get_preset

pytest.importorskip("matplotlib")


@pytest.fixture
def captured(monkeypatch):
    """The matplotlib figures the plot functions save."""
    figs = []

    def keep(fig, path, dpi):
        figs.append(fig)
        return path

    monkeypatch.setattr(vu, "_save", keep)
    return figs


def _hist(best):
    n = len(best)
    return {"nit": list(range(1, n + 1)), "nfev": [40 * i for i in range(1, n + 1)], "best": list(best)}


def test_convergence_axis_shows_the_converged_range(captured, tmp_path):
    best = np.minimum.accumulate(np.r_[4.2e4, np.linspace(225, 162, 99)])
    vu.plot_plan_convergence({"pcaoa": _hist(best)}, tmp_path / "c.png")
    ax = captured[0].axes[0]
    lo, hi = ax.get_ylim()
    assert lo <= 162 and 225 <= hi < 1000  # the 4.2e4 start no longer flattens the curve
    assert any("off scale" in t.get_text() and "4.2e+04" in t.get_text() for t in ax.texts)


def test_infeasible_curve_does_not_hide_the_others(captured, tmp_path):
    good = np.minimum.accumulate(np.linspace(230, 163, 100))
    bad = np.full(100, 1.5e5)
    vu.plot_plan_convergence({"pcaoa": _hist(good), "pcaoa (authors)": _hist(bad)}, tmp_path / "c.png",
                             infeasible={"pcaoa (authors)"})
    ax = captured[0].axes[0]
    assert ax.get_ylim()[1] < 500
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "pcaoa (authors) (infeasible)" in labels
    assert next(ln for ln in ax.get_lines() if ln.get_label().startswith("pcaoa (authors)")).get_linestyle() == "--"
    assert any("ends at 1.5e+05" in t.get_text() for t in ax.texts)
    # without the flag a curve ending 10x above the best one is kept off the range too
    vu.plot_plan_convergence({"a": _hist(good), "b": _hist(bad)}, tmp_path / "d.png")
    assert captured[1].axes[0].get_ylim()[1] < 500


def test_infeasible_paths_are_dashed_and_their_violations_crossed(captured, tmp_path):
    sc = get_preset("paper")
    s = np.linspace(0, 1, 200)[:, None]
    through = np.asarray(sc.start) + s * (np.asarray(sc.goal) - np.asarray(sc.start))  # the blocked straight line
    high = np.column_stack([through[:, :2], np.full(200, 99.0)])
    high[0], high[-1] = sc.start, sc.goal
    assert vu.violations(sc, through).any() and not vu.violations(sc, high[1:-1]).any()
    vu.plot_paths([sc], [{"straight": through, "high": high[1:-1], "told": high[1:-1]}], tmp_path / "p.png",
                  view="top", ncols=1, infeasible=[{"told"}])
    ax = captured[0].axes[0]
    style = {ln.get_label(): ln.get_linestyle() for ln in ax.get_lines()}
    assert style["straight (infeasible)"] == "--" and style["high"] == "-" and style["told (infeasible)"] == "--"
    assert "violating samples" in style
