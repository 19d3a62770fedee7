"""Space-time trajectories: a polyline flown at a piecewise-constant speed after a departure time.

A :class:`Trajectory` is a polyline ``path`` (``m`` vertices) and one speed per segment
(``speeds``, each at most the leg's full speed: ``cruise_speed``, or in a wind the ground speed at
that airspeed), flown from ``t_dep`` on. Position is linear in time on
every segment, so the vertices with their times (:meth:`Trajectory.samples`) give the trajectory
*exactly* under linear interpolation. The vehicle is airborne from ``t_dep`` to ``t_arr`` only.

Local changes used by deconfliction (each returns a new trajectory and keeps the vertex count):
:meth:`Trajectory.with_offset` (a smooth vertical or lateral bump over an arc window, raised-cosine
ramps), :meth:`Trajectory.with_slowdown` (a factor on the speeds of a segment range) and
:meth:`Trajectory.with_delay`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from ..wind import Wind, WindError, leg_ground_speeds, max_ground_speed, wind_reason

__all__ = ["Trajectory", "positions"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Trajectory:
    """A polyline flown at piecewise-constant speed.

    Attributes
    ----------
    id
        The vehicle.
    path
        ``(m, 3)`` vertices from start to goal.
    speeds
        ``(m - 1,)`` ground speed on each segment (``0 < speeds <= full_speeds``).
    t_dep
        Departure time (seconds).
    cruise_speed
        The airspeed; in calm air also the largest allowed speed.
    departure_s
        Earliest departure the scenario allows (``delay = t_dep - departure_s``).
    wind
        The wind (``None``: calm). Speeds are ground speeds; a leg's largest one is its ground
        speed at ``cruise_speed`` airspeed (:attr:`full_speeds`, SPEC §9.12).
    """

    id: str
    path: FloatArray
    speeds: FloatArray
    t_dep: float
    cruise_speed: float
    departure_s: float = 0.0
    wind: Wind | None = None

    @staticmethod
    def at_cruise(vid: str, path: FloatArray, cruise_speed: float, departure_s: float = 0.0,
                  wind: Wind | None = None) -> Trajectory:
        """The path flown at full speed from ``departure_s``: ``cruise_speed`` (the airspeed) in calm air,
        else each leg's ground speed in ``wind`` at that airspeed (:func:`pcaoa.uav.wind.leg_ground_speeds`).

        Raises
        ------
        WindError
            A leg cannot be flown in the wind (cross wind at least the airspeed, or blown backwards).
        """
        p = np.asarray(path, dtype=float)
        tr = Trajectory(vid, p, np.full(p.shape[0] - 1, float(cruise_speed)), float(departure_s),
                        float(cruise_speed), float(departure_s), None if wind is None or wind.calm else wind)
        if tr.wind is None:
            return tr
        why = wind_reason(p, float(cruise_speed), tr.wind)
        if why is not None:
            raise WindError(f"vehicle {vid!r}: {why}")
        return replace(tr, speeds=tr.full_speeds)

    # ----------------------------------------------------------------- geometry and timing
    # (cached: a trajectory never changes; the local changes below return new ones)
    @cached_property
    def seg_lengths(self) -> FloatArray:
        return np.linalg.norm(np.diff(self.path, axis=0), axis=1)

    @cached_property
    def arc(self) -> FloatArray:
        """Arc length at each vertex."""
        return np.concatenate([[0.0], np.cumsum(self.seg_lengths)])

    @cached_property
    def times(self) -> FloatArray:
        """Time at each vertex."""
        return self.t_dep + np.concatenate([[0.0], np.cumsum(self.seg_lengths / self.speeds)])

    @cached_property
    def length(self) -> float:
        return float(self.seg_lengths.sum())

    @cached_property
    def t_arr(self) -> float:
        return float(self.times[-1])

    @property
    def flight_time(self) -> float:
        return self.t_arr - self.t_dep

    @property
    def delay(self) -> float:
        return self.t_dep - self.departure_s

    @property
    def max_speed(self) -> float:
        return float(self.speeds.max())

    @cached_property
    def full_speeds(self) -> FloatArray:
        """Each leg's speed at full airspeed: ``cruise_speed`` in calm air, else its ground speed in the wind."""
        if self.wind is None:
            return np.full(self.speeds.shape, self.cruise_speed)
        return leg_ground_speeds(self.path, self.cruise_speed, self.wind)

    @property
    def speed_bound(self) -> float:
        """A bound of every leg's speed whatever the path: ``cruise_speed + |wind|`` (``max_ground_speed``)."""
        return max_ground_speed(self.cruise_speed, self.wind)

    def samples(self) -> FloatArray:
        """``(m, 4)`` rows ``[t, x, y, z]``: exact under linear interpolation in ``t``."""
        return np.column_stack([self.times, self.path])

    def position(self, t: FloatArray) -> FloatArray:
        """Positions ``(k, 3)`` at times ``t`` (clamped to the start before departure, the goal after)."""
        return positions(self.times, self.path, np.asarray(t, dtype=float))

    def arc_at(self, t: FloatArray) -> FloatArray:
        """Arc length reached at times ``t``."""
        return np.interp(np.asarray(t, dtype=float), self.times, self.arc)

    def slow_segments(self, tol: float = 1e-9) -> list[dict[str, float]]:
        """Runs of segments flown below cruise speed: ``{from_m, to_m, speed}`` (arc from the start)."""
        arc, out = self.arc, []
        slow = self.speeds < self.full_speeds * (1 - tol)
        i, n = 0, len(self.speeds)
        while i < n:
            if not slow[i]:
                i += 1
                continue
            j = i
            while j + 1 < n and slow[j + 1] and abs(self.speeds[j + 1] - self.speeds[i]) <= tol * self.cruise_speed:
                j += 1
            out.append({"from": float(arc[i]), "to": float(arc[j + 1]), "speed": float(self.speeds[i])})
            i = j + 1
        return out

    # ------------------------------------------------------------------------ local changes
    def with_offset(self, s0: float, s1: float, height: float, ramp: float, *, lateral: bool = False) -> Trajectory:
        """Shift the path by ``height`` over the arc window ``[s0, s1]``, with raised-cosine ramps of ``ramp``.

        ``lateral=False``: upwards (``height > 0``) or downwards; ``lateral=True``: horizontally, to the
        left of the direction of flight for ``height > 0``. Start and goal never move; the speeds of the
        segments are kept (their times change with their lengths).
        """
        arc = self.arc
        L = arc[-1]
        a, b = max(0.0, s0), min(L, s1)
        w = np.ones_like(arc)
        r = max(float(ramp), 1e-9)
        lo = arc < a
        w[lo] = 0.5 * (1 + np.cos(np.pi * np.clip((a - arc[lo]) / r, 0.0, 1.0)))
        hi = arc > b
        w[hi] = 0.5 * (1 + np.cos(np.pi * np.clip((arc[hi] - b) / r, 0.0, 1.0)))
        w[0] = w[-1] = 0.0
        p = self.path.copy()
        if lateral:
            d = np.gradient(self.path[:, :2], axis=0)
            nrm = np.linalg.norm(d, axis=1, keepdims=True)
            left = np.column_stack([-d[:, 1], d[:, 0]]) / np.maximum(nrm, 1e-12)
            p[:, :2] += height * w[:, None] * left
        else:
            p[:, 2] += height * w
        if self.wind is None:
            return replace(self, path=p)
        moved = replace(self, path=p)  # in a wind, each leg keeps its fraction of the (new) full ground speed
        return replace(moved, speeds=moved.full_speeds * (self.speeds / self.full_speeds))

    def at_full_speed(self) -> Trajectory:
        """The same path and departure at full speed on every leg (slowdowns undone)."""
        return replace(self, speeds=self.full_speeds.copy())

    def with_slowdown(self, i0: int, i1: int, factor: float, min_ratio: float) -> Trajectory:
        """Multiply the speeds of segments ``i0 .. i1 - 1`` by ``factor``, never below ``min_ratio`` x full speed."""
        v = self.speeds.copy()
        v[i0:i1] = np.maximum(v[i0:i1] * float(factor), float(min_ratio) * self.full_speeds[i0:i1])
        return replace(self, speeds=v)

    def with_delay(self, extra: float) -> Trajectory:
        """Depart ``extra`` seconds later."""
        return replace(self, t_dep=self.t_dep + float(extra))


def positions(times: FloatArray, path: FloatArray, t: FloatArray) -> FloatArray:
    """Linear interpolation of the vertices ``path`` at times ``times``, evaluated at ``t``."""
    return np.column_stack([np.interp(t, times, path[:, k]) for k in range(3)])
