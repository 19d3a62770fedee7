"""Deconfliction of fixed single-vehicle paths by local changes (SPEC §9.9).

Every vehicle starts from its own single plan flown at cruise speed. A conflict (two airborne
vehicles closer than ``(1 + margin) x separation`` on the proof grid of
:func:`~pcaoa.uav.fleet.separation.find_conflicts`) is resolved by *local* changes of one of the two,
never by re-planning from scratch; the candidate moves, cheapest kind first:

* ``slow``: fly the part before the conflict slower, so the vehicle arrives there later
  (by 1/4, 1/2, 1 or 2 conflict durations; speed never below ``min_speed_ratio x cruise_speed``);
* ``climb`` / ``descend``: a smooth vertical bump of ``±1.25`` or ``2.5 x separation`` over the
  conflict's arc window (raised-cosine ramps of ``8 x separation``);
* ``left`` / ``right``: the same bump sideways;
* ``delay``: a later departure (last resort: weighted more than any other time, and limited by
  ``max_delay_s``);
* ``path reset`` / ``speed reset``: undo earlier changes (back to the single plan's path, or to
  cruise speed), so a vehicle can shed a detour once its conflict is gone.

Shifts accumulate, but no vertex ends up more than ``max_offset`` away from the single plan,
vertically or horizontally.

Geometric moves are kept only if the vehicle's changed path is still proven feasible (the
``feasible`` callback; the proof of :func:`pcaoa.uav.safety.constraints.certify` in ``plan_fleet``). A
move search combines up to ``depth`` moves (beam search, ``beam`` partial combinations per level,
each level attacking the earliest conflict left) and returns the cheapest conflict-free
combination, else the one leaving the least conflicting time. The cost, with ``v`` the cruise
speed: the added length, plus ``0.2 v`` per second of later arrival, ``0.5 v`` per second by which
the arrival extends the scheduled makespan, ``4 v`` per second beyond the makespan budget
(``1.25 x`` the longest single flight after the first departure, SPEC §9.9), and ``0.5 v`` per
second of departure delay.

Two methods:

``prioritized``
    Vehicles in an order (longest flight first, then random orders on failure); each one is
    changed until it is free of conflicts with those already fixed.
``negotiate``
    The joint repair after the paper's parallel-compact idea: every vehicle is a module, the
    conflict list is the communication; in each round every vehicle in conflict proposes its best
    move against all others' current trajectories, and the proposals are accepted in order of
    cost per second of conflict removed (cheapest first; ordering by the conflict removed alone
    gave 6.4 % instead of 6.2 % above the lower bound and a 1.7x instead of 1.18x makespan on
    ``crossing-16``), one vehicle per conflicting pair, each re-checked against the moves accepted before it
    in the round, until no conflict is left. Above :data:`~pcaoa.uav.fleet.separation.INDEX_FROM`
    vehicles, only the moved vehicles' conflicts are searched again after a round, and a conflict
    the rounds cannot remove is resolved by a *sweep*: the smallest doubling departure delay that
    frees one of its two vehicles from every other (at worst, after every other vehicle has landed).

Above ``INDEX_FROM`` vehicles a vehicle's conflicts are searched only in the time slabs where the
space-time index (:class:`~pcaoa.uav.fleet.index.SlabIndex`) cannot clear a pair
(:func:`~pcaoa.uav.fleet.separation.conflicts_near`), and a move search measures its candidates
cheapest first, stopping at the cost of the best conflict-free one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ...errors import ParameterError
from .index import SlabIndex
from .separation import INDEX_FROM, Conflict, conflicts_near, find_conflicts, grid_step
from .trajectory import Trajectory

__all__ = ["DeconflictionLimits", "DeconflictionResult", "deconflict", "METHODS"]

METHODS = ("prioritized", "negotiate", "none")
#: ramp length of the vertical and lateral shifts, in separations
RAMP = 8.0
#: grid steps per slab of the space-time index (a reach of about twice the separation)
SLAB_STEPS = 20
#: trajectories whose grid positions are kept (a few move searches' worth)
CACHE_SIZE = 512


@dataclass(frozen=True)
class DeconflictionLimits:
    """How far deconfliction may change a vehicle's flight.

    Attributes
    ----------
    min_speed_ratio
        Slowest allowed speed as a fraction of the cruise speed (``1`` = speed changes forbidden).
    max_offset
        Largest vertical / lateral shift of the path (default ``None``: ``2.5 x separation``; ``0``
        forbids path changes).
    max_delay_s
        Largest departure delay (``None``: no limit; ``0``: no delays).
    lateral
        Whether sideways shifts are allowed.
    """

    min_speed_ratio: float = 0.6
    max_offset: float | None = None
    max_delay_s: float | None = None
    lateral: bool = True

    def __post_init__(self) -> None:
        if not 0 < self.min_speed_ratio <= 1:
            raise ParameterError(f"min_speed_ratio must be in (0, 1], got {self.min_speed_ratio!r}")
        if self.max_offset is not None and self.max_offset < 0:
            raise ParameterError(f"max_offset must be >= 0 or None, got {self.max_offset!r}")
        if self.max_delay_s is not None and self.max_delay_s < 0:
            raise ParameterError(f"max_delay_s must be >= 0 or None, got {self.max_delay_s!r}")

    def to_dict(self) -> dict[str, Any]:
        return {"min_speed_ratio": self.min_speed_ratio, "max_offset": self.max_offset,
                "max_delay_s": self.max_delay_s, "lateral": self.lateral}


@dataclass
class DeconflictionResult:
    """Trajectories after deconfliction and what it did."""

    trajectories: list[Trajectory]
    method: str
    conflicts_left: list[Conflict]
    moves: list[dict[str, Any]] = field(default_factory=list)
    rounds: int = 0
    orders_tried: int = 0


@dataclass
class _Ctx:
    separation: float
    margin: float
    limits: DeconflictionLimits
    feasible: Callable[[int, Trajectory], bool]
    budget_end: float  # makespan budget: first departure + 1.25 x longest single flight
    plan_end: float  # last arrival of the single plans as scheduled
    dt: float
    base: list[Trajectory]
    depth: int = 3
    beam: int = 3
    grid: np.ndarray | None = None
    cache: dict[int, tuple[Trajectory, np.ndarray, np.ndarray]] = field(default_factory=dict)
    index: SlabIndex | None = None  # the space-time index of large fleets (one vehicle against the others)

    def sampled(self, tr: Trajectory, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions and airborne mask of ``tr`` on the grid ``t`` (cached while ``tr`` is alive in the cache)."""
        hit = self.cache.get(id(tr))
        if hit is not None and hit[0] is tr:
            return hit[1], hit[2]
        P, up = tr.position(t), (t >= tr.t_dep) & (t <= tr.t_arr)
        if len(self.cache) > CACHE_SIZE:
            self.cache.clear()
        self.cache[id(tr)] = (tr, P, up)
        return P, up


def _measure(trs: Sequence[Trajectory], i: int, ctx: _Ctx) -> tuple[float, list[Conflict]]:
    """Conflicting time of vehicle ``i`` and its conflicts, on the context's grid with cached positions."""
    g = ctx.grid
    if ctx.index is not None:  # large fleets: the index knows which rows fly outside the grid
        ctx.index.sync(trs, skip=i)
        out = ctx.index.outside(len(trs), skip=i) or trs[i].t_dep < g[0] or trs[i].t_arr > g[-1]
    else:
        out = g is None or any(t.t_dep < g[0] or t.t_arr > g[-1] for t in trs)
    if out:  # outside the cached grid
        cs = find_conflicts(trs, ctx.separation, margin=ctx.margin, only=i, dt=ctx.dt, index=False)
    elif ctx.index is not None:  # only the slabs where another vehicle may come that close
        cs = conflicts_near(trs, i, ctx.index, (1 + ctx.margin) * ctx.separation)
    else:
        cs = find_conflicts(trs, ctx.separation, margin=ctx.margin, only=i, grid=g, sampled=ctx.sampled,
                            index=False)
    return sum(c.t1 - c.t0 + ctx.dt for c in cs), cs


def _cost(tr: Trajectory, base: Trajectory, ctx: _Ctx) -> float:
    v = tr.cruise_speed
    later = max(0.0, tr.t_arr - base.t_arr)
    longer = max(0.0, tr.t_arr - ctx.plan_end)  # extends the makespan
    over = max(0.0, tr.t_arr - ctx.budget_end)  # beyond the budget
    return (tr.length - base.length) + v * (0.2 * later + 0.5 * longer + 4.0 * over + 0.5 * tr.delay)


def _candidates(i: int, tr: Trajectory, c: Conflict, ctx: _Ctx) -> list[tuple[str, Trajectory, bool]]:
    """Moves of vehicle ``i`` against conflict ``c``: ``(name, trajectory, path changed)``.

    A changed path still needs ``ctx.feasible`` (checked lazily, only for moves that may be chosen).
    """
    sep, lim = ctx.separation, ctx.limits
    out: list[tuple[str, Trajectory, bool]] = []
    s_a, s_b = float(tr.arc_at(np.array([c.t0]))[0]), float(tr.arc_at(np.array([c.t1]))[0])
    duration = c.t1 - c.t0 + 2 * sep / tr.cruise_speed
    # later arrival at the conflict: slow the segments before it
    arc = tr.arc
    k = int(np.searchsorted(arc, max(0.0, s_a - sep)))
    if k > 0 and lim.min_speed_ratio < 1:
        t_before = float(tr.times[k] - tr.t_dep)
        for mult in (0.25, 0.5, 1.0, 2.0):
            f = t_before / (t_before + mult * duration)
            if f >= lim.min_speed_ratio - 1e-12:
                out.append((f"slow x{f:.3f}", tr.with_slowdown(0, k, f, lim.min_speed_ratio),
                            False))
    max_off = 2.5 * sep if lim.max_offset is None else lim.max_offset
    ramp = RAMP * sep
    base = ctx.base[i]
    for h in (1.25 * sep, 2.5 * sep):
        if h > max_off + 1e-12:
            continue
        kinds = [("climb", h, False), ("descend", -h, False)]
        if lim.lateral:
            kinds += [("left", h, True), ("right", -h, True)]
        for name, hh, lat in kinds:
            cand = tr.with_offset(s_a - sep, s_b + sep, hh, ramp, lateral=lat)
            moved = cand.path - base.path
            too_far = (np.abs(moved[:, 2]).max() > max_off * (1 + 1e-9)
                       or np.hypot(moved[:, 0], moved[:, 1]).max() > max_off * (1 + 1e-9))
            if not too_far and np.isfinite(cand.speeds).all():  # (in a wind, a moved leg may not be flyable)
                out.append((f"{name} {abs(hh):.3g}", cand, True))
    if tr is not base:  # undo: back to the single plan's path, or to cruise speed
        if not np.array_equal(tr.path, base.path):
            speeds = tr.speeds if tr.wind is None else base.full_speeds * (tr.speeds / tr.full_speeds)
            out.append(("path reset", replace(tr, path=base.path, speeds=speeds), False))
        if (tr.speeds < tr.full_speeds).any():
            out.append(("speed reset", tr.at_full_speed(), False))
    for mult in (1.0, 2.0):
        d = mult * duration
        if lim.max_delay_s is None or tr.delay + d <= lim.max_delay_s + 1e-12:
            out.append((f"delay {d:.3g}s", tr.with_delay(d), False))
    return out


def _best_move(i: int, trs: list[Trajectory], c: Conflict, ctx: _Ctx, gi: int | None = None
               ) -> tuple[float, float, str, Trajectory] | None:
    """Best combination of up to ``ctx.depth`` moves of ``trs[i]`` (vehicle ``gi``, default ``i``) against ``trs``.

    A beam search: each level applies every candidate move for the earliest conflict left to the
    ``ctx.beam`` combinations with the fewest conflicts; the cheapest conflict-free combination
    wins, else the one with the fewest conflicts. Returns ``(conflict time left, cost, names, trajectory)``.
    """
    gi = i if gi is None else gi
    base = ctx.base[gi]
    free: tuple[float, float, str, Trajectory] | None = None
    anyk: tuple[float, float, str, Trajectory] | None = None
    frontier: list[tuple[float, float, str, Trajectory, Conflict]] = [(math.inf, 0.0, "", trs[i], c)]
    view = list(trs)

    def ok(e: tuple[Any, ...]) -> bool:
        return not e[5] or ctx.feasible(gi, e[3])

    for _ in range(ctx.depth):
        todo: list[tuple[float, int, str, Trajectory, bool]] = []
        for _, _, names, tr, conflict in frontier:
            for name, cand, check in _candidates(gi, tr, conflict, ctx):
                todo.append((_cost(cand, base, ctx), len(todo), f"{names} + {name}" if names else name, cand, check))
        todo.sort(key=lambda e: e[:2])
        level: list[tuple[float, float, str, Trajectory, list[Conflict], bool, int]] = []
        for cost, k, names, cand, check in todo:  # cheapest first: none at or above the best conflict-free one
            if free is not None and cost >= free[1]:
                break
            view[i] = cand
            bad, cs = _measure(view, i, ctx)
            e = (bad, cost, names, cand, cs, check, k)
            level.append(e)
            if not cs and ok(e):
                free = (0.0, cost, names, cand)
        level.sort(key=lambda e: (e[0], e[1], e[6]))
        for e in level if free is None else ():  # fewest conflicts (only wanted while none is conflict-free)
            if anyk is not None and (e[0], e[1]) >= anyk[:2]:
                break
            if ok(e):
                anyk = (e[0], e[1], e[2], e[3])
                break
        frontier = []
        for e in level:
            if len(frontier) >= ctx.beam:
                break
            if e[4] and (free is None or e[1] < free[1]) and ok(e):
                frontier.append((e[0], e[1], e[2], e[3], e[4][0]))
        if not frontier:
            break
    return free or anyk


def _prioritized(ctx: _Ctx, rng: np.random.Generator, max_orders: int, max_steps: int) -> DeconflictionResult:
    n = len(ctx.base)
    first = sorted(range(n), key=lambda i: -ctx.base[i].flight_time)
    orders = [first] + [list(rng.permutation(n)) for _ in range(max(0, max_orders - 1))]
    best: DeconflictionResult | None = None
    best_key = (math.inf, math.inf)
    for k, order in enumerate(orders):
        trs = list(ctx.base)
        placed: list[int] = []
        moves: list[dict[str, Any]] = []
        for i in order:
            placed.append(i)
            view = [trs[j] for j in placed]
            me = len(view) - 1
            for _ in range(max_steps):
                bad, cs = _measure(view, me, ctx)
                if not cs:
                    break
                mv = _best_move(me, view, cs[0], ctx, i)
                if mv is None or mv[0] >= bad - 1e-12 and mv[0] > 0:
                    break
                view[me] = mv[3]
                moves.append({"vehicle": trs[i].id, "move": mv[2], "against": view[
                    cs[0].b if cs[0].a == me else cs[0].a].id})
            trs[i] = view[me]
        left = find_conflicts(trs, ctx.separation, margin=ctx.margin, dt=ctx.dt)
        key = (sum(c.t1 - c.t0 + ctx.dt for c in left),
               sum(_cost(t, b, ctx) for t, b in zip(trs, ctx.base, strict=True)))
        if key < best_key:
            best_key = key
            best = DeconflictionResult(trs, "prioritized", left, moves, orders_tried=k + 1)
        if not left:
            break
    assert best is not None
    best.orders_tried = k + 1
    return best


def _conflicts(trs: list[Trajectory], ctx: _Ctx, left: list[Conflict] | None = None, moved: set[int] | None = None
               ) -> list[Conflict]:
    """Every conflict of ``trs``; with the index, only those of the ``moved`` vehicles are searched again.

    ``left`` (the conflicts before the vehicles in ``moved`` changed) keeps the conflicts of the
    pairs none of which moved; the moved ones are searched one against all on the index's grid
    (:func:`~pcaoa.uav.fleet.separation.conflicts_near`). Without the index, or when a trajectory
    leaves the index's grid, the whole fleet is searched again.
    """
    idx = ctx.index
    if idx is not None:
        idx.sync(trs)
    if idx is None or idx.outside(len(trs)):
        return find_conflicts(trs, ctx.separation, margin=ctx.margin, dt=ctx.dt)
    thr = (1 + ctx.margin) * ctx.separation
    if left is None or moved is None:
        todo, out = range(len(trs)), []
    else:
        todo, out = sorted(moved), [c for c in left if c.a not in moved and c.b not in moved]
    done: set[int] = set()
    for i in todo:
        out += [c for c in conflicts_near(trs, i, idx, thr) if (c.b if c.a == i else c.a) not in done]
        done.add(i)
    return sorted(out, key=lambda c: (c.t0, c.a, c.b))


def _negotiate(ctx: _Ctx, rng: np.random.Generator, max_rounds: int) -> DeconflictionResult:
    trs = list(ctx.base)
    moves: list[dict[str, Any]] = []
    left = _conflicts(trs, ctx)
    rounds = 0
    while left and rounds < max_rounds:
        rounds += 1
        first: dict[int, Conflict] = {}
        partners: dict[int, set[int]] = {}
        for c in left:
            for me, other in ((c.a, c.b), (c.b, c.a)):
                first.setdefault(me, c)
                partners.setdefault(me, set()).add(other)
        proposals = []
        bads = dict.fromkeys(first, 0.0)
        for c in left:
            bads[c.a] += c.t1 - c.t0 + ctx.dt
            bads[c.b] += c.t1 - c.t0 + ctx.dt
        for i, c in first.items():  # every module proposes against the others' current trajectories
            bad = bads[i] if ctx.index is not None else _measure(trs, i, ctx)[0]  # the same on the index's grid
            mv = _best_move(i, trs, c, ctx)
            if mv is not None and mv[0] < bad - 1e-12:
                gain = bad - mv[0]
                proposals.append((mv[1] / gain, mv[1], float(rng.random()), i, mv))  # cheapest per second removed
        if not proposals:
            break
        proposals.sort(key=lambda p: p[:3])
        moved: set[int] = set()
        for _, _, _, i, mv in proposals:
            if partners[i] & moved:
                continue
            if moved:  # re-validate against the moves accepted so far in this round
                now, _ = _measure(trs, i, ctx)
                trial = list(trs)
                trial[i] = mv[3]
                after, _ = _measure(trial, i, ctx)
                if after >= now - 1e-12:
                    continue
            trs[i] = mv[3]
            moved.add(i)
            moves.append({"vehicle": trs[i].id, "move": mv[2], "round": rounds})
        left = _conflicts(trs, ctx, left, moved)
    if left and ctx.index is not None:  # large fleets: what the rounds left, resolved by later departures
        left = _sweep(ctx, trs, left, moves)
    return DeconflictionResult(trs, "negotiate", left, moves, rounds=rounds)


def _sweep(ctx: _Ctx, trs: list[Trajectory], left: list[Conflict], moves: list[dict[str, Any]]) -> list[Conflict]:
    """Resolve the conflicts the rounds left by delaying one vehicle of each until it is free of all others.

    The delays tried double from the conflict's duration up to the last arrival of the others
    (then every other vehicle has landed, so the delayed one meets nobody), within
    ``max_delay_s``; of the two vehicles the one whose conflict-free delay costs less is delayed.
    ``trs`` and ``moves`` are updated in place; returns the conflicts left.
    """
    lim = ctx.limits
    for _ in range(2 * len(trs)):
        if not left:
            break
        c = left[0]
        best: tuple[float, int, Trajectory] | None = None
        for me in (c.a, c.b):
            tr = trs[me]
            last = max(t.t_arr for j, t in enumerate(trs) if j != me) - tr.t_dep + ctx.dt
            d = c.t1 - c.t0 + 2 * ctx.separation / tr.cruise_speed
            while True:
                d = min(d, last)
                if lim.max_delay_s is not None and tr.delay + d > lim.max_delay_s + 1e-12:
                    break
                view = list(trs)
                view[me] = tr.with_delay(d)
                if not _measure(view, me, ctx)[1]:
                    cost = _cost(view[me], ctx.base[me], ctx)
                    if best is None or cost < best[0]:
                        best = (cost, me, view[me])
                    break
                if d >= last:
                    break
                d *= 2
        if best is None:
            break
        _, me, tr = best
        trs[me] = tr
        moves.append({"vehicle": tr.id, "move": f"delay {tr.delay:.3g}s (sweep)", "round": "sweep"})
        left = _conflicts(trs, ctx, left, {me})
    return left


def deconflict(
    trajectories: Sequence[Trajectory],
    separation: float,
    *,
    method: str = "negotiate",
    feasible: Callable[[int, Trajectory], bool] | None = None,
    limits: DeconflictionLimits | None = None,
    margin: float = 0.05,
    rng: int | np.random.Generator | None = None,
    max_orders: int = 8,
    max_steps: int = 40,
    max_rounds: int = 200,
    depth: int = 2,
    beam: int = 3,
) -> DeconflictionResult:
    """Resolve the conflicts between single-vehicle trajectories by local changes.

    Parameters
    ----------
    trajectories
        One per vehicle, each flown at cruise speed from its earliest departure.
    separation
        Required distance.
    method
        ``"negotiate"`` (default), ``"prioritized"`` or ``"none"`` (no change).
    feasible
        ``feasible(i, trajectory)``: whether vehicle ``i``'s changed path is valid (default: all are).
    limits
        :class:`DeconflictionLimits`.
    margin
        Conflicts are distances below ``(1 + margin) x separation``; none left means the separation
        holds with a proof on the detection grid.
    rng
        Seed or generator (tie-breaking, random orders).
    max_orders, max_steps, max_rounds
        Orders tried and move searches per vehicle (``prioritized``); rounds (``negotiate``).
    depth, beam
        Each move search combines up to ``depth`` moves, keeping ``beam`` partial combinations per level.
    """
    if method not in METHODS:
        raise ParameterError(f"unknown deconfliction method {method!r}; methods are {', '.join(METHODS)}")
    base = list(trajectories)
    limits = limits or DeconflictionLimits()
    gen = np.random.default_rng(rng)
    longest = max(t.flight_time for t in base)
    ctx = _Ctx(float(separation), float(margin), limits, feasible or (lambda i, t: True),
               min(t.t_dep for t in base) + 1.25 * longest, max(t.t_arr for t in base),
               grid_step(base, separation, margin), base, depth, beam)
    lo = min(t.t_dep for t in base)
    hi = max(t.t_arr for t in base) + 2.0 * longest  # room for the later arrivals of the moves
    ctx.grid = np.linspace(lo, hi, int(np.ceil((hi - lo) / ctx.dt)) + 2)
    if len(base) > INDEX_FROM:
        ctx.index = SlabIndex(ctx.grid, SLAB_STEPS, (1 + margin) * separation, max(t.speed_bound for t in base))
    if method == "none":
        return DeconflictionResult(base, "none", find_conflicts(base, separation, margin=margin, dt=ctx.dt))
    if method == "prioritized":
        return _prioritized(ctx, gen, max_orders, max_steps)
    return _negotiate(ctx, gen, max_rounds)
