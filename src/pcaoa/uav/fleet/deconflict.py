"""Deconfliction of fixed single-vehicle paths by local changes (SPEC §9.9).

Every vehicle starts from its own single plan flown at cruise speed. A conflict (two airborne
vehicles closer than ``(1 + margin) x separation`` on the proof grid of
:func:`~pcaoa.uav.fleet.separation.find_conflicts`) is resolved by *local* changes of one of the two,
never by re-planning from scratch; the candidate moves, cheapest kind first:

* ``slow``: fly the part before the conflict slower, so the vehicle arrives there later
  (speed never below ``min_speed_ratio x cruise_speed``);
* ``climb`` / ``descend``: a smooth vertical bump of ``±1.25`` or ``2.5 x separation`` over the
  conflict's arc window (raised-cosine ramps of ``4 x separation``);
* ``left`` / ``right``: the same bump sideways;
* ``delay``: a later departure (last resort: weighted more than any other time, and limited by
  ``max_delay_s``).

Geometric moves are kept only if the vehicle's changed path still passes the scenario's
certification (:func:`pcaoa.uav.constraints.certify`). A move is scored by the conflicts it leaves
(total conflicting time, dominant) and then by its cost: the added length, plus
``0.1 x cruise_speed`` per second of later arrival, plus ``2 x cruise_speed`` per second beyond the
makespan budget (``1.25 x`` the longest single flight after the first departure), plus
``0.5 x cruise_speed`` per second of departure delay.

Two methods:

``prioritized``
    Vehicles in an order (longest flight first, then random orders on failure); each one is
    changed until it is free of conflicts with those already fixed.
``negotiate``
    The joint repair after the paper's parallel-compact idea: every vehicle is a module, the
    conflict list is the communication; in each round every vehicle in conflict proposes its best
    move against all others' current trajectories, and the proposals are accepted in order of
    benefit, one vehicle per conflicting pair, until no conflict is left.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import ParameterError
from .separation import Conflict, find_conflicts, grid_step
from .trajectory import Trajectory

__all__ = ["DeconflictionLimits", "DeconflictionResult", "deconflict", "METHODS"]

METHODS = ("prioritized", "negotiate", "none")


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
    dt: float
    base: list[Trajectory]


def _measure(trs: Sequence[Trajectory], i: int, ctx: _Ctx) -> tuple[float, list[Conflict]]:
    cs = find_conflicts(trs, ctx.separation, margin=ctx.margin, only=i, dt=ctx.dt)
    return sum(c.t1 - c.t0 + ctx.dt for c in cs), cs


def _cost(tr: Trajectory, base: Trajectory, ctx: _Ctx) -> float:
    v = tr.cruise_speed
    over = max(0.0, tr.t_arr - ctx.budget_end)
    return ((tr.length - base.length) + 0.1 * v * max(0.0, tr.t_arr - base.t_arr) + 2.0 * v * over
            + 0.5 * v * tr.delay)


def _candidates(i: int, tr: Trajectory, c: Conflict, ctx: _Ctx) -> list[tuple[str, Trajectory]]:
    sep, lim = ctx.separation, ctx.limits
    out: list[tuple[str, Trajectory]] = []
    s_a, s_b = float(tr.arc_at(np.array([c.t0]))[0]), float(tr.arc_at(np.array([c.t1]))[0])
    duration = c.t1 - c.t0 + 2 * sep / tr.cruise_speed
    # later arrival at the conflict: slow the segments before it
    arc = tr.arc
    k = int(np.searchsorted(arc, max(0.0, s_a - sep)))
    if k > 0 and lim.min_speed_ratio < 1:
        t_before = float(tr.times[k] - tr.t_dep)
        for mult in (0.5, 1.0, 2.0):
            f = t_before / (t_before + mult * duration)
            if f >= lim.min_speed_ratio - 1e-12:
                out.append((f"slow x{f:.3f}", tr.with_slowdown(0, k, f, lim.min_speed_ratio * tr.cruise_speed)))
    max_off = 2.5 * sep if lim.max_offset is None else lim.max_offset
    ramp = 4.0 * sep
    for h in (1.25 * sep, 2.5 * sep):
        if h > max_off + 1e-12:
            continue
        kinds = [("climb", h, False), ("descend", -h, False)]
        if lim.lateral:
            kinds += [("left", h, True), ("right", -h, True)]
        for name, hh, lat in kinds:
            cand = tr.with_offset(s_a - sep, s_b + sep, hh, ramp, lateral=lat)
            if ctx.feasible(i, cand):
                out.append((f"{name} {abs(hh):.3g}", cand))
    for mult in (1.0, 2.0):
        d = mult * duration
        if lim.max_delay_s is None or tr.delay + d <= lim.max_delay_s + 1e-12:
            out.append((f"delay {d:.3g}s", tr.with_delay(d)))
    return out


def _best_move(i: int, trs: list[Trajectory], c: Conflict, ctx: _Ctx, gi: int | None = None
               ) -> tuple[float, float, str, Trajectory] | None:
    """Best candidate move of ``trs[i]`` (vehicle ``gi`` of the fleet, default ``i``) against ``trs``."""
    gi = i if gi is None else gi
    best: tuple[float, float, str, Trajectory] | None = None
    for name, cand in _candidates(gi, trs[i], c, ctx):
        trial = list(trs)
        trial[i] = cand
        bad, _ = _measure(trial, i, ctx)
        key = (bad, _cost(cand, ctx.base[gi], ctx))
        if best is None or key < best[:2]:
            best = (key[0], key[1], name, cand)
    return best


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


def _negotiate(ctx: _Ctx, rng: np.random.Generator, max_rounds: int) -> DeconflictionResult:
    trs = list(ctx.base)
    moves: list[dict[str, Any]] = []
    left = find_conflicts(trs, ctx.separation, margin=ctx.margin, dt=ctx.dt)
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
        for i, c in first.items():  # every module proposes against the others' current trajectories
            bad, _ = _measure(trs, i, ctx)
            mv = _best_move(i, trs, c, ctx)
            if mv is not None and mv[0] < bad - 1e-12:
                proposals.append((-(bad - mv[0]), mv[1], float(rng.random()), i, mv))
        if not proposals:
            break
        proposals.sort(key=lambda p: p[:3])
        moved: set[int] = set()
        for _, _, _, i, mv in proposals:
            if partners[i] & moved:
                continue
            trs[i] = mv[3]
            moved.add(i)
            moves.append({"vehicle": trs[i].id, "move": mv[2], "round": rounds})
        left = find_conflicts(trs, ctx.separation, margin=ctx.margin, dt=ctx.dt)
    return DeconflictionResult(trs, "negotiate", left, moves, rounds=rounds)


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
        Orders tried and moves per vehicle (``prioritized``); rounds (``negotiate``).
    """
    if method not in METHODS:
        raise ParameterError(f"unknown deconfliction method {method!r}; methods are {', '.join(METHODS)}")
    base = list(trajectories)
    limits = limits or DeconflictionLimits()
    gen = np.random.default_rng(rng)
    longest = max(t.flight_time for t in base)
    ctx = _Ctx(float(separation), float(margin), limits, feasible or (lambda i, t: True),
               min(t.t_dep for t in base) + 1.25 * longest, grid_step(base, separation, margin), base)
    if method == "none":
        return DeconflictionResult(base, "none", find_conflicts(base, separation, margin=margin, dt=ctx.dt))
    if method == "prioritized":
        return _prioritized(ctx, gen, max_orders, max_steps)
    return _negotiate(ctx, gen, max_rounds)
