"""The feasible near-optimal path ``UB`` of SPEC §9.5: lattice, shortcut, ground-track refinement.

1. A 3-D lattice over the box; nodes at least a margin above the floor (terrain + clearance, threat
   cylinders as obstacles); 26-neighbour edges checked at their midpoints; ``S`` and ``G`` joined to
   the free nodes near them by certified segments. Dijkstra (scipy.sparse.csgraph) from ``S`` and
   from ``G`` gives, for every node, the shortest lattice path through it; the local minima of that
   length over the nodes near three cuts across ``SG`` (at 1/4, 1/2, 3/4) are distinct routes (over,
   left, right of the obstacles). :func:`pcaoa.uav.planners.reference.compute_reference` adds the straight
   ground track ("over everything") as one more start.
2. Each route is shortcut greedily with continuous-safe segment checks.
3. For a fixed ground track, the shortest path above the floor is the upper convex hull of the
   floor profile (:func:`~pcaoa.uav.planners.reference.hull.track_profile_path`); the track's vertices
   are optimised (scipy Nelder-Mead, then more vertices), and the best route is kept.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ...safety.validity import validity_of
from .hull import track_profile_path

if TYPE_CHECKING:
    from ...scenario import Scenario

__all__ = ["lattice_routes", "shortcut", "refine_track"]

FloatArray = NDArray[np.float64]

_OFFSETS = np.array([(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
                     if (dx, dy, dz) > (0, 0, 0)], dtype=int)


def _axis(lo: float, hi: float, h: float) -> FloatArray:
    n = max(2, int(round((hi - lo) / h)) + 1)
    return np.linspace(lo, hi, n)


def _signature(xy: FloatArray, n: int = 32) -> FloatArray:
    """The ground track resampled at ``n`` points evenly spaced in arc length (to compare routes)."""
    seg = np.hypot(*np.diff(xy, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, xy[:, 0]), np.interp(t, s, xy[:, 1])])


def lattice_routes(scenario: Scenario, *, spacing: float = 2.0, z_spacing: float | None = None,
                   margin: float | None = None,
                   n_routes: int = 4, cuts: tuple[float, ...] = (0.5, 0.25, 0.75)) -> list[FloatArray]:
    """Shortest lattice paths of distinct routes from ``S`` to ``G`` (best first).

    Parameters
    ----------
    scenario
        Duck-typed scenario.
    spacing, z_spacing
        Lattice spacing horizontally and vertically (default vertical: the horizontal spacing, but
        at most a 25th of the box height).
    margin
        Required node height above the floor (default ``spacing / 2``).
    n_routes
        Maximum number of routes returned.
    cuts
        Positions (fractions of ``SG``) of the cuts across which distinct routes are sought: at each,
        the local minima over the lateral coordinate of the shortest lattice path through a node;
        routes whose ground tracks stay within three lattice steps of an earlier one are dropped.

    Returns
    -------
    list of ndarray
        Polylines ``(m, 3)`` from ``S`` to ``G``; empty if ``G`` is unreachable on the lattice.
    """
    from scipy.sparse.csgraph import dijkstra

    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    coords, graph = _lattice_graph(scenario, spacing=spacing, z_spacing=z_spacing, margin=margin)
    s_id, g_id = coords.shape[0] - 2, coords.shape[0] - 1
    dist, pred = dijkstra(graph, directed=False, indices=[s_id, g_id], return_predecessors=True)
    if not np.isfinite(dist[0, g_id]):
        return []

    def chain(src: int, node: int) -> list[int]:
        out = [node]
        while out[-1] != (s_id if src == 0 else g_id):
            out.append(int(pred[src, out[-1]]))
        return out

    total = dist[0] + dist[1]
    if np.hypot(*(G[:2] - S[:2])) < 1e-9:
        return [coords[chain(0, g_id)[::-1]]]
    found = _cut_minima(coords, total, S, G, spacing=spacing, n_routes=n_routes, cuts=cuts)
    routes: list[FloatArray] = []
    signatures: list[FloatArray] = []
    for _, node in found:
        if len(routes) >= n_routes:
            break
        path = coords[chain(0, node)[::-1] + chain(1, node)[1:]]
        sig = _signature(path[:, :2])
        if any(np.max(np.hypot(*(sig - o).T)) < 3 * spacing for o in signatures):
            continue  # the same route seen from another cut
        routes.append(path)
        signatures.append(sig)
    if not routes:
        routes.append(coords[chain(0, g_id)[::-1]])
    return routes


def _lattice_graph(scenario: Scenario, *, spacing: float, z_spacing: float | None,
                   margin: float | None) -> tuple[FloatArray, object]:
    """The lattice of :func:`lattice_routes` as a sparse graph.

    Returns the node coordinates ``(n + 2, 3)`` (lattice nodes, then ``S``, then ``G``) and the CSR
    matrix of edge lengths between free nodes, with ``S`` and ``G`` joined to their certified
    neighbours (and to each other when the straight segment is safe).
    """
    from scipy.sparse import coo_matrix

    b = np.asarray(scenario.bounds, dtype=float)
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    # vertical spacing: the horizontal one, but at least 25 levels over the box height
    hz = min(spacing, (b[2, 1] - b[2, 0]) / 25.0) if z_spacing is None else z_spacing
    m = 0.5 * spacing if margin is None else margin
    xs, ys, zs = _axis(b[0, 0], b[0, 1], spacing), _axis(b[1, 0], b[1, 1], spacing), _axis(b[2, 0], b[2, 1], hz)
    nx, ny, nz = xs.size, ys.size, zs.size
    xh = np.linspace(xs[0], xs[-1], 2 * nx - 1)
    yh = np.linspace(ys[0], ys[-1], 2 * ny - 1)
    fh = validity_of(scenario).floor(xh[:, None], yh[None, :], threat_pad=0.5 * spacing)  # half-grid floor
    f = fh[::2, ::2]
    free = zs[None, None, :] >= f[:, :, None] + m
    ids = np.arange(nx * ny * nz).reshape(nx, ny, nz)
    rows, cols, wts = [], [], []
    steps = np.array([xs[1] - xs[0], ys[1] - ys[0], zs[1] - zs[0]])
    for dx, dy, dz in _OFFSETS:
        sl_a = tuple(slice(max(0, -d), n - max(0, d)) for d, n in zip((dx, dy, dz), (nx, ny, nz), strict=True))
        sl_b = tuple(slice(max(0, d), n - max(0, -d)) for d, n in zip((dx, dy, dz), (nx, ny, nz), strict=True))
        ok = free[sl_a] & free[sl_b]
        ia = np.arange(nx)[sl_a[0]]
        ja = np.arange(ny)[sl_a[1]]
        ka = np.arange(nz)[sl_a[2]]
        fm = fh[(2 * ia + dx)[:, None], (2 * ja + dy)[None, :]]
        zm = zs[ka] + 0.5 * dz * steps[2]
        ok &= zm[None, None, :] >= fm[:, :, None] + 0.5 * m
        rows.append(ids[sl_a][ok])
        cols.append(ids[sl_b][ok])
        wts.append(np.full(int(ok.sum()), float(np.linalg.norm(steps * (dx, dy, dz)))))
    n_nodes = nx * ny * nz
    coords = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1).reshape(-1, 3)
    _join_endpoints(scenario, coords, free.ravel(), spacing, rows, cols, wts)
    r, c, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(wts)
    graph = coo_matrix((w, (r, c)), shape=(n_nodes + 2, n_nodes + 2)).tocsr()
    return np.vstack([coords, S, G]), graph


def _join_endpoints(scenario: Scenario, coords: FloatArray, free_flat: NDArray[np.bool_], spacing: float,
                    rows: list, cols: list, wts: list) -> None:
    """Append the edges from ``S`` (id ``n``) and ``G`` (id ``n + 1``) to the free nodes they see safely.

    The neighbourhood grows (1.8, 3, 5 lattice steps) until it holds a certified segment; ``S`` and
    ``G`` are joined directly when the straight segment is safe.
    """
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    n_nodes = coords.shape[0]
    s_id, g_id = n_nodes, n_nodes + 1
    for pt, pid in ((S, s_id), (G, g_id)):
        for radius in (1.8, 3.0, 5.0):
            near = np.flatnonzero(free_flat & (np.linalg.norm(coords - pt, axis=1) <= radius * spacing))
            if near.size:
                okn = validity_of(scenario).segments_ok(np.repeat(pt[None], near.size, 0), coords[near])
                near = near[okn]
            if near.size:
                break
        rows.append(np.full(near.size, pid))
        cols.append(near)
        wts.append(np.linalg.norm(coords[near] - pt, axis=1))
    if validity_of(scenario).segments_ok(S[None], G[None])[0]:
        rows.append(np.array([s_id]))
        cols.append(np.array([g_id]))
        wts.append(np.array([float(np.linalg.norm(G - S))]))


def _cut_minima(coords: FloatArray, total: FloatArray, S: FloatArray, G: FloatArray, *, spacing: float,
                n_routes: int, cuts: tuple[float, ...]) -> list[tuple[float, int]]:
    """Route candidates ``(length, node)``, shortest first: local minima across cuts of ``SG``.

    At each cut (a fraction of ``SG``), the nodes within 0.75 steps of the cut line are binned by
    their lateral coordinate; the shortest path through each bin gives a profile whose local minima,
    at least 5 steps apart, are the candidates.
    """
    d = G[:2] - S[:2]
    u = d / np.hypot(*d)
    perp = np.array([-u[1], u[0]])
    found: list[tuple[float, int]] = []
    for frac in cuts:
        centre = S[:2] + frac * d
        along = (coords[:, :2] - centre) @ u
        lateral = (coords[:, :2] - centre) @ perp
        band = np.flatnonzero((np.abs(along) <= 0.75 * spacing) & np.isfinite(total))
        if band.size == 0:
            continue
        bins = np.floor(lateral[band] / spacing).astype(int)
        order = np.lexsort((total[band], bins))
        first = np.concatenate([[True], np.diff(bins[order]) != 0])
        best_nodes = band[order[first]]
        prof = total[best_nodes]
        # local minima of the best length over the lateral coordinate, separated by >= 5 bins
        picks: list[int] = []
        for k in np.argsort(prof):
            if len(picks) >= n_routes:
                break
            lat = lateral[best_nodes[k]]
            if all(abs(lat - lateral[p]) > 5 * spacing for p in picks):
                lo_k, hi_k = max(0, k - 1), min(prof.size - 1, k + 1)
                if prof[k] <= prof[lo_k] and prof[k] <= prof[hi_k]:
                    picks.append(int(best_nodes[k]))
        found.extend((float(total[n]), n) for n in picks)
    found.sort()
    return found


def shortcut(scenario: Scenario, path: FloatArray, *, margin: float = 0.0, batch: int = 16) -> FloatArray:
    """Greedy shortcutting: from each kept vertex jump to the farthest vertex it sees safely.

    The candidates of each jump are tested from the far end in batches of ``batch``, stopping at
    the first batch with a visible vertex (it holds the farthest one, so the result is that of
    testing them all): a segment proven safe costs a full proof, one that hits the terrain is
    rejected at its first bad sample, so this proves few segments.
    """
    path = np.asarray(path, dtype=float)
    out = [path[0]]
    i, n = 0, len(path)
    while i < n - 1:
        j = i + 1
        for hi in range(n, i + 1, -batch):
            cand = np.arange(max(i + 1, hi - batch), hi)
            ok = validity_of(scenario).segments_ok(np.repeat(path[i][None], cand.size, 0), path[cand],
                                                   margin=margin)
            if np.any(ok):
                j = int(cand[ok].max())
                break
        out.append(path[j])
        i = j
    return np.asarray(out)


def _track_length(scenario: Scenario, inner: FloatArray, step: float) -> float:
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    track = np.vstack([S[:2], inner.reshape(-1, 2), G[:2]])
    return min(track_profile_path(scenario, track, step=step)[0], 1e300)  # finite for Nelder-Mead


def refine_track(scenario: Scenario, inner_xy: FloatArray, *, step: float = 0.25, max_vertices: int = 12,
                 maxfev: int = 3000) -> tuple[float, FloatArray]:
    """Optimise the interior ground-track vertices of a route for the hull length.

    Nelder-Mead (bounded by the box) on the vertex coordinates; then every track piece is split at
    its midpoint and the search is repeated while the number of vertices stays ``<= max_vertices``
    and the length improves.

    Returns
    -------
    length : float
        Hull length at floor sampling ``step``.
    inner_xy : ndarray, shape (k, 2)
    """
    from scipy.optimize import minimize as sp_minimize

    b = np.asarray(scenario.bounds, dtype=float)
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    inner = np.asarray(inner_xy, dtype=float).reshape(-1, 2)
    if inner.shape[0] == 0:
        inner = (0.5 * (S[:2] + G[:2]))[None]
    best_len = _track_length(scenario, inner, step)
    if best_len >= 1e300:
        best_len = math.inf
    while True:
        k = inner.shape[0]
        bounds = [(b[0, 0], b[0, 1]), (b[1, 0], b[1, 1])] * k
        res = sp_minimize(lambda x: _track_length(scenario, x, step), inner.ravel(), method="Nelder-Mead",
                          bounds=bounds, options={"maxfev": maxfev, "xatol": 1e-4, "fatol": 1e-7, "adaptive": True})
        if res.fun < best_len and res.fun < 1e300:
            best_len, inner = float(res.fun), np.asarray(res.x).reshape(-1, 2)
        if 2 * k + 1 > max_vertices:
            break
        track = np.vstack([S[:2], inner, G[:2]])
        mids = 0.5 * (track[:-1] + track[1:])
        new = np.empty((2 * k + 1, 2))
        new[0::2] = mids
        new[1::2] = inner
        prev = best_len
        inner = new
        best_len = _track_length(scenario, inner, step)
        if not prev < 1e300:
            break
    return (best_len if best_len < 1e300 else math.inf), inner
