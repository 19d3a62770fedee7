"""Global stage: distinct corridors from a coarse-to-fine lattice search, shortcut and pulled taut.

1. The reference's lattice Dijkstra (:func:`pcaoa.uav.planners.reference.path.lattice_routes`) on two
   coarse lattices (spacings 4 and 3, vertical 4, in units of the 100 x 100 presets; a
   different lattice sees different gaps) gives the shortest lattice paths of distinct routes
   (over, left of, right of the main obstacles); if neither finds a route, finer lattices
   (spacing 2, then 1) are tried before giving up.
2. Each route is shortcut with the continuous segment check
   (:func:`pcaoa.uav.planners.reference.path.shortcut`).
3. Each shortcut route (and the direct ground track, over everything, as the reference
   adds it) is pulled taut at vertex spacing 4 (:func:`~.band.tighten`); routes that end
   up the same are merged, routes clearly longer than the best are dropped, and the rest
   are tightened at spacing 2, and where a piece between two vertices then cuts the floor
   a vertex is inserted there and the polyline relaxed again (the corridor is valid
   between its vertices too, :func:`~.band.tighten`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..reference.hull import track_profile_path
from ..reference.path import lattice_routes, shortcut
from .band import polyline_length, tighten

__all__ = ["Corridor", "find_corridors", "LATTICES", "FALLBACK_LATTICE", "FINEST_LATTICE"]

FloatArray = NDArray[np.float64]

#: lattices whose routes are pooled: (horizontal, vertical) spacing, times the scenario's scale
LATTICES = ((4.0, 4.0), (3.0, 4.0))
#: the finer lattice tried when the pooled ones find no route
FALLBACK_LATTICE = (2.0, 2.0)
#: finer still, when that one finds none either: a passage narrower than two units (e.g. a gap between
#: threat cylinders; the nodes keep half a spacing from the floor and the threats) needs spacing 1
FINEST_LATTICE = (1.0, 4.0)


#: the lattice has at least this many levels over the box's height
MIN_LEVELS = 10


def _lattice_kw(scenario: Any, sp: float, hz: float, scale: float) -> dict[str, float]:
    """Spacings and node margin of one lattice: ``(sp, hz) x scale``, the vertical ones capped by the box's height.

    ``scale`` follows the box's horizontal size, so on a long real mission (200 km, a few hundred metres
    of relief) ``hz x scale`` and the default node margin (half the horizontal spacing) exceed the
    whole box's height and no node is free (QA: 200 km without a band found no corridor under an open
    sky). The vertical spacing keeps :data:`MIN_LEVELS` levels and the margin at most half of it; on the
    presets and generated worlds neither cap binds.
    """
    height = float(np.ptp(np.asarray(scenario.bounds, dtype=float)[2]))
    z_spacing = min(hz * scale, height / MIN_LEVELS)
    margin = 0.5 * sp * scale  # lattice_routes' default
    if z_spacing < hz * scale:  # capped: the nodes keep at most half a level from the floor
        margin = min(margin, 0.5 * z_spacing)
    return {"spacing": sp * scale, "z_spacing": z_spacing, "margin": margin}


@dataclass
class Corridor:
    """One route from start to goal.

    Attributes
    ----------
    path
        The tightened polyline ``(m, 3)``.
    lattice_length, shortcut_length, length
        Length of the lattice path, of its shortcut and of the tightened polyline.
    route
        Index of the lattice route (0 = shortest on the lattice; the last one is the direct ground
        track, over everything).
    """

    path: FloatArray
    lattice_length: float
    shortcut_length: float
    length: float
    route: int
    info: dict[str, Any] = field(default_factory=dict)


def _signature(path: FloatArray, n: int = 24) -> FloatArray:
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, path[:, j]) for j in range(3)])


def find_corridors(scenario: Any, *, scale: float = 1.0, n_routes: int = 3, keep: float = 0.03,
                   max_corridors: int = 2, margin: float = 0.05,
                   threat_margin: float | None = None,
                   normal_margin: float = 0.0) -> tuple[list[Corridor], dict[str, Any]]:
    """The best few distinct corridors from start to goal, shortest first.

    Parameters
    ----------
    scenario
        The scenario.
    scale
        Its length scale (1 for the 100 x 100 presets).
    n_routes
        Lattice routes asked for.
    keep
        Routes longer than ``(1 + keep)`` times the best after the coarse tightening are dropped.
    max_corridors
        Largest number of corridors returned.
    margin
        Height kept above the floor by the tightened polylines.
    threat_margin
        Distance they keep from threat cylinders (default ``margin``).
    normal_margin
        Distance they keep from the terrain along its normal (see :func:`~.band.tighten`).

    Returns
    -------
    corridors : list of Corridor
        Empty when the lattice finds no route at its finest spacing.
    info : dict
        ``lattice_spacing``, per-stage times (``lattice_s``, ``shortcut_s``, ``tighten_s``), the
        routes found and every route's shortcut polyline (``shortcuts``).
    """
    info: dict[str, Any] = {}
    t0 = time.perf_counter()
    routes: list[FloatArray] = []
    for sp, hz in LATTICES:
        routes += lattice_routes(scenario, n_routes=n_routes, **_lattice_kw(scenario, sp, hz, scale))
    info["lattice"] = [list(LATTICES)]
    for sp, hz in (FALLBACK_LATTICE, FINEST_LATTICE):
        if routes:
            break
        routes = lattice_routes(scenario, n_routes=n_routes, **_lattice_kw(scenario, sp, hz, scale))
        info["lattice"].append((sp, hz))
    info["lattice_s"] = time.perf_counter() - t0
    info["n_routes"] = len(routes)
    t1 = time.perf_counter()
    cut = [shortcut(scenario, r) for r in routes]
    if routes:  # one more start, as the reference does: straight over everything along the direct ground track
        S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
        over_len, over = track_profile_path(scenario, np.vstack([S[:2], G[:2]]), step=scale, lift=margin)
        if np.isfinite(over_len):
            routes.append(over)
            cut.append(over)
    info["shortcut_s"] = time.perf_counter() - t1
    t2 = time.perf_counter()
    coarse: list[tuple[float, int, FloatArray]] = []
    seen: list[FloatArray] = []
    for k, c in enumerate(cut):
        sig = _signature(c)
        if any(np.max(np.linalg.norm(sig - o, axis=1)) < 1.0 * scale for o in seen):
            continue  # the same shortcut route from another lattice
        seen.append(sig)
        P, _ = tighten(scenario, c, margin=margin, levels=(4.0,), iterations=60, scale=scale,
                       threat_margin=threat_margin, normal_margin=normal_margin, check_spacing=None)
        coarse.append((polyline_length(P), k, P))
    coarse.sort(key=lambda r: r[0])
    chosen: list[tuple[float, int, FloatArray]] = []
    sigs: list[FloatArray] = []
    for length, k, P in coarse:
        if chosen and length > (1 + keep) * chosen[0][0]:
            continue
        sig = _signature(P)
        if any(np.max(np.linalg.norm(sig - o, axis=1)) < 1.0 * scale for o in sigs):
            continue  # the same route as a better one
        chosen.append((length, k, P))
        sigs.append(sig)
        if len(chosen) >= max_corridors:
            break
    out: list[Corridor] = []
    for _, k, P in chosen:
        fine, tinfo = tighten(scenario, P, margin=margin, levels=(2.0,), iterations=100, scale=scale,
                              threat_margin=threat_margin, normal_margin=normal_margin)
        out.append(Corridor(path=fine, lattice_length=polyline_length(routes[k]),
                            shortcut_length=polyline_length(cut[k]), length=polyline_length(fine), route=k,
                            info={"tighten_steps": tinfo["steps"], "inserted": tinfo["inserted"], "shortcut": cut[k],
                                  **({"unrepaired": tinfo["unrepaired"]} if "unrepaired" in tinfo else {})}))
    out.sort(key=lambda c: c.length)
    info["tighten_s"] = time.perf_counter() - t2
    info["shortcuts"] = cut  # every route's shortcut polyline (valid: the continuous segment check)
    info["routes"] = [{"route": k, "lattice_length": polyline_length(routes[k]),
                       "shortcut_length": polyline_length(cut[k]), "coarse_length": L} for L, k, _ in coarse]
    return out, info
