"""The corridor planner's proof stage: the shortest candidate that passes the plan's own proof (SPEC §9.7).

:func:`prove` proves a control net as :func:`~pcaoa.uav.planner.plan` will (the curve and its
output polyline). :func:`prove_candidates` proves the fitted candidates shortest first (a failing
one lifted by twice the margin, up to three times) and, where no smooth fit proved close to the
shortest corridor or re-profiled track, the corridors' polylines as exact curves
(:func:`~.fit.polyline_control_points`).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...safety.lift import prove_curve
from ...spline import smooth
from .band import polyline_length
from .fit import polyline_control_points

__all__ = ["prove", "prove_candidates", "POLYLINE_GAP"]

FloatArray = NDArray[np.float64]

#: when the shortest proven smooth fit is longer than the tightest corridor (or re-profiled track) by more
#: than this fraction, the corridors' polylines are proven as exact curves too (a gap in a wall of threats)
POLYLINE_GAP = 0.005


def prove(scenario: Any, ctrl: FloatArray, *, spacing: float, ds: float) -> tuple[bool, float, dict[str, Any]]:
    """Prove a control net as the plan will: the curve itself and its ``ds`` polyline (SPEC §9.7).

    Uses :func:`pcaoa.uav.safety.lift.prove_curve` (the proof of :func:`pcaoa.uav.safety.constraints.certify`).

    Returns
    -------
    ok : bool
        Both proven (and within the flight limits).
    length : float
        Length of the curve sampled at ``spacing`` (Eq. 3).
    info : dict
        ``min_clearance`` (sampled), ``clearance_lower_bound`` (proven, of ``z - T``) and ``reason``.
    """
    cert, poly, _ = prove_curve(scenario, ctrl, kind="bspline", ds=ds, spacing=spacing)
    length = polyline_length(smooth(ctrl, scenario.start, scenario.goal, ds=spacing))
    ok = bool(cert.feasible and poly.feasible)
    lbs = [c.clearance_lower_bound for c in (cert, poly) if c.clearance_lower_bound is not None]
    return ok, length, {"min_clearance": float(min(cert.min_clearance, poly.min_clearance)),
                        "clearance_lower_bound": float(min(lbs)) if lbs else None,
                        "reason": cert.reason or poly.reason}


def prove_candidates(scenario: Any, cands: list[tuple[str, FloatArray, int]], polys: list[tuple[str, FloatArray, int]],
                     checked: list[dict[str, Any]], repair: Any, *, taut: float, spacing: float, ds: float,
                     margin: float, deadline: float, cut: list[str], polylines: bool
                     ) -> tuple[float, FloatArray, str, int] | None:
    """The shortest candidate ``(label, control points, corridor)`` of ``cands`` that passes the proof.

    A failing one is lifted by ``repair(ctrl, 2^a margin)`` and proven again (three times at most).
    Then, with ``polylines``, where no smooth fit proved within :data:`POLYLINE_GAP` of ``taut`` (the
    shortest corridor or re-profiled track), the polylines ``polys`` (``(label, polyline, corridor)``)
    as exact curves, shortest first. Every proof is appended to ``checked``; ``"proof"``
    to ``cut`` when the deadline stopped it. Returns ``(length, ctrl, label, corridor)`` or ``None``.
    """
    best_out: tuple[float, FloatArray, str, int] | None = None
    lengths = [polyline_length(smooth(c[1], scenario.start, scenario.goal, ds=spacing)) for c in cands]
    for L, (label, ctrl, k) in sorted(zip(lengths, cands, strict=True), key=lambda r: r[0]):
        if best_out is not None and L >= best_out[0]:  # shortest first: the rest cannot beat a proven one
            break
        if best_out is not None and time.perf_counter() > deadline:
            cut.append("proof")
            break
        c = ctrl
        for attempt in range(4):
            ok, length, cinfo = prove(scenario, c, spacing=spacing, ds=ds)
            checked.append({"candidate": label, "attempt": attempt, "proven": ok, "length": length, **cinfo})
            if ok:
                if best_out is None or length < best_out[0]:
                    best_out = (length, c, label, k)
                break
            lifted = repair(ctrl, margin * 2.0 ** (attempt + 1))
            if lifted is None:
                break
            c = lifted
    if polylines and (best_out is None or best_out[0] > (1.0 + POLYLINE_GAP) * taut):
        # narrow passages: no smooth fit proven close to the corridor; the corridor polylines, as exact curves
        poly = _prove_polylines(scenario, polys, checked, spacing=spacing, ds=ds,
                                shorter_than=math.inf if best_out is None else best_out[0])
        best_out = poly or best_out
    return best_out


def _prove_polylines(scenario: Any, polys: list[tuple[str, FloatArray, int]], checked: list[dict[str, Any]], *,
                     spacing: float, ds: float, shorter_than: float = math.inf
                     ) -> tuple[float, FloatArray, str, int] | None:
    """The shortest proven of the polylines as exact curves (:func:`~.fit.polyline_control_points`).

    Tried when no fitted curve proved close to them: in a passage narrower than the fit's deviation (a gap
    in a wall of threat cylinders) the polyline of the continuous segment check is valid where no smooth
    fit is.
    """
    for label, path, k in sorted(polys, key=lambda r: polyline_length(r[1])):
        if polyline_length(path) >= shorter_than:
            break
        ctrl = polyline_control_points(path)
        ok, length, cinfo = prove(scenario, ctrl, spacing=spacing, ds=ds)
        checked.append({"candidate": label, "attempt": 0, "proven": ok, "length": length, **cinfo})
        if ok:
            return length, ctrl, label, k
    return None
