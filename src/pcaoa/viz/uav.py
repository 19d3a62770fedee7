"""Pictures of UAV plans (SPEC §9.4): 3-D view, top view, altitude profile, convergence.

matplotlib is imported inside the functions only, through its object-oriented API with
the Agg canvas (no global backend is switched). Without matplotlib every function
raises :class:`~pcaoa.errors.MissingDependencyError` naming ``pip install pcaoa[plot]``.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import MissingDependencyError

if TYPE_CHECKING:
    from ..uav.planner import Plan
    from ..uav.scenario import Scenario

__all__ = ["axis_titles", "plot_plan_3d", "plot_topview", "plot_profile", "plot_plan_convergence", "plot_paths",
           "write_plan_figures", "violations", "mark_off_scale", "FIGSIZE", "DPI", "INFEASIBLE_TAG"]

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
    # zlib level 1 instead of Pillow's 6: 10 % less CPU for the three plan figures, files about 10 % larger
    fig.savefig(out, dpi=dpi, format="png", pil_kwargs={"compress_level": 1})
    return out


def _grid(scenario: Scenario, n: int = 90) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    b = np.asarray(scenario.bounds, dtype=float)
    X, Y = np.meshgrid(np.linspace(b[0, 0], b[0, 1], n), np.linspace(b[1, 0], b[1, 1], n))
    return X, Y, np.asarray(scenario.terrain.height(X, Y), dtype=float)


def _paths_of(paths: Mapping[str, ArrayLike] | ArrayLike) -> dict[str, NDArray[np.float64]]:
    if isinstance(paths, Mapping):
        return {str(k): np.asarray(v, dtype=float) for k, v in paths.items()}
    return {"path": np.asarray(paths, dtype=float)}


INFEASIBLE_TAG = "(infeasible)"


def violations(scenario: Scenario, p: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Samples of a path that break a point constraint (terrain + clearance, box, threats, band, no-fly zones).

    The rule of the proof's point margins (:meth:`pcaoa.uav.safety.validity.Validity.points_ok`), so the
    marks agree with the certification.
    """
    from ..uav.safety.validity import validity_of

    return ~validity_of(scenario).points_ok(np.asarray(p, dtype=float).reshape(-1, 3))


def _styled(scenario: Scenario, paths: dict[str, NDArray[np.float64]], infeasible: Collection[str]
            ) -> list[tuple[str, NDArray[np.float64], bool, NDArray[np.bool_]]]:
    """``(label, path, infeasible, violating samples)``; infeasible = named, tagged, or seen violating."""
    out = []
    for name, p in paths.items():
        bad = violations(scenario, p)
        flag = name in infeasible or INFEASIBLE_TAG in name.lower() or bool(bad.any())
        label = name if not flag or INFEASIBLE_TAG in name.lower() else f"{name} {INFEASIBLE_TAG}"
        out.append((label, p, flag, bad))
    return out


def _draw_3d(ax: Any, scenario: Scenario, paths: dict[str, NDArray[np.float64]],
             infeasible: Collection[str] = (), *, endpoints: bool = True, lw: float = 2.0) -> None:
    X, Y, Z = _grid(scenario, 55)
    ax.plot_surface(X, Y, Z, cmap="terrain", linewidth=0, antialiased=False, alpha=0.75, rstride=1, cstride=1)
    for i, (name, p, flag, bad) in enumerate(_styled(scenario, paths, infeasible)):
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=_COLORS[i % len(_COLORS)], lw=lw, label=name, zorder=10,
                ls="--" if flag else "-")
        if bad.any():
            ax.scatter(p[bad, 0], p[bad, 1], p[bad, 2], color="black", marker="x", s=18, depthshade=False, zorder=12,
                       label="violating samples")
    if endpoints:  # a fleet marks each vehicle's own start and goal instead
        S, D = scenario.start, scenario.goal
        ax.scatter(*S, color="lime", edgecolor="black", s=60, label="start", depthshade=False, zorder=11)
        ax.scatter(*D, color="gold", edgecolor="black", marker="*", s=160, label="goal", depthshade=False, zorder=11)
    b = np.asarray(scenario.bounds, dtype=float)
    ax.set_xlim(*b[0])
    ax.set_ylim(*b[1])
    ax.set_zlim(*b[2])
    t = axis_titles(scenario)
    ax.set_xlabel(t["x"])
    ax.set_ylabel(t["y"])
    ax.set_zlabel(t["z"])
    ax.view_init(elev=35, azim=-125)
    ax.legend(loc="upper left", fontsize=8)


def axis_titles(scenario: Any) -> dict[str, str]:
    """Axis titles with units: metres east / north / up for a georeferenced (DEM) scenario, plain ``x, y, z``
    in the scenario's units for an analytic one."""
    geo = getattr(scenario, "geo", None)
    if geo is None:
        return {"x": "x", "y": "y", "z": "z", "along": "distance along the path", "alt": "altitude z"}
    crs = f", {geo.crs}" if getattr(geo, "crs", None) else ""
    alt0 = float(getattr(geo, "alt0", 0.0))
    zt = "z (m; AMSL = z + " + f"{alt0:g})" if alt0 else "altitude (m AMSL)"
    return {"x": f"x east (m{crs})", "y": f"y north (m{crs})", "z": zt, "along": "distance along the path (m)",
            "alt": zt}


def _draw_top(ax: Any, scenario: Scenario, paths: dict[str, NDArray[np.float64]],
              infeasible: Collection[str] = (), *, endpoints: bool = True, lw: float = 2.0) -> Any:
    X, Y, Z = _grid(scenario)
    cs = ax.contourf(X, Y, Z, levels=20, cmap="terrain")
    ax.contour(X, Y, Z, levels=20, colors="k", linewidths=0.3, alpha=0.5)
    for t in scenario.threats:
        ax.add_patch(_circle(t.x, t.y, t.radius))
    from .wind import draw_wind  # SPEC 9.12: arrows of the wind, when the scenario has one

    draw_wind(ax, scenario)
    for i, (name, p, flag, bad) in enumerate(_styled(scenario, paths, infeasible)):
        ax.plot(p[:, 0], p[:, 1], color=_COLORS[i % len(_COLORS)], lw=lw, label=name, ls="--" if flag else "-")
        if bad.any():
            ax.plot(p[bad, 0], p[bad, 1], "x", color="black", ms=4, label="violating samples")
    if endpoints:
        ax.plot(*scenario.start[:2], "o", color="lime", mec="black", ms=8, label="start")
        ax.plot(*scenario.goal[:2], "*", color="gold", mec="black", ms=14, label="goal")
    b = np.asarray(scenario.bounds, dtype=float)
    ax.set_xlim(*b[0])
    ax.set_ylim(*b[1])
    ax.set_aspect("equal")
    t = axis_titles(scenario)
    ax.set_xlabel(t["x"])
    ax.set_ylabel(t["y"])
    ax.legend(loc="lower right", fontsize=8)
    return cs


def _circle(x: float, y: float, r: float) -> Any:
    from matplotlib.patches import Circle

    return Circle((x, y), r, fill=False, color="red", lw=1.5, ls="--")


def plot_plan_3d(scenario: Scenario, paths: Mapping[str, ArrayLike] | ArrayLike, path: str | Path, *,
                 title: str | None = None, figsize: tuple[float, float] = FIGSIZE, dpi: int = DPI,
                 infeasible: Collection[str] = ()) -> Path:
    """3-D terrain surface with the path(s), start and goal; written as PNG.

    Parameters
    ----------
    scenario
        Supplies terrain, box, start and goal.
    paths
        One ``(m, 3)`` path or a mapping label → path.
    path
        Output file.
    infeasible
        Labels of infeasible paths. They, paths whose label says ``(infeasible)`` and paths
        with samples that break a constraint are dashed and labelled infeasible; the
        breaking samples are marked with black crosses.
    """
    fig = _figure(figsize)  # first: raises MissingDependencyError without matplotlib
    import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3-D projection)

    ax = fig.add_subplot(projection="3d")
    _draw_3d(ax, scenario, _paths_of(paths), infeasible)
    ax.set_title(title or f"scenario {scenario.name}")
    return _save(fig, path, dpi)


def plot_topview(scenario: Scenario, paths: Mapping[str, ArrayLike] | ArrayLike, path: str | Path, *,
                 title: str | None = None, figsize: tuple[float, float] = FIGSIZE, dpi: int = DPI,
                 infeasible: Collection[str] = ()) -> Path:
    """Top view: terrain contours (and threats) with the path(s); PNG (``infeasible``: as :func:`plot_plan_3d`)."""
    fig = _figure(figsize)
    ax = fig.add_subplot()
    cs = _draw_top(ax, scenario, _paths_of(paths), infeasible)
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
    t = axis_titles(scenario)
    ax.set_xlabel(t["along"])
    ax.set_ylabel(t["alt"])
    ax.set_xlim(0, s[-1] if s[-1] > 0 else 1)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    above = p[:, 2] - ground
    default = f"altitude profile (height above ground {float(above.min()):.3f} to {float(above.max()):.3f})"
    if flight is not None:
        default += f"\nflight {flight.summary()}"
        from .wind import draw_energy  # SPEC 9.12: energy along the path, the budget, the point of no return

        draw_energy(ax, scenario, p, flight)
    ax.set_title(title or default, fontsize=10)
    return _save(fig, path, dpi)


def mark_off_scale(ax: Any, curves: Sequence[tuple[NDArray[np.float64], NDArray[np.float64], str]],
                   hi: float, *, fontsize: int = 8) -> int:
    """Mark the points above ``hi`` (the top of the axis) with triangles on the top edge; say how far they go.

    ``curves`` are ``(x, y, colour)``. Returns how many points were off scale.
    """
    from matplotlib.transforms import blended_transform_factory

    top = blended_transform_factory(ax.transData, ax.transAxes)
    n, worst = 0, -np.inf
    for x, y, colour in curves:
        off = np.isfinite(y) & (y > hi)
        if off.any():
            ax.plot(x[off], np.full(int(off.sum()), 0.985), "^", color=colour, ms=4, transform=top, clip_on=False)
            n += int(off.sum())
            worst = max(worst, float(y[off].max()))
    if n:
        ax.text(0.99, 0.93, f"▲ {n} value{'s' if n > 1 else ''} off scale (up to {worst:.3g})", transform=ax.transAxes,
                ha="right", va="top", fontsize=fontsize, color="#a33",
                bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none", "pad": 1})
    return n


def plot_plan_convergence(histories: Mapping[str, Any], path: str | Path, *, xaxis: str = "nit",
                          title: str | None = None, log: bool = True, figsize: tuple[float, float] = FIGSIZE,
                          dpi: int = DPI, infeasible: Collection[str] = ()) -> Path:
    """Best-so-far cost against iterations (``xaxis="nit"``) or FEs (``"nfev"``); PNG.

    The y axis shows the range the runs converge in (see
    :func:`pcaoa.viz.html.display_range`): the first, far worse values (an infeasible
    start costs length + 1000 × violation, e.g. 4e4 against a length of 160) are drawn
    as triangles on the top edge with a note of how far they go, instead of squashing
    the rest into a flat line. Curves named in ``infeasible`` are dashed, labelled
    infeasible and do not set the range, nor does a curve ending more than 10 times
    above the lowest final value; either is noted as off scale with its final value.
    The scale is logarithmic (``log``) only where the shown range spans more than a decade.

    Parameters
    ----------
    histories
        Label → :class:`pcaoa.History` (or its dict form).
    infeasible
        Labels of curves whose runs ended infeasible.
    """
    from .html import display_range

    fig = _figure(figsize)
    ax = fig.add_subplot()
    drawn: list[tuple[NDArray[np.float64], NDArray[np.float64], str]] = []
    named: list[tuple[str, NDArray[np.float64]]] = []
    notes: list[tuple[str, float]] = []
    for i, (name, h) in enumerate(histories.items()):
        if h is None:
            continue
        d = h.to_dict() if hasattr(h, "to_dict") else dict(h)
        x = np.asarray(d[xaxis], dtype=float)
        y = np.asarray([np.inf if v in (None, "inf") else float(v) for v in d["best"]], dtype=float)
        ok = np.isfinite(y)
        if not ok.any():
            continue
        bad = name in infeasible
        colour = _COLORS[i % len(_COLORS)]
        ax.plot(x[ok], y[ok], color=colour, lw=1.8, ls="--" if bad else "-", drawstyle="steps-post",
                label=f"{name} {INFEASIBLE_TAG}" if bad and INFEASIBLE_TAG not in name else name)
        drawn.append((x[ok], y[ok], colour))
        if not bad:
            named.append((name, y[ok]))
        else:
            notes.append((f"{name} {INFEASIBLE_TAG}", float(y[ok][-1])))
    # a curve ending 10x above the best one (an infeasible run's penalty) must not flatten the others either
    low = min((float(y[-1]) for _, y in named), default=0.0)
    if len(named) > 1 and low > 0:
        notes += [(n, float(y[-1])) for n, y in named if y[-1] > 10 * low]
        named = [(n, y) for n, y in named if y[-1] <= 10 * low]
    ranged = [y for _, y in named]
    rng = display_range(ranged or [c[1] for c in drawn])
    ys = np.concatenate(ranged or [c[1] for c in drawn]) if drawn else np.zeros(0)
    lo = float(ys.min()) if ys.size else 1.0
    hi = rng[1] if rng is not None else (float(ys.max()) if ys.size else 1.0)
    if drawn:
        use_log = log and lo > 0 and hi / lo > 10
        if use_log:
            ax.set_yscale("log")
        pad = 0.03 * (hi - lo) if not use_log else 0.0
        ax.set_ylim(lo * 0.98 if use_log else lo - pad, hi if rng is not None else hi + pad)
        if rng is not None or any(v > hi for _, v in notes):
            mark_off_scale(ax, [c for c in drawn if c[1][-1] <= hi], hi)
        for k, (name, final) in enumerate(v for v in notes if v[1] > hi):
            ax.text(0.99, 0.86 - 0.06 * k, f"{name}: off scale, ends at {final:.4g}",
                    transform=ax.transAxes, ha="right", va="top", fontsize=8, color="#a33")
    ax.set_xlabel("iteration" if xaxis == "nit" else "function evaluations")
    ax.set_ylabel("best cost (length + penalty × violation)")
    ax.grid(alpha=0.3, which="both")
    if drawn:
        ax.legend(loc="center right", fontsize=8)
    ax.set_title(title or "convergence")
    return _save(fig, path, dpi)


def plot_paths(scenarios: Sequence[Scenario], paths: Sequence[Mapping[str, ArrayLike]], path: str | Path, *,
               titles: Sequence[str] | None = None, view: str = "3d", ncols: int = 2, dpi: int = DPI,
               infeasible: Sequence[Collection[str]] | None = None) -> Path:
    """A grid of panels, one per scenario, each with several labelled paths (Fig. 6 / Fig. 8).

    ``infeasible[k]`` names the infeasible paths of panel ``k``; they (and paths whose label
    says ``(infeasible)`` or whose samples break a constraint) are dashed and labelled so.
    """
    n = len(scenarios)
    ncols = max(1, min(ncols, n))
    nrows = -(-n // ncols)
    fig = _figure((6.0 * ncols, 4.8 * nrows))  # first: raises MissingDependencyError without matplotlib
    import mpl_toolkits.mplot3d  # noqa: F401

    for k, (sc, ps) in enumerate(zip(scenarios, paths, strict=True)):
        if view == "3d":
            ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d")
            _draw_3d(ax, sc, _paths_of(ps), infeasible[k] if infeasible else ())
        else:
            ax = fig.add_subplot(nrows, ncols, k + 1)
            _draw_top(ax, sc, _paths_of(ps), infeasible[k] if infeasible else ())
        ax.set_title(titles[k] if titles else sc.name)
    fig.tight_layout()
    return _save(fig, path, dpi)


def write_plan_figures(plan: Plan, out_dir: str | Path, *, dpi: int = DPI) -> list[Path]:
    """``plan.png``, ``topview.png``, ``profile.png`` and, when the plan has a cost history (an optimizer's),
    ``convergence.png`` of one plan (a planner such as ``corridor`` records stages, not iterations)."""
    out = Path(out_dir)
    sc, label = plan.scenario, plan.algorithm
    title = f"{plan.algorithm} on {sc.name}: length {plan.length:.2f}, {'feasible' if plan.feasible else 'INFEASIBLE'}"
    bad = () if plan.feasible else (label,)
    files = [
        plot_plan_3d(sc, {label: plan.path}, out / "plan.png", title=title, dpi=dpi, infeasible=bad),
        plot_topview(sc, {label: plan.path}, out / "topview.png", title=title, dpi=dpi, infeasible=bad),
        plot_profile(sc, plan.path, out / "profile.png", dpi=dpi, flight=getattr(plan, "flight", None)),
    ]
    if plan.history is not None and len(plan.history.nit) > 0:
        files.append(plot_plan_convergence({label: plan.history}, out / "convergence.png",
                                           title=f"{plan.algorithm} on {sc.name}: best cost per iteration", dpi=dpi))
    return files
