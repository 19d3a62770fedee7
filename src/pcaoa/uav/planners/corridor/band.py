"""Corridor tightening: an elastic band pulled taut over the floor (coarse to fine).

A corridor polyline from the lattice is only as good as the lattice: its vertices sit on
grid nodes. This pulls it taut in continuous space, keeping its route (homotopy class):
the polyline is resampled at spacing ``h``; every interior vertex moves halfway toward the
midpoint of its two neighbours (a Jacobi step of the discrete Laplacian, which shortens
the polyline), then is projected back onto the allowed set, ``z >= T(x, y) + clearance +
margin`` by Newton steps along the gradient of ``z - T(x, y)`` (so a vertex on a steep
flank moves sideways, one on a ridge moves up), outside every threat cylinder (pushed to
the nearer of its rim or its top) and inside the box. The spacing is halved level by level
(a diffusion over ``N`` vertices needs ~``N²`` steps; each level starts near its optimum).
The result touches the floor (plus ``margin``) where the shortest path does and is straight
in between, to within the spacing.

The vertices are feasible (Newton steps, then a vertical lift for those the box kept low);
the pieces between them may cut the floor by the terrain's curvature times ``h² / 8``
(metres at ``h = 4`` on a steep peak), so at the end every piece is sampled and the deepest
sample of each piece that cuts the floor or a threat becomes a vertex, projected, and the
polyline is relaxed again (:func:`_repair_segments`). The spline fit that follows is checked
and lifted on its own (:mod:`pcaoa.uav.planners.corridor.fit`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...safety.threats import threat_index_of
from ...safety.validity import validity_of

__all__ = ["tighten", "resample_arclength", "polyline_length", "ZONE_ROUNDING"]

#: extra distance (times the scale) the band keeps from a no-fly zone: the taut string then turns round a
#: zone's corner on an arc of about this radius (as round a threat), which the spline fit can follow
ZONE_ROUNDING = 1.0

FloatArray = NDArray[np.float64]

#: rounds of pushing points out of the threat cylinders in :func:`_project` (one round sufficed for
#: cylinders apart; a wall of overlapping ones pushed points from one into its neighbour)
THREAT_PASSES = 4


def polyline_length(path: FloatArray) -> float:
    """Sum of the segment lengths of ``(m, 3)`` points (Eq. 3)."""
    return float(np.linalg.norm(np.diff(np.asarray(path, dtype=float), axis=0), axis=1).sum())


def resample_arclength(path: FloatArray, h: float) -> FloatArray:
    """The polyline resampled at equal arc spacing ``<= h`` (end points kept)."""
    P = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0:
        return P[[0, -1]].copy()
    n = max(2, int(np.ceil(s[-1] / h)) + 1)
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, P[:, j]) for j in range(3)])


def _height_grad(terrain: Any, x: FloatArray, y: FloatArray, eps: float
                 ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Terrain height and gradient: analytic when the terrain has it, else central differences."""
    fn = getattr(terrain, "height_and_gradient", None)
    if callable(fn):
        return fn(x, y)  # type: ignore[no-any-return]
    h = np.asarray(terrain.height(x, y), dtype=float)
    tx = (terrain.height(x + eps, y) - terrain.height(x - eps, y)) / (2 * eps)
    ty = (terrain.height(x, y + eps) - terrain.height(x, y - eps)) / (2 * eps)
    return h, np.asarray(tx, dtype=float), np.asarray(ty, dtype=float)


def _project(scenario: Any, Q: FloatArray, margin: float, thr: FloatArray, lo: FloatArray, hi: FloatArray,
             eps: float, newton: int = 2, threat_margin: float | None = None,
             normal_margin: float = 0.0, threat_passes: int = 1) -> FloatArray:
    """Move points ``Q`` (k, 3) onto the allowed set (in place, returned).

    ``newton`` Newton steps along the gradient of ``z - T``, then the points still low are
    lifted straight up to ``margin`` above ``terrain + clearance`` (without the normal margin,
    which is room for a sideways error the box face there rules out): the box can undo a
    Newton step (on a flank rising toward a box face its sideways part is clipped away and
    the point stays under the terrain), a vertical lift always reaches the floor (up to the
    box top).

    A point must be ``margin + normal_margin · sqrt(1 + |∇T|²)`` above ``terrain + clearance``:
    ``normal_margin`` is (to first order) a distance from the terrain along its normal, so a
    curve that strays that far from the point in any direction stays above the terrain.
    """
    terrain = scenario.terrain
    need = float(scenario.clearance) + margin
    idx = np.arange(Q.shape[0])
    for it in range(newton + 1):
        h, tx, ty = _height_grad(terrain, Q[idx, 0], Q[idx, 1], eps)
        g = Q[idx, 2] - h - need
        if normal_margin > 0:
            g = g - normal_margin * np.sqrt(1.0 + tx * tx + ty * ty)
        low = g < 0
        if not np.any(low):
            break
        if it == newton:  # the steps ran out (the box may have clipped them): straight up onto the floor
            sel = idx[low]
            Q[sel, 2] = np.minimum(np.maximum(Q[sel, 2], h[low] + need), hi[2])
            break
        idx, g, tx, ty = idx[low], g[low], tx[low], ty[low]
        step = -g / (1.0 + tx * tx + ty * ty)  # Newton step on g(p) = z - T(x, y) - need along grad g
        Q[idx, 0] -= step * tx
        Q[idx, 1] -= step * ty
        Q[idx, 2] += step
        np.clip(Q, lo, hi, out=Q)
    margin = margin if threat_margin is None else threat_margin
    for _ in range(threat_passes):  # overlapping cylinders: a point pushed out of one may land in the next
        moved = False
        for cx, cy, r, top in thr:
            dx, dy = Q[:, 0] - cx, Q[:, 1] - cy
            rho = np.hypot(dx, dy)
            inside = (rho < r + margin) & (Q[:, 2] < top + margin)
            if not np.any(inside):
                continue
            moved = True
            out_h = r + margin - rho[inside]
            out_v = top + margin - Q[inside, 2]
            up = (out_v < out_h) & (top + margin <= hi[2])
            idx = np.flatnonzero(inside)
            Q[idx[up], 2] = top + margin
            side = idx[~up]
            safe = np.maximum(rho[side], 1e-12)
            scale = (r + margin) / safe
            Q[side, 0] = cx + dx[side] * scale
            Q[side, 1] = cy + dy[side] * scale
        if not moved or len(thr) < 2:
            break
    for c in _obstacles(scenario):  # other constraints that push points out (no-fly zones), as the threats
        c.project(Q, margin + ZONE_ROUNDING * validity_of(scenario).scale, hi[2])
    np.clip(Q, lo, hi, out=Q)
    return Q


def _obstacles(scenario: Any) -> list[Any]:
    """The scenario's constraints with a ``project`` rule (uav/safety: the no-fly zones)."""
    return [c for c in validity_of(scenario).constraints if hasattr(c, "project")]


def tighten(scenario: Any, path: FloatArray, *, margin: float = 0.05, levels: tuple[float, ...] = (4.0, 2.0),
            iterations: int = 150, tol: float = 1e-4, scale: float = 1.0, momentum: float = 0.85,
            threat_margin: float | None = None, normal_margin: float = 0.0,
            check_spacing: float | None = 0.25, repair_rounds: int = 1,
            repair_iterations: int = 25) -> tuple[FloatArray, dict[str, Any]]:
    """Pull a corridor polyline taut above the floor, keeping its route.

    Parameters
    ----------
    scenario
        The scenario (terrain, clearance, box, threats).
    path
        ``(m, 3)`` polyline from start to goal (e.g. a shortcut lattice route).
    margin
        Extra height kept above ``terrain + clearance`` at the vertices.
    levels
        Vertex spacings, coarse to fine (times ``scale``).
    iterations
        Largest number of relaxation steps per level.
    tol
        A level ends when no vertex moves more than ``tol * scale`` in a step.
    scale
        Length scale of the scenario (1 for the 100 x 100 presets).
    momentum
        Heavy-ball factor: each step adds this fraction of the previous step (a plain Jacobi
        relaxation over ``N`` vertices needs ``~N²`` steps, with momentum ``~N``).
    threat_margin
        Distance kept from the threat cylinders (default ``margin``): room for the spline fit,
        which a vertical lift cannot give when the path passes beside a cylinder.
    normal_margin
        Distance kept from the terrain along its normal (on a steep flank the vertical margin
        grows as ``sqrt(1 + |∇T|²)``): room for the spline fit's sideways error.
    check_spacing
        Spacing (times ``scale``) at which the pieces between the vertices are checked at the
        end; a piece that cuts the floor or a threat gets a vertex at its deepest sample,
        projected onto the allowed set (:func:`_repair_segments`). ``None``: no check (the
        polyline is then only valid at its vertices, e.g. a coarse pass whose length ranks
        the routes and which a finer pass tightens again).
    repair_rounds, repair_iterations
        Rounds of (insert such vertices, ``repair_iterations`` relaxation steps without
        resampling) before the final check, so that the inserted vertices are pulled taut too.

    Returns
    -------
    path : ndarray (k, 3)
        The tightened polyline (its vertices inside the allowed set).
    info : dict
        ``length_in``, ``length``, the relaxation steps per level (``steps``), the vertices
        the final check inserted (``inserted``) and, when it inserted any, the polyline
        before (``unrepaired``: shorter, valid at its vertices only).
    """
    P = np.asarray(path, dtype=float)
    b = np.asarray(scenario.bounds, dtype=float)
    lo, hi = b[:, 0].copy(), b[:, 1].copy()
    thr = threat_index_of(scenario).array
    eps = 1e-4 * scale
    steps: list[int] = []
    length0 = polyline_length(P)
    walls = _overlapping(thr, margin if threat_margin is None else threat_margin)
    project = dict(threat_margin=threat_margin, normal_margin=normal_margin,
                   threat_passes=THREAT_PASSES if walls else 1)

    def relax(P: FloatArray, n_iter: int, spread: float | None) -> tuple[FloatArray, int]:
        """Heavy-ball Jacobi steps toward the neighbours' midpoints, projected (``spread``: resample)."""
        n_done = 0
        velocity = np.zeros((P.shape[0] - 2, 3))
        for it in range(n_iter):
            inner = P[1:-1]
            old = inner.copy()
            inner += 0.5 * (0.5 * (P[:-2] + P[2:]) - inner) + momentum * velocity  # toward the neighbours' midpoint
            _project(scenario, inner, margin, thr, lo, hi, eps, **project)
            if walls:  # a vertex pushed across a wall of overlapping cylinders would change the route: kept back
                jumped = _crosses_threat(old, inner, thr)
                inner[jumped] = old[jumped]
            velocity = inner - old
            n_done = it + 1
            if float(np.max(np.abs(velocity))) < tol * scale:
                break
            if spread is not None and it % 40 == 39:  # keep the vertices evenly spread along the arc
                P = resample_arclength(P, spread)
                if P.shape[0] <= 2:
                    break
                velocity = np.zeros((P.shape[0] - 2, 3))
        return P, n_done

    for h in levels:
        P = resample_arclength(P, h * scale)
        if P.shape[0] <= 2:
            steps.append(0)
            continue
        P, n_done = relax(P, iterations, h * scale)
        steps.append(n_done)
    # the pieces between the vertices may cut a curved floor: vertices where they do, relaxed again
    if check_spacing is None:
        return P, {"length_in": length0, "length": polyline_length(P), "steps": steps, "inserted": 0}
    inserted, before, clean = 0, P, False
    for _ in range(repair_rounds):
        P, k = _repair_segments(scenario, P, margin, thr, lo, hi, eps, spacing=check_spacing * scale,
                                passes=2, **project)
        inserted += k
        if k == 0 or P.shape[0] <= 2:
            clean = True  # nothing cut (or nothing left to relax): the final check would find the same
            break
        P, n_done = relax(P, repair_iterations, None)
        steps.append(n_done)
    if not clean:
        P, k = _repair_segments(scenario, P, margin, thr, lo, hi, eps, spacing=check_spacing * scale, **project)
        inserted += k
    out: dict[str, Any] = {"length_in": length0, "length": polyline_length(P), "steps": steps, "inserted": inserted}
    if inserted:
        out["unrepaired"] = before
    return P, out


def _overlapping(thr: FloatArray, margin: float) -> bool:
    """Whether two threat cylinders' discs (widened by ``margin``) overlap: a wall the projection can cross."""
    if len(thr) < 2:
        return False
    c, r = thr[:, :2], thr[:, 2] + margin
    d = np.hypot(c[:, None, 0] - c[None, :, 0], c[:, None, 1] - c[None, :, 1])
    np.fill_diagonal(d, np.inf)
    return bool(np.any(d < r[:, None] + r[None, :]))


def _crosses_threat(a: FloatArray, b: FloatArray, thr: FloatArray) -> NDArray[np.bool_]:
    """Whether the move ``a[i] -> b[i]`` passes through the inside of a threat cylinder (below its top)."""
    d = b[:, :2] - a[:, :2]
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    out = np.zeros(a.shape[0], dtype=bool)
    for cx, cy, r, top in thr:
        w = np.array([cx, cy]) - a[:, :2]
        t = np.clip(np.einsum("ij,ij->i", w, d) / dd, 0.0, 1.0)
        near = a[:, :2] + t[:, None] * d
        z = a[:, 2] + t * (b[:, 2] - a[:, 2])
        out |= (np.hypot(near[:, 0] - cx, near[:, 1] - cy) < r) & (z < top)
    return out


def _repair_segments(scenario: Any, P: FloatArray, margin: float, thr: FloatArray, lo: FloatArray, hi: FloatArray,
                     eps: float, *, threat_margin: float | None, normal_margin: float, spacing: float,
                     passes: int = 8, threat_passes: int = 1) -> tuple[FloatArray, int]:
    """Insert vertices where a piece of the polyline cuts the floor or a threat (returns the count).

    The relaxation keeps only the vertices on the allowed set; between two of them a straight
    piece sags below a curved floor (by its curvature times ``h² / 8``, metres on a steep peak
    at ``h = 4``). Each piece is sampled at ``spacing``; in every piece with a sample under
    ``terrain + clearance`` (or inside a threat cylinder) the deepest sample becomes a vertex,
    projected onto the allowed set as the others are, until no piece cuts (or ``passes`` ran
    out). The route is unchanged and the polyline only grows where it was invalid.
    """
    terrain = scenario.terrain
    need = float(scenario.clearance)
    inserted = 0
    for _ in range(passes):
        seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
        n_in = np.maximum(1, np.ceil(seg / spacing).astype(int))  # samples per piece (start point excluded)
        owner = np.repeat(np.arange(seg.size), n_in)
        start = np.concatenate([[0], np.cumsum(n_in)[:-1]])
        t = (np.arange(owner.size) - start[owner] + 1) / n_in[owner]
        inner = t < 1.0  # the pieces' end points are vertices, already projected
        owner, t = owner[inner], t[inner]
        if owner.size == 0:
            break
        X = P[owner] + t[:, None] * (P[owner + 1] - P[owner])
        depth = (need - (X[:, 2] - np.asarray(terrain.height(X[:, 0], X[:, 1]), dtype=float)))
        for cx, cy, r, top in thr:
            pen = np.minimum(r - np.hypot(X[:, 0] - cx, X[:, 1] - cy), top - X[:, 2])
            depth = np.maximum(depth, pen)
        keep = 0.9 * ((margin if threat_margin is None else threat_margin)  # a chord may not cut a zone's corner
                      + ZONE_ROUNDING * validity_of(scenario).scale)
        for c in _obstacles(scenario):
            depth = np.maximum(depth, keep - c.margin(X, None))
        bad = depth > 0
        if not np.any(bad):
            break
        worst = np.full(seg.size, -np.inf)
        np.maximum.at(worst, owner[bad], depth[bad])
        pick = np.flatnonzero(bad & (depth == worst[owner]))
        pick = pick[np.unique(owner[pick], return_index=True)[1]]  # one sample per piece
        new = _project(scenario, X[pick].copy(), margin, thr, lo, hi, eps, threat_margin=threat_margin,
                       normal_margin=normal_margin, threat_passes=threat_passes)
        P = np.insert(P, owner[pick] + 1, new, axis=0)
        inserted += int(pick.size)
    return P, inserted
