"""Random scenarios: analytic terrain with random peaks, off-diagonal start and goal, threats.

:func:`random_scenario` draws a complete scenario document (SPEC §9.2) from a seed, for
benchmarks and property tests: the ``paper`` base terrain (Eq. 1) plus random Gaussian
peaks (Eq. 2) as in :mod:`pcaoa.uav.presets`, a start and a goal anywhere above the
terrain (far apart, their ground track not along the diagonal ``x = y``), one peak
across the direct line so that the straight path is usually blocked, and optional
threat cylinders near that line that keep the start and the goal outside. With
``wall=True`` a ridge higher than the box top is laid across the whole box between
start and goal: no feasible path exists (the case a planner must report as
``lb1 = inf``).

The same seed and options give the same document; every document loads with
:func:`pcaoa.uav.scenario.scenario_from_dict`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import ParameterError
from .presets import PAPER_BASE
from .safety.builtin import terrain_floor
from .world.terrain import AnalyticTerrain, Peak

__all__ = ["random_scenario"]

#: smallest angle (degrees) between the start-goal ground track and the diagonal x = y
MIN_DIAGONAL_ANGLE = 10.0


#: most peaks / threats of a random scenario, largest box side: the planners evaluate every peak at every
#: sample, so a million peaks never finish; a side beyond 1e9 makes coordinates the reader refuses (1e12 limit)
MAX_RANDOM_PEAKS, MAX_RANDOM_THREATS, MAX_RANDOM_SIZE = 500, 100, 1e9


def _check(name: str, value: Any, low: float, *, integer: bool = False, open_low: bool = False,
           high: float = math.inf) -> float:
    ok_type = isinstance(value, (int, np.integer)) if integer else isinstance(value, (int, float, np.integer,
                                                                                         np.floating))
    if isinstance(value, bool) or not ok_type or not math.isfinite(float(value)):
        kind = "an integer" if integer else "a finite number"
        raise ParameterError(f"random_scenario: {name} must be {kind}, got {value!r}")
    v = float(value)
    if v < low or (open_low and v == low):
        raise ParameterError(f"random_scenario: {name} must be {'>' if open_low else '>='} {low:g}, got {v:g}")
    if v > high:
        raise ParameterError(f"random_scenario: {name} must be at most {high:g}, got {value}")
    return v


def _angle_to_diagonal(d: np.ndarray) -> float:
    """Angle in degrees (0..90) between the horizontal direction ``d`` and the line x = y."""
    ang = math.degrees(math.atan2(float(d[1]), float(d[0]))) % 180.0
    return abs(ang - 45.0) if abs(ang - 45.0) <= 90.0 else 180.0 - abs(ang - 45.0)


def random_scenario(seed: int, *, peaks: int = 10, clearance: float = 0.0, threats: int = 0,
                    size: float = 100.0, wall: bool = False, name: str | None = None) -> dict[str, Any]:
    """A random valid scenario document.

    Parameters
    ----------
    seed
        Seed (``>= 0``); the same seed and options give the same document.
    peaks
        Number of random Gaussian peaks (1 to :data:`MAX_RANDOM_PEAKS`; one of them is placed across the direct
        line from start to goal). Heights are 35-90 % of the box height, attenuations 6-11 %
        of ``size`` (the presets' range).
    clearance
        Required height above the terrain (``>= 0``); start and goal respect it.
    threats
        Number of no-fly cylinders (0 to :data:`MAX_RANDOM_THREATS`; radius 4-8 % of ``size``, top 50-120 % of the box
        height), centred near the direct line; start and goal stay outside them.
    size
        Box side: ``x, y, z`` in ``[0, size]`` (the presets: 100; from 1 to :data:`MAX_RANDOM_SIZE`).
    wall
        Add a ridge higher than the box top across the whole box between start and goal, so
        that no feasible path exists.
    name
        Scenario name (default ``random-<seed>``, with ``-wall`` when ``wall``).

    Returns
    -------
    dict
        A scenario document (``"version": 1``).

    Raises
    ------
    ParameterError
        If an option is out of range.

    Examples
    --------
    >>> from pcaoa.uav.scenario import scenario_from_dict
    >>> doc = random_scenario(3, peaks=6, threats=2)
    >>> sc = scenario_from_dict(doc)
    >>> sc.name, len(sc.terrain.peaks), len(sc.threats)
    ('random-3', 6, 2)
    """
    seed_v = int(_check("seed", seed, 0, integer=True))
    n_peaks = int(_check("peaks", peaks, 1, integer=True, high=MAX_RANDOM_PEAKS))
    clear = _check("clearance", clearance, 0.0)
    n_threats = int(_check("threats", threats, 0, integer=True, high=MAX_RANDOM_THREATS))
    side = _check("size", size, 1.0, high=MAX_RANDOM_SIZE)
    if clear > 0.25 * side:
        raise ParameterError(f"random_scenario: clearance {clear:g} leaves no room in a box of height {side:g} "
                             f"(use at most {0.25 * side:g})")
    rng = np.random.default_rng(np.random.SeedSequence([seed_v, 0x5CE7A]))
    base = dict(PAPER_BASE)
    top = side
    for _attempt in range(1000):
        start, goal = _endpoints_xy(rng, side)
        pk = _peaks(rng, n_peaks, side, start, goal)
        if wall:
            pk += _wall(start, goal, side)
        terrain = AnalyticTerrain(base, [Peak(*p) for p in pk])
        zs = _altitude(rng, terrain, start, clear, side, top)
        zg = _altitude(rng, terrain, goal, clear, side, top)
        if zs is None or zg is None:
            continue
        S, G = np.array([*start, zs]), np.array([*goal, zg])
        thr = _threats(rng, n_threats, side, S, G)
        if thr is None:
            continue
        break
    else:  # pragma: no cover - each attempt succeeds with high probability
        raise ParameterError(f"random_scenario: no valid scenario found for seed {seed_v} with these options")
    label = name if name is not None else f"random-{seed_v}{'-wall' if wall else ''}"
    opts = f"seed {seed_v}, {n_peaks} peaks, clearance {clear:g}, {n_threats} threats, size {side:g}"
    return {
        "version": 1,
        "name": label,
        "description": f"random scenario ({opts}{', wall above the box' if wall else ''})",
        "bounds": {"x": [0.0, side], "y": [0.0, side], "z": [0.0, top]},
        "start": [float(v) for v in S],
        "goal": [float(v) for v in G],
        "terrain": {
            "kind": "analytic",
            "combine": "sum",
            "base": base,
            "peaks": [{"x": float(x), "y": float(y), "height": float(h), "sx": float(sx), "sy": float(sy)}
                      for x, y, h, sx, sy in pk],
        },
        "clearance": clear,
        "threats": thr,
        "limits": {"max_climb_deg": None, "max_turn_deg": None},
    }


def _endpoints_xy(rng: np.random.Generator, side: float) -> tuple[np.ndarray, np.ndarray]:
    """Start and goal ground positions: at least 60 % of the side apart, off the diagonal."""
    inset = 0.02 * side
    while True:
        a = rng.uniform(inset, side - inset, 2)
        b = rng.uniform(inset, side - inset, 2)
        d = b - a
        if np.hypot(*d) < 0.6 * side:
            continue
        if _angle_to_diagonal(d) < MIN_DIAGONAL_ANGLE:
            continue
        return a, b


def _peaks(rng: np.random.Generator, n: int, side: float, start: np.ndarray,
           goal: np.ndarray) -> list[tuple[float, float, float, float, float]]:
    """``n`` peaks ``(x, y, height, sx, sy)``; the first one sits across the direct line."""
    out = []
    for k in range(n):
        if k == 0:  # block the direct line, somewhere in its middle part
            c = start + rng.uniform(0.35, 0.65) * (goal - start)
            c = c + rng.normal(0.0, 0.03 * side, 2)
        else:
            c = rng.uniform(0.0, side, 2)
        h = rng.uniform(0.35, 0.9) * side
        sx = rng.uniform(0.06, 0.11) * side
        sy = sx * rng.uniform(0.8, 1.25)
        out.append((float(c[0]), float(c[1]), float(h), float(sx), float(sy)))
    return out


def _wall(start: np.ndarray, goal: np.ndarray, side: float) -> list[tuple[float, float, float, float, float]]:
    """Overlapping peaks twice the box height along the perpendicular bisector of the start-goal track."""
    mid = 0.5 * (start + goal)
    d = (goal - start) / np.hypot(*(goal - start))
    perp = np.array([-d[1], d[0]])
    s = 0.06 * side
    step = 0.5 * s  # adjacent peaks overlap: the ridge between them stays above 1.8 x their height
    n = int(math.ceil(1.5 * side / step))
    return [(float(p[0]), float(p[1]), 2.0 * side, s, s)
            for p in (mid + (k - n) * step * perp for k in range(2 * n + 1))]


def _altitude(rng: np.random.Generator, terrain: AnalyticTerrain, xy: np.ndarray, clearance: float, side: float,
              top: float) -> float | None:
    """An altitude above the terrain + clearance at ``xy`` (1-15 % of the side above it), or None."""
    ground = float(terrain_floor(terrain, clearance, xy[0], xy[1]))
    z = ground + rng.uniform(0.01, 0.15) * side
    if z > top - 0.05 * side:
        return None
    return max(float(z), 0.0)


def _threats(rng: np.random.Generator, n: int, side: float, S: np.ndarray,
             G: np.ndarray) -> list[dict[str, float]] | None:
    """``n`` threat cylinders near the direct line, none containing the start or the goal."""
    out: list[dict[str, float]] = []
    d = G[:2] - S[:2]
    perp = np.array([-d[1], d[0]]) / np.hypot(*d)
    for _ in range(n):
        for _try in range(100):
            r = rng.uniform(0.04, 0.08) * side
            c = S[:2] + rng.uniform(0.2, 0.8) * d + rng.uniform(-0.2, 0.2) * side * perp
            keep = r + 0.03 * side
            if min(np.hypot(*(c - S[:2])), np.hypot(*(c - G[:2]))) > keep:
                top = rng.uniform(0.5, 1.2) * side
                out.append({"x": float(c[0]), "y": float(c[1]), "radius": float(r), "top": float(top)})
                break
        else:
            return None
    return out
