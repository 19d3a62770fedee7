"""Proof of separation between flying vehicles, and conflict detection (SPEC §9.9).

Two vehicles ``a``, ``b`` with speeds bounded by ``v_a``, ``v_b`` have a 3-D distance ``d(t)`` with
``|d'(t)| <= v_a + v_b = V``. On a time interval ``[t0, t1]`` with end distances ``d0``, ``d1``,
``d(t) >= max(d0 - V (t - t0), d1 - V (t1 - t))``, so

    min d  >=  (d0 + d1) / 2 - V (t1 - t0) / 2.

:func:`prove_pair` subdivides the common airborne interval (``max(dep) .. min(arr)``; outside it
one of the two is on the ground and does not count, SPEC §9.9) until every piece's bound is at
least the separation (proven), a sampled distance is below it (violated, with the instant), or a
work limit is hit (unproven). Pieces keep being split near the pair's closest approach until the
bound is within ``tol`` of the smallest sampled distance (capped at ``2 x separation``: a pair far
apart is reported with a bound of at least that), so ``min_separation`` is a tight proven bound.
The bound uses nothing but the positions at the sampled instants and the speed bounds: it holds
for any motion of the vehicles with those speeds between the samples.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .index import SlabIndex, candidate_pairs
from .trajectory import Trajectory

__all__ = ["PairProof", "SeparationProof", "prove_pair", "prove_separation", "closest_pair_series",
           "Conflict", "find_conflicts", "conflicts_near", "grid_step", "INDEX_FROM"]

FloatArray = NDArray[np.float64]
#: fleets of more vehicles are proven and searched with the space-time index (:mod:`.index`) by default
INDEX_FROM = 20


@dataclass(frozen=True)
class PairProof:
    """Outcome of the separation proof for one pair.

    Attributes
    ----------
    a, b
        Vehicle ids.
    proven
        ``lower_bound >= separation`` was proven over the whole common airborne interval.
    lower_bound
        Proven lower bound of their distance while both are airborne (``inf`` if never both; when
        ``violated``, the bound at the moment the violation was found, possibly 0).
    min_sampled
        Smallest distance at a sampled instant (an upper bound of the true minimum).
    t_min
        The instant of ``min_sampled``.
    violated
        A sampled distance is below the separation (then ``proven`` is false for sure).
    n_eval
        Instants evaluated.
    """

    a: str
    b: str
    proven: bool
    lower_bound: float
    min_sampled: float
    t_min: float | None
    violated: bool
    n_eval: int

    def to_dict(self) -> dict[str, Any]:
        inf = not np.isfinite(self.lower_bound)
        return {"a": self.a, "b": self.b, "proven": self.proven,
                "lower_bound": None if inf else float(self.lower_bound),
                "min_sampled": None if not np.isfinite(self.min_sampled) else float(self.min_sampled),
                "t_min": self.t_min, "violated": self.violated, "n_eval": self.n_eval}


@dataclass(frozen=True)
class SeparationProof:
    """The proof for every pair of a fleet.

    ``pairs`` lists the pairs proven one by one; with the space-time index
    (:func:`~pcaoa.uav.fleet.index.candidate_pairs`) the other ``n_pairs - len(pairs)`` pairs
    are proven by the index itself, never closer than ``cleared`` while both are airborne.
    """

    separation: float
    pairs: tuple[PairProof, ...]
    n_pairs: int | None = None
    cleared: float = float("inf")

    @property
    def proven(self) -> bool:
        return all(p.proven for p in self.pairs) and (self.n_unlisted == 0 or self.cleared >= self.separation)

    @property
    def n_unlisted(self) -> int:
        return 0 if self.n_pairs is None else self.n_pairs - len(self.pairs)

    @property
    def min_separation(self) -> float:
        """Smallest proven pairwise bound (``inf`` if no two vehicles are ever airborne together)."""
        rest = self.cleared if self.n_unlisted else float("inf")
        return min(min((p.lower_bound for p in self.pairs), default=float("inf")), rest)

    @property
    def closest(self) -> PairProof | None:
        return min(self.pairs, key=lambda p: p.lower_bound, default=None)

    def failures(self) -> list[PairProof]:
        return [p for p in self.pairs if not p.proven]

    def to_dict(self) -> dict[str, Any]:
        ms = self.min_separation
        return {"separation": self.separation, "proven": self.proven,
                "min_separation": float(ms) if np.isfinite(ms) else None, **self.index_dict(),
                "pairs": [p.to_dict() for p in self.pairs]}

    def index_dict(self) -> dict[str, Any]:
        """``pairs_total``, ``pairs_listed`` and ``pairs_cleared_by_index`` with their bound ``cleared``."""
        n = len(self.pairs) if self.n_pairs is None else self.n_pairs
        return {"pairs_total": n, "pairs_listed": len(self.pairs), "pairs_cleared_by_index": self.n_unlisted,
                "cleared": float(self.cleared) if self.n_unlisted and np.isfinite(self.cleared) else None}


def _dist(a: Trajectory, b: Trajectory, t: FloatArray) -> FloatArray:
    return np.linalg.norm(a.position(t) - b.position(t), axis=1)


def prove_pair(a: Trajectory, b: Trajectory, separation: float, *, tol: float | None = None,
               max_eval: int = 200_000, min_width: float = 1e-9) -> PairProof:
    """Prove ``dist(a(t), b(t)) >= separation`` while both are airborne (see the module docstring).

    Parameters
    ----------
    a, b
        The trajectories (speed bound: each one's largest segment speed).
    separation
        Required distance.
    tol
        Tightness of the reported bound near the closest approach (default ``1e-3 x separation``).
    max_eval, min_width
        Work limits: at most ``max_eval`` instants; pieces narrower than ``min_width`` seconds are not split.
    """
    tol = 1e-3 * separation if tol is None else float(tol)
    t0, t1 = max(a.t_dep, b.t_dep), min(a.t_arr, b.t_arr)
    if t0 > t1:
        return PairProof(a.id, b.id, True, float("inf"), float("inf"), None, False, 0)
    V = a.max_speed + b.max_speed
    if t1 - t0 <= 0:
        d = float(_dist(a, b, np.array([t0]))[0])
        return PairProof(a.id, b.id, d >= separation, d, d, t0, d < separation, 1)
    n0 = int(min(max_eval // 4, max(2, np.ceil((t1 - t0) * V / separation))))
    ts = np.linspace(t0, t1, n0 + 1)
    ds = _dist(a, b, ts)
    n_eval = ts.size
    best = float(ds.min())
    t_best = float(ts[int(ds.argmin())])
    lo, hi, dlo, dhi = ts[:-1], ts[1:], ds[:-1], ds[1:]

    def violated() -> PairProof:  # still a valid lower bound: the Lipschitz bound of the current pieces
        lb = float(np.min(0.5 * (dlo + dhi) - 0.5 * V * (hi - lo), initial=best))
        return PairProof(a.id, b.id, False, max(0.0, min(lb, *leaves)) if leaves else max(0.0, lb), best, t_best,
                         True, n_eval)

    leaves: list[float] = []
    if best < separation:
        return violated()
    while lo.size:
        lb = 0.5 * (dlo + dhi) - 0.5 * V * (hi - lo)
        target = min(best - tol, 2.0 * separation)
        done = (lb >= target) | (hi - lo <= min_width) | (n_eval + 2 * lo.size > max_eval)
        if done.any():
            leaves.append(float(lb[done].min()))
        keep = ~done
        lo, hi, dlo, dhi = lo[keep], hi[keep], dlo[keep], dhi[keep]
        if not lo.size:
            break
        mid = 0.5 * (lo + hi)
        dm = _dist(a, b, mid)
        n_eval += mid.size
        k = int(dm.argmin())
        if dm[k] < best:
            best, t_best = float(dm[k]), float(mid[k])
        lo, hi, dlo, dhi = np.concatenate([lo, mid]), np.concatenate([mid, hi]), np.concatenate([dlo, dm]), \
            np.concatenate([dm, dhi])
        if best < separation:
            return violated()
    bound = min(min(leaves, default=best), best)
    return PairProof(a.id, b.id, bool(bound >= separation), float(bound), best, t_best, False, n_eval)


def prove_separation(trajectories: Sequence[Trajectory], separation: float, *, index: bool | None = None,
                     **kw: Any) -> SeparationProof:
    """:func:`prove_pair` for every pair (or for the pairs the space-time index cannot clear).

    Parameters
    ----------
    trajectories : sequence of Trajectory
        The fleet's timed trajectories; every unordered pair ``(i, j)``, ``i < j``, is proven.
    separation : float
        Required distance between two airborne vehicles (scenario length units).
    index : bool, optional
        Use the space-time index (:func:`~pcaoa.uav.fleet.index.candidate_pairs` at twice the
        separation): only the pairs it cannot clear are proven one by one, the others are proven
        at least ``2 x separation`` apart. Default: for more than :data:`INDEX_FROM` vehicles.
    **kw
        Passed to :func:`prove_pair`: ``tol``, ``max_eval``, ``min_width``.

    Returns
    -------
    SeparationProof
        ``separation`` and the :class:`PairProof` of each pair (each pair the index did not clear),
        in the order ``(0, 1), (0, 2), ..., (1, 2), ...``.
    """
    trs = list(trajectories)
    n = len(trs)
    if not (n > INDEX_FROM if index is None else index):
        pairs = [prove_pair(trs[i], trs[j], separation, **kw) for i in range(n) for j in range(i + 1, n)]
        return SeparationProof(float(separation), tuple(pairs))
    cand, cleared = candidate_pairs(trs, 2.0 * separation)
    pairs = [prove_pair(trs[i], trs[j], separation, **kw) for i, j in cand.tolist()]
    return SeparationProof(float(separation), tuple(pairs), n * (n - 1) // 2, cleared)


def closest_pair_series(trajectories: Sequence[Trajectory], n: int = 2000, *, cap: float | None = None
                        ) -> tuple[FloatArray, FloatArray, list[tuple[str, str] | None]]:
    """Times, the distance of the closest airborne pair at each, and that pair (``inf`` / ``None`` if < 2 fly).

    With ``cap``, only the pairs the space-time index finds within ``cap`` are measured (``inf``
    where none is: the closest pair is then farther than ``cap``); the default measures every pair.
    """
    trs = list(trajectories)
    t = np.linspace(min(tr.t_dep for tr in trs), max(tr.t_arr for tr in trs), n)
    P = np.stack([tr.position(t) for tr in trs])  # (N, n, 3)
    up = np.stack([(t >= tr.t_dep) & (t <= tr.t_arr) for tr in trs])
    best = np.full(n, np.inf)
    who: list[tuple[str, str] | None] = [None] * n
    arg = np.full(n, -1)
    pair_ids = []
    todo = ([(i, j) for i in range(len(trs)) for j in range(i + 1, len(trs))] if cap is None
            else [(int(i), int(j)) for i, j in candidate_pairs(trs, cap)[0]])
    for i, j in todo:
        d = np.linalg.norm(P[i] - P[j], axis=1)
        d[~(up[i] & up[j])] = np.inf
        better = d < best
        best[better] = d[better]
        arg[better] = len(pair_ids)
        pair_ids.append((trs[i].id, trs[j].id))
    for k in np.flatnonzero(arg >= 0):
        who[k] = pair_ids[arg[k]]
    return t, best, who


@dataclass(frozen=True)
class Conflict:
    """Two vehicles closer than the detection threshold over ``[t0, t1]`` (closest ``d_min`` at ``t_min``)."""

    a: int
    b: int
    t0: float
    t1: float
    t_min: float
    d_min: float


def grid_step(trajectories: Sequence[Trajectory], separation: float, margin: float) -> float:
    """Time step at which samples ``>= (1 + margin) separation`` prove ``>= separation`` for every pair."""
    v = max(tr.speed_bound for tr in trajectories)  # the cruise speed, or airspeed + wind
    return margin * separation / v  # V dt / 2 <= margin * separation with V <= 2 v


def find_conflicts(trajectories: Sequence[Trajectory], separation: float, *, margin: float = 0.05,
                   only: int | None = None, dt: float | None = None, grid: FloatArray | None = None,
                   sampled: Callable[[Trajectory, FloatArray], tuple[FloatArray, NDArray[np.bool_]]] | None = None,
                   index: SlabIndex | bool | None = None) -> list[Conflict]:
    """Runs of instants (on a grid of step :func:`grid_step`) where two airborne vehicles are closer than
    ``(1 + margin) x separation``. With ``only=i``, just the pairs involving vehicle ``i``.

    No conflict found means the separation is proven (the grid is fine enough for the Lipschitz bound).
    ``grid`` (a uniform time grid covering every trajectory's flight) and ``sampled(trajectory, grid)``
    (positions and airborne mask on it, e.g. cached) let a caller reuse the positions of trajectories
    that do not change. ``index``: the space-time index picks the pairs that can come that close
    (:class:`~pcaoa.uav.fleet.index.SlabIndex` on this grid with ``only``,
    :func:`~pcaoa.uav.fleet.index.candidate_pairs` without; ``None``: for more than
    :data:`INDEX_FROM` vehicles); the others cannot, so the conflicts are the same.
    """
    trs = list(trajectories)
    if grid is None:
        dt = grid_step(trs, separation, margin) if dt is None else dt
        lo, hi = min(tr.t_dep for tr in trs), max(tr.t_arr for tr in trs)
        grid = np.linspace(lo, hi, int(np.ceil((hi - lo) / dt)) + 2)
    t = grid
    thr = (1 + margin) * separation
    P: dict[int, tuple[FloatArray, NDArray[np.bool_]]] = {}

    def get(i: int) -> tuple[FloatArray, NDArray[np.bool_]]:
        if i not in P:
            P[i] = sampled(trs[i], t) if sampled is not None else _sample(trs[i], t)
        return P[i]

    out: list[Conflict] = []
    for i, j in _pairs_to_check(trs, thr, only, index):
        ti, tj = trs[i], trs[j]
        if tj.t_arr < ti.t_dep or tj.t_dep > ti.t_arr:
            continue
        k0 = int(np.searchsorted(t, max(ti.t_dep, tj.t_dep)))
        k1 = int(np.searchsorted(t, min(ti.t_arr, tj.t_arr), side="right"))
        if k1 <= k0:
            continue
        (pi, ui), (pj, uj) = get(i), get(j)
        diff = pi[k0:k1] - pj[k0:k1]
        d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        bad = ui[k0:k1] & uj[k0:k1] & (d < thr)
        if not bad.any():
            continue
        k = np.flatnonzero(bad)
        for run in np.split(k, np.flatnonzero(np.diff(k) > 1) + 1):
            m = run[int(d[run].argmin())]
            a, b = (i, j) if i < j else (j, i)
            out.append(Conflict(a, b, float(t[run[0] + k0]), float(t[run[-1] + k0]), float(t[m + k0]), float(d[m])))
    return sorted(out, key=lambda c: c.t0)


def conflicts_near(trajectories: Sequence[Trajectory], only: int, index: SlabIndex, threshold: float
                   ) -> list[Conflict]:
    """:func:`find_conflicts` with ``only`` on the index's grid, looking only where the index cannot clear a pair.

    ``index`` (a :class:`~pcaoa.uav.fleet.index.SlabIndex` of reach ``threshold + ...``, synced here)
    names, per other vehicle, the slabs in which it may come within ``threshold`` of vehicle
    ``only`` (:meth:`~pcaoa.uav.fleet.index.SlabIndex.close_slabs`); the grid instants of the other
    slabs are farther apart than ``threshold`` by the index's bound, so the conflicts are the same
    as those of :func:`find_conflicts` on that grid (same instants, same distances), at a cost that
    grows with the time the vehicles spend near each other, not with the fleet.
    """
    trs = list(trajectories)
    index.sync(trs, skip=only)
    me = trs[only]
    rows, close, s0 = index.close_slabs(only, me, len(trs))
    t, steps, G = index.grid, index.steps, index.grid.size
    offs = np.arange(steps)
    out: list[Conflict] = []
    for j, cl in zip(rows.tolist(), close, strict=True):
        other = trs[j]
        lo, hi = max(me.t_dep, other.t_dep), min(me.t_arr, other.t_arr)
        if hi < lo:
            continue
        idx = (index.starts[np.flatnonzero(cl) + s0][:, None] + offs).ravel()
        idx = idx[idx < G]
        tt = t[idx]
        diff = me.position(tt) - other.position(tt)
        d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        bad = (tt >= lo) & (tt <= hi) & (d < threshold)
        if not bad.any():
            continue
        k = np.flatnonzero(bad)
        for run in np.split(k, np.flatnonzero(np.diff(idx[k]) > 1) + 1):
            m = run[int(d[run].argmin())]
            a, b = (only, j) if only < j else (j, only)
            out.append(Conflict(a, b, float(tt[run[0]]), float(tt[run[-1]]), float(tt[m]), float(d[m])))
    return sorted(out, key=lambda c: c.t0)


def _pairs_to_check(trs: list[Trajectory], thr: float, only: int | None, index: SlabIndex | bool | None
                    ) -> list[tuple[int, int]]:
    """The pairs ``(i, j)`` :func:`find_conflicts` measures: all, or those the index cannot clear."""
    n = len(trs)
    use = n > INDEX_FROM if index is None else index is not False
    if only is not None:
        if use and isinstance(index, SlabIndex):
            index.sync(trs, skip=only)
            return [(only, int(j)) for j in index.near(only, trs[only], n)]
        return [(only, j) for j in range(n) if j != only]
    if use:
        cand, _ = candidate_pairs(trs, thr)
        return [(int(i), int(j)) for i, j in cand]
    return [(i, j) for i in range(n) for j in range(i + 1, n)]


def _sample(tr: Trajectory, t: FloatArray) -> tuple[FloatArray, NDArray[np.bool_]]:
    return tr.position(t), (t >= tr.t_dep) & (t <= tr.t_arr)
