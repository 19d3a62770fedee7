"""The terrain of a top view drawn ahead of time: a colour image and contour lines (``pip install pcaoa[plot]``).

A Plotly heatmap under a contour trace makes the browser colour every pixel and trace
every contour line when the page opens (0.3–0.7 s in headless Chromium). Here the same
picture is computed once in Python: the heights become a small PNG (embedded in the
page as a ``data:`` URI, so nothing is fetched) and the contour lines become one
NaN-separated line trace, which the browser only has to stroke.
"""

from __future__ import annotations

import base64
import math
import re
import struct
import zlib
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["nice_levels", "contour_lines", "colorize", "png_bytes", "png_data_uri"]


def nice_levels(lo: float, hi: float, n: int = 20) -> NDArray[np.float64]:
    """About ``n`` round contour levels strictly inside ``(lo, hi)`` (steps of 1, 2, 2.5 or 5 × 10^k)."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return np.zeros(0)
    raw = (hi - lo) / max(1, n) * (1 - 1e-9)
    mag = 10.0 ** math.floor(math.log10(raw))
    steps = [m * mag for m in (0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 2.5, 5.0, 10.0)]
    k = next(i for i, st in enumerate(steps) if st >= raw)
    for step in reversed(steps[:k + 1]):  # the first round step, or a finer one if none falls inside
        levels = np.arange(math.floor(lo / step) * step, hi + step, step)
        levels = levels[(levels > lo) & (levels < hi)]
        if levels.size:
            return levels
    return np.array([(lo + hi) / 2])


def contour_lines(x: Any, y: Any, Z: Any, levels: Sequence[float] | NDArray[np.float64]
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(xs, ys, level)``: every contour line of ``Z`` on the grid ``x`` × ``y``, NaN between lines.

    ``Z[i, j]`` is the height at ``(x[j], y[i])``; ``level`` holds each point's contour
    level (NaN at the breaks), for hover text.
    """
    import contourpy  # a dependency of matplotlib (the plot extra)

    gen = contourpy.contour_generator(np.asarray(x, float), np.asarray(y, float), np.asarray(Z, float),
                                      line_type=contourpy.LineType.Separate)
    xs: list[NDArray[np.float64]] = []
    ys: list[NDArray[np.float64]] = []
    ls: list[NDArray[np.float64]] = []
    gap = np.array([np.nan])
    for lv in levels:
        for line in gen.lines(float(lv)):
            pts = np.asarray(line, dtype=float)
            if len(pts) < 2:
                continue
            xs += [pts[:, 0], gap]
            ys += [pts[:, 1], gap]
            ls += [np.full(len(pts), float(lv)), gap]
    if not xs:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    return np.concatenate(xs[:-1]), np.concatenate(ys[:-1]), np.concatenate(ls[:-1])


def _rgb(c: str) -> tuple[float, float, float]:
    m = re.fullmatch(r"\s*rgba?\(([^)]*)\)\s*", c)
    if m:
        r, g, b = (float(v) for v in m.group(1).split(",")[:3])
        return r, g, b
    h = c.strip().lstrip("#")
    if len(h) == 3:
        h = "".join(ch * 2 for ch in h)
    return float(int(h[0:2], 16)), float(int(h[2:4], 16)), float(int(h[4:6], 16))


def colorize(Z: Any, colorscale: Sequence[Sequence[Any]], lo: float, hi: float) -> NDArray[np.uint8]:
    """RGBA pixels (``Z.shape + (4,)``) of ``Z`` through a Plotly colour scale from ``lo`` to ``hi``.

    ``colorscale`` is a list of ``[position, colour]`` stops (``rgb(...)`` or ``#rrggbb``),
    as Plotly resolves a named scale; NaN heights are transparent.
    """
    z = np.asarray(Z, dtype=float)
    pos = np.array([float(s[0]) for s in colorscale])
    cols = np.array([_rgb(str(s[1])) for s in colorscale])
    t = np.clip((z - lo) / (hi - lo), 0.0, 1.0) if hi > lo else np.zeros_like(z)
    t = np.where(np.isfinite(t), t, 0.0)
    out = np.empty(z.shape + (4,), dtype=np.uint8)
    for k in range(3):
        out[..., k] = np.round(np.interp(t, pos, cols[:, k])).astype(np.uint8)
    out[..., 3] = np.where(np.isfinite(z), 255, 0).astype(np.uint8)
    return out


def png_bytes(rgba: Any) -> bytes:
    """A PNG file (8-bit RGBA, no filter) of an ``(h, w, 4)`` uint8 array, top row first."""
    a = np.ascontiguousarray(rgba, dtype=np.uint8)
    if a.ndim != 3 or a.shape[2] != 4:
        raise ValueError(f"png_bytes needs an (h, w, 4) array, got shape {a.shape}")
    h, w, _ = a.shape
    raw = np.concatenate([np.zeros((h, 1), dtype=np.uint8), a.reshape(h, w * 4)], axis=1).tobytes()

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)  # 8 bits per channel, colour type 6 (RGBA)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def png_data_uri(rgba: Any) -> str:
    """``data:image/png;base64,…`` of :func:`png_bytes` (an image a page shows without fetching it)."""
    return "data:image/png;base64," + base64.b64encode(png_bytes(rgba)).decode("ascii")
