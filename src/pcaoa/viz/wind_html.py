"""Wind arrows on ``plan.html``'s top view and the energy along the path on its profile (SPEC §9.12).

The numbers are those of the PNGs (:func:`pcaoa.viz.wind.wind_arrows`,
:func:`pcaoa.viz.wind.energy_along`); each part is added only when the plan has it: the arrows
with a wind, the energy with an energy report (a battery, a wind, a fixed wing or a loiter),
the usable budget, the energy back and the point of no return with a battery.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .html import plotly_modules, rounded
from .wind import energy_along, wind_arrows

if TYPE_CHECKING:
    from ..uav.scenario import Scenario

__all__ = ["add_wind_arrows", "add_energy_profile", "WIND_COLOR", "ENERGY_COLOR"]

WIND_COLOR = "rgba(0,0,128,0.6)"  # matplotlib's navy at alpha 0.6, as in topview.png
ENERGY_COLOR = "#9467bd"  # matplotlib's tab:purple, as in profile.png
#: the arrow head: barbs this share of the arrow long, this many degrees off its shaft
_HEAD, _HEAD_DEG = 0.3, 25.0


def add_wind_arrows(fig: Any, scenario: Scenario, n: int = 5) -> Any:
    """Add the wind's arrows (one line trace, ``meta.wind`` holding its numbers) to a top view ``fig``."""
    a = wind_arrows(scenario, n)
    if a is None:
        return fig
    go, _ = plotly_modules()
    ang = math.atan2(a.v, a.u)
    size = _HEAD * math.hypot(a.u, a.v)
    barbs = [(size * math.cos(ang + math.pi + s * math.radians(_HEAD_DEG)),
              size * math.sin(ang + math.pi + s * math.radians(_HEAD_DEG))) for s in (-1.0, 1.0)]
    xs: list[float | None] = []
    ys: list[float | None] = []
    for x0, y0 in zip(a.x.tolist(), a.y.tolist(), strict=True):
        hx, hy = x0 + a.u, y0 + a.v
        xs += [x0, hx, None, hx + barbs[0][0], hx, hx + barbs[1][0], None]
        ys += [y0, hy, None, hy + barbs[0][1], hy, hy + barbs[1][1], None]
    meta = {"wind": {"speed": a.speed, "from_deg": a.from_deg, "arrow": [a.u, a.v],
                     "tails": np.column_stack([a.x, a.y]).round(4).tolist()}}
    fig.add_trace(go.Scatter(x=[None if v is None else round(v, 4) for v in xs],
                             y=[None if v is None else round(v, 4) for v in ys], mode="lines", name=a.label,
                             meta=meta, line={"color": WIND_COLOR, "width": 1.5}, hoverinfo="name"))
    return fig


def add_energy_profile(fig: Any, scenario: Scenario, path: Any, flight: dict[str, Any] | None) -> Any:
    """Add the energy used along ``path`` (a right-hand axis over the altitude profile) and the reserve marks.

    ``flight`` is plan.json's ``flight`` object; nothing is added without its energy report.
    """
    en = energy_along(scenario, path, flight)
    if en is None:
        return fig
    go, _ = plotly_modules()
    on = {"xaxis": "x", "yaxis": "y3"}  # the profile's top row, on an axis of its own
    S = rounded(en.s, 3)
    fig.add_trace(go.Scatter(x=S, y=rounded(en.used_wh, 5), mode="lines", name="energy used (Wh)", meta="energy",
                             line={"color": ENERGY_COLOR, "width": 1.5},
                             hovertemplate="energy used %{y:.4g} Wh<extra></extra>", **on))
    top = float(en.used_wh[-1])
    if en.budget_wh is not None and en.back_wh is not None:
        top = max(top, en.budget_wh, float(en.used_wh[-1]) + en.back_wh)
        fig.add_trace(go.Scatter(x=[0.0, S[-1]], y=[en.budget_wh, en.budget_wh], mode="lines", meta="budget",
                                 name=f"usable {en.budget_wh:.3g} Wh (reserve {100 * (en.reserve or 0.0):g} %)",
                                 line={"color": ENERGY_COLOR, "dash": "dash", "width": 1}, **on))
        fig.add_trace(go.Scatter(x=[S[-1]], y=[round(float(en.used_wh[-1]) + en.back_wh, 5)], mode="markers",
                                 meta="back", name=f"+ back ({en.end}) {en.back_wh:.3g} Wh",
                                 marker={"color": ENERGY_COLOR, "symbol": "triangle-down", "size": 10}, **on))
    if en.pnr_s is not None:
        fig.add_trace(go.Scatter(x=[en.pnr_s, en.pnr_s], y=[0.0, 1.05 * top], mode="lines", meta="pnr",
                                 name=f"point of no return ({en.pnr_s:.1f} along the path)",
                                 line={"color": "black", "dash": "dashdot", "width": 1}, **on))
    fig.update_layout(yaxis3={"title": {"text": "energy (Wh)"}, "overlaying": "y", "side": "right",
                              "range": [0.0, 1.08 * top if top > 0 else 1.0], "tickmode": "auto", "showgrid": False,
                              "zeroline": False},
                      margin={"r": 60}, legend={"x": 1.07})
    return fig
