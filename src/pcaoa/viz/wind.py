"""Wind arrows on a top view and the energy along a path on a profile (SPEC §9.12).

:func:`wind_arrows` and :func:`energy_along` compute what is drawn; :func:`draw_wind` and
:func:`draw_energy` draw it on matplotlib axes (``topview.png``, ``profile.png``) and
:mod:`pcaoa.viz.wind_html` draws the same numbers in ``plan.html``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from ..uav.scenario import Scenario

__all__ = ["WindArrows", "EnergyAlong", "wind_arrows", "energy_along", "draw_wind", "draw_energy"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WindArrows:
    """Arrows of a scenario's wind on a grid of the top view.

    Attributes
    ----------
    x, y
        ``(k,)`` tails of the arrows (scenario units).
    u, v
        The arrow of every tail, ``(dx, dy)``: the wind vector (where the air goes) scaled to
        0.6 of the grid spacing; the strongest layer is drawn.
    speed, from_deg
        That layer's speed (m/s) and meteorological direction (degrees, from).
    label
        Legend text naming every layer.
    """

    x: FloatArray
    y: FloatArray
    u: float
    v: float
    speed: float
    from_deg: float
    label: str


@dataclass(frozen=True)
class EnergyAlong:
    """The energy used along a path and the reserve marks of its energy report.

    Attributes
    ----------
    s, used_wh
        Arc length along the path and energy used up to there (Wh), ``(m,)`` each.
    budget_wh, reserve
        Usable energy ``battery_wh × (1 − reserve)`` and the reserve fraction (``None`` without a battery).
    back_wh, end
        Energy of what follows the goal (per ``end``) and the end mode.
    pnr_s
        Arc length of the point of no return, ``None`` when there is none or it is the goal.
    """

    s: FloatArray
    used_wh: FloatArray
    budget_wh: float | None
    reserve: float | None
    back_wh: float | None
    end: str | None
    pnr_s: float | None


def wind_arrows(scenario: Scenario, n: int = 5) -> WindArrows | None:
    """Arrows of the scenario's wind on an ``n × n`` grid (``None`` without a wind or in calm air)."""
    wind = getattr(getattr(scenario, "vehicle", None), "wind", None)
    if wind is None or wind.calm:
        return None
    layer = max(wind.layers, key=lambda la: la.speed)
    wx, wy = layer.vector
    b = np.asarray(scenario.bounds, dtype=float)
    gx = np.linspace(b[0, 0], b[0, 1], n + 2)[1:-1]
    gy = np.linspace(b[1, 0], b[1, 1], n + 2)[1:-1]
    X, Y = np.meshgrid(gx, gy)
    scale = 0.6 * (gx[1] - gx[0] if n > 1 else b[0, 1] - b[0, 0]) / max(layer.speed, 1e-12)
    text = ", ".join(f"{la.speed:g} m/s from {la.from_deg:g}°" for la in wind.layers)
    return WindArrows(x=X.ravel(), y=Y.ravel(), u=float(wx * scale), v=float(wy * scale), speed=float(layer.speed),
                      from_deg=float(layer.from_deg),
                      label=f"wind {text}" if len(wind.layers) == 1 else f"wind layers: {text}")


def energy_along(scenario: Scenario, path: ArrayLike, report: dict[str, Any] | None) -> EnergyAlong | None:
    """The energy along ``path`` flown by the scenario's vehicle and the marks of its energy ``report``.

    ``report`` is the plan's energy report (``Flight.energy``, or plan.json's ``flight`` object,
    which carries the same keys); ``None`` when it has none (no finite ``energy_out_wh``).
    """
    out = None if not report else report.get("energy_out_wh")
    if out is None or not np.isfinite(out):  # no report, or a leg the vehicle cannot fly (no energy to draw)
        return None
    from ..uav.flight import segment_energy

    p = np.asarray(path, dtype=float)
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]
    _, e = segment_energy(p, scenario.vehicle)
    used = np.r_[0.0, np.cumsum(e)] / 3600.0
    pnr = report.get("point_of_no_return")
    budget = report.get("budget_wh")
    back = report.get("energy_back_wh")
    return EnergyAlong(s=s, used_wh=used, budget_wh=None if budget is None else float(budget),
                       reserve=None if budget is None else float(report.get("reserve") or 0.0),
                       back_wh=None if back is None else float(back), end=report.get("end"),
                       pnr_s=None if pnr is None or pnr.get("at_goal") else float(pnr["s"]))


def draw_wind(ax: Any, scenario: Scenario, n: int = 5) -> None:
    """Arrows of the scenario's wind on an ``n × n`` grid of the top view (the strongest layer), if it has one."""
    a = wind_arrows(scenario, n)
    if a is None:
        return
    ax.quiver(a.x, a.y, np.full(a.x.shape, a.u), np.full(a.x.shape, a.v), angles="xy", scale_units="xy",
              scale=1.0, color="navy", alpha=0.6, width=0.004)
    ax.plot([], [], color="navy", alpha=0.6, label=a.label)


def draw_energy(ax: Any, scenario: Scenario, path: ArrayLike, flight: Any) -> Any:
    """A second y axis on a profile: energy used along the path, the usable budget and the point of no return.

    ``flight`` is the plan's :class:`~pcaoa.uav.flight.Flight`; nothing is drawn without its energy
    report. Returns the new axis (or ``None``).
    """
    en = energy_along(scenario, path, getattr(flight, "energy", None))
    if en is None:
        return None
    ax2 = ax.twinx()
    ax2.plot(en.s, en.used_wh, color="tab:purple", lw=1.5, label="energy used (Wh)")
    if en.budget_wh is not None and en.back_wh is not None:
        ax2.axhline(en.budget_wh, color="tab:purple", ls="--", lw=1,
                    label=f"usable {en.budget_wh:.3g} Wh (reserve {100 * (en.reserve or 0.0):g} %)")
        ax2.plot([en.s[-1]], [en.used_wh[-1] + en.back_wh], "v", color="tab:purple",
                 label=f"+ back ({en.end}) {en.back_wh:.3g} Wh")
    if en.pnr_s is not None:
        ax2.axvline(en.pnr_s, color="black", ls="-.", lw=1, label="point of no return")
    ax2.set_ylabel("energy (Wh)")
    ax2.set_ylim(bottom=0.0)
    ax2.legend(loc="upper right", fontsize=7)
    return ax2
