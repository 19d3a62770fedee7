"""Fleet plans in ``plan.html``: every vehicle, a time slider that moves them, separation over time.

A fleet plan document (SPEC §9.9) carries ``fleet: [{id, feasible, length,
flight_time_s, delay_s, trajectory: [[t, x, y, z], ...]}, ...]``, ``separation`` and
``min_separation``. A vehicle sits at its first point before departure and at its
last point after arrival (drawn hollow: not airborne), and moves linearly between
trajectory samples.
"""

from __future__ import annotations

import html
import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .html import Section, escape_cells, plotly_modules, rounded, summary_table
from .plan_html import COLORS, figure_3d, figure_top, summary_rows

if TYPE_CHECKING:
    from ..uav.scenario import Scenario

__all__ = ["fleet_sections", "positions_at", "min_separation_over_time", "FRAMES"]

#: slider positions (frames) between the first departure and the last arrival
FRAMES = 61


def _trajectories(doc: dict[str, Any]) -> dict[str, NDArray[np.float64]]:
    out = {}
    for k, v in enumerate(doc["fleet"]):
        tr = np.asarray(v.get("trajectory") or [], dtype=float)
        if tr.ndim != 2 or tr.shape[1] != 4 or len(tr) < 2:
            from .plan_html import PlanViewError

            raise PlanViewError(f"fleet[{k}].trajectory must be a list of at least 2 [t, x, y, z] rows")
        out[str(v.get("id", k))] = tr
    return out


def positions_at(trajs: dict[str, NDArray[np.float64]], t: float) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Each vehicle's ``(x, y, z)`` at time ``t`` (rows in ``trajs`` order) and whether it is airborne."""
    pos, air = [], []
    for tr in trajs.values():
        pos.append([np.interp(t, tr[:, 0], tr[:, j]) for j in (1, 2, 3)])
        air.append(bool(tr[0, 0] <= t <= tr[-1, 0]))
    return np.asarray(pos, dtype=float), np.asarray(air, dtype=bool)


def min_separation_over_time(trajs: dict[str, NDArray[np.float64]], times: NDArray[np.float64]
                             ) -> NDArray[np.float64]:
    """Smallest 3-D distance between two airborne vehicles at each time (``nan`` if fewer than two fly)."""
    out = np.full(len(times), np.nan)
    for i, t in enumerate(times):
        p, air = positions_at(trajs, float(t))
        q = p[air]
        if len(q) >= 2:
            d = np.linalg.norm(q[:, None, :] - q[None, :, :], axis=2)
            out[i] = float(d[np.triu_indices(len(q), 1)].min())
    return out


def _vehicle_trace(go: Any, trajs: dict[str, NDArray[np.float64]], t: float) -> Any:
    p, air = positions_at(trajs, t)
    return go.Scatter3d(x=rounded(p[:, 0], 3), y=rounded(p[:, 1], 3), z=rounded(p[:, 2], 3), mode="markers+text",
                        text=list(trajs), textposition="top center", name="vehicles",
                        marker={"size": 8, "color": [COLORS[i % len(COLORS)] for i in range(len(trajs))],
                                "symbol": ["circle" if a else "circle-open" for a in air],
                                "line": {"color": "black", "width": 1}},
                        hovertemplate="%{text}<br>x %{x:.2f}<br>y %{y:.2f}<br>z %{z:.2f}<extra></extra>")


def figure_fleet_3d(scenario: Scenario, trajs: dict[str, NDArray[np.float64]], infeasible: set[str], *,
                    grid: tuple[Any, Any, Any], frames: int = FRAMES) -> Any:
    """The 3-D view with every vehicle's path and a slider (and play button) over time."""
    go, _ = plotly_modules()
    paths = {k: tr[:, 1:4] for k, tr in trajs.items()}
    fig = figure_3d(scenario, paths, grid=grid, infeasible=infeasible, endpoints=False)
    starts = np.array([tr[0, 1:4] for tr in trajs.values()])
    goals = np.array([tr[-1, 1:4] for tr in trajs.values()])
    fig.add_trace(go.Scatter3d(x=starts[:, 0], y=starts[:, 1], z=starts[:, 2], mode="markers", name="starts",
                               marker={"size": 5, "color": "lime", "line": {"color": "black", "width": 1}}))
    fig.add_trace(go.Scatter3d(x=goals[:, 0], y=goals[:, 1], z=goals[:, 2], mode="markers", name="goals",
                               marker={"size": 6, "color": "gold", "symbol": "diamond",
                                       "line": {"color": "black", "width": 1}}))
    t0 = min(float(tr[0, 0]) for tr in trajs.values())
    t1 = max(float(tr[-1, 0]) for tr in trajs.values())
    times = np.linspace(t0, t1, max(2, frames))
    fig.add_trace(_vehicle_trace(go, trajs, t0))
    idx = len(fig.data) - 1
    names = [f"{t:.2f}" for t in times]
    fig.frames = [go.Frame(name=n, data=[_vehicle_trace(go, trajs, float(t))], traces=[idx])
                  for n, t in zip(names, times, strict=True)]
    anim = {"mode": "immediate", "frame": {"duration": 0, "redraw": True}, "transition": {"duration": 0}}
    nd = 1 if t1 - t0 < 60 else 0
    steps = [{"method": "animate", "label": f"{t:.{nd}f}", "args": [[n], anim]}
             for n, t in zip(names, times, strict=True)]
    fig.update_layout(
        sliders=[{"active": 0, "steps": steps, "x": 0.05, "len": 0.9, "y": 0.02, "yanchor": "top",
                  "currentvalue": {"prefix": "t = ", "suffix": " s", "visible": True}, "pad": {"t": 10}}],
        updatemenus=[{"type": "buttons", "showactive": False, "x": 0.0, "y": 0.02, "xanchor": "right",
                      "yanchor": "top", "buttons": [
                          {"label": "▶", "method": "animate",
                           "args": [None, {"mode": "immediate", "fromcurrent": True, "transition": {"duration": 0},
                                           "frame": {"duration": 120, "redraw": True}}]},
                          {"label": "❚❚", "method": "animate", "args": [[None], anim]}]}],
        margin={"l": 0, "r": 0, "t": 10, "b": 80}, meta={"vehicles_trace": idx})
    return fig


def figure_fleet_time(scenario: Scenario, trajs: dict[str, NDArray[np.float64]], separation: float | None) -> Any:
    """Altitude of each vehicle over time (top) and the smallest airborne separation (bottom)."""
    go, sp = plotly_modules()
    fig = sp.make_subplots(rows=2, cols=1, shared_xaxes=True, row_heights=[0.6, 0.4], vertical_spacing=0.07)
    for i, (name, tr) in enumerate(trajs.items()):
        c = COLORS[i % len(COLORS)]
        ground = np.asarray(scenario.terrain.height(tr[:, 1], tr[:, 2]), dtype=float)
        fig.add_trace(go.Scatter(x=rounded(tr[:, 0], 3), y=rounded(tr[:, 3], 3), mode="lines", name=f"{name} altitude",
                                 legendgroup=name, line={"color": c, "width": 2}), 1, 1)
        fig.add_trace(go.Scatter(x=rounded(tr[:, 0], 3), y=rounded(ground, 3), mode="lines", name=f"{name} terrain",
                                 legendgroup=name, line={"color": c, "width": 1, "dash": "dot"}), 1, 1)
    t0 = min(float(tr[0, 0]) for tr in trajs.values())
    t1 = max(float(tr[-1, 0]) for tr in trajs.values())
    times = np.linspace(t0, t1, 400)
    sep = min_separation_over_time(trajs, times)
    fig.add_trace(go.Scatter(x=rounded(times, 3), y=rounded(sep, 3), mode="lines", name="closest airborne pair",
                             line={"color": "#444", "width": 2}), 2, 1)
    if separation is not None:
        fig.add_trace(go.Scatter(x=[t0, t1], y=[separation, separation], mode="lines",
                                 name=f"required separation {separation:g}",
                                 line={"color": "#d62728", "dash": "dash", "width": 1}), 2, 1)
    fig.update_yaxes(title_text="altitude", row=1, col=1)
    fig.update_yaxes(title_text="separation", row=2, col=1)
    fig.update_xaxes(title_text="time (s)", row=2, col=1)
    fig.update_layout(margin={"l": 60, "r": 10, "t": 10, "b": 40}, legend={"x": 1.01, "y": 1})
    return fig


def _f(v: Any, nd: int = 2) -> str:
    try:
        x = float(v)
    except (TypeError, ValueError):
        return "—"
    return f"{x:.{nd}f}" if math.isfinite(x) else "—"


def fleet_sections(doc: dict[str, Any], scenario: Scenario, grid: tuple[Any, Any, Any]) -> list[Section]:
    """The sections of a fleet plan's page: summary, vehicles, 3-D with slider, top view, time profiles."""
    trajs = _trajectories(doc)
    fleet = doc["fleet"]
    bad = {str(v.get("id", k)) for k, v in enumerate(fleet) if v.get("feasible") is False}
    t0 = min(float(tr[0, 0]) for tr in trajs.values())
    t1 = max(float(tr[-1, 0]) for tr in trajs.values())
    sep = doc.get("separation")
    rows = [r for r in summary_rows(doc, scenario) if r[0] in ("scenario", "algorithm", "seed")]
    if doc.get("method"):
        rows.append(("method", "deconfliction", html.escape(str(doc["method"]))))
    if "feasible" in doc:
        ok = bool(doc["feasible"])
        rows.append(("feasible", "feasible (vehicles and separation proven)",
                     f"<span class=\"{'v-good' if ok else 'v-bad'}\">{'yes' if ok else 'NO'}</span>"
                     + (f" ({html.escape(str(doc['reason']))})" if doc.get("reason") else "")))
    total = doc.get("total_length", sum(float(v.get("length", 0.0)) for v in fleet))
    rows += [("vehicles", "vehicles", str(len(fleet))),
             ("separation", "required separation", _f(sep, 3)),
             ("min_separation", "proven smallest separation" if doc.get("separation_proven") is not None
              else "smallest separation", _f(doc.get("min_separation"), 3)),
             ("makespan", "makespan (departure to last arrival)", f"{_f(doc.get('makespan_s', t1 - t0))} s"
              + (f" (longest single flight {_f(doc['longest_single_flight_s'])} s)"
                 if doc.get("longest_single_flight_s") is not None else "")),
             ("total_length", "total length", _f(total, 3)
              + (f" ({100 * float(doc['gap_to_lower_bound']):.2f} % above the lower bound "
                 f"{_f(doc.get('lower_bound_total'), 3)})" if doc.get("gap_to_lower_bound") is not None else ""))]
    if doc.get("min_separation") is not None and sep is not None:
        ok = float(doc["min_separation"]) >= float(sep)
        rows.append(("separated", "separated", f"<span class=\"{'v-good' if ok else 'v-bad'}\">"
                     f"{'yes' if ok else 'NO'}</span>"))
    if (doc.get("timings") or {}).get("total_s") is not None:
        rows.append(("time", "planning time", f"{_f(doc['timings']['total_s'])} s"))
    table = escape_cells(
        [[str(v.get("id", k)), "yes" if v.get("feasible", True) else "NO", _f(v.get("length"), 3),
          _f(v.get("flight_time_s")), _f(v.get("delay_s")), _f(trajs[str(v.get("id", k))][0, 0]),
          _f(trajs[str(v.get("id", k))][-1, 0])] for k, v in enumerate(fleet)],
        ["vehicle", "feasible", "length", "flight time (s)", "delay (s)", "departure (s)", "arrival (s)"],
        table_id="vehicles", classes={(k, 1): "v-good" if v.get("feasible", True) else "v-bad"
                                      for k, v in enumerate(fleet)})
    note = ("<p class=\"note\">Move the slider (or press ▶) to fly the fleet; a hollow marker is a vehicle "
            "on the ground (before departure or after arrival).</p>")
    return [
        Section("Summary and 3-D view over time", summary_table(rows) + note,
                [("fig3d", figure_fleet_3d(scenario, trajs, bad, grid=grid), "tall")], anchor="summary-section",
                side=True),
        Section("Vehicles", table, anchor="vehicles-section"),
        Section("Top view", "", [("figtop", figure_top(scenario, {k: tr[:, 1:4] for k, tr in trajs.items()},
                                                       grid=grid, infeasible=bad, endpoints=False), "tall")],
                anchor="top"),
        Section("Altitude and separation over time", "",
                [("figtime", figure_fleet_time(scenario, trajs, None if sep is None else float(sep)), "")],
                anchor="profile"),
    ]
