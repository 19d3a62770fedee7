"""Terrain of Eq. (1)-(2): values, combine switch, slope bound."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.presets import PAPER_BASE, preset_names
from pcaoa.uav.scenario import get_preset, terrain_from_dict
from pcaoa.uav.world.terrain import AnalyticTerrain, Peak


def hand_m1(x, y, a, b, c, d, e, f, g):
    r = math.sqrt(x * x + y * y)
    return a * math.sin(x) + math.sin(b + y) + c * math.sin(d * r) + e * math.cos(f * r) + g * math.cos(y)


def hand_peak(x, y, xm, ym, h, sx, sy):
    return h * math.exp(-((x - xm) / sx) ** 2 - ((y - ym) / sy) ** 2)


PAPER = get_preset("paper").terrain


@pytest.mark.parametrize("pt", [(1.0, 1.0), (20.0, 20.0), (50.0, 50.0), (0.0, 0.0), (73.3, 12.9), (100.0, 100.0)])
def test_paper_terrain_matches_hand_computed(pt):
    x, y = pt
    want = hand_m1(x, y, **PAPER_BASE) + sum(hand_peak(x, y, p.x, p.y, p.height, p.sx, p.sy) for p in PAPER.peaks)
    assert float(PAPER.height(x, y)) == pytest.approx(want, rel=1e-12, abs=1e-12)
    assert float(PAPER.height_fast(x, y)) == pytest.approx(want, abs=1e-3)


def test_start_is_above_ground_on_paper():
    assert float(PAPER.height(1.0, 1.0)) < 1.0
    assert float(PAPER.height(1.0, 1.0)) == pytest.approx(0.4409396, abs=1e-6)


def test_combine_switch():
    base = {k: 0.0 for k in "abcdefg"}  # M1 = sin(y) with b = 0 and a, c, e, g = 0
    peaks = [Peak(0, 0, 5, 2, 2), Peak(1, 0, 3, 2, 2)]
    s = AnalyticTerrain(base, peaks, "sum")
    m = AnalyticTerrain(base, peaks, "max")
    x, y = 0.5, 0.3
    p1, p2 = hand_peak(x, y, 0, 0, 5, 2, 2), hand_peak(x, y, 1, 0, 3, 2, 2)
    m1 = math.sin(y)
    assert float(s.height(x, y)) == pytest.approx(m1 + p1 + p2)
    assert float(m.height(x, y)) == pytest.approx(max(m1, p1, p2))
    assert float(m.height_fast(x, y)) == pytest.approx(max(m1, p1, p2), abs=1e-4)
    with pytest.raises(ValueError):
        AnalyticTerrain(base, peaks, "min")  # type: ignore[arg-type]


def test_height_broadcasts_any_shape():
    x = np.linspace(0, 100, 24).reshape(2, 3, 4)
    h = PAPER.height(x, 5.0)
    assert h.shape == (2, 3, 4)
    assert np.allclose(h.ravel(), [PAPER.height(v, 5.0) for v in x.ravel()])
    assert PAPER.height_fast(x, x.T.copy().T).shape == (2, 3, 4)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-10, 110), min_size=4, max_size=4), st.sampled_from(preset_names()),
       st.sampled_from(["sum", "max"]))
def test_slope_bound_holds(c, name, combine):
    t0 = get_preset(name).terrain
    t = AnalyticTerrain(t0.base, t0.peaks, combine)
    x1, y1, x2, y2 = c
    d = math.hypot(x1 - x2, y1 - y2)
    diff = abs(float(t.height(x1, y1)) - float(t.height(x2, y2)))
    assert diff <= t.slope_bound * d + 1e-9


def test_slope_bound_is_near_tight_for_one_peak():
    t = AnalyticTerrain({k: 0.0 for k in "abcdefg"} | {"b": 0.0}, [Peak(0, 0, 10, 2, 2)])
    # base: sin(y) contributes 1; peak max slope sqrt(2) e^-1/2 * 10 / 2
    assert t.slope_bound == pytest.approx(1 + math.sqrt(2) * math.exp(-0.5) * 5)
    r = np.linspace(0, 3, 3001)
    slope = np.abs(np.diff(t.peak_height(r, 0.0))) / np.diff(r)
    assert slope.max() == pytest.approx(math.sqrt(2) * math.exp(-0.5) * 5, rel=1e-3)


def test_to_dict_round_trip():
    t = terrain_from_dict(PAPER.to_dict())
    xs = np.random.default_rng(0).uniform(0, 100, (50, 2))
    assert np.array_equal(t.height(xs[:, 0], xs[:, 1]), PAPER.height(xs[:, 0], xs[:, 1]))


def test_bad_peak():
    with pytest.raises(ValueError, match="sx"):
        Peak(0, 0, 1, 0, 1)


@pytest.mark.parametrize("name", preset_names())
@pytest.mark.parametrize("combine", ["sum", "max"])
def test_fast_height_is_close_to_exact(name, combine):
    t0 = get_preset(name).terrain
    t = AnalyticTerrain(t0.base, t0.peaks, combine)
    xy = np.random.default_rng(1).uniform(-5, 105, (2, 9000))  # more than one internal chunk
    assert np.abs(t.height_fast(xy[0], xy[1]) - t.height(xy[0], xy[1])).max() < 1e-4
