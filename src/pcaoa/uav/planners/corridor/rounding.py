"""Corridors rounded for the turn limits, kept out of the threat cylinders they pass beside (SPEC §9.8).

A fillet of radius ``R`` shortcuts its corner on the inside. Where a corridor bends around a
threat cylinder of radius ``ρ < R`` (it was pulled taut against it), the arc cuts into the
cylinder: a vehicle that cannot turn tighter than ``R`` cannot hug it. The shortest way
around is then an arc of radius ``R`` that holds the cylinder on its inner side, touching
it where the corridor did. So for every cylinder a rounded corridor enters, a *virtual*
cylinder of radius ``R`` (plus the threat margin) is put there, tangent to the real one at
the corridor's closest point and containing it, the corridor is pulled taut again around
both (:func:`~.band.tighten`), and its corners are rounded again: its bends around the
virtual cylinder have the fillet's radius, so the arcs no longer cut in. Cylinders the
corridor flies over are left alone (the fit lifts it over them).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...fillet import fillet_track
from ...vehicle import turn_limits
from .band import polyline_length, resample_arclength, tighten
from .search import Corridor

__all__ = ["round_corridors", "FILLET_FACTOR"]

FloatArray = NDArray[np.float64]

#: fillet radius of the corridors' corners, times ``min_turn_radius``: the fitted spline deviates from its
#: corridor by up to ``fit_tol``, so the corners are rounded with room to spare
FILLET_FACTOR = 1.5

#: re-tightenings around the virtual cylinders, each with them grown by what the rounded track still lacked
ROUNDS = 3


def _entered(scenario: Any, corridor: FloatArray, track: FloatArray, margin: float, scale: float
             ) -> list[tuple[Any, FloatArray]]:
    """The threats the corridor passes beside whose disc (widened by ``margin``) the rounded track enters.

    Each with the corridor's point closest to the threat's axis.
    """
    dense = resample_arclength(corridor, 0.25 * scale)
    rounded = resample_arclength(track, 0.25 * scale)
    out = []
    for th in tuple(getattr(scenario, "threats", ()) or ()):
        d = np.hypot(dense[:, 0] - th.x, dense[:, 1] - th.y)
        if d.min() < th.radius:  # the corridor flies over this one
            continue
        below = rounded[:, 2] < th.top + margin
        if np.any(below & (np.hypot(rounded[:, 0] - th.x, rounded[:, 1] - th.y) < th.radius + margin)):
            out.append((th, dense[int(np.argmin(d))]))
    return out


def _gap(track: FloatArray, th: Any, scale: float) -> float:
    """Smallest horizontal distance from the track (sampled at ``0.05`` times the scale) to the cylinder's side."""
    d = resample_arclength(track, 0.05 * scale)
    return float(np.hypot(d[:, 0] - th.x, d[:, 1] - th.y).min() - th.radius)


def _virtual(th: Any, near: FloatArray, radius: float) -> Any:
    """A cylinder of ``radius`` containing ``th``, tangent to it at the point nearest to ``near``."""
    inward = np.array([th.x - near[0], th.y - near[1]])
    inward /= max(float(np.hypot(*inward)), 1e-12)
    shift = max(radius - float(th.radius), 0.0)
    return dataclasses.replace(th, x=float(th.x + shift * inward[0]), y=float(th.y + shift * inward[1]),
                               radius=float(max(radius, th.radius)))


def round_corridors(scenario: Any, corridors: list[Corridor], *, scale: float, margin: float = 0.05,
                    threat_margin: float = 0.0, normal_margin: float = 0.0) -> list[Corridor]:
    """Corridors with their corners rounded by fillets of ``FILLET_FACTOR`` times ``min_turn_radius`` (SPEC 9.8).

    A corner turning by ``θ`` becomes an arc of that radius sampled every ``0.25`` (times the
    scale), also at most ``max_turn_deg`` per vertex; the fit then follows a track whose
    curvature is within the limit, and the proof checks the curve. A rounded corridor that
    enters a threat cylinder it passed beside is pulled taut again around a virtual cylinder of
    the fillet's radius there (module docstring) and rounded again (``info["virtual_threats"]``
    counts them); ``margin``, ``threat_margin`` and ``normal_margin`` are the tightening's.
    """
    radius, max_turn = turn_limits(scenario)
    r = FILLET_FACTOR * float(radius) if radius is not None else 0.5 * scale
    out = []
    for c in corridors:
        track, smallest = fillet_track(c.path, r, step=0.25 * scale, max_turn_deg=max_turn)
        hit = _entered(scenario, c.path, track, threat_margin, scale)
        extra: dict[str, Any] = {}
        grow = np.zeros(len(hit))
        for attempt in range(ROUNDS if hit else 0):  # the re-rounded corners may still cut in a little: grow
            virtual = tuple(_virtual(th, near, r + threat_margin + g) for (th, near), g in zip(hit, grow, strict=True))
            around = dataclasses.replace(scenario, threats=tuple(scenario.threats) + virtual)
            path, _ = tighten(around, c.path, margin=margin, levels=(2.0,), iterations=100, scale=scale,
                              threat_margin=threat_margin, normal_margin=normal_margin)
            track, smallest = fillet_track(path, r, step=0.25 * scale, max_turn_deg=max_turn)
            extra = {"virtual_threats": len(virtual), "virtual_rounds": attempt + 1}
            short = np.array([threat_margin - _gap(track, th, scale) for th, _ in hit])
            if np.all(short <= 0.1 * threat_margin):
                break
            grow += np.maximum(short, 0.0) + 0.02 * scale
        out.append(Corridor(path=track, lattice_length=c.lattice_length, shortcut_length=c.shortcut_length,
                            length=polyline_length(track), route=c.route,
                            info={**c.info, "fillet_radius": r, "smallest_fillet": smallest, **extra}))
    out.sort(key=lambda c: c.length)
    return out
