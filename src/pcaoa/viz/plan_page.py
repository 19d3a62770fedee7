"""``plan.html``: the page of a plan or of a fleet plan (``pcaoa plan``, ``pcaoa view``).

It composes the figures of one plan (:mod:`pcaoa.viz.plan_html`) or, for a fleet plan (a
``fleet`` list), those of every vehicle with a time slider (:mod:`pcaoa.viz.fleet_html`); both
figure modules are below it, so neither imports the other's page.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..uav.plandoc import PlanDocument
from .fleet_html import fleet_sections
from .html import Section, page, summary_table
from .plan_html import (
    GRID_MAX,
    PlanViewError,
    figure_3d,
    figure_convergence,
    figure_profile,
    figure_top,
    load_plan_doc,
    scenario_of,
    summary_rows,
    terrain_grid,
)
from .wind_html import add_energy_profile, add_wind_arrows

if TYPE_CHECKING:
    from ..uav.scenario import Scenario

__all__ = ["plan_page", "write_plan_html"]


def plan_page(doc: dict[str, Any], scenario: Scenario | str | None = None, *, grid_max: int = GRID_MAX,
              full_bundle: bool = False) -> str:
    """The whole ``plan.html`` document of a plan (or fleet plan) document.

    ``full_bundle`` inlines the full plotly.js instead of the partial one that draws
    every figure of a plan (for comparison; see :func:`pcaoa.viz.html.plotly_bundle`).
    """
    doc = PlanDocument.from_dict(doc, error=PlanViewError)  # the fields view needs (uav/plan_io.py)
    sc = scenario_of(doc, scenario)
    grid = terrain_grid(sc, grid_max)
    alg = str(doc.get("algorithm", "plan"))
    title = f"{alg} on {doc.get('scenario', sc.name)}"
    if doc.get("fleet"):
        sections = fleet_sections(doc, sc, grid)
    else:
        path = np.asarray(doc["path"], dtype=float)
        bad = frozenset() if doc.get("feasible", True) else frozenset({alg})
        cert = doc.get("certification") or {}
        hist = doc.get("history") or {}
        below = "the top view, the altitude profile" + (" and the convergence curve" if hist.get("nit") else "")
        sections = [
            Section("Summary and 3-D view", summary_table(summary_rows(doc, sc))
                    + "<p class=\"note\">Drag the 3-D view to turn it, scroll to zoom; click a legend entry to hide "
                    f"it. Below: {below}.</p>",
                    [("fig3d", figure_3d(sc, {alg: path}, grid=grid, infeasible=bad), "tall")],
                    anchor="summary-section", side=True),
            Section("Top view", "", [("figtop", add_wind_arrows(
                figure_top(sc, {alg: path}, grid=grid, infeasible=bad), sc), "tall")], anchor="top"),
            Section("Altitude profile", "", [("figprofile", add_energy_profile(figure_profile(
                sc, path, bound=cert.get("clearance_lower_bound")), sc, path, doc.get("flight")), "")],
                    anchor="profile"),
        ]
        if doc.get("mission"):  # the legs as flown and the way home (pcaoa.uav.export.mission_section)
            from .legs_html import legs_section_body

            sections.append(Section("Mission legs as flown", legs_section_body(doc["mission"]), anchor="legs-section"))
        if hist.get("nit"):
            sections.append(Section("Convergence", "", [("figconv", figure_convergence({alg: hist}, infeasible=bad),
                                                         "small")], anchor="convergence"))
    sub = html.escape(str(sc.description)) if sc.description else ""
    return page(title, sections, subtitle=sub, full_bundle=full_bundle)


def write_plan_html(doc: dict[str, Any] | str | Path, out: str | Path | None = None, *,
                    scenario: Scenario | str | None = None, grid_max: int = GRID_MAX) -> Path:
    """Write ``plan.html`` of a plan document (or of a ``plan.json`` path).

    Parameters
    ----------
    doc
        The plan document (``Plan.to_dict()``) or the path of its ``plan.json``.
    out
        Output file (default: ``plan.html`` beside the ``plan.json`` given, else ``./plan.html``).
    scenario
        The scenario, if ``doc`` cannot rebuild it (see :func:`scenario_of`).
    grid_max
        Terrain samples per axis (see :data:`GRID_MAX`).

    Returns
    -------
    Path
        The file written.
    """
    if isinstance(doc, (str, Path)):
        src = Path(doc)
        doc = load_plan_doc(src)
        target = Path(out) if out is not None else src.with_name("plan.html" if src.name == "plan.json"
                                                                 else src.stem + ".html")
    else:
        target = Path(out) if out is not None else Path("plan.html")
    text = plan_page(doc, scenario, grid_max=grid_max)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text, encoding="utf-8")
    return target
