"""The top view's terrain drawn ahead of time: PNG, colours, contour levels and lines."""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.viz.terrain2d import colorize, contour_lines, nice_levels, png_bytes, png_data_uri

SCALE = [[0.0, "rgb(161, 105, 40)"], [0.5, "#edeac2"], [1.0, "rgb(40, 135, 161)"]]


def test_png_decodes_to_the_same_pixels():
    pil = pytest.importorskip("PIL.Image")
    rng = np.random.default_rng(3)
    a = rng.integers(0, 256, size=(7, 11, 4), dtype=np.uint8)
    back = np.asarray(pil.open(io.BytesIO(png_bytes(a))).convert("RGBA"))
    assert back.shape == (7, 11, 4) and np.array_equal(back, a)
    assert png_data_uri(a).startswith("data:image/png;base64,iVBORw0KGgo")
    with pytest.raises(ValueError, match=r"\(h, w, 4\)"):
        png_bytes(a[..., :3])


def test_colorize_follows_the_scale_and_leaves_holes_transparent():
    Z = np.array([[0.0, 5.0, 10.0, np.nan]])
    c = colorize(Z, SCALE, 0.0, 10.0)
    assert c[0, 0].tolist() == [161, 105, 40, 255] and c[0, 1].tolist() == [237, 234, 194, 255]
    assert c[0, 2].tolist() == [40, 135, 161, 255] and c[0, 3, 3] == 0
    assert colorize(np.array([[-5.0, 50.0]]), SCALE, 0.0, 10.0)[0, :, :3].tolist() == [[161, 105, 40], [40, 135, 161]]


@settings(max_examples=60, deadline=None)
@given(st.floats(-1e4, 1e4), st.floats(1e-3, 1e4), st.integers(2, 40))
def test_nice_levels_are_round_and_inside(lo, span, n):
    hi = lo + span
    lv = nice_levels(lo, hi, n)
    assert lv.size >= 1 and np.all((lv > lo) & (lv < hi)) and lv.size <= 2 * n + 1
    step = np.diff(lv)
    if step.size:
        assert np.allclose(step, step[0], rtol=1e-6)
        mant = step[0] / 10.0 ** np.floor(np.log10(step[0]))
        assert any(np.isclose(mant, m, rtol=1e-6) for m in (1.0, 2.0, 2.5, 5.0, 10.0))
    assert nice_levels(0.0, 100.0, 20).tolist() == list(range(5, 100, 5))
    assert nice_levels(64.0, 64.001, 2).size >= 1 and nice_levels(1.0, 1.0).size == 0


def test_contour_lines_lie_on_their_level():
    x, y = np.linspace(0, 10, 41), np.linspace(0, 5, 23)
    X, Y = np.meshgrid(x, y)
    Z = 2 * X + Y  # linear: the interpolated contours are exact
    xs, ys, lv = contour_lines(x, y, Z, [3.0, 11.0, 20.0])
    ok = np.isfinite(xs)
    assert ok.sum() > 20 and (~ok).sum() == 2  # three lines, NaN between them
    assert np.allclose(2 * xs[ok] + ys[ok], lv[ok], atol=1e-9)
    assert set(np.unique(lv[ok])) == {3.0, 11.0, 20.0}
    assert [a.size for a in contour_lines(x, y, Z, [100.0])] == [0, 0, 0]  # a level outside the terrain
    Z[5:9, 10:20] = np.nan  # a hole in a DEM: the lines stop at it and stay on their level elsewhere
    xs, ys, lv = contour_lines(x, y, Z, [11.0])
    ok = np.isfinite(xs)
    assert ok.sum() > 5 and np.allclose(2 * xs[ok] + ys[ok], 11.0, atol=1e-9)
