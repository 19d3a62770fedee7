"""The ``corridor`` planner: global corridors, adaptive B-spline, local polish, proof (issue 12).

Modules: :mod:`~.search` (global stage: coarse-to-fine lattice corridors, shortcut),
:mod:`~.band` (corridors pulled taut), :mod:`~.rounding` (corners rounded for the turn
limits, clear of the threats), :mod:`~.fit` (adaptive number of control points, lift),
:mod:`~.climb` (altitudes reshaped for the climb / descent limits), :mod:`~.polish`
(trust-region polish with any registered optimizer), :mod:`~.planner` (the planner
function, registered as ``corridor``).
"""

from __future__ import annotations

from .planner import CORRIDOR_PARAMS, DEFAULT_REFINE, auto_control_points, corridor_planner, prove

__all__ = ["corridor_planner", "auto_control_points", "prove", "CORRIDOR_PARAMS", "DEFAULT_REFINE"]


def _register() -> None:
    from ..registry import register_planner

    register_planner(
        "corridor", corridor_planner,
        "default planner: distinct lattice corridors pulled taut, a B-spline with as many control points as the "
        "corridor needs, lifted to clear the terrain, optionally polished by any optimizer in a trust region "
        "(-p refine=NAME), then proven",
        "pcaoa's own method (SPEC 9.3 spline model, SPEC 9.5 lattice search); see docs/guide/choosing-a-planner.md",
    )


_register()
