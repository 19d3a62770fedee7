"""The figures of ``plan.html`` (the page itself: :mod:`pcaoa.viz.plan_page`, ``pcaoa plan``, ``pcaoa view``).

The page is made from the ``plan.json`` document alone: the scenario is rebuilt from
its ``scenario_doc`` (or passed in), so ``pcaoa view plan.json`` works on any plan
written before. It shows the terrain as a 3-D surface with the path, start, goal,
threat cylinders and altitude band; a top view with contours; the altitude profile
with terrain, clearance and band; the convergence curve; and a summary. Fleet plans
(a ``fleet`` list) add every vehicle with a time slider (:mod:`pcaoa.viz.fleet_html`).
"""

from __future__ import annotations

import html
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import PcaoaError
from .html import display_range, plotly_modules, rounded
from .terrain2d import colorize, contour_lines, nice_levels, png_data_uri
from .zones import zone_traces_3d, zone_traces_top

if TYPE_CHECKING:
    from ..uav.scenario import Scenario

__all__ = ["PlanViewError", "load_plan_doc", "scenario_of", "terrain_grid", "figure_3d", "figure_top",
           "figure_profile", "figure_convergence", "summary_rows", "GRID_MAX", "COLORS"]

#: the terrain surface is sampled on at most this many points per axis (a 120 × 120 grid ≈ 0.2 MB of JSON)
GRID_MAX = 120
#: colour scale of the terrain (3-D surface and top view)
TERRAIN_COLORSCALE = "Earth"
COLORS = ["#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22",
          "#000000"]


class PlanViewError(PcaoaError, ValueError):
    """A plan document cannot be shown (unreadable, or its scenario cannot be rebuilt)."""


def load_plan_doc(path: str | Path) -> dict[str, Any]:
    """Read a ``plan.json`` file with the validating reader of ``pcaoa export``
    (:func:`pcaoa.uav.plan_io.read_plan_file`: bounded size and depth, every field used here checked).

    Raises
    ------
    PlanViewError
        If the file is not a plan document (the message names the field and the fix).
    """
    from ..uav.plandoc import PlanDocument  # the validating reader of uav/plan_io.py, as the plan document type

    return PlanDocument.read(path, error=PlanViewError)


def scenario_of(doc: dict[str, Any], scenario: Scenario | str | None = None) -> Scenario:
    """The plan's scenario: ``scenario`` if given (a Scenario, preset name or file), else ``scenario_doc``.

    Raises
    ------
    PlanViewError
        If the recorded scenario cannot be rebuilt (e.g. a DEM file that moved); the
        message names ``--scenario`` as the fix.
    """
    from ..uav.scenario import Scenario, load_scenario, scenario_from_dict

    if isinstance(scenario, Scenario):
        return scenario
    if scenario is not None:
        return load_scenario(scenario)
    sd = doc.get("scenario_doc")
    try:
        if isinstance(sd, dict) and "fleet" in sd:  # a fleet document: the vehicles share one world
            from ..uav.fleet.scenario import fleet_from_dict

            return fleet_from_dict(sd).world
        if isinstance(sd, dict):
            return scenario_from_dict(sd)
        return load_scenario(str(doc.get("scenario", "")))
    except (PcaoaError, OSError) as exc:
        raise PlanViewError(f"cannot rebuild the plan's scenario ({exc}); pass it with --scenario NAME|FILE") from None


def _titles(scenario: Any) -> dict[str, str]:
    from .uav import axis_titles  # matplotlib is imported lazily there

    return axis_titles(scenario)


def terrain_grid(scenario: Scenario, n_max: int = GRID_MAX) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                                    NDArray[np.float64]]:
    """``(x, y, Z)``: terrain heights on a grid of at most ``n_max`` points per axis, aspect kept."""
    b = np.asarray(scenario.bounds, dtype=float)
    wx, wy = b[0, 1] - b[0, 0], b[1, 1] - b[1, 0]
    nx = max(8, int(round(n_max * min(1.0, wx / wy))))
    ny = max(8, int(round(n_max * min(1.0, wy / wx))))
    x, y = np.linspace(b[0, 0], b[0, 1], nx), np.linspace(b[1, 0], b[1, 1], ny)
    Z = np.asarray(scenario.terrain.height(*np.meshgrid(x, y)), dtype=float)
    return x, y, Z


def _band(scenario: Scenario) -> tuple[float | None, float | None]:
    agl, alt = getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)
    return (None if agl is None else float(agl)), (None if alt is None else float(alt))


def _cylinder(t: Any, z0: float, n: int = 40) -> tuple[NDArray[np.float64], ...]:
    a = np.linspace(0, 2 * np.pi, n)
    top = float(t.top) if math.isfinite(float(t.top)) else z0
    zz = np.array([z0, top])
    A, Zc = np.meshgrid(a, zz)
    return t.x + t.radius * np.cos(A), t.y + t.radius * np.sin(A), Zc


def _aspect(b: NDArray[np.float64]) -> dict[str, float]:
    w = b[:, 1] - b[:, 0]
    m = max(w[0], w[1])
    return {"x": float(w[0] / m), "y": float(w[1] / m), "z": float(max(0.3, min(1.0, w[2] / m)))}


# ------------------------------------------------------------------- figures
def figure_3d(scenario: Scenario, paths: dict[str, NDArray[np.float64]], *, grid: tuple[Any, Any, Any],
              infeasible: set[str] | frozenset[str] = frozenset(), title: str = "", endpoints: bool = True) -> Any:
    """Terrain surface, band, threats, paths (``name → (m, 3)``) and (``endpoints``) start and goal."""
    go, _ = plotly_modules()
    x, y, Z = grid
    b = np.asarray(scenario.bounds, dtype=float)
    data = [go.Surface(x=rounded(x, 3), y=rounded(y, 3), z=rounded(Z, 2), colorscale=TERRAIN_COLORSCALE, name="terrain",
                       showscale=False, opacity=0.92, showlegend=True,
                       hovertemplate="x %{x:.2f}<br>y %{y:.2f}<br>terrain %{z:.2f}<extra></extra>")]
    agl, alt = _band(scenario)
    if agl is not None:
        data.append(go.Surface(x=rounded(x, 3), y=rounded(y, 3), z=rounded(Z + agl, 2),
                               name=f"terrain + agl_max {agl:g}",
                               colorscale=[[0, "#7fb3ff"], [1, "#7fb3ff"]], showscale=False, opacity=0.18,
                               showlegend=True, hoverinfo="skip"))
    if alt is not None:
        data.append(go.Surface(x=[b[0, 0], b[0, 1]], y=[b[1, 0], b[1, 1]], z=[[alt, alt], [alt, alt]],
                               name=f"alt_max {alt:g}", colorscale=[[0, "#ff9f40"], [1, "#ff9f40"]],
                               showscale=False, opacity=0.2, showlegend=True, hoverinfo="skip"))
    for k, t in enumerate(scenario.threats):
        cx, cy, cz = _cylinder(t, float(b[2, 0]))
        data.append(go.Surface(x=rounded(cx, 3), y=rounded(cy, 3), z=rounded(cz, 3), name="threat" if k == 0 else "",
                               legendgroup="threats", showlegend=k == 0, showscale=False, opacity=0.35,
                               colorscale=[[0, "#e03030"], [1, "#e03030"]],
                               hovertemplate=f"threat r {t.radius:g}, top {t.top:g}<extra></extra>"))
    data += zone_traces_3d(go, scenario)  # SPEC 9.11
    for i, (name, p) in enumerate(paths.items()):
        bad = name in infeasible
        data.append(go.Scatter3d(x=rounded(p[:, 0], 6), y=rounded(p[:, 1], 6), z=rounded(p[:, 2], 6), mode="lines",
                                 name=f"{name} (infeasible)" if bad else name, meta=name,
                                 line={"color": COLORS[i % len(COLORS)], "width": 6,
                                       "dash": "dash" if bad else "solid"},
                                 hovertemplate="x %{x:.3f}<br>y %{y:.3f}<br>z %{z:.3f}<extra>" + html.escape(name)
                                 + "</extra>"))
    S, D = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    if endpoints:
        data.append(go.Scatter3d(x=[S[0]], y=[S[1]], z=[S[2]], mode="markers", name="start",
                                 marker={"size": 7, "color": "lime", "line": {"color": "black", "width": 1}}))
        data.append(go.Scatter3d(x=[D[0]], y=[D[1]], z=[D[2]], mode="markers", name="goal",
                                 marker={"size": 8, "color": "gold", "symbol": "diamond",
                                         "line": {"color": "black", "width": 1}}))
    fig = go.Figure(data)
    zr = [min(float(b[2, 0]), float(np.nanmin(Z))), max(float(b[2, 1]), float(np.nanmax(Z)))]
    fig.update_layout(title=title or None, margin={"l": 0, "r": 0, "t": 40 if title else 10, "b": 0},
                      legend={"x": 0.01, "y": 0.99, "bgcolor": "rgba(255,255,255,0.7)"},
                      scene={"xaxis": {"title": _titles(scenario)["x"], "range": b[0].tolist()},
                             "yaxis": {"title": _titles(scenario)["y"], "range": b[1].tolist()},
                             "zaxis": {"title": _titles(scenario)["z"], "range": zr}, "aspectmode": "manual",
                             "aspectratio": _aspect(b), "camera": {"eye": {"x": -1.5, "y": -1.6, "z": 1.1}}},
                      uirevision="keep")
    return fig


def figure_top(scenario: Scenario, paths: dict[str, NDArray[np.float64]], *, grid: tuple[Any, Any, Any],
               infeasible: set[str] | frozenset[str] = frozenset(), title: str = "", endpoints: bool = True) -> Any:
    """Top view: terrain contours, threat circles, paths, start and goal (or each path's ends; equal axes)."""
    go, _ = plotly_modules()
    x, y, Z = grid
    b = np.asarray(scenario.bounds, dtype=float)
    # the terrain is drawn ahead of time (pcaoa.viz.terrain2d): a PNG under contour lines computed here
    # opens 0.3-0.7 s sooner in software-rendered Chromium than a heatmap and a contour trace, and looks the same
    scale = go.Surface(colorscale=TERRAIN_COLORSCALE).colorscale
    lo, hi = float(np.nanmin(Z)), float(np.nanmax(Z))
    levels = nice_levels(lo, hi, 20)
    cx, cy, cl = contour_lines(x, y, Z, levels)
    data = [go.Scatter(x=[None], y=[None], mode="markers", name="terrain", showlegend=False, hoverinfo="skip",
                       marker={"color": [lo], "colorscale": scale, "cmin": lo, "cmax": hi, "showscale": True,
                               "colorbar": {"title": {"text": "terrain"}, "len": 0.8}}),
            go.Scatter(x=rounded(cx, 3), y=rounded(cy, 3), customdata=rounded(cl, 4), mode="lines", name="contours",
                       showlegend=False, line={"width": 0.6, "color": "rgba(0,0,0,0.35)"},
                       hovertemplate="x %{x:.2f}<br>y %{y:.2f}<br>contour %{customdata:.4g}<extra></extra>")]
    a = np.linspace(0, 2 * np.pi, 73)
    for k, t in enumerate(scenario.threats):
        data.append(go.Scatter(x=rounded(t.x + t.radius * np.cos(a), 3), y=rounded(t.y + t.radius * np.sin(a), 3),
                               mode="lines", name="threat", legendgroup="threats", showlegend=k == 0,
                               line={"color": "#e03030", "dash": "dash", "width": 2}, hoverinfo="name"))
    data += zone_traces_top(go, scenario)
    for i, (name, p) in enumerate(paths.items()):
        bad = name in infeasible
        data.append(go.Scatter(x=rounded(p[:, 0], 4), y=rounded(p[:, 1], 4), mode="lines",
                               name=f"{name} (infeasible)" if bad else name,
                               line={"color": COLORS[i % len(COLORS)], "width": 3, "dash": "dash" if bad else "solid"}))
    if endpoints:
        S, D = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    else:
        S, D = (np.array([p[k] for p in paths.values()]).T for k in (0, -1))
    data.append(go.Scatter(x=np.atleast_1d(S[0]), y=np.atleast_1d(S[1]), mode="markers", name="start",
                           marker={"size": 11, "color": "lime", "line": {"color": "black", "width": 1}}))
    data.append(go.Scatter(x=np.atleast_1d(D[0]), y=np.atleast_1d(D[1]), mode="markers", name="goal",
                           marker={"size": 15, "color": "gold", "symbol": "star",
                                   "line": {"color": "black", "width": 1}}))
    fig = go.Figure(data)
    fig.update_layout(title=title or None, margin={"l": 50, "r": 10, "t": 40 if title else 10, "b": 40},
                      xaxis={"title": _titles(scenario)["x"], "range": b[0].tolist(), "constrain": "domain",
                             "showgrid": False, "zeroline": False},
                      yaxis={"title": _titles(scenario)["y"], "range": b[1].tolist(), "scaleanchor": "x",
                             "scaleratio": 1,
                             "constrain": "domain", "showgrid": False, "zeroline": False},
                      legend={"orientation": "h", "y": -0.12},
                      images=[terrain_image(x, y, Z, scale, lo, hi)])
    return fig


def terrain_image(x: Any, y: Any, Z: Any, colorscale: Any, lo: float, hi: float) -> dict[str, Any]:
    """A layout image of the heights ``Z`` (``Z[i, j]`` at ``(x[j], y[i])``) placed on the x/y axes.

    Each pixel is centred on its grid point (the image reaches half a cell past the
    grid; the plot area clips it), as a heatmap's cells are.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    dx, dy = (x[-1] - x[0]) / max(1, len(x) - 1), (y[-1] - y[0]) / max(1, len(y) - 1)
    return {"source": png_data_uri(colorize(np.asarray(Z, float)[::-1], colorscale, lo, hi)), "xref": "x",
            "yref": "y", "x": float(x[0] - dx / 2), "y": float(y[-1] + dy / 2), "sizex": float(x[-1] - x[0] + dx),
            "sizey": float(y[-1] - y[0] + dy), "xanchor": "left", "yanchor": "top", "sizing": "stretch",
            "layer": "below", "name": "terrain"}


def figure_profile(scenario: Scenario, p: NDArray[np.float64], *, bound: float | None = None) -> Any:
    """Altitude along the path over the terrain (top) and height above terrain with the limits (bottom)."""
    go, sp = plotly_modules()
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    ground = np.asarray(scenario.terrain.height(p[:, 0], p[:, 1]), dtype=float)
    agl, alt = _band(scenario)
    c = float(scenario.clearance)
    fig = sp.make_subplots(rows=2, cols=1, shared_xaxes=True, row_heights=[0.62, 0.38], vertical_spacing=0.06)
    S = rounded(s, 3)
    fig.add_trace(go.Scatter(x=S, y=rounded(ground, 3), fill="tozeroy", mode="lines", name="terrain under the path",
                             line={"color": "sienna"}, fillcolor="rgba(160,82,45,0.35)"), 1, 1)
    if c > 0:
        fig.add_trace(go.Scatter(x=S, y=rounded(ground + c, 3), mode="lines", name=f"terrain + clearance {c:g}",
                                 line={"color": "sienna", "dash": "dash", "width": 1}), 1, 1)
    if agl is not None:
        fig.add_trace(go.Scatter(x=S, y=rounded(ground + agl, 3), mode="lines", name=f"terrain + agl_max {agl:g}",
                                 line={"color": "#3a7bd5", "dash": "dot", "width": 1}), 1, 1)
    if alt is not None:
        fig.add_trace(go.Scatter(x=[0, S[-1]], y=[alt, alt], mode="lines", name=f"alt_max {alt:g}",
                                 line={"color": "#ff7f0e", "dash": "dot", "width": 1}), 1, 1)
    fig.add_trace(go.Scatter(x=S, y=rounded(p[:, 2], 3), mode="lines", name="path altitude",
                             line={"color": "#1f77b4", "width": 2.5}), 1, 1)
    h = p[:, 2] - ground
    fig.add_trace(go.Scatter(x=S, y=rounded(h, 4), mode="lines", name="height above terrain z − T",
                             line={"color": "#2ca02c"}), 2, 1)
    fig.add_trace(go.Scatter(x=[0, S[-1]], y=[c, c], mode="lines", name=f"required clearance {c:g}",
                             line={"color": "black", "dash": "dash", "width": 1}), 2, 1)
    if agl is not None:
        fig.add_trace(go.Scatter(x=[0, S[-1]], y=[agl, agl], mode="lines", name=f"agl_max {agl:g}",
                                 line={"color": "#3a7bd5", "dash": "dot", "width": 1}, showlegend=False), 2, 1)
    if bound is not None and math.isfinite(bound):
        fig.add_trace(go.Scatter(x=[0, S[-1]], y=[bound, bound], mode="lines", name=f"proven lower bound {bound:.3f}",
                                 line={"color": "#9467bd", "dash": "dashdot", "width": 1}), 2, 1)
    k = int(np.argmin(h))
    fig.add_trace(go.Scatter(x=[S[k]], y=[float(h[k])], mode="markers", name=f"min sampled {h[k]:.3f}",
                             marker={"color": "#d62728", "size": 9, "symbol": "x"}), 2, 1)
    fig.update_yaxes(title_text=_titles(scenario)["alt"], row=1, col=1)
    fig.update_yaxes(title_text="z − T", row=2, col=1)
    fig.update_xaxes(title_text=_titles(scenario)["along"], row=2, col=1)
    fig.update_layout(margin={"l": 60, "r": 10, "t": 10, "b": 40}, legend={"x": 1.01, "y": 1}, hovermode="x unified")
    return fig


def history_values(h: dict[str, Any]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(nit, nfev, best)`` of a history dict (``"inf"`` / ``None`` become ``inf``)."""
    best = np.asarray([np.inf if v in (None, "inf") else -np.inf if v == "-inf" else float(v) for v in h["best"]],
                      dtype=float)
    return np.asarray(h["nit"], dtype=float), np.asarray(h["nfev"], dtype=float), best


def figure_convergence(histories: dict[str, dict[str, Any]], *, infeasible: set[str] | frozenset[str] = frozenset(),
                       ylabel: str = "best cost (length + penalty × violation)") -> Any:
    """Best-so-far cost per iteration (hover shows FEs), zoomed on the converged range.

    Early records far above the rest are off the initial range (an annotation says so;
    double-click shows everything); curves in ``infeasible`` are dashed and do not set the range.
    """
    go, _ = plotly_modules()
    fig = go.Figure()
    ys, tops = [], []
    for i, (name, h) in enumerate(histories.items()):
        nit, nfev, best = history_values(h)
        ok = np.isfinite(best)
        bad = name in infeasible
        fig.add_trace(go.Scatter(x=rounded(nit[ok], 0), y=rounded(best[ok], 6), customdata=rounded(nfev[ok], 0),
                                 mode="lines", name=f"{name} (infeasible)" if bad else name,
                                 line={"color": COLORS[i % len(COLORS)], "width": 2, "dash": "dash" if bad else "solid",
                                       "shape": "hv"},
                                 hovertemplate="iteration %{x}<br>FEs %{customdata}<br>best %{y:.6g}<extra>"
                                 + html.escape(name) + "</extra>"))
        if ok.any():
            tops.append(float(best[ok].max()))
            if not bad:
                ys.append(best[ok])
    allpos = all(np.all(np.asarray(t) > 0) for t in ys) and bool(ys)
    rng = display_range(ys) if ys else None
    yaxis: dict[str, Any] = {"title": ylabel}
    if rng is not None:
        lo, hi = rng
        span = hi - lo
        log = allpos and hi / lo > 10
        yaxis.update({"type": "log", "range": [math.log10(lo * 0.98), math.log10(hi)]} if log
                     else {"range": [lo - 0.04 * span, hi]})
        fig.add_annotation(xref="paper", yref="paper", x=0.99, y=0.99, xanchor="right", showarrow=False,
                           text=f"values above {hi:.4g} off scale (up to {max(tops):.4g}); double-click to see all",
                           font={"size": 11, "color": "#a33"}, bgcolor="rgba(255,255,255,0.8)")
    elif allpos and ys and max(tops) / max(min(float(np.min(t)) for t in ys), 1e-300) > 10:
        yaxis["type"] = "log"
    fig.update_layout(xaxis={"title": "iteration"}, yaxis=yaxis, margin={"l": 70, "r": 10, "t": 10, "b": 45},
                      legend={"x": 1.01, "y": 1}, hovermode="closest")
    return fig


# ------------------------------------------------------------------- summary
def _num(v: Any, nd: int = 3) -> str:
    if v is None:
        return "—"
    try:
        f = float(v)
    except (TypeError, ValueError):
        return html.escape(str(v))
    return f"{f:.{nd}f}" if math.isfinite(f) else html.escape(str(v))


def _yes(ok: bool | None, yes: str, no: str) -> str:
    if ok is None:
        return "—"
    return f"<span class=\"{'v-good' if ok else 'v-bad'}\">{yes if ok else no}</span>"


def summary_rows(doc: dict[str, Any], scenario: Scenario) -> list[tuple[str, str, str]]:
    """``(id, label, HTML)`` rows of the plan summary: what, how good, proven, how long, how much energy."""
    cert = doc.get("certification") or {}
    params = doc.get("params") or {}
    rows = [("scenario", "scenario", html.escape(str(doc.get("scenario", scenario.name)))),
            ("algorithm", "algorithm", html.escape(str(doc.get("algorithm", "?")))
             + (f" ({html.escape(str(params['variant']))} variant)" if params.get("variant") else "")),
            ("seed", "seed", html.escape(str(doc.get("seed")))),
            ("nfev", "function evaluations", html.escape(str(doc.get("nfev", "—")))),
            ("time", "planning time", f"{_num(doc.get('time_s'), 2)} s")]
    stages = params.get("stages") if isinstance(params, dict) else None
    if isinstance(stages, dict) and stages:  # a planner (corridor): stage times, no convergence curve
        times = [f"{html.escape(str(k))} {_num(v.get('time_s'), 2)} s" for k, v in stages.items()
                 if isinstance(v, dict)]
        if times:
            rows.append(("stages", "planner stages (no cost evaluations)", ", ".join(times)))
    if doc.get("run_id"):
        rows.append(("run_id", "run id (plan.json, run.json)", html.escape(str(doc["run_id"]))))
    if "length" in doc:
        d0 = float(np.linalg.norm(np.asarray(scenario.goal, float) - np.asarray(scenario.start, float)))
        rows.append(("length", "length", f"{_num(doc['length'])} (straight line {d0:.3f})"))
    if "feasible" in doc:
        rows.append(("feasible", "feasible",
                     _yes(bool(doc["feasible"]), "yes", "NO")
                     + (" (proven over the whole curve)" if cert.get("proven") else
                        f" (sampled at spacing {_num(cert.get('spacing'), 3)})")))
    if "min_clearance" in doc:
        rows.append(("min_clearance", "min clearance (sampled)",
                     f"{_num(doc['min_clearance'])} (required {float(scenario.clearance):g})"))
    if "proven" in cert:
        rows.append(("proven", "proof of feasibility", _yes(bool(cert["proven"]), "proven", "not proven")))
    if cert.get("clearance_lower_bound") is not None:
        rows.append(("bound", "proven lower bound of z − T",
                     f"{_num(cert['clearance_lower_bound'])} (required {float(scenario.clearance):g})"))
    ref = doc.get("reference")
    if doc.get("gap_to_ub") is not None:
        ub = (ref or {}).get("ub")
        rows.append(("gap", "gap to the reference path",
                     f"{100 * float(doc['gap_to_ub']):.3f} % (ub {_num(ub)})"))
    if doc.get("gap_bound") is not None:
        rows.append(("gap_bound", "certified gap to the optimum ≤",
                     f"{100 * float(doc['gap_bound']):.3f} % (lb1 {_num((ref or {}).get('lb1'))})"))
    flight = doc.get("flight") or {}
    if flight.get("time_s") is not None:
        rows.append(("flight_time", "flight time", f"{_num(flight['time_s'], 1)} s"))
    if flight.get("energy_wh") is not None:
        rows.append(("energy", "energy", f"{_num(flight['energy_wh'], 2)} Wh"))
    if flight.get("climb_m") is not None or flight.get("descent_m") is not None:
        rows.append(("climb", "climb / descent",
                     f"{_num(flight.get('climb_m'), 1)} / {_num(flight.get('descent_m'), 1)}"))
    if flight.get("reserve_left_wh") is not None:  # SPEC 9.12: the energy reserve
        pnr = flight.get("point_of_no_return")
        rows.append(("reserve", "energy back / reserve left",
                     f"{_num(flight.get('energy_back_wh'), 2)} Wh ({flight.get('end')}) / "
                     f"{_num(flight['reserve_left_wh'], 2)} Wh of {_num(flight.get('battery_wh'), 1)} Wh"))
        rows.append(("pnr", "point of no return", "none" if pnr is None else
                     "the goal" if pnr.get("at_goal") else f"{_num(pnr.get('s'), 1)} along the path"))
    agl, alt = _band(scenario)
    if agl is not None or alt is not None:
        rows.append(("band", "altitude band", f"agl_max {_num(agl, 2)}, alt_max {_num(alt, 2)}"))
    if scenario.threats:
        rows.append(("threats", "threats", f"{len(scenario.threats)} no-fly cylinders"))
    if getattr(scenario, "no_fly", ()):
        rows.append(("zones", "no-fly zones", ", ".join(z.name for z in scenario.no_fly)))
    return rows
