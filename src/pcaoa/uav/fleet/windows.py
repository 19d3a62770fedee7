"""Time-windowed no-fly zones in a fleet (SPEC §9.11, ``active: [t0, t1]`` in seconds of the fleet's clock).

A zone with a window holds only during it: a vehicle may fly through it before ``t0`` or after
``t1``. :func:`plan_fleet <pcaoa.uav.fleet.plan.plan_fleet>` uses the windows this way:

1. each vehicle is planned without its windowed zones (:func:`relaxed`);
2. a vehicle whose trajectory at its planned timing is inside a windowed zone during its
   window is planned again with that zone always active (:func:`violated_zones`);
3. the deconfliction accepts a move only if the moved trajectory still keeps out of every
   zone during its window, and the final proof of each vehicle adds, for every windowed zone,
   the proof (SPEC §9.7) that the part of its trajectory flown during the window is outside the
   zone (:func:`window_certification`).

A zone without a window is always active, as for single plans.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from ..safety.constraints import Certification
    from ..safety.zones import NoFlyZone
    from .trajectory import Trajectory

__all__ = ["windowed", "relaxed", "during", "window_certification", "violated_zones", "with_zones_always_active"]


def windowed(scenario: Any) -> tuple[NoFlyZone, ...]:
    """The scenario's zones that hold only during a time window."""
    return tuple(z for z in getattr(scenario, "no_fly", ()) if z.active is not None)


def relaxed(scenario: Any) -> Any:
    """The scenario without its windowed zones (the same object when it has none)."""
    if not windowed(scenario):
        return scenario
    return replace(scenario, no_fly=tuple(z for z in scenario.no_fly if z.active is None))


def with_zones_always_active(scenario: Any, zones: tuple[NoFlyZone, ...]) -> Any:
    """``relaxed(scenario)`` with ``zones`` added as always active."""
    base = relaxed(scenario)
    return replace(base, no_fly=tuple(base.no_fly) + tuple(replace(z, active=None) for z in zones))


def during(tr: Trajectory, t0: float, t1: float) -> NDArray[np.float64] | None:
    """The part of the trajectory flown during ``[t0, t1]`` as a polyline (``None``: not airborne then)."""
    a, b = max(float(t0), tr.t_dep), min(float(t1), tr.t_arr)
    if a > b:
        return None
    inner = (tr.times > a) & (tr.times < b)
    pts = np.vstack([tr.position(np.array([a])), tr.path[inner], tr.position(np.array([b]))])
    return pts


def _failures(scenario: Any, tr: Trajectory, spacing: float) -> Iterator[tuple[NoFlyZone, Certification]]:
    """Each windowed zone the trajectory is not proven to keep out of during its window, with the failing proof."""
    from ..safety.constraints import certify

    for z in windowed(scenario):
        sub = during(tr, *z.active)
        if sub is None:
            continue
        if np.linalg.norm(np.diff(sub, axis=0), axis=1).sum() <= 0.0:  # airborne for one instant of the window
            if not bool(z.contains(*sub[0])):
                continue
            sub = np.vstack([sub[0], sub[0] + np.array([1e-6, 0.0, 0.0])])  # inside: a tiny piece, to fail
        cert = certify(with_zones_always_active(scenario, (z,)), sub, spacing)
        if not cert.feasible:
            yield z, cert


def window_certification(scenario: Any, tr: Trajectory, spacing: float) -> Certification | None:
    """The failing proof of the first windowed zone the trajectory enters during its window (``None``: none)."""
    return next((cert for _, cert in _failures(scenario, tr, spacing)), None)


def violated_zones(scenario: Any, tr: Trajectory, spacing: float) -> tuple[NoFlyZone, ...]:
    """The windowed zones the trajectory is not proven to keep out of during their windows."""
    return tuple(z for z, _ in _failures(scenario, tr, spacing))
