"""One validity model of a scenario: margins of points, safe segments, and the proof of a curve (SPEC §9.7).

Everything that decides whether a place or a path is safe goes through :class:`Validity`. Its
*margins* are signed distances to the three constraints (``>= 0`` means satisfied):

* ``terrain``: ``z - T(x, y) - clearance`` (``z - T`` is reported separately as the clearance);
* ``threat``: ``min_t max(d_t - r_t, z - top_t)`` over the no-fly cylinders, capped at
  ``threat_cap`` (default 10 × :func:`scale_of`), which keeps it 1-Lipschitz;
* ``box``: the distance to the nearest face of the box (negative outside);
* ``agl`` and ``alt`` when the scenario has an altitude band (SPEC §9.8): ``agl_max - (z - T)``
  and ``alt_max - z``;
* ``no_fly`` when it has no-fly zones (SPEC §9.11): the signed 3-D distance to the zones, capped
  like the threats (:mod:`pcaoa.uav.safety.zones`).

The terms come from the constraint list of :mod:`pcaoa.uav.safety` (each constraint's margin,
Lipschitz rule and floor); a new constraint kind registered there is proven here unchanged.

Against the source DEM (SPEC §9.10): a terrain with ``envelope(x, y) -> (lower, upper, source)``
(a coarsened :class:`~pcaoa.uav.world.dem.DEMTerrain`) has its terrain margin taken above ``upper``
and its ``agl`` margin below ``lower``, both Lipschitz grids with ``lower <= source <= upper``;
``z - T`` is reported against ``source``. A terrain's ``vertical_error`` is added to the
clearance and taken from ``agl_max`` (:attr:`Validity.clearance`, :attr:`Validity.agl_max`).

Proof of a curve
----------------
A curve (a polyline, or the project's spline through a control net) is cut into pieces by
parameter. On a piece whose arc length is at most ``ℓ`` and whose end margins are ``g0, g1``, a
margin that is ``K``-Lipschitz in arc length is at least ``(g0 + g1)/2 - K ℓ/2`` everywhere on it.
For the terrain and ``agl`` margins ``K = sqrt(1 + L²)`` (``|dz/ds|`` and the horizontal speed are the parts of
a unit vector, and ``|dT/ds| <= L ×`` horizontal speed; SPEC §9.7's ``1 + L`` is the looser
triangle-inequality form), with ``L`` the local slope bound (:mod:`pcaoa.uav.world.slopes`) over the disc
around the chord's midpoint of radius ``ℓ/2``, which holds the whole piece. For threats, zones,
the box and ``alt`` ``K = 1``. ``ℓ`` is the segment length for a polyline; for a spline it is the piece's
parameter width times ``(|C'(a)| + |C'(b)| + M2 (b - a)) / 2``, with ``M2`` the largest ``|C''|``
on the piece's knot span (at one of the span's ends, as ``C''`` is linear there).

Pieces are bisected (all at once, vectorised) until every bound is at least
``max(-tol, tightness × sampled minimum)`` (*proven*), or a sampled margin is below ``-tol``
(*violated*), or the depth / work limit is reached (*unproven*). ``tol`` (:data:`FEAS_TOL`)
absorbs rounding and lets an end point that sits exactly on the clearance prove in a few dozen
halvings. The box is proven exactly when the curve lies in the convex hull of points inside it
(every polyline with its vertices inside, a B-spline with its control net inside).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import ShapeError
from .._cache import cached_on
from ..spline import SplineKind, control_net, curve_points, smooth_params, span_bounds
from ..world.slopes import slope_bound_of
from . import kinds
from .builtin import terrain_floor
from .constraint import Ground
from .feasible import FEAS_TOL
from .settings import SPACING_FACTOR, scale_of
from .threats import threat_index_of

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["Validity", "Proof", "LegMargins", "validity_of", "scale_of", "FEAS_TOL", "MAX_DEPTH", "MAX_EVALS"]

#: the proof terms' report order (the built-in ones as before; every other constraint after them)
_PROOF_ORDER = ("terrain", "threat", "box", "agl", "alt")

FloatArray = NDArray[np.float64]

#: largest number of bisections of one piece
MAX_DEPTH = 48
#: largest number of points evaluated by one proof (beyond the initial samples)
MAX_EVALS = 2_000_000


@dataclass
class Proof:
    """Outcome of the proof of a curve (or of a set of segments).

    Attributes
    ----------
    status
        ``"proven"`` (every term's bound ``>= -tol``), ``"violated"`` (a sampled margin ``< -tol``)
        or ``"unproven"`` (depth or work limit reached first).
    lower
        Per term (``terrain``, ``threat``, ``box``), a rigorous lower bound of its margin over the
        whole curve.
    sampled
        Per term, the smallest margin at the evaluated points.
    min_clearance
        Smallest sampled ``z - T``.
    worst
        The evaluated point of smallest combined margin.
    reason
        Why the curve is not proven (``None`` when it is).
    depth, n_evaluated
        Bisection levels used and points evaluated.
    fail_seg, fail_t, fail_deficit, fail_term
        The pieces left with a negative bound: their segment (0 for a spline), the parameter of
        their midpoint, what they lack (the sampled violation at an invalid end, else ``-bound``)
        and the failing term; what a lift needs.
    seg_lower
        For a set of segments, the rigorous lower bound of the combined margin of each segment.
    """

    status: str
    lower: dict[str, float]
    sampled: dict[str, float]
    min_clearance: float
    worst: list[float]
    reason: str | None = None
    depth: int = 0
    n_evaluated: int = 0
    fail_seg: NDArray[np.intp] = field(default_factory=lambda: np.zeros(0, dtype=np.intp))
    fail_t: FloatArray = field(default_factory=lambda: np.zeros(0))
    fail_deficit: FloatArray = field(default_factory=lambda: np.zeros(0))
    fail_term: list[str] = field(default_factory=list)
    seg_lower: FloatArray | None = None

    @property
    def proven(self) -> bool:
        return self.status == "proven"

    @property
    def lower_bound(self) -> float:
        """Rigorous lower bound of the combined margin (the smallest of the terms')."""
        return min(self.lower.values(), default=math.inf)


@dataclass
class LegMargins:
    """Margins of the legs of a polyline (one entry per leg).

    Attributes
    ----------
    sampled
        Smallest sampled margin (terrain + clearance, threats, the altitude band; not the box).
    clearance, top
        Smallest and largest sampled height above the terrain, ``z - T``.
    proven
        Rigorous lower bound of the margin over the whole leg (the box included).
    """

    sampled: FloatArray
    clearance: FloatArray
    top: FloatArray
    proven: FloatArray


class _Segments:
    """Straight segments ``a[i] + t (b[i] - a[i])``, ``t in [0, 1]``."""

    def __init__(self, a: FloatArray, b: FloatArray) -> None:
        self.a, self.d = a, b - a
        self.len = np.linalg.norm(self.d, axis=1)

    def points(self, seg: NDArray[np.intp], t: FloatArray) -> FloatArray:
        return self.a[seg] + t[:, None] * self.d[seg]

    def speeds(self, seg: NDArray[np.intp], t: FloatArray) -> FloatArray:
        return self.len[seg]

    def curvature(self, seg: NDArray[np.intp], t0: FloatArray) -> FloatArray:
        return np.zeros(t0.shape)


class _Spline:
    """The spline of a control net, parameter ``u in [0, 1]`` (one "segment")."""

    def __init__(self, net: FloatArray, kind: SplineKind) -> None:
        self.net, self.kind, self.n = net, kind, net.shape[0] - 2
        knots, self.M2 = span_bounds(net, kind)  # |C''| per knot span (local basis: linear in the net)
        self.knots = np.asarray(knots)

    def points(self, seg: NDArray[np.intp], t: FloatArray) -> FloatArray:
        return curve_points(self.net, t, self.kind)

    def speeds(self, seg: NDArray[np.intp], t: FloatArray) -> FloatArray:
        return np.linalg.norm(curve_points(self.net, np.clip(t, 0.0, 1.0), self.kind, der=1), axis=1)

    def curvature(self, seg: NDArray[np.intp], t0: FloatArray) -> FloatArray:
        span = np.clip(np.searchsorted(self.knots, t0, side="right") - 1, 0, self.M2.size - 1)
        return self.M2[span]


class Validity:
    """The validity model of one scenario (see the module docstring).

    Parameters
    ----------
    scenario
        The scenario (terrain, clearance, box, threats).
    clearance
        Required height above the terrain (default: the scenario's).
    threat_cap
        Cap of the threat margin (default ``10 × scale_of(scenario)``).

    Attributes
    ----------
    clearance, agl_max
        What the proof requires: the clearance plus the terrain's ``vertical_error``, and
        ``agl_max`` less it (SPEC §9.10); planners aiming at the proven band use these.
    vertical_error
        The terrain's vertical error (0 for terrains without one).

    Examples
    --------
    >>> from pcaoa.uav import get_preset
    >>> v = Validity(get_preset("paper"))
    >>> bool(v.prove_polyline([[1, 1, 1], [1, 1, 99], [100, 100, 99], [100, 100, 80]]).proven)
    True
    """

    def __init__(self, scenario: Scenario, clearance: float | None = None, *, threat_cap: float | None = None) -> None:
        self.scenario = scenario
        self.terrain = scenario.terrain
        self.clearance = float(scenario.clearance if clearance is None else clearance)
        b = np.asarray(scenario.bounds, dtype=float)
        self.lo, self.hi = b[:, 0].copy(), b[:, 1].copy()
        self.scale = scale_of(scenario)
        self.threats = threat_index_of(scenario)
        self.threat_cap = 10.0 * self.scale if threat_cap is None else float(threat_cap)
        self.slope = slope_bound_of(scenario.terrain)
        agl, alt = getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)  # SPEC §9.8 band
        self.vertical_error = float(getattr(self.terrain, "vertical_error", 0.0) or 0.0)  # SPEC §9.10
        self.clearance += self.vertical_error
        self.agl_max = None if agl is None else float(agl) - self.vertical_error
        self._envelope = getattr(self.terrain, "envelope", None)
        self.alt_max = None if alt is None else float(alt)
        self._constraints: tuple[Any, list[Any]] | None = None

    @property
    def constraints(self) -> list[Any]:
        """The point constraints of :mod:`pcaoa.uav.safety` for this model, in report order.

        Built from the model's current attributes (box, band, clearance, threat cap) and rebuilt when
        one of them, or the model itself (a copy), changes: a variant made by editing a copy (the way
        home without the band, say) proves what it says.
        """
        key = (id(self), self.agl_max, self.alt_max, id(self.lo), id(self.hi), self.clearance, self.threat_cap)
        if self._constraints is None or self._constraints[0] != key:
            found = [c for k in kinds() for c in k.constraints(self)]  # the constraint protocol (uav/safety)
            rank = {n: i for i, n in enumerate(_PROOF_ORDER)}
            self._constraints = (key, sorted(found, key=lambda c: rank.get(c.name, len(rank))))
        return self._constraints[1]

    # ------------------------------------------------------------------------------- points
    def height(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """Exact terrain height."""
        return np.asarray(self.terrain.height(x, y), dtype=float)

    def term_margins(self, pts: ArrayLike, *, offset: float = 0.0) -> dict[str, FloatArray]:
        """Margins of points ``(k, 3)``, one per constraint (``threat`` always); ``above`` = ``z - T``.

        ``offset`` is subtracted from the margins of the constraints that take it (terrain, threats,
        zones: a planner's extra distance).
        """
        P = np.asarray(pts, dtype=float).reshape(-1, 3)
        if self._envelope is None:
            low = high = self.height(P[:, 0], P[:, 1])
            above = P[:, 2] - low
        else:  # SPEC §9.10: clearance above the upper envelope, agl_max below the lower, AGL of the source
            low, high, src = self._envelope(P[:, 0], P[:, 1])
            above = P[:, 2] - src
        out = {"above": above}
        ground = Ground(low=low, high=high, above=above)
        for c in self.constraints:  # the constraint protocol (uav/safety): terrain, threat, box, agl, alt, no_fly
            m = c.margin(P, ground)
            out[c.name] = m - offset if c.offset else m
        out.setdefault("threat", np.full(P.shape[0], math.inf))
        return out

    def margins(self, pts: ArrayLike, *, box: bool = False, offset: float = 0.0) -> FloatArray:
        """Combined margin of points ``(k, 3)``: every constraint but the box (and it if ``box``); ``>= 0``: valid."""
        m = self.term_margins(pts, offset=offset)
        g = m["terrain"]
        for c in self.constraints:
            if c.name != "terrain" and (box or c.name != "box"):
                g = np.minimum(g, m[c.name])
        return g

    def points_ok(self, pts: ArrayLike, *, offset: float = 0.0) -> NDArray[np.bool_]:
        """Whether each point is valid (box; terrain + clearance + ``offset``; ``offset`` clear of threats)."""
        return self.margins(pts, box=True, offset=offset) >= -FEAS_TOL

    def floor(self, x: ArrayLike, y: ArrayLike, *, threat_pad: float = 0.0) -> FloatArray:
        """Lowest allowed altitude at ``(x, y)``: terrain + clearance, raised by the constraints that raise it.

        A threat raises it to its top inside its disc, a no-fly zone to its ceiling inside its polygon
        (above the box without a ceiling). ``threat_pad`` widens every disc and polygon (used when the
        floor is sampled, so that a straight piece between two samples cannot cut a rim).
        """
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        f = self.terrain_floor(x, y)
        for c in self.constraints:  # a threat raises it to its top inside its disc, a zone to its ceiling
            raised = c.raised_floor(x, y, threat_pad)
            if raised is not None:
                f = np.maximum(f, np.asarray(raised).reshape(f.shape))
        return f

    def terrain_floor(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """Terrain + clearance at ``(x, y)`` as the proof demands it (:func:`.safety.builtin.terrain_floor`)."""
        return terrain_floor(self.terrain, self.clearance, x, y)

    def piece_floor(self, e0: ArrayLike, e1: ArrayLike, low: ArrayLike) -> FloatArray:
        """A certified floor over each whole ground segment ``e0[i] -> e1[i]`` (``(k, 2)`` each).

        ``low`` (``(k,)``) is a lower bound of terrain + clearance over each segment; the result is
        ``low`` raised by every constraint that covers the whole segment (a threat's top, a zone's
        ceiling: see ``Constraint.piece_floor``, which receives the bound raised so far), so no
        feasible point above a segment is lower.
        """
        E0, E1 = np.atleast_2d(np.asarray(e0, dtype=float)), np.atleast_2d(np.asarray(e1, dtype=float))
        f = np.asarray(low, dtype=float)
        for c in self.constraints:
            raised = c.piece_floor(E0, E1, f)
            if raised is not None:
                f = np.maximum(f, raised)
        return f

    def slope_bound(self, x: ArrayLike, y: ArrayLike, radius: ArrayLike) -> FloatArray:
        """A Lipschitz constant of the terrain over each disc (see :mod:`pcaoa.uav.world.slopes`)."""
        return self.slope(x, y, radius)

    # ----------------------------------------------------------------------------- segments
    def prove_segments(self, a: ArrayLike, b: ArrayLike, *, spacing: float | None = None, offset: float = 0.0,
                       max_depth: int = MAX_DEPTH, max_evals: int = MAX_EVALS, tightness: float = 0.0) -> Proof:
        """Prove straight segments ``a[i] -> b[i]`` (``(k, 3)`` each); ``Proof.seg_lower`` per segment."""
        A = np.atleast_2d(np.asarray(a, dtype=float))
        B = np.atleast_2d(np.asarray(b, dtype=float))
        if A.shape != B.shape or A.shape[1] != 3:
            raise ShapeError(f"segment ends must both have shape (k, 3), got {A.shape} and {B.shape}")
        model = _Segments(A, B)
        h = (SPACING_FACTOR * self.scale) if spacing is None else float(spacing)
        k = np.maximum(np.ceil(model.len / h).astype(np.int64), 1)
        seg = np.repeat(np.arange(A.shape[0]), k)
        j = np.arange(seg.size) - np.repeat(np.cumsum(k) - k, k)
        t0 = j / np.repeat(k, k)
        t1 = (j + 1) / np.repeat(k, k)
        box_ok = np.all((A >= self.lo - FEAS_TOL) & (A <= self.hi + FEAS_TOL)
                        & (B >= self.lo - FEAS_TOL) & (B <= self.hi + FEAS_TOL), axis=1)  # convex box: ends suffice
        proof = self._prove(model, seg, t0, t1, n_seg=A.shape[0], offset=offset, with_box=False,
                            max_depth=max_depth, max_evals=max_evals, tightness=tightness)
        # the box margin is concave (a minimum of linear functions): its minimum over a segment is at an end
        end_box = np.minimum(np.minimum(A - self.lo, self.hi - A).min(axis=1),
                             np.minimum(B - self.lo, self.hi - B).min(axis=1))
        proof.lower["box"] = proof.sampled["box"] = float(end_box.min())
        assert proof.seg_lower is not None
        proof.seg_lower = np.minimum(proof.seg_lower, end_box)
        if not np.all(box_ok):
            proof.status = "violated"
            proof.reason = f"violated: {int(np.sum(~box_ok))} segment(s) leave the box (by {-float(end_box.min()):.6g})"
        return proof

    def segments_ok(self, a: ArrayLike, b: ArrayLike, *, margin: float = 0.0, max_depth: int = MAX_DEPTH) -> NDArray[
            np.bool_]:
        """Continuous-safe test of segments ``a[i] -> b[i]``: every point (not only samples) valid,
        at least ``clearance + margin`` above the terrain and ``margin`` clear of every threat.
        ``(k,)`` bool (``False`` when unproven)."""
        A = np.atleast_2d(np.asarray(a, dtype=float))
        if A.shape[0] == 0:
            return np.zeros(0, dtype=bool)
        # a decision, not a report: start from coarse pieces (2 x scale), the bisection refines where needed
        p = self.prove_segments(A, b, spacing=2.0 * self.scale, offset=margin, max_depth=max_depth)
        assert p.seg_lower is not None
        return p.seg_lower >= -FEAS_TOL

    def segment_ok(self, a: ArrayLike, b: ArrayLike, *, margin: float = 0.0, max_depth: int = 24) -> bool:
        """Is the one segment ``a -> b`` proven valid (``margin`` beyond the clearance and the threats)?

        The fast path of :meth:`segments_ok` for callers that check one motion at a time (OMPL's
        motion validator): the combined margin ``min(terrain, threat)`` is ``sqrt(1 + L²)``-Lipschitz
        (the larger of the two constants), so one bound per piece suffices; the box holds when both
        ends are inside. ``False`` when violated or unproven.
        """
        A, B = np.asarray(a, dtype=float).reshape(3), np.asarray(b, dtype=float).reshape(3)
        if np.any(A < self.lo - FEAS_TOL) or np.any(A > self.hi + FEAS_TOL) or np.any(B < self.lo - FEAS_TOL) \
                or np.any(B > self.hi + FEAS_TOL):
            return False
        D = B - A
        length = float(np.sqrt(D @ D))
        g = self.margins(np.vstack([A, B]), offset=margin)
        if g.min() < -FEAS_TOL:
            return False
        t0, t1, g0, g1 = np.zeros(1), np.ones(1), g[:1], g[1:]
        for _ in range(max_depth + 1):
            tm = 0.5 * (t0 + t1)
            mid = A + tm[:, None] * D
            ell = (t1 - t0) * length
            L = self.slope(mid[:, 0], mid[:, 1], 0.5 * ell)
            open_ = 0.5 * (g0 + g1) - 0.5 * np.sqrt(1.0 + L * L) * ell < -FEAS_TOL  # SPEC §9.7 tent bound
            if not open_.any():
                return True
            t0, t1, tm, g0, g1, mid = t0[open_], t1[open_], tm[open_], g0[open_], g1[open_], mid[open_]
            gm = self.margins(mid, offset=margin)
            if gm.min() < -FEAS_TOL:
                return False
            t0, t1 = np.concatenate([t0, tm]), np.concatenate([tm, t1])
            g0, g1 = np.concatenate([g0, gm]), np.concatenate([gm, g1])
        return False

    def leg_margins(self, wp: ArrayLike, spacing: float) -> LegMargins:
        """Per leg of the polyline ``wp`` ``(m, 3)``, sampled at spacing ``<= spacing`` (ends included)
        and proven (continuously); see :class:`LegMargins`."""
        W = np.asarray(wp, dtype=float)
        seg = np.linalg.norm(np.diff(W, axis=0), axis=1)
        k = np.maximum(np.ceil(seg / spacing).astype(np.int64), 1)
        idx = np.repeat(np.arange(seg.size), k + 1)
        first = np.repeat(np.cumsum(k + 1) - (k + 1), k + 1)
        frac = (np.arange(idx.size) - first) / np.repeat(k, k + 1)
        pts = W[idx] + frac[:, None] * (W[idx + 1] - W[idx])
        g = self.margins(pts)
        above = self.term_margins(pts)["above"]
        offs = np.cumsum(k + 1) - (k + 1)
        proof = self.prove_segments(W[:-1], W[1:], spacing=spacing)
        assert proof.seg_lower is not None
        return LegMargins(sampled=np.minimum.reduceat(g, offs), clearance=np.minimum.reduceat(above, offs),
                          top=np.maximum.reduceat(above, offs), proven=proof.seg_lower)

    # ------------------------------------------------------------------------------ curves
    def prove_polyline(self, path: ArrayLike, *, spacing: float | None = None, offset: float = 0.0,
                       max_depth: int = MAX_DEPTH, max_evals: int = MAX_EVALS, tightness: float = 0.5) -> Proof:
        """Prove every point of the polyline ``path`` ``(m, 3)`` valid (see the module docstring)."""
        P = np.asarray(path, dtype=float)
        if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
            raise ShapeError(f"a path must have shape (m, 3) with m >= 2, got {P.shape}")
        return self.prove_segments(P[:-1], P[1:], spacing=spacing, offset=offset, max_depth=max_depth,
                                   max_evals=max_evals, tightness=tightness)

    def prove_spline(self, control_points: ArrayLike, kind: SplineKind = "bspline", *, spacing: float | None = None,
                     offset: float = 0.0, max_depth: int = MAX_DEPTH, max_evals: int = MAX_EVALS,
                     tightness: float = 0.5) -> Proof:
        """Prove every point of the spline of interior ``control_points`` ``(n, 3)`` valid.

        The initial pieces are those of :func:`~pcaoa.uav.spline.smooth` at ``spacing`` (default
        ``0.05 × scale_of``), so the sampled minimum is that of the dense certification samples.
        """
        sc = self.scenario
        net = control_net(np.asarray(control_points, dtype=float).reshape(-1, 3), sc.start, sc.goal)
        h = (SPACING_FACTOR * self.scale) if spacing is None else float(spacing)
        u = smooth_params(net, h, kind)
        model = _Spline(net, kind)
        with_box = not (kind == "bspline" and np.all((net >= self.lo - FEAS_TOL) & (net <= self.hi + FEAS_TOL)))
        proof = self._prove(model, np.zeros(u.size - 1, dtype=np.intp), u[:-1], u[1:], n_seg=1, offset=offset,
                            with_box=with_box, max_depth=max_depth, max_evals=max_evals, tightness=tightness)
        if not with_box:  # concave box margin: its minimum over the control polygon's hull is at a vertex
            proof.lower["box"] = proof.sampled["box"] = float(np.minimum(net - self.lo, self.hi - net).min())
        return proof

    # ------------------------------------------------------------------------------- engine
    def _prove(self, model: Any, seg: NDArray[np.intp], t0: FloatArray, t1: FloatArray, *, n_seg: int,
               offset: float, with_box: bool, max_depth: int, max_evals: int, tightness: float) -> Proof:
        used = [c for c in self.constraints if with_box or c.name != "box"]
        names = [c.name for c in used]
        slope_terms = [i for i, c in enumerate(used) if c.slope]
        T = len(names)
        tol = FEAS_TOL

        def evaluate(sg: NDArray[np.intp], t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
            P = model.points(sg, t)
            m = self.term_margins(P, offset=offset)
            return P, np.column_stack([m[k] for k in names]), m["above"], model.speeds(sg, t)

        (pa, pb, ga, gb, sa, sb), (samples_p, samples_g, samples_above) = _initial_samples(evaluate, seg, t0, t1,
                                                                                          n_seg)
        sampled = samples_g.min(axis=0) if samples_g.size else np.full(T, math.inf)
        comb = samples_g.min(axis=1)
        iw = int(np.argmin(comb))
        worst_val, worst = float(comb[iw]), samples_p[iw].tolist()
        min_above = float(samples_above.min())
        lower = np.full(T, math.inf)
        seg_lower = np.full(n_seg, math.inf)
        fails: list[tuple[NDArray[np.intp], FloatArray, FloatArray, NDArray[np.intp]]] = []
        n_eval, depth, limit_hit = 0, 0, False
        while seg.size:
            ell = 0.5 * (sa + sb + model.curvature(seg, t0) * (t1 - t0)) * (t1 - t0)  # arc length bound
            K = np.ones((seg.size, T))
            mid = 0.5 * (pa + pb)
            L = self.slope(mid[:, 0], mid[:, 1], 0.5 * ell)
            K[:, slope_terms] = np.sqrt(1.0 + L * L)[:, None]
            bnd = 0.5 * (ga + gb) - 0.5 * K * ell[:, None]  # SPEC §9.7 tent bound per term
            bad_end = np.any((ga < -tol) | (gb < -tol), axis=1)
            target = np.maximum(-tol, tightness * np.minimum(sampled, 1e300))
            done = np.all(bnd >= target, axis=1) & ~bad_end
            stop = bad_end | done
            last = depth >= max_depth or n_eval + int(np.sum(~stop)) > max_evals
            if last:
                limit_hit = bool(np.any(~stop))
                stop = np.ones(seg.size, dtype=bool)
            if np.any(stop):
                b = bnd[stop]
                lower = np.minimum(lower, b.min(axis=0))
                np.minimum.at(seg_lower, seg[stop], b.min(axis=1))
                # what each failing piece lacks: its sampled violation if an end is invalid, else -bound
                lack = np.where(bad_end[stop][:, None], -np.minimum(ga[stop], gb[stop]), -b)
                neg = lack.max(axis=1) > tol
                if np.any(neg):
                    sel = np.flatnonzero(stop)[neg]
                    fails.append((seg[sel], 0.5 * (t0[sel] + t1[sel]), lack[neg].max(axis=1),
                                  np.argmax(lack[neg], axis=1)))
                keep = ~stop
                seg, t0, t1, pa, pb, ga, gb, sa, sb = (v[keep] for v in (seg, t0, t1, pa, pb, ga, gb, sa, sb))
            if seg.size == 0:
                break
            tm = 0.5 * (t0 + t1)
            Pm, Gm, Am, Sm = evaluate(seg, tm)
            n_eval += seg.size
            depth += 1
            sampled = np.minimum(sampled, Gm.min(axis=0))
            cm = Gm.min(axis=1)
            i = int(np.argmin(cm))
            if cm[i] < worst_val:
                worst_val, worst = float(cm[i]), Pm[i].tolist()
            min_above = min(min_above, float(Am.min()))
            seg = np.concatenate([seg, seg])
            t0, t1 = np.concatenate([t0, tm]), np.concatenate([tm, t1])
            pa, pb = np.concatenate([pa, Pm]), np.concatenate([Pm, pb])
            ga, gb = np.concatenate([ga, Gm]), np.concatenate([Gm, gb])
            sa, sb = np.concatenate([sa, Sm]), np.concatenate([Sm, sb])
        lower = np.minimum(lower, sampled)  # a valid bound never exceeds a sample; guards rounding
        status, reason = _verdict(names, lower, sampled, worst, tol, depth=depth, max_depth=max_depth,
                                  n_eval=n_eval, limit_hit=limit_hit)
        if fails:
            fseg, ft, fd, fterm = (np.concatenate([f[j] for f in fails]) for j in range(4))
        else:
            fseg, ft, fd, fterm = (np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.intp))
        return Proof(status=status, lower={k: float(lower[i]) for i, k in enumerate(names)},
                     sampled={k: float(sampled[i]) for i, k in enumerate(names)}, min_clearance=min_above,
                     worst=worst, reason=reason, depth=depth, n_evaluated=n_eval, fail_seg=fseg, fail_t=ft,
                     fail_deficit=fd, fail_term=[names[int(k)] for k in fterm], seg_lower=seg_lower)


def _initial_samples(evaluate: Any, seg: NDArray[np.intp], t0: FloatArray, t1: FloatArray, n_seg: int
                     ) -> tuple[tuple[FloatArray, ...], tuple[FloatArray, FloatArray, FloatArray]]:
    """The pieces' end samples ``(pa, pb, ga, gb, sa, sb)`` and all samples ``(points, margins, above)``.

    One curve: its pieces share their ends, evaluated once; segments: both ends of each.
    """
    if n_seg == 1:
        ts = np.concatenate([t0, t1[-1:]])
        P, G, above, S = evaluate(np.zeros(ts.size, dtype=np.intp), ts)
        return (P[:-1], P[1:], G[:-1], G[1:], S[:-1], S[1:]), (P, G, above)
    Pa, Ga, Aa, Sa = evaluate(seg, t0)
    Pb, Gb, Ab, Sb = evaluate(seg, t1)
    return (Pa, Pb, Ga, Gb, Sa, Sb), (np.vstack([Pa, Pb]), np.vstack([Ga, Gb]), np.concatenate([Aa, Ab]))


def _verdict(names: list[str], lower: FloatArray, sampled: FloatArray, worst: list[float], tol: float, *,
             depth: int, max_depth: int, n_eval: int, limit_hit: bool) -> tuple[str, str | None]:
    """The proof's status and reason from the per-term bounds and sampled minima."""
    if np.any(sampled < -tol):
        i = int(np.argmin(sampled))  # the most violated term (every violated one is < -tol)
        return "violated", f"violated: sampled {names[i]} margin {sampled[i]:.6g} at {np.round(worst, 6).tolist()}"
    if np.all(lower >= -tol):
        return "proven", None
    i = int(np.argmin(lower))
    why = "depth" if depth >= max_depth else "work"
    return "unproven", (f"unproven: {names[i]} bound {lower[i]:.3g} < 0 when the {why} limit was reached "
                        f"(depth {depth}, {n_eval} points)" if limit_hit else
                        f"unproven: {names[i]} bound {lower[i]:.3g} < 0")


def validity_of(scenario: Scenario) -> Validity:
    """The (cached) :class:`Validity` of a scenario with its own clearance.

    Parameters
    ----------
    scenario : Scenario
        The scenario to model. The :class:`Validity` built for it (with the scenario's
        ``clearance`` and the default threat cap) is stored on the scenario object and
        reused by later calls with the same scenario; when the scenario does not accept
        the attribute, a fresh one is built each call.

    Returns
    -------
    Validity
        The validity model of ``scenario``.
    """
    return cached_on(scenario, "_pcaoa_validity", lambda: Validity(scenario),
                     lambda c: isinstance(c, Validity) and c.scenario is scenario)
