"""A route within the climb / descent limits, for when no corridor's ground track has one (SPEC §9.8).

The corridors are searched without the climb limits: on steep terrain the shortest routes may
climb a flank too steep for the vehicle while another ground track (leaving the start away from
the hill, along the contour lines) would do. :func:`slope_route` searches a lattice whose edges
all keep the limits: nodes every ``spacing`` horizontally and ``z_spacing`` vertically that are
``margin`` above the floor (terrain + clearance, threat tops inside their discs) and, with a
band, below its ceiling; edges to the 16 horizontal neighbours of a node (the 8 adjacent ones
and the 8 a knight's move away) at any vertical step whose climb (or descent, in the direction
of travel) is within the limit, checked at three inner points against the floor and the
ceiling. Dijkstra's shortest path (directed: climbs and descents have their own limits) from the
start to the goal gives a ground track; :func:`pull_track` shortcuts its zigzag wherever the
shorter track still has a profile within the limits, and the planner re-profiles, fits and
proves it as any other corridor.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...safety.validity import validity_of
from ...vehicle import climb_limits

__all__ = ["slope_route", "pull_track"]

FloatArray = NDArray[np.float64]

#: horizontal neighbour offsets of a lattice node (adjacent and knight's moves), one of each opposite pair
_MOVES = ((1, 0), (0, 1), (1, 1), (1, -1), (2, 1), (1, 2), (2, -1), (1, -2))


def _ceiling(scenario: Any, x: FloatArray, y: FloatArray) -> FloatArray:
    top = np.full(np.broadcast(x, y).shape, float(np.asarray(scenario.bounds, dtype=float)[2, 1]))
    agl_max, alt_max = getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)
    if agl_max is not None:
        top = np.minimum(top, np.asarray(scenario.terrain.height(x, y), dtype=float) + float(agl_max))
    if alt_max is not None:
        top = np.minimum(top, float(alt_max))
    return top


def slope_route(scenario: Any, *, spacing: float, z_spacing: float, margin: float) -> FloatArray | None:
    """The shortest lattice path from start to goal whose every edge keeps the climb / descent limits.

    Parameters
    ----------
    scenario
        The scenario (its ``vehicle`` or ``limits`` set the climb and descent angles).
    spacing, z_spacing
        Horizontal and vertical lattice spacing.
    margin
        Height kept above the floor and below the band's ceiling by the nodes and the edges.

    Returns
    -------
    ndarray (m, 3) or None
        The route (start, lattice nodes, goal), ``None`` when the lattice has none.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    up, down = climb_limits(scenario)
    tu = math.tan(math.radians(up)) if up is not None and up < 90 else math.inf
    td = math.tan(math.radians(down)) if down is not None and down < 90 else math.inf
    b = np.asarray(scenario.bounds, dtype=float)
    v = validity_of(scenario)
    xs = np.linspace(b[0, 0], b[0, 1], max(2, int(round((b[0, 1] - b[0, 0]) / spacing)) + 1))
    ys = np.linspace(b[1, 0], b[1, 1], max(2, int(round((b[1, 1] - b[1, 0]) / spacing)) + 1))
    zs = np.linspace(b[2, 0], b[2, 1], max(2, int(round((b[2, 1] - b[2, 0]) / z_spacing)) + 1))
    hx, hy, hz = xs[1] - xs[0], ys[1] - ys[0], zs[1] - zs[0]
    nx, ny, nz = xs.size, ys.size, zs.size
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    low = v.floor(X, Y, threat_pad=0.5 * spacing) + margin
    high = _ceiling(scenario, X, Y) - margin
    free = (zs[None, None, :] >= low[:, :, None]) & (zs[None, None, :] <= high[:, :, None])
    ids = np.arange(nx * ny * nz).reshape(nx, ny, nz)
    rows, cols, wts = [], [], []
    for mx, my in _MOVES:
        for sx, sy in ((mx, my), (-mx, -my)):
            ia = np.arange(max(0, -sx), nx - max(0, sx))
            ja = np.arange(max(0, -sy), ny - max(0, sy))
            L = math.hypot(sx * hx, sy * hy)
            kmax = int(math.floor(min(tu, 1e6) * L / hz)) if math.isfinite(tu) else nz
            kmin = -int(math.floor(min(td, 1e6) * L / hz)) if math.isfinite(td) else -nz
            # floor and ceiling at three inner points of the move (the same for every height)
            fr = (0.25, 0.5, 0.75)
            xm = [np.broadcast_to(xs[ia][:, None] + f * sx * hx, (ia.size, ja.size)) for f in fr]
            ym = [np.broadcast_to(ys[ja][None, :] + f * sy * hy, (ia.size, ja.size)) for f in fr]
            lows = [v.floor(a, c, threat_pad=0.25 * spacing) + 0.5 * margin for a, c in zip(xm, ym, strict=True)]
            highs = [_ceiling(scenario, a, c) - 0.5 * margin for a, c in zip(xm, ym, strict=True)]
            for k in range(max(kmin, -(nz - 1)), min(kmax, nz - 1) + 1):
                ka = np.arange(max(0, -k), nz - max(0, k))
                ok = free[np.ix_(ia, ja, ka)] & free[np.ix_(ia + sx, ja + sy, ka + k)]
                for f, lo_f, hi_f in zip(fr, lows, highs, strict=True):
                    zf = zs[ka] + f * k * hz
                    ok &= (zf[None, None, :] >= lo_f[:, :, None]) & (zf[None, None, :] <= hi_f[:, :, None])
                rows.append(ids[np.ix_(ia, ja, ka)][ok])
                cols.append(ids[np.ix_(ia + sx, ja + sy, ka + k)][ok])
                wts.append(np.full(int(ok.sum()), math.hypot(L, k * hz)))
    n_nodes = nx * ny * nz
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    coords = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1).reshape(-1, 3)
    flat = free.ravel()
    for pt, pid, outgoing in ((S, n_nodes, True), (G, n_nodes + 1, False)):
        near = np.flatnonzero(flat & (np.hypot(coords[:, 0] - pt[0], coords[:, 1] - pt[1]) <= 1.5 * spacing))
        d = coords[near] - pt if outgoing else pt - coords[near]  # in the direction of travel
        h = np.hypot(d[:, 0], d[:, 1])
        keep = (d[:, 2] <= tu * h) & (-d[:, 2] <= td * h)
        near = near[keep]
        if near.size:
            seg_a = np.repeat(pt[None], near.size, 0)
            near = near[v.segments_ok(seg_a, coords[near])]
        rows.append(np.full(near.size, pid) if outgoing else near)
        cols.append(near if outgoing else np.full(near.size, pid))
        wts.append(np.linalg.norm(coords[near] - pt, axis=1))
    r, c, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(wts)
    graph = coo_matrix((w, (r, c)), shape=(n_nodes + 2, n_nodes + 2)).tocsr()
    dist, pred = dijkstra(graph, directed=True, indices=n_nodes, return_predecessors=True)
    if not np.isfinite(dist[n_nodes + 1]):
        return None
    chain = [n_nodes + 1]
    while chain[-1] != n_nodes:
        chain.append(int(pred[chain[-1]]))
    all_coords = np.vstack([coords, S, G])
    return all_coords[chain[::-1]]


def pull_track(scenario: Any, route: FloatArray, *, margin: float) -> FloatArray:
    """The lattice route's ground track with its vertices dropped wherever a profile within the limits remains.

    Greedy shortcuts from the start: from each kept vertex, the farthest later vertex whose
    direct ground segment leaves the whole track with a slope-limited profile over the floor and
    the threats, under the ceiling (:func:`pcaoa.uav.planners.band_path.band_profile` with ``margin``).
    """
    from ....errors import ParameterError
    from ..band_path import band_profile

    slopes = climb_limits(scenario)
    P = np.asarray(route, dtype=float)

    def ok(track: FloatArray) -> bool:
        try:
            band_profile(scenario, track, margin=margin, slopes=slopes, threats=True)
        except ParameterError:
            return False
        return True

    keep = [0]
    i = 0
    while i < P.shape[0] - 1:
        for j in range(P.shape[0] - 1, i, -1):
            if j == i + 1 or ok(np.vstack([P[keep], P[j:]])):
                keep.append(j)
                i = j
                break
    return P[keep]
