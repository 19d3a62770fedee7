"""Wind arrows on a top view and the energy along a path on a profile (SPEC §9.12); matplotlib axes only."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ..uav.scenario import Scenario

__all__ = ["draw_wind", "draw_energy"]


def draw_wind(ax: Any, scenario: Scenario, n: int = 5) -> None:
    """Arrows of the scenario's wind on an ``n × n`` grid of the top view (the strongest layer), if it has one."""
    wind = getattr(getattr(scenario, "vehicle", None), "wind", None)
    if wind is None or wind.calm:
        return
    layer = max(wind.layers, key=lambda la: la.speed)
    wx, wy = layer.vector
    b = np.asarray(scenario.bounds, dtype=float)
    gx = np.linspace(b[0, 0], b[0, 1], n + 2)[1:-1]
    gy = np.linspace(b[1, 0], b[1, 1], n + 2)[1:-1]
    X, Y = np.meshgrid(gx, gy)
    scale = 0.6 * (gx[1] - gx[0] if n > 1 else b[0, 1] - b[0, 0]) / max(layer.speed, 1e-12)
    ax.quiver(X, Y, np.full(X.shape, wx * scale), np.full(X.shape, wy * scale), angles="xy", scale_units="xy",
              scale=1.0, color="navy", alpha=0.6, width=0.004)
    label = ", ".join(f"{la.speed:g} m/s from {la.from_deg:g}°" for la in wind.layers)
    ax.plot([], [], color="navy", alpha=0.6, label=f"wind {label}" if len(wind.layers) == 1 else
            f"wind layers: {label}")


def draw_energy(ax: Any, scenario: Scenario, path: ArrayLike, flight: Any) -> Any:
    """A second y axis on a profile: energy used along the path, the usable budget and the point of no return.

    ``flight`` is the plan's :class:`~pcaoa.uav.flight.Flight`; nothing is drawn without its energy
    report. Returns the new axis (or ``None``).
    """
    rep = getattr(flight, "energy", None)
    if not rep:
        return None
    from ..uav.flight import segment_energy

    p = np.asarray(path, dtype=float)
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]
    _, e = segment_energy(p, scenario.vehicle)
    used = np.r_[0.0, np.cumsum(e)] / 3600.0
    ax2 = ax.twinx()
    ax2.plot(s, used, color="tab:purple", lw=1.5, label="energy used (Wh)")
    if rep.get("budget_wh") is not None:
        ax2.axhline(rep["budget_wh"], color="tab:purple", ls="--", lw=1,
                    label=f"usable {rep['budget_wh']:.3g} Wh (reserve {100 * rep['reserve']:g} %)")
        ax2.plot([s[-1]], [used[-1] + rep["energy_back_wh"]], "v", color="tab:purple",
                 label=f"+ back ({rep['end']}) {rep['energy_back_wh']:.3g} Wh")
    pnr = rep.get("point_of_no_return")
    if pnr is not None and not pnr.get("at_goal"):
        ax2.axvline(pnr["s"], color="black", ls="-.", lw=1, label="point of no return")
    ax2.set_ylabel("energy (Wh)")
    ax2.set_ylim(bottom=0.0)
    ax2.legend(loc="upper right", fontsize=7)
    return ax2
