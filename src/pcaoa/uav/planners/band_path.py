"""Terrain following inside the altitude band: the shortest altitude profile over a ground track (SPEC §9.8).

For a fixed ground track ``(x(s), y(s))`` the altitude profile must stay between the
floor ``T + clearance`` and the ceiling ``min(T + agl_max, alt_max)``. The shortest
such profile is the *taut string* through that tube: the string pulled tight between
the start and the goal heights, which bends only where it touches the floor (from
above) or the ceiling (from below). :func:`taut_string` computes it on samples with
the funnel method: from the last bend, keep the steepest slope to the floor samples and
the flattest slope to the ceiling samples; when the two cross, the string bends at the
sample that set the one crossed.

:func:`band_path` follows the straight ground track from start to goal inside a band
shrunk by ``margin`` on both sides (room for the B-spline smoothing and for the
proof between certification samples), and the ``terrain-follow`` planner
(:mod:`pcaoa.uav.planners.terrain_follow`) returns its points, every ``spacing``, as the
control points of the path; ``corridor`` re-profiles its corridors with :func:`band_profile`. It is a
constructive feasible path for band scenarios (and the band-respecting upper bound of
the reference), not an optimiser: it does not move the ground track.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...errors import ParameterError
from ..safety.threats import threat_index_of
from ..safety.validity import validity_of

if TYPE_CHECKING:
    from ..scenario import Scenario
    from .registry import PlannerOutput

__all__ = ["taut_string", "slope_envelope", "band_tube", "band_profile", "band_path", "band_control_points",
           "without_band", "terrain_follow", "band_ub", "has_band", "SlopeError"]


class SlopeError(ParameterError):
    """No altitude profile within the climb / descent limits fits between the floor and the ceiling of a track.

    ``at`` is the ground point ``(x, y)`` where the tube closes (``None`` when unknown).
    """

    def __init__(self, message: str, at: tuple[float, float] | None = None) -> None:
        super().__init__(message)
        self.at = at


def taut_string(s: NDArray[np.float64], lower: NDArray[np.float64], upper: NDArray[np.float64],
                z0: float, z1: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The shortest polyline from ``(s[0], z0)`` to ``(s[-1], z1)`` with ``lower <= z <= upper`` at every sample.

    Parameters
    ----------
    s
        Increasing abscissae ``(n,)``.
    lower, upper
        The tube at ``s`` (``lower <= upper``; ``z0``, ``z1`` inside at the ends).

    Returns
    -------
    s_bend, z_bend
        The string's vertices (start, bends, end).
    """
    n = s.size
    bs, bz = [float(s[0])], [float(z0)]
    i = 0
    while True:
        ps, pz = bs[-1], bz[-1]
        lo, lo_k, hi, hi_k = -math.inf, -1, math.inf, -1
        bend = None
        for k in range(i + 1, n):
            ds = s[k] - ps
            if k == n - 1:
                end = (z1 - pz) / ds
                if end < lo:
                    bend = (lo_k, float(lower[lo_k]))
                elif end > hi:
                    bend = (hi_k, float(upper[hi_k]))
                break
            a, b = (lower[k] - pz) / ds, (upper[k] - pz) / ds
            if a > hi:  # the floor rises above every line under the ceiling so far: bend under the ceiling
                bend = (hi_k, float(upper[hi_k]))
                break
            if b < lo:  # the ceiling drops below every line over the floor so far: bend over the floor
                bend = (lo_k, float(lower[lo_k]))
                break
            if a > lo:
                lo, lo_k = a, k
            if b < hi:
                hi, hi_k = b, k
        if bend is None:
            bs.append(float(s[-1]))
            bz.append(float(z1))
            return np.array(bs), np.array(bz)
        i = bend[0]
        bs.append(float(s[i]))
        bz.append(bend[1])


def _reach(s: NDArray[np.float64], bound: NDArray[np.float64], rate: float, sign: float) -> NDArray[np.float64]:
    """``sign · max_{j <= k} (sign · bound_j - rate (s_k - s_j))`` at every ``k`` (a forward pass)."""
    if math.isinf(rate):
        return bound.copy()
    v = sign * bound + rate * s
    return sign * (np.maximum.accumulate(v) - rate * s)


def slope_envelope(s: NDArray[np.float64], lower: NDArray[np.float64], upper: NDArray[np.float64],
                   z0: float, z1: float, up: float | None, down: float | None
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The tube of the profiles within the climb / descent limits from ``(s[0], z0)`` to ``(s[-1], z1)``.

    A profile ``z`` with ``lower <= z <= upper`` at the samples and slopes in ``[-tan(down),
    tan(up)]`` must also satisfy ``z_k >= lower_j - tan(up) (s_j - s_k)`` for every sample ``j``
    ahead (it must still climb over ``lower_j``) and ``z_k >= lower_j - tan(down) (s_k - s_j)``
    for every ``j`` behind (it cannot have descended faster); the ceiling likewise from above.
    The tightened bounds ``L`` (the smallest such profile) and ``U`` (the largest) come from one
    forward and one backward pass each (running maxima). Both are themselves within the slope
    limits, so the tube is non-empty (``L <= U``) exactly when a slope-feasible profile exists at
    the samples, and the taut string inside ``[L, U]`` (:func:`taut_string`) is then the
    shortest one: it minimises every convex function of the slope along with the length, so it
    keeps the slopes of ``L`` and ``U`` within the limits.

    Parameters
    ----------
    s, lower, upper
        Increasing abscissae (horizontal arc length) and the tube at them.
    z0, z1
        Heights at the two ends (the tube is pinned there).
    up, down
        Steepest climb / descent angle in degrees (``None``: unlimited).

    Returns
    -------
    L, U
        The tightened tube (``L <= U`` is not checked: :func:`band_profile` reports where it fails).
    """
    tu = math.tan(math.radians(up)) if up is not None and up < 90.0 else math.inf
    td = math.tan(math.radians(down)) if down is not None and down < 90.0 else math.inf
    lo, hi = np.asarray(lower, dtype=float).copy(), np.asarray(upper, dtype=float).copy()
    lo[0] = hi[0] = z0
    lo[-1] = hi[-1] = z1
    r = s[-1] - s[::-1]  # the same passes backwards
    L = np.maximum(_reach(s, lo, td, 1.0), _reach(r, lo[::-1], tu, 1.0)[::-1])
    U = np.minimum(_reach(s, hi, tu, -1.0), _reach(r, hi[::-1], td, -1.0)[::-1])
    return L, U


def band_tube(scenario: Scenario, xy: NDArray[np.float64], margin: float) -> tuple[NDArray, NDArray]:
    """Floor and ceiling of the band (shrunk by ``margin``, kept inside the box) at ground points ``(m, 2)``."""
    ground = np.asarray(scenario.terrain.height(xy[:, 0], xy[:, 1]), dtype=float)
    zlo, zhi = (float(v) for v in np.asarray(scenario.bounds, dtype=float)[2])
    lower = np.maximum(validity_of(scenario).terrain_floor(xy[:, 0], xy[:, 1]) + margin, zlo)
    upper = np.full_like(ground, zhi)
    if getattr(scenario, "agl_max", None) is not None:
        upper = np.minimum(upper, ground + float(scenario.agl_max) - margin)
    if getattr(scenario, "alt_max", None) is not None:
        upper = np.minimum(upper, float(scenario.alt_max) - margin)
    return lower, upper


def band_profile(scenario: Scenario, track: NDArray[np.float64], *, margin: float | None = None,
                 step: float | None = None, slopes: tuple[float | None, float | None] | None = None,
                 threats: bool = False) -> NDArray[np.float64]:
    """The taut string in the band over a ground track from start to goal, ``(m, 3)``.

    Parameters
    ----------
    track
        Ground track ``(k, 2)`` (or ``(k, 3)``: the heights are ignored) from the start's
        ``(x, y)`` to the goal's; the heights at its ends are the start's and the goal's.
    margin
        Distance kept from the floor and the ceiling (default: a fifth of the band's
        width ``agl_max - clearance``, at most 20).
    step
        Sample spacing of the tube along the track (default: a third of the terrain grid
        spacing for a DEM, else 0.5); the track's vertices are always samples.
    slopes
        Steepest climb and descent angles in degrees (``None`` in either: unlimited); with
        them the tube is first tightened by :func:`slope_envelope`, and the string is the
        shortest profile within those limits.
    threats
        Also raise the floor to ``margin`` above the top of every threat cylinder whose disc
        (widened by ``margin``) the track crosses: the profile flies over them (a track that
        passes beside them is unchanged).

    Raises
    ------
    ParameterError
        The shrunk band is empty somewhere on the track (raise ``agl_max``/``alt_max``,
        lower the margin).
    SlopeError
        With ``slopes``: no profile within them fits in the shrunk band (the message says where).
    """
    from ..safety.constraints import resample

    start, goal = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    agl_max = getattr(scenario, "agl_max", None)
    width = (float(agl_max) - scenario.clearance) if agl_max is not None else math.inf
    margin = min(0.2 * width, 20.0) if margin is None else float(margin)
    dx = getattr(scenario.terrain, "dx", None)
    step = (float(dx) / 3.0 if dx else 0.5) if step is None else float(step)
    tr = np.asarray(track, dtype=float)[:, :2]
    if tr.shape[0] < 2 or not np.linalg.norm(np.diff(tr, axis=0), axis=1).sum() > 0:
        raise ParameterError("a ground track needs at least two distinct points")
    xy = resample(np.column_stack([tr, np.zeros(tr.shape[0])]), step)[:, :2]
    sarc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    lower, upper = band_tube(scenario, xy, margin)
    if threats:  # margin above the highest top of the discs (widened by margin) the track crosses
        lower = np.maximum(lower, threat_index_of(scenario).raised_floor(xy[:, 0], xy[:, 1], margin) + margin)
    lower[0], upper[0] = min(lower[0], start[2]), max(upper[0], start[2])
    lower[-1], upper[-1] = min(lower[-1], goal[2]), max(upper[-1], goal[2])
    if np.any(lower > upper):
        k = int(np.argmax(lower - upper))
        raise ParameterError(f"the band shrunk by {margin:g} is empty at ({xy[k, 0]:.1f}, {xy[k, 1]:.1f}) on the "
                             "ground track; widen the band or lower the margin")
    if slopes is not None and any(v is not None for v in slopes):
        lower, upper = slope_envelope(sarc, lower, upper, float(start[2]), float(goal[2]), *slopes)
        gap = lower - upper
        if np.any(gap > 1e-9):
            k = int(np.argmax(gap))
            up, down = (f"{v:g} deg" if v is not None else "unlimited" for v in slopes)
            raise SlopeError(
                f"no altitude profile within the climb limit ({up}) and the descent limit ({down}) fits on this "
                f"ground track: at ({xy[k, 0]:.1f}, {xy[k, 1]:.1f}) it must be at least {lower[k]:.4g} high to clear "
                f"the floor (+ {margin:.3g}) nearby and at most {upper[k]:.4g} to stay under the ceiling and reach the "
                "start and goal heights", at=(float(xy[k, 0]), float(xy[k, 1])))
        upper = np.maximum(upper, lower)  # rounding: the two may cross by a hair where they touch
    sb, zb = taut_string(sarc, lower, upper, float(start[2]), float(goal[2]))
    at = np.union1d(sb, _vertex_arcs(tr))  # the string's bends (track samples) and the track's corners
    out = np.column_stack([np.interp(at, sarc, xy[:, 0]), np.interp(at, sarc, xy[:, 1]), np.interp(at, sb, zb)])
    out[0], out[-1] = start, goal
    return out


def _vertex_arcs(track: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(track, axis=0), axis=1))])


def band_path(scenario: Scenario, *, margin: float | None = None, step: float | None = None) -> NDArray[np.float64]:
    """:func:`band_profile` over the straight ground track from start to goal."""
    ends = np.asarray([scenario.start, scenario.goal], dtype=float)
    return band_profile(scenario, ends, margin=margin, step=step)


def band_control_points(scenario: Scenario, poly: NDArray[np.float64], spacing: float | None = None
                        ) -> NDArray[np.float64]:
    """Interior control points along a polyline every ``spacing`` (default: the DEM grid spacing, else 1)."""
    from ..safety.constraints import resample

    dx = getattr(scenario.terrain, "dx", None)
    h = (float(dx) if dx else 1.0) if spacing is None else float(spacing)
    if not h > 0:
        raise ParameterError(f"spacing must be > 0, got {spacing!r}")
    dense = resample(np.asarray(poly, dtype=float), h / 8.0)
    seg = np.linalg.norm(np.diff(dense, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    m = max(1, math.ceil(arc[-1] / h) - 1)
    at = np.linspace(0.0, arc[-1], m + 2)[1:-1]
    return np.column_stack([np.interp(at, arc, dense[:, j]) for j in range(3)])


def without_band(scenario: Scenario) -> Scenario:
    """The scenario without its altitude band (a corridor search that only needs the floor)."""
    import dataclasses

    return dataclasses.replace(scenario, agl_max=None, alt_max=None)


def terrain_follow(scenario: Scenario, *, n_control: int = 5, rng: Any = None, max_iter: int | None = None,
                   time_limit: float | None = None, spacing: float | None = None, margin: float | None = None
                   ) -> PlannerOutput:
    """Planner ``terrain-follow``: :func:`band_path`, resampled every ``spacing`` as control points.

    ``spacing`` defaults to the terrain grid spacing (DEM) or 1 length unit;
    ``n_control``, ``rng``, ``max_iter`` and ``time_limit`` are not used (the result is
    deterministic). The returned control points are the string's points at that
    spacing, so the number of control points adapts to the track's length.
    """
    from .registry import PlannerOutput

    poly = band_path(scenario, margin=margin)
    ctrl = band_control_points(scenario, poly, spacing)
    return PlannerOutput(control_points=ctrl, path=poly, nfev=0,
                         params={"spacing": spacing, "margin": margin, "bends": int(poly.shape[0] - 2)})


# ------------------------------------------------------------------ the reference's upper bound with a band


def has_band(scenario: Any) -> bool:
    """Whether the scenario sets ``agl_max`` or ``alt_max``."""
    return getattr(scenario, "agl_max", None) is not None or getattr(scenario, "alt_max", None) is not None


def band_ub(scenario: Any, path: NDArray[np.float64]) -> NDArray[np.float64]:
    """The reference's ``ub`` path re-profiled inside the band: the taut string over its ground track.

    The reference's path (SPEC §9.5) flies the upper convex hull of the terrain profile,
    which ignores a ceiling; with a band the shortest profile over the same ground track is
    the taut string in the band, kept ``10 %`` of the band's width (at most 10) off its
    floor and ceiling so that the Lipschitz certificate between samples holds. ``lb1``
    needs no change: it minimises over a superset of the band-feasible points of each
    plane, so it stays a valid (if looser) lower bound.
    """
    agl_max = getattr(scenario, "agl_max", None)
    width = (float(agl_max) - scenario.clearance) if agl_max is not None else 100.0
    return band_profile(scenario, np.asarray(path, dtype=float), margin=min(0.1 * width, 10.0))
