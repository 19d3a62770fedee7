"""The chain-of-planes lower bound: many ordered cut planes at once (SPEC §9.5, beyond one or two).

Let ``P_1, ..., P_k`` be vertical planes such that each separates ``S`` from ``G`` and, inside the
box, ``P_{i+1}`` lies strictly on ``G``'s side of ``P_i``. A path from ``S`` to ``G`` first reaches
``P_1`` at some point ``p_1``; it cannot reach ``P_2`` before crossing ``P_1``, so it first reaches
``P_2`` later, at ``p_2``, and so on. The points are feasible (the path is), hence

    L >= min over feasible p_i in P_i of |S p_1| + |p_1 p_2| + ... + |p_k G|.

With one plane this is the cut bound of :mod:`.bound`, with two its pair bound; adding a plane
never lowers the minimum (by the triangle inequality). The planes that matter are those that force
a detour (across a ridge, between threats), so :func:`grow_chain` inserts, one at a time, the
candidate plane that raises the chain's estimated minimum most.

The minimum is bracketed by dynamic programming over *states*: a state is a piece of a plane's
ground line (half-width ``w``) times an altitude interval (half-height ``h``), above a rigorous
lower bound of the floor over the piece. The distance between two states is bounded below
component by component (:func:`_edge_lb`), so the shortest chain of states is a lower bound of
the chain minimum; chains through representative feasible points give an upper value. States
whose best chain through them (forward + backward lower bounds) exceeds the upper value cannot
hold the minimum and are dropped, as are states too far from ``S`` and ``G`` for any chain
shorter than it; the rest are split in two, along the ground line and in altitude by turns
(measured: as tight as splitting both at once, in about half the time), until the bracket closes,
a state budget is spent or a time limit passes. The bound reached at any level is valid.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from itertools import pairwise
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...safety.validity import validity_of
from .bound import CutPlane, _line_box, _piece_floor_lb, planes_ordered

if TYPE_CHECKING:
    from ...scenario import Scenario

__all__ = ["chain_lower_bound", "grow_chain", "separates"]

FloatArray = NDArray[np.float64]
_CHUNK = 2_000_000  # state pairs per block of the dynamic programme


def _side(plane: CutPlane, p: FloatArray) -> float:
    c, v = np.asarray(plane.point, dtype=float), np.asarray(plane.direction, dtype=float)
    return float((p[:2] - c) @ np.array([-v[1], v[0]]))


def separates(scenario: Scenario, plane: CutPlane) -> bool:
    """Whether the plane's ground line puts ``S`` and ``G`` strictly on opposite sides."""
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    return _side(plane, S) * _side(plane, G) < 0


@dataclass
class _Layer:
    """The live states of one plane at one refinement level."""

    c: FloatArray  # plane point (2,)
    v: FloatArray  # ground-line direction (2,)
    s: FloatArray  # piece centres along the line (n,)
    zc: FloatArray  # altitude-interval centres (n,)
    w: float  # piece half-width
    h: float  # altitude half-height
    zlo: FloatArray  # lowest feasible altitude of the state (n,): max(zc - h, floor lower bound)
    zhi: FloatArray  # highest (n,): min(zc + h, zmax)
    rep: FloatArray  # a feasible representative point (n, 3), NaN where the centre is infeasible

    @property
    def n(self) -> int:
        return int(self.s.size)

    @property
    def normal(self) -> FloatArray:
        return np.array([-self.v[1], self.v[0]])

    def take(self, keep: NDArray[np.bool_]) -> _Layer:
        """The states where ``keep`` is true."""
        return _Layer(self.c, self.v, self.s[keep], self.zc[keep], self.w, self.h, self.zlo[keep], self.zhi[keep],
                      self.rep[keep])


def _make_layer(scenario: Scenario, c: FloatArray, v: FloatArray, s: FloatArray, zc: FloatArray, w: float,
                h: float, zmin: float, zmax: float, ends: tuple[FloatArray, FloatArray, float]
                ) -> _Layer:
    """States ``(s, zc)`` of half-sizes ``(w, h)`` that can hold a feasible point of a short enough chain.

    A state is dropped when it holds no feasible point (its altitude interval lies below the floor's
    lower bound or above the box) or when every chain through it is longer than ``upper`` by the
    triangle inequality alone (``|S p| + |p G| > upper`` for every point ``p`` of the state).
    """
    m = _piece_floor_lb(scenario, c, v, s, w)  # rigorous floor lower bound over each piece
    zlo = np.maximum(np.maximum(zc - h, m), zmin)
    zhi = np.minimum(zc + h, zmax)
    layer = _Layer(c, v, s, zc, w, h, zlo, zhi, np.empty((s.size, 3))).take(zlo <= zhi)
    S, G, upper = ends
    if math.isfinite(upper):
        layer = layer.take(_endpoint_lb(S, layer) + _endpoint_lb(G, layer) <= upper * (1 + 1e-12))
    xy = c + layer.s[:, None] * v
    f = np.maximum(validity_of(scenario).floor(xy[:, 0], xy[:, 1]), zmin)
    zr = np.clip(layer.zc, f, zmax)  # on the plane, above the exact floor, in the box: a feasible point
    layer.rep = np.column_stack([xy, np.where(f <= zmax, zr, np.nan)])
    return layer


def _point_piece_dist(p: FloatArray, layer: _Layer) -> FloatArray:
    """Exact horizontal distances from points ``p`` (m, 2) to every piece of ``layer``: (m, n)."""
    perp = (p - layer.c) @ layer.normal  # (m,): every piece lies on the same line
    along = (p - layer.c) @ layer.v
    gap = np.maximum(np.abs(along[:, None] - layer.s[None, :]) - layer.w, 0.0)
    return np.hypot(perp[:, None], gap)


def _edge_lb(a: _Layer, ia: slice, b: _Layer) -> FloatArray:
    """Lower bounds of the distance between states ``a[ia]`` and every state of ``b``: (len, b.n).

    In the frame of ``b``'s ground line (unit ``v_b``, normal ``n_b``), a point ``A + σ v_a`` of a
    piece of ``a`` and a point ``c_b + (s_b + τ) v_b`` of a piece of ``b`` differ by
    ``(α + σ κ) n_b + (β + σ γ - τ) v_b`` with ``α = (A - c_b)·n_b``, ``κ = v_a·n_b``,
    ``β = (A - c_b)·v_b - s_b`` and ``γ = v_a·v_b``. Each component is bounded below over
    ``|σ| <= w_a``, ``|τ| <= w_b`` on its own (``|α| - w_a |κ|`` and ``|β| - w_a |γ| - w_b``), which
    bounds the horizontal distance; the gap between the altitude intervals bounds the vertical one.
    """
    nb = b.normal
    A = a.c + a.s[ia, None] * a.v
    kappa, gamma = float(a.v @ nb), float(a.v @ b.v)
    perp = np.maximum(np.abs((A - b.c) @ nb) - a.w * abs(kappa), 0.0)  # (len,): one value per piece of a
    along = (A - b.c) @ b.v
    d = np.abs(along[:, None] - b.s[None, :])
    d -= a.w * abs(gamma) + b.w
    np.maximum(d, 0.0, out=d)
    vd = b.zlo[None, :] - a.zhi[ia, None]
    np.maximum(vd, a.zlo[ia, None] - b.zhi[None, :], out=vd)
    np.maximum(vd, 0.0, out=vd)
    d *= d
    vd *= vd
    d += vd
    d += (perp * perp)[:, None]
    return np.sqrt(d, out=d)


def _slice_layer(a: _Layer, ia: slice) -> _Layer:
    return _Layer(a.c, a.v, a.s[ia], a.zc[ia], a.w, a.h, a.zlo[ia], a.zhi[ia], a.rep[ia])


def _endpoint_lb(p: FloatArray, layer: _Layer) -> FloatArray:
    hd = _point_piece_dist(p[None, :2], layer)[0]
    vd = np.maximum(np.maximum(layer.zlo - p[2], p[2] - layer.zhi), 0.0)
    return np.hypot(hd, vd)


def _endpoint_rep(p: FloatArray, layer: _Layer) -> FloatArray:
    d = np.linalg.norm(layer.rep - p[None, :], axis=1)
    return np.where(np.isnan(d), np.inf, d)


def _blocks(n_a: int, n_b: int) -> list[slice]:
    step = max(1, _CHUNK // max(n_b, 1))
    return [slice(i, min(i + step, n_a)) for i in range(0, n_a, step)]


def _rep_dist(a: FloatArray, b: FloatArray) -> FloatArray:
    """Distances between representative points ``a`` (m, 3) and ``b`` (n, 3), NaN rows as 0."""
    a, b = np.nan_to_num(a), np.nan_to_num(b)
    d = a[:, 0, None] - b[None, :, 0]
    d *= d
    for k in (1, 2):
        e = a[:, k, None] - b[None, :, k]
        e *= e
        d += e
    return np.sqrt(d, out=d)


def _forward(layers: list[_Layer], S: FloatArray) -> tuple[list[FloatArray], list[FloatArray]]:
    """Forward lower bounds and upper values of the shortest chain from ``S`` to each state.

    The upper values follow chains through the states' representative points; a state without one
    (NaN) is unreachable there (``inf``).
    """
    F = [_endpoint_lb(S, layers[0])]
    U = [_endpoint_rep(S, layers[0])]
    for a, b in pairwise(layers):
        fb, ub = np.full(b.n, np.inf), np.full(b.n, np.inf)
        for ia in _blocks(a.n, b.n):
            e = _edge_lb(a, ia, b)
            e += F[-1][ia, None]
            np.minimum(fb, e.min(axis=0), out=fb)
            d = _rep_dist(a.rep[ia], b.rep)
            d += U[-1][ia, None]
            np.minimum(ub, d.min(axis=0), out=ub)
        F.append(fb)
        U.append(np.where(np.isnan(b.rep[:, 2]), np.inf, ub))
    return F, U


def _backward(layers: list[_Layer], G: FloatArray) -> list[FloatArray]:
    B = [_endpoint_lb(G, layers[-1])]
    for a, b in zip(layers[-2::-1], layers[:0:-1], strict=True):
        ba = np.full(a.n, np.inf)
        for ia in _blocks(a.n, b.n):
            e = _edge_lb(a, ia, b)
            e += B[0][None, :]
            ba[ia] = e.min(axis=1)
        B.insert(0, ba)
    return B


def chain_lower_bound(scenario: Scenario, planes: list[CutPlane], *, upper: float = math.inf, w0: float = 2.0,
                      h0: float = 2.0, tol: float = 1e-4, max_levels: int = 10, max_states: int = 6_000,
                      time_limit: float | None = None, progress: Any = None) -> tuple[float, float, dict[str, Any]]:
    """Certified lower bound (and a sampled upper value) of the chain minimum over ``planes``.

    Parameters
    ----------
    scenario
        The scenario (bounds, start, goal, terrain with a slope bound, clearance, threats).
    planes
        An ordered chain (:func:`chain_planes`): every plane separates ``S`` and ``G`` and each lies
        strictly on ``G``'s side of the previous one inside the box (checked).
    upper
        A known upper value of the chain minimum (e.g. the length of a feasible path); ``inf`` if none.
    w0, h0
        Initial piece half-width and altitude half-height.
    tol
        Stop when ``upper - lower <= tol * upper``.
    max_levels, max_states
        Refinement levels (each halves the pieces or the altitude intervals, by turns), and the
        largest number of live states on any plane (refinement stops
        before exceeding it; the bound of the current states stays valid).
    time_limit
        Seconds after which no further level is started (the bound reached so far is returned).
    progress
        Optional callable ``progress(level, lower, upper, n_states)``.

    Returns
    -------
    lower, upper : float
        ``lower <= min chain length <= upper``.
    info : dict
        ``levels``, ``states`` (largest live count per level), ``sampled`` (the shortest chain through
        representative points found, not capped by ``upper``).
    """
    if not planes:
        return -math.inf, math.inf, {"levels": 0, "states": []}
    for p in planes:
        if not separates(scenario, p):
            raise ValueError("a chain plane does not separate S from G")
    for p, q in pairwise(planes):
        if not planes_ordered(scenario, p, q):
            raise ValueError("the chain planes are not ordered from S to G")
    b = np.asarray(scenario.bounds, dtype=float)
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    zmin, zmax = float(b[2, 0]), float(b[2, 1])
    layers: list[_Layer] = []
    for p in planes:
        c, v = np.asarray(p.point, dtype=float), np.asarray(p.direction, dtype=float)
        s0, s1 = _line_box(c, v, b[:2, 0], b[:2, 1])
        n_s = max(1, int(math.ceil((s1 - s0) / (2 * w0))))
        w = 0.5 * (s1 - s0) / n_s
        n_z = max(1, int(math.ceil((zmax - zmin) / (2 * h0))))
        h = 0.5 * (zmax - zmin) / n_z
        sc, zc = np.meshgrid(s0 + (2 * np.arange(n_s) + 1) * w, zmin + (2 * np.arange(n_z) + 1) * h, indexing="ij")
        layers.append(_make_layer(scenario, c, v, sc.ravel(), zc.ravel(), w, h, zmin, zmax, (S, G, upper)))
    lower, best_upper, sampled = -math.inf, float(upper), math.inf
    sizes: list[int] = []
    t0 = time.perf_counter()
    level = 0
    for level in range(max_levels + 1):
        if any(layer.n == 0 for layer in layers):
            if not math.isfinite(best_upper):
                lower = math.inf  # no state of some plane can hold a feasible point: no chain at all
            break  # (with a finite upper value only rounding can empty a plane: keep the last bound)
        F, U = _forward(layers, S)
        sampled = min(sampled, float(np.min(U[-1] + _endpoint_rep(G, layers[-1]))))
        best_upper = min(best_upper, sampled)
        B = _backward(layers, G)
        lower = max(lower, float(np.min(F[-1] + B[-1])))
        sizes.append(max(layer.n for layer in layers))
        if progress is not None:
            progress(level, lower, best_upper, sizes[-1])
        if (math.isfinite(best_upper) and best_upper - lower <= tol * best_upper) or level == max_levels:
            break
        if time_limit is not None and time.perf_counter() - t0 > time_limit:
            break
        live = [f + bk <= best_upper * (1 + 1e-12) for f, bk in zip(F, B, strict=True)]
        along = level % 2 == 0  # split in two, along the ground line and in altitude by turns
        if 2 * max(int(k.sum()) for k in live) > max_states:
            break
        new: list[_Layer] = []
        for layer, keep in zip(layers, live, strict=True):
            w, h = (0.5 * layer.w, layer.h) if along else (layer.w, 0.5 * layer.h)
            ds = np.array([-w, w]) if along else np.zeros(2)
            dz = np.zeros(2) if along else np.array([-h, h])
            s = (layer.s[keep, None] + ds).ravel()
            zc = (layer.zc[keep, None] + dz).ravel()
            new.append(_make_layer(scenario, layer.c, layer.v, s, zc, w, h, zmin, zmax, (S, G, best_upper)))
        layers = new
    return float(lower), float(best_upper), {"levels": level, "states": sizes, "n_planes": len(planes),
                                             "sampled": sampled}


def _ordered(scenario: Scenario, chain: list[CutPlane]) -> bool:
    return all(separates(scenario, p) for p in chain) and all(
        planes_ordered(scenario, p, q) for p, q in pairwise(chain))


def grow_chain(scenario: Scenario, planes: list[CutPlane], *, upper: float, n_add: int = 4, n_t: int = 17,
               n_theta: int = 7, max_theta: float = 1.2, est_levels: int = 6, scale: float = 1.0,
               target: float = math.inf, time_limit: float | None = None,
               progress: Any = None) -> tuple[list[CutPlane], float]:
    """Greedily insert planes into an ordered chain where they raise its (estimated) minimum most.

    Candidates are the planes crossing ``SG`` at ``n_t`` fractions and ``n_theta`` angles (as in
    :func:`.bound.cut_lower_bound`), inserted at every position where the chain stays ordered. Each
    chain is estimated by the upper value of :func:`chain_lower_bound` after ``est_levels`` levels (a
    sampled estimate: the choice of planes needs no proof, their bound is certified afterwards).
    Growth stops after ``n_add`` planes, when no candidate raises the estimate by 0.01 %, when the
    estimate reaches ``target`` or after ``time_limit`` seconds.

    Parameters
    ----------
    scenario
        The scenario (bounds, start, goal, terrain with a slope bound, clearance, threats).
    planes
        The ordered chain to grow (possibly empty), e.g. the cut bound's best pair.
    upper
        An upper value of the chain minimum (the length of a feasible path), used for pruning.
    n_add
        Largest number of planes added.
    n_t, n_theta, max_theta
        Candidate planes: crossing fractions of ``SG`` and angles in ``[-max_theta, max_theta]``.
    est_levels
        Refinement levels of each estimate.
    scale
        Length scale of the scenario (:func:`pcaoa.uav.safety.validity.scale_of`) for the initial states.
    target
        Stop once the estimate reaches it (e.g. just below ``upper``).
    time_limit
        Seconds after which no further plane is added.
    progress
        Optional callable ``progress(n_planes, estimate)``.

    Returns
    -------
    planes : list of CutPlane
        The grown chain (ordered).
    estimate : float
        Its estimated minimum.
    """
    from .bound import _plane

    opts = {"w0": 2.0 * scale, "h0": 2.0 * scale, "max_levels": est_levels, "upper": upper}

    def estimate(chain: list[CutPlane]) -> float:
        return float(chain_lower_bound(scenario, chain, **opts)[2]["sampled"])

    chain = list(planes)
    value = estimate(chain) if chain else -math.inf
    ts = (np.arange(n_t) + 0.5) / n_t
    thetas = np.linspace(-max_theta, max_theta, n_theta)
    t0 = time.perf_counter()
    for _ in range(n_add):
        if value >= target or (time_limit is not None and time.perf_counter() - t0 > time_limit):
            break
        best: tuple[float, list[CutPlane]] | None = None
        for t in ts:
            for th in thetas:
                p = _plane(scenario, float(t), float(th))
                if not separates(scenario, p):
                    continue
                for pos in range(len(chain) + 1):
                    cand = chain[:pos] + [p] + chain[pos:]
                    if not _ordered(scenario, cand):
                        continue
                    val = estimate(cand)
                    if math.isfinite(val) and (best is None or val > best[0]):
                        best = (val, cand)
        if best is None or best[0] <= value * (1 + 1e-4):
            break
        value, chain = best
        if progress is not None:
            progress(len(chain), value)
    return chain, value
