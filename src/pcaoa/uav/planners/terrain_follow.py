"""The ``terrain-follow`` planner: the taut string inside the altitude band (:mod:`pcaoa.uav.planners.band_path`)."""

from __future__ import annotations

from ...optimizers.params import Float, Param
from .band_path import terrain_follow
from .registry import register_planner

__all__ = ["TERRAIN_FOLLOW_PARAMS"]

#: parameters of the ``terrain-follow`` planner
TERRAIN_FOLLOW_PARAMS: dict[str, Param] = {
    "spacing": Float(None, "control-point spacing along the path (default: the DEM grid spacing, else 1)",
                     low=0.0, low_open=True),
    "margin": Float(None, "distance kept from the band's floor and ceiling (default: a fifth of its width, "
                    "at most 20)", low=0.0),
}

register_planner(
    "terrain-follow", terrain_follow,
    "taut string inside the altitude band over the straight ground track (deterministic; SPEC 9.8)",
    "this project, SPEC 9.8; taut strings as in P. L. Davies and A. Kovac, Ann. Statist. 29(1), 2001",
    TERRAIN_FOLLOW_PARAMS,
)
