"""Built-in scenario presets (SPEC §9.1): ``paper`` and three harder maps.

Every preset is a complete scenario document (SPEC §9.2), so ``pcaoa scenario show
NAME`` prints something a user can copy, edit and load with ``--scenario FILE``.

None of these is the paper's terrain: the seed paper prints Eq. (1)-(2) but no
constants. ``paper`` is the project's default reading (SPEC §9.1); the other three
reproduce the *spirit* of the paper's Fig. 8 (maps of increasing difficulty).

=========  ====================================================================
preset     what it is
=========  ====================================================================
``paper``  base ``a = 0.5, b = 4, c..g = 0.5``; the 10 peaks of a public
           100×100×100 MATLAB map (SPEC §9.1); the straight line is blocked,
           the shortest feasible curve is about 161.8 long.
``ridge``  the ``paper`` base; a ridge of six overlapping peaks (height 75,
           ``sx = sy = 10``) on the anti-diagonal ``x + y = 100`` from (15, 85) to
           (85, 15), crossing the direct line (crest 55-80 high), plus four
           ``paper`` peaks away from it. A path must climb over the ridge or go
           round its ends near the corners (0, 100) and (100, 0).
``pass``   the ``paper`` base; a wall of nine peaks (height 130, ``sx = sy = 11``)
           along ``x + y = 100``, at least 113 high (above the box top) except
           for one gap between the peaks at (12, 88) and (38, 62): a pass whose
           floor is 16 high at (24.5, 75.5), 12.6 units wide at altitude 40,
           17 at 60 and 21 at 80, far off the direct line (the shortest path is
           about 171 long, against 161.8 on ``paper``); two peaks of height 60
           at (12, 45) and (55, 88) sit near its approaches.
``dense``  the ``paper`` base; 22 peaks of height 55-95 and attenuation
           5.6-9 scattered over the whole map (drawn once with a fixed seed,
           then written out): many local optima and narrow valleys.
=========  ====================================================================

Real terrain (:data:`REAL_PRESETS`, geographic scenarios over a DEM, not in
:func:`preset_names`, which lists the analytic maps the paper experiments run on):

=============  ================================================================
``jacksboro``  the SRTM DEM that matplotlib ships as sample data (public domain;
               provenance in :mod:`pcaoa.uav.world.sample_dem`), Cumberland Mountains,
               Tennessee/Kentucky, resampled at 90 m; a 7.7 km mission from
               (36.56 N, 84.32 W, ground 495 m) over three ridges of 860-930 m
               and valleys of 570-710 m to (36.61 N, 84.26 W), both 60 m above
               ground, inside the band [30 m, 120 m] above ground. Needs
               matplotlib (``pcaoa[plot]``).
=============  ================================================================
"""

from __future__ import annotations

import copy
from typing import Any

__all__ = ["PRESETS", "REAL_PRESETS", "preset_doc", "preset_names", "real_preset_names", "PAPER_BASE"]

#: the base-terrain constants of the ``paper`` preset (SPEC §9.1)
PAPER_BASE: dict[str, float] = {"a": 0.5, "b": 4.0, "c": 0.5, "d": 0.5, "e": 0.5, "f": 0.5, "g": 0.5}

#: (x, y, height, attenuation) of the 10 peaks of the ``paper`` preset (SPEC §9.1)
_PAPER_PEAKS = [
    (20, 20, 30, 9), (36, 71, 34, 8), (75, 25, 73, 8.4), (56, 32, 95, 9.6), (50, 89, 81, 9.7),
    (86, 52, 65, 7.5), (82, 93, 79, 7.3), (97, 26, 43, 8.2), (62, 92, 64, 9.8), (50, 50, 73, 6.6),
]

_RIDGE_PEAKS = [(x, 100 - x, 75, 10) for x in (15, 29, 43, 57, 71, 85)] + [
    (20, 20, 30, 9), (50, 89, 81, 9.7), (82, 93, 79, 7.3), (97, 26, 43, 8.2),
]

_PASS_PEAKS = [(x, 100 - x, 130, 11) for x in (-16, -2, 12, 38, 52, 66, 80, 94, 108)] + [
    (12, 45, 60, 7), (55, 88, 60, 7),
]

_DENSE_PEAKS = [
    (66, 24, 69, 8.3), (95, 18, 59, 6.1), (37, 20, 81, 7.7), (14, 56, 55, 7.1), (93, 77, 82, 6.6),
    (24, 45, 68, 8.6), (24, 30, 91, 6.4), (47, 29, 95, 6.5), (75, 49, 76, 8.9), (86, 55, 72, 8.4),
    (36, 66, 65, 5.6), (58, 43, 73, 8.8), (9, 34, 78, 7.6), (82, 6, 87, 7.1), (17, 68, 60, 6.5),
    (25, 17, 80, 6.2), (7, 88, 66, 7.2), (62, 86, 78, 6.0), (63, 62, 91, 5.9), (25, 89, 80, 6.2),
    (53, 72, 93, 5.6), (80, 21, 58, 7.9),
]


def _doc(name: str, description: str, peaks: list[tuple[float, float, float, float]]) -> dict[str, Any]:
    return {
        "version": 1,
        "name": name,
        "description": description,
        "bounds": {"x": [0.0, 100.0], "y": [0.0, 100.0], "z": [0.0, 100.0]},
        "start": [1.0, 1.0, 1.0],
        "goal": [100.0, 100.0, 80.0],
        "terrain": {
            "kind": "analytic",
            "combine": "sum",
            "base": dict(PAPER_BASE),
            "peaks": [{"x": float(x), "y": float(y), "height": float(h), "sx": float(s), "sy": float(s)}
                      for x, y, h, s in peaks],
        },
        "clearance": 0.0,
        "threats": [],
        "limits": {"max_climb_deg": None, "max_turn_deg": None},
    }


PRESETS: dict[str, dict[str, Any]] = {
    "paper": _doc("paper", "SPEC 9.1 default: base a=0.5, b=4, c..g=0.5 and 10 peaks of a public MATLAB map "
                  "(not the paper's own constants, which are unpublished)", _PAPER_PEAKS),
    "ridge": _doc("ridge", "a 75-high ridge across the direct line (x + y = 100) plus four paper peaks",
                  _RIDGE_PEAKS),
    "pass": _doc("pass", "a wall above the box top along x + y = 100 with one narrow pass near (24.5, 75.5)",
                 _PASS_PEAKS),
    "dense": _doc("dense", "22 peaks of height 55-95 scattered over the map", _DENSE_PEAKS),
}


REAL_PRESETS: dict[str, dict[str, Any]] = {
    "jacksboro": {
        "version": 1, "name": "jacksboro",
        "description": "real SRTM DEM (public domain, shipped by matplotlib): Cumberland Mountains, TN/KY, "
                       "on its own 3-arc-second samples; band [30 m, 120 m] above ground",
        "terrain": {"kind": "dem", "sample": "jacksboro", "resolution": 90.0},
        "bbox": [-84.345, 36.535, -84.235, 36.635],
        "start": {"lat": 36.56, "lon": -84.32, "alt_agl": 60.0},
        "goal": {"lat": 36.61, "lon": -84.26, "alt_agl": 60.0},
        "clearance": 30.0, "agl_max": 120.0,
    },
}


def real_preset_names() -> list[str]:
    """Names of the geographic presets over real DEMs."""
    return list(REAL_PRESETS)


def preset_names() -> list[str]:
    """Preset names, in order of increasing difficulty."""
    return list(PRESETS)


def preset_doc(name: str) -> dict[str, Any]:
    """A deep copy of the preset's scenario document, analytic or real (raises ``KeyError`` if unknown)."""
    return copy.deepcopy(PRESETS[name] if name in PRESETS else REAL_PRESETS[name])
