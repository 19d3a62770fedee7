"""Pictures of UAV plans (SPEC §9.4): 3-D view, top view, altitude profile, convergence.

matplotlib is imported inside the functions only, through its object-oriented API with
the Agg canvas (no global backend is switched). Without matplotlib every function
raises :class:`~pcaoa.errors.MissingDependencyError` naming ``pip install pcaoa[plot]``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import MissingDependencyError

if TYPE_CHECKING:
    from ..uav.planner import Plan
    from ..uav.scenario import Scenario

__all__ = ["plot_plan_3d", "plot_topview", "plot_profile", "plot_plan_convergence", "plot_paths",
           "write_plan_figures", "FIGSIZE", "DPI"]

#: default figure size (inches) and resolution: 800 × 600 pixels
FIGSIZE = (8.0, 6.0)
DPI = 100

_COLORS = ["tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive",
           "tab:cyan", "black"]


def _figure(figsize: tuple[float, float] = FIGSIZE) -> Any:
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise MissingDependencyError("plots need matplotlib: pip install pcaoa[plot]") from None
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Any, path: str | Path, dpi: int) -> Path:
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi, format="png")
    return out


def _grid(scenario: Scenario, n: int = 90) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    b = np.asarray(scenario.bounds, dtype=float)
    X, Y = np.meshgrid(np.linspace(b[0, 0], b[0, 1], n), np.linspace(b[1, 0], b[1, 1], n))
    return X, Y, np.asarray(scenario.terrain.height(X, Y), dtype=float)


def _paths_of(paths: Mapping[str, ArrayLike] | ArrayLike) -> dict[str, NDArray[np.float64]]:
    if isinstance(paths, Mapping):
        return {str(k): np.asarray(v, dtype=float) for k, v in paths.items()}
    return {"path": np.asarray(paths, dtype=float)}


def _draw_3d(ax: Any, scenario: Scenario, paths: dict[str, NDArray[np.float64]], *, endpoints: bool = True,
             lw: float = 2.0) -> None:
    X, Y, Z = _grid(scenario, 55)
    ax.plot_surface(X, Y, Z, cmap="terrain", linewidth=0, antialiased=False, alpha=0.75, rstride=1, cstride=1)
    for i, (name, p) in enumerate(paths.items()):
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=_COLORS[i % len(_COLORS)], lw=lw, label=name, zorder=10)
    if endpoints:  # a fleet marks each vehicle's own start and goal instead
        S, D = scenario.start, scenario.goal
        ax.scatter(*S, color="lime", edgecolor="black", s=60, label="start", depthshade=False, zorder=11)
        ax.scatter(*D, color="gold", edgecolor="black", marker="*", s=160, label="goal", depthshade=False, zorder=11)
    b = np.asarray(scenario.bounds, dtype=float)
    ax.set_xlim(*b[0])
    ax.set_ylim(*b[1])
    ax.set_zlim(*b[2])
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.view_init(elev=35, azim=-125)
    ax.legend(loc="upper left", fontsize=8)


def _draw_top(ax: Any, scenario: Scenario, paths: dict[str, NDArray[np.float64]], *, endpoints: bool = True,
              lw: float = 2.0) -> Any:
    X, Y, Z = _grid(scenario)
    cs = ax.contourf(X, Y, Z, levels=20, cmap="terrain")
    ax.contour(X, Y, Z, levels=20, colors="k", linewidths=0.3, alpha=0.5)
    for t in scenario.threats:
        ax.add_patch(_circle(t.x, t.y, t.radius))
    for i, (name, p) in enumerate(paths.items()):
        ax.plot(p[:, 0], p[:, 1], color=_COLORS[i % len(_COLORS)], lw=lw, label=name)
    if endpoints:
        ax.plot(*scenario.start[:2], "o", color="lime", mec="black", ms=8, label="start")
        ax.plot(*scenario.goal[:2], "*", color="gold", mec="black", ms=14, label="goal")
    b = np.asarray(scenario.bounds, dtype=float)
    ax.set_xlim(*b[0])
    ax.set_ylim(*b[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(loc="lower right", fontsize=8)
    return cs


def _circle(x: float, y: float, r: float) -> Any:
    from matplotlib.patches import Circle

    return Circle((x, y), r, fill=False, color="red", lw=1.5, ls="--")


def plot_plan_3d(scenario: Scenario, paths: Mapping[str, ArrayLike] | ArrayLike, path: str | Path, *,
                 title: str | None = None, figsize: tuple[float, float] = FIGSIZE, dpi: int = DPI) -> Path:
    """3-D terrain surface with the path(s), start and goal; written as PNG.

    Parameters
    ----------
    scenario
        Supplies terrain, box, start and goal.
    paths
        One ``(m, 3)`` path or a mapping label → path.
    path
        Output file.
    """
    import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3-D projection)

    fig = _figure(figsize)
    ax = fig.add_subplot(projection="3d")
    _draw_3d(ax, scenario, _paths_of(paths))
    ax.set_title(title or f"scenario {scenario.name}")
    return _save(fig, path, dpi)


def plot_topview(scenario: Scenario, paths: Mapping[str, ArrayLike] | ArrayLike, path: str | Path, *,
                 title: str | None = None, figsize: tuple[float, float] = FIGSIZE, dpi: int = DPI) -> Path:
    """Top view: terrain contours (and threats) with the path(s); written as PNG."""
    fig = _figure(figsize)
    ax = fig.add_subplot()
    cs = _draw_top(ax, scenario, _paths_of(paths))
    fig.colorbar(cs, ax=ax, label="terrain height")
    ax.set_title(title or f"scenario {scenario.name}: top view")
    return _save(fig, path, dpi)


def plot_profile(scenario: Scenario, path_xyz: ArrayLike, path: str | Path, *, title: str | None = None,
                 figsize: tuple[float, float] = FIGSIZE, dpi: int = DPI, flight: Any = None) -> Path:
    """Path altitude and terrain height (plus clearance and the altitude band) against distance flown; PNG.

    ``flight`` (a :class:`~pcaoa.uav.flight.Flight`) adds its time and energy to the title.
    """
    p = np.asarray(path_xyz, dtype=float)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    ground = np.asarray(scenario.terrain.height(p[:, 0], p[:, 1]), dtype=float)
    fig = _figure(figsize)
    ax = fig.add_subplot()
    ax.fill_between(s, np.minimum(ground.min(), scenario.bounds[2][0]), ground, color="sienna", alpha=0.5,
                    label="terrain under the path")
    if scenario.clearance > 0:
        ax.plot(s, ground + scenario.clearance, color="sienna", ls="--", lw=1, label="terrain + clearance")
    agl_max, alt_max = getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)
    if agl_max is not None:
        ax.fill_between(s, ground + scenario.clearance, ground + agl_max, color="tab:green", alpha=0.15,
                        label=f"altitude band [{scenario.clearance:g}, {agl_max:g}] above ground")
    if alt_max is not None:
        ax.axhline(alt_max, color="tab:red", ls=":", lw=1, label=f"ceiling {alt_max:g}")
    ax.plot(s, p[:, 2], color="tab:blue", lw=2, label="path altitude")
    ax.set_xlabel("distance along the path")
    ax.set_ylabel("altitude")
    ax.set_xlim(0, s[-1] if s[-1] > 0 else 1)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    above = p[:, 2] - ground
    default = f"altitude profile (height above ground {float(above.min()):.3f} to {float(above.max()):.3f})"
    if flight is not None:
        default += f"\nflight {flight.summary()}"
    ax.set_title(title or default, fontsize=10)
    return _save(fig, path, dpi)


def plot_plan_convergence(histories: Mapping[str, Any], path: str | Path, *, xaxis: str = "nit",
                          title: str | None = None, log: bool = True, figsize: tuple[float, float] = FIGSIZE,
                          dpi: int = DPI) -> Path:
    """Best-so-far cost against iterations (``xaxis="nit"``) or FEs (``"nfev"``); PNG.

    Parameters
    ----------
    histories
        Label → :class:`pcaoa.History` (or its dict form).
    """
    fig = _figure(figsize)
    ax = fig.add_subplot()
    drawn = 0
    for i, (name, h) in enumerate(histories.items()):
        if h is None:
            continue
        d = h.to_dict() if hasattr(h, "to_dict") else dict(h)
        x = np.asarray(d[xaxis], dtype=float)
        y = np.asarray([np.inf if v in (None, "inf") else float(v) for v in d["best"]], dtype=float)
        ok = np.isfinite(y)
        if ok.any():
            ax.plot(x[ok], y[ok], color=_COLORS[i % len(_COLORS)], lw=1.8, label=name)
            drawn += 1
    if log and drawn:
        ax.set_yscale("log")
    ax.set_xlabel("iteration" if xaxis == "nit" else "function evaluations")
    ax.set_ylabel("best cost (length + penalty × violation)")
    ax.grid(alpha=0.3, which="both")
    if drawn:
        ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or "convergence")
    return _save(fig, path, dpi)


def plot_paths(scenarios: Sequence[Scenario], paths: Sequence[Mapping[str, ArrayLike]], path: str | Path, *,
               titles: Sequence[str] | None = None, view: str = "3d", ncols: int = 2, dpi: int = DPI) -> Path:
    """A grid of panels, one per scenario, each with several labelled paths (Fig. 6 / Fig. 8)."""
    import mpl_toolkits.mplot3d  # noqa: F401

    n = len(scenarios)
    ncols = max(1, min(ncols, n))
    nrows = -(-n // ncols)
    fig = _figure((6.0 * ncols, 4.8 * nrows))
    for k, (sc, ps) in enumerate(zip(scenarios, paths, strict=True)):
        if view == "3d":
            ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d")
            _draw_3d(ax, sc, _paths_of(ps))
        else:
            ax = fig.add_subplot(nrows, ncols, k + 1)
            _draw_top(ax, sc, _paths_of(ps))
        ax.set_title(titles[k] if titles else sc.name)
    fig.tight_layout()
    return _save(fig, path, dpi)


def write_plan_figures(plan: Plan, out_dir: str | Path, *, dpi: int = DPI) -> list[Path]:
    """``plan.png``, ``topview.png``, ``profile.png``, ``convergence.png`` of one plan."""
    out = Path(out_dir)
    sc, label = plan.scenario, plan.algorithm
    title = f"{plan.algorithm} on {sc.name}: length {plan.length:.2f}, {'feasible' if plan.feasible else 'INFEASIBLE'}"
    return [
        plot_plan_3d(sc, {label: plan.path}, out / "plan.png", title=title, dpi=dpi),
        plot_topview(sc, {label: plan.path}, out / "topview.png", title=title, dpi=dpi),
        plot_profile(sc, plan.path, out / "profile.png", dpi=dpi, flight=getattr(plan, "flight", None)),
        plot_plan_convergence({label: plan.history}, out / "convergence.png",
                              title=f"{plan.algorithm} on {sc.name}: best cost per iteration", dpi=dpi),
    ]
