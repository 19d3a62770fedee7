"""Plotly traces of the no-fly zones (SPEC §9.11): prism edges in 3-D, polygons in the top view."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["zone_traces_3d", "zone_traces_top"]

_COLOR = "#b0208a"


def _ring(V: Any) -> tuple[list[float | None], list[float | None]]:
    x = [float(v) for v in V[:, 0]] + [float(V[0, 0])]
    y = [float(v) for v in V[:, 1]] + [float(V[0, 1])]
    return x, y


def zone_traces_3d(go: Any, scenario: Any) -> list[Any]:
    """One ``Scatter3d`` per zone: its floor and ceiling rings and the vertical edges (box z where null)."""
    b = np.asarray(scenario.bounds, dtype=float)
    out = []
    for k, z in enumerate(getattr(scenario, "no_fly", ()) or ()):
        V = z.vertices
        lo = float(b[2, 0]) if z.floor is None else float(z.floor)
        hi = float(b[2, 1]) if z.ceiling is None else float(z.ceiling)
        rx, ry = _ring(V)
        xs: list[float | None] = rx + [None] + rx
        ys: list[float | None] = ry + [None] + ry
        zs: list[float | None] = [lo] * len(rx) + [None] + [hi] * len(rx)
        for vx, vy in V:
            xs += [None, float(vx), float(vx)]
            ys += [None, float(vy), float(vy)]
            zs += [None, lo, hi]
        top = "no top" if z.ceiling is None else f"ceiling {z.ceiling:g}"
        out.append(go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", name="no-fly zone" if k == 0 else "",
                                legendgroup="zones", showlegend=k == 0, line={"color": _COLOR, "width": 4},
                                hovertemplate=f"{z.name}: floor {'ground' if z.floor is None else f'{z.floor:g}'}, "
                                f"{top}<extra></extra>"))
    return out


def zone_traces_top(go: Any, scenario: Any) -> list[Any]:
    """One filled ``Scatter`` polygon per zone, for the top view."""
    out = []
    for k, z in enumerate(getattr(scenario, "no_fly", ()) or ()):
        rx, ry = _ring(z.vertices)
        out.append(go.Scatter(x=rx, y=ry, mode="lines", fill="toself", fillcolor="rgba(176,32,138,0.15)",
                              name="no-fly zone" if k == 0 else z.name, legendgroup="zones", showlegend=k == 0,
                              line={"color": _COLOR, "width": 2}, hovertemplate=f"{z.name}<extra></extra>"))
    return out
