"""Constraint terms of a sampled path and the dense certification (SPEC §9.3, Eq. 4).

All terms are *violations* (zero when satisfied) in units of length, computed on
samples laid out "planar": ``x, y, z`` arrays of shape ``(S, N)`` (samples down,
candidates across), so one call scores a whole population.

* ``terrain``: ``Σ_k max(0, T(x_k, y_k) + clearance − z_k) Δs_k`` (trapezoidal ``Δs_k``).
* ``box``: the same integral of the distance outside the box.
* ``threat``: the same integral of the penetration depth into no-fly cylinders.
* ``climb``: ``Σ_k max(0, |climb angle_k| − max_climb) · |segment_k|`` (radians × length).
* ``turn``: at each interior vertex of the control polygon (the waypoints), the
  horizontal heading change beyond ``max_turn`` (radians) times the shorter leg.
* ``band``: the integral of the height above the altitude band (``agl_max`` above the
  terrain, ``alt_max``), SPEC §9.8.
* ``no_fly``: the integral of the summed depth inside the no-fly zones (SPEC §9.11).
* ``radius``: the turn-radius violation of the vehicle's ``min_turn_radius``
  (:func:`pcaoa.uav.vehicle.radius_excess`); :func:`certify` measures a polyline's at its
  own turning vertices (:func:`pcaoa.uav.fillet.ground_vertices`), not at the resampled
  points, which would split its legs.

``climb`` uses the stricter of ``limits.max_climb_deg`` and the vehicle's
``max_climb_deg`` (climbs) / ``max_descent_deg`` (descents).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import ShapeError
from ..fillet import ground_vertices
from ..spline import SplineKind, control_net, smooth
from ..vehicle import climb_excess, radius_excess
from . import decide, kinds
from . import terms as _terms
from .turns import vertex_turns
from .validity import FEAS_TOL, MAX_DEPTH, MAX_EVALS, Proof, validity_of

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["Certification", "certify", "path_terms", "turn_term", "resample", "TERMS", "FEAS_TOL"]

#: names of the violation terms, in report order (the constraint kinds of :mod:`pcaoa.uav.safety` and the
#: flight limits)
TERMS = _terms()

HeightFn = Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]]


def _integrate(g: NDArray[np.float64], seg: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Σ_k g_k Δs_k`` with trapezoidal weights; ``g`` (S, N), ``seg`` (S-1, N)."""
    return 0.5 * (np.einsum("sn,sn->n", g[:-1], seg) + np.einsum("sn,sn->n", g[1:], seg))


def path_terms(
    x: NDArray[np.float64], y: NDArray[np.float64], z: NDArray[np.float64], scenario: Scenario, *,
    height: HeightFn | None = None, margin: float = 0.0, terms: tuple[str, ...] = TERMS,
) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]], NDArray[np.float64]]:
    """Length (Eq. 3), violation terms and clearances of sampled paths.

    Parameters
    ----------
    x, y, z
        Samples, shape ``(S, N)``.
    scenario
        Supplies the terrain, clearance, box, threats and limits.
    height
        Terrain height function (default: the exact ``scenario.terrain.height``).
    margin
        Extra clearance demanded by the ``terrain`` term (a safety margin for coarse
        sampling).
    terms
        Which terms to compute (``"turn"`` needs the control polygon and is computed by
        :func:`turn_term`, so it is ignored here).

    Returns
    -------
    length : ndarray (N,)
        Sum of segment lengths, Eq. (3).
    viol : dict of ndarray (N,)
        One entry per computed term.
    clearance : ndarray (S, N)
        Height of each sample above the terrain, ``z − T(x, y)``.
    """
    if x.ndim != 2:
        raise ShapeError(f"samples must have shape (S, N), got {x.shape}")
    dx, dy, dz = x[1:] - x[:-1], y[1:] - y[:-1], z[1:] - z[:-1]
    dxy2 = dx * dx
    dxy2 += dy * dy
    seg = dz * dz
    seg += dxy2
    np.sqrt(seg, out=seg)
    length = seg.sum(axis=0)  # Eq. (3)
    h = (height or scenario.terrain.height)(x, y)
    above = z - h
    viol: dict[str, NDArray[np.float64]] = {}
    for kind in kinds():  # the point constraints (uav/safety): terrain, box, threat, band, no_fly, ...
        if kind.term in terms:
            viol[kind.term] = _integrate(kind.violation(x, y, z, above, scenario, margin), seg)
    if "climb" in terms:
        viol["climb"] = climb_excess(dz, np.sqrt(dxy2), seg, scenario)
    if "radius" in terms:
        r = getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None)
        viol["radius"] = np.zeros(x.shape[1]) if r is None else radius_excess(dx, dy, float(r))
    viol = {k: viol[k] for k in TERMS if k in viol}  # report order
    return length, viol, above


def turn_term(net: NDArray[np.float64], max_turn_deg: float | None) -> NDArray[np.float64]:
    """Heading-change violation at the control polygon's interior vertices.

    Parameters
    ----------
    net
        Control nets ``(N, m, 3)`` (``S`` first, ``D`` last).
    max_turn_deg
        Largest allowed horizontal heading change per waypoint (``None``: no limit).
    """
    net = np.asarray(net, dtype=float)
    if net.ndim == 2:
        net = net[None]
    if max_turn_deg is None or net.shape[1] < 3:
        return np.zeros(net.shape[0])
    ln = np.linalg.norm(np.diff(net[..., :2], axis=1), axis=2)  # (N, m-1) horizontal leg lengths
    ang = vertex_turns(net)  # 0 when a leg has no horizontal extent
    excess = np.maximum(ang - np.radians(max_turn_deg), 0.0)
    return (excess * np.minimum(ln[:, :-1], ln[:, 1:])).sum(axis=1)


def resample(path: ArrayLike, spacing: float) -> NDArray[np.float64]:
    """Insert points on every segment of a polyline so that spacing ``<= spacing``."""
    P = np.asarray(path, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
        raise ShapeError(f"a path must have shape (m, 3) with m >= 2, got {P.shape}")
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    k = np.maximum(np.ceil(seg / spacing).astype(np.int64), 1)  # pieces per segment
    if np.all(k == 1):
        return P
    idx = np.repeat(np.arange(seg.size), k)
    frac = (np.arange(idx.size) - np.repeat(np.cumsum(k) - k, k)) / np.repeat(k, k)
    pts = P[idx] + frac[:, None] * (P[idx + 1] - P[idx])
    return np.vstack([pts, P[-1:]])


@dataclass
class Certification:
    """Outcome of the certification of a path: the proof of SPEC §9.7 and the dense sampled check.

    Attributes
    ----------
    feasible
        The path is **proven** valid (every point of the curve, not only samples: inside the box, at
        least ``clearance`` above the terrain, outside every threat, inside the band) and within the
        flight limits: for a B-spline curve every set climb, descent and turn-radius limit is proven
        by :attr:`limits`; ``max_turn_deg`` (on the control polygon, exact) and a polyline's limits
        are checked on the dense samples.
    proven
        The proof of SPEC §9.7 succeeded (``status == "proven"``): terrain + clearance, threats, the
        box and the band over the whole curve. It does not cover the vehicle limits, which
        :attr:`limits_proven` reports; ``feasible`` needs both.
    status
        ``"proven"``, ``"violated"`` (a sampled point is invalid) or ``"unproven"`` (the proof hit its
        depth / work limit with a negative bound).
    min_clearance
        Smallest sampled height above the terrain, ``min z − T(x, y)`` (the sampled minimum).
    clearance_lower_bound
        Proven lower bound of ``z − T`` over the whole curve (compare with ``clearance``).
    lower_bounds, sampled_margins
        Per constraint (``terrain``: ``z − T − clearance``; ``threat``; ``box``), the proven lower
        bound and the sampled minimum of its margin.
    terms
        Per-term violations (see the module docstring), at the dense spacing.
    spacing
        Largest distance between the initial samples.
    n_checked
        Number of initial samples; ``n_refined`` more points were evaluated by the proof.
    n_refined
        Points the proof evaluated beyond the initial samples.
    depth
        Deepest subdivision level the proof reached.
    worst
        ``[x, y, z]`` of the evaluated point of smallest margin.
    reason
        Why the path is not feasible (``None`` when it is).
    proof
        The full :class:`~pcaoa.uav.safety.validity.Proof` (not serialised), or ``None``.
    limits
        With climb / descent / turn-radius limits and a B-spline curve: their proven bounds over
        the whole curve (:func:`pcaoa.uav.safety.limits.prove_limits`; ``proven`` says whether every set
        limit holds by them). ``feasible`` requires it: a curve whose limit bound fails is not
        feasible even when the dense samples pass (``reason`` names the limit).
    limits_proven
        ``limits["proven"]``: whether every set climb, descent and turn-radius limit is proven on
        the curve; ``None`` when there is no such proof (no limit set, or a polyline, whose limits
        are checked on its vertices by ``terms``).
    """

    feasible: bool
    min_clearance: float
    terms: dict[str, float]
    spacing: float = 0.05
    n_checked: int = 0
    worst: list[float] = field(default_factory=list)
    clearance_lower_bound: float | None = None
    proven: bool = False
    status: str = "unproven"
    lower_bounds: dict[str, float] = field(default_factory=dict)
    sampled_margins: dict[str, float] = field(default_factory=dict)
    reason: str | None = None
    n_refined: int = 0
    depth: int = 0
    proof: Proof | None = field(default=None, repr=False, compare=False)
    limits: dict[str, Any] | None = None

    @property
    def limits_proven(self) -> bool | None:
        """Whether the vehicle limits are proven on the curve (``None``: no such proof, see the class doc)."""
        return None if self.limits is None else bool(self.limits.get("proven"))

    def to_dict(self) -> dict[str, Any]:
        def num(v: float) -> float | None:
            return float(v) if np.isfinite(v) else None

        return {"feasible": self.feasible, "proven": self.proven, "limits_proven": self.limits_proven,
                "status": self.status,
                "min_clearance": self.min_clearance, "clearance_lower_bound": self.clearance_lower_bound,
                "lower_bounds": {k: num(v) for k, v in self.lower_bounds.items()},
                "sampled_margins": {k: num(v) for k, v in self.sampled_margins.items()},
                "terms": dict(self.terms), "spacing": self.spacing, "n_checked": self.n_checked,
                "n_refined": self.n_refined, "depth": self.depth, "worst": list(self.worst), "reason": self.reason,
                **({"limits": self.limits} if self.limits is not None else {})}


def certify(scenario: Scenario, path: ArrayLike, spacing: float = 0.05, *,
            control_points: ArrayLike | None = None, kind: SplineKind | None = None,
            max_depth: int = MAX_DEPTH, max_evals: int = MAX_EVALS) -> Certification:
    """Prove a path valid (SPEC §9.7) and measure its violation terms densely (SPEC §9.3).

    Parameters
    ----------
    scenario
        The scenario.
    path
        The path as a polyline ``(m, 3)``, proven as a polyline (every point of every segment).
    spacing
        Spacing of the initial samples of the proof and of the violation terms (SPEC: ``<= 0.05``).
    control_points
        Interior control points, for the ``turn`` limit (checked on the waypoints
        ``S, c_1..c_n, D``); without them the path's own vertices are the waypoints.
    kind
        With ``control_points``: prove the spline of that kind through them (the curve itself)
        instead of the polyline ``path``.
    max_depth, max_evals
        Limits of the proof (bisection levels, points evaluated); beyond them the path is unproven.

    Returns
    -------
    Certification
        ``feasible`` means proven (and within the flight limits).
    """
    v = validity_of(scenario)
    if kind is not None and control_points is not None:
        proof: Proof = v.prove_spline(control_points, kind, spacing=spacing, max_depth=max_depth,
                                      max_evals=max_evals)
        pts = smooth(np.asarray(control_points, dtype=float).reshape(-1, 3), scenario.start, scenario.goal,
                     ds=spacing, kind=kind)
    else:
        proof = v.prove_polyline(path, spacing=spacing, max_depth=max_depth, max_evals=max_evals)
        pts = resample(path, spacing)
    curve = kind is not None and control_points is not None
    cert = _certification(scenario, proof, pts, spacing, control_points, path, polyline=not curve)
    if curve:
        _add_limit_proof(cert, scenario, control_points, kind)
    return cert


def _add_limit_proof(cert: Certification, scenario: Scenario, control_points: ArrayLike, kind: SplineKind) -> None:
    """Vehicle limits proven on the curve (SPEC 9.8, :func:`~.limits.prove_limits`) into ``cert.limits``."""
    from .limits import prove_limits

    cert.limits = lim = prove_limits(scenario, control_points, kind)
    if lim is None or lim["proven"]:
        return
    v = decide(cert.proven, cert.proof.reason if cert.proof is not None else cert.reason, cert.terms, lim)
    cert.feasible, cert.reason = v.feasible, v.reason


def _certification(scenario: Scenario, proof: Proof, pts: NDArray[np.float64], spacing: float,
                   control_points: ArrayLike | None, path: ArrayLike, polyline: bool) -> Certification:
    x, y, z = pts[:, 0:1], pts[:, 1:2], pts[:, 2:3]
    _, viol, above = path_terms(x, y, z, scenario)
    terms = {k: float(v[0]) for k, v in viol.items()}
    net = (control_net(control_points, scenario.start, scenario.goal) if control_points is not None
           else np.asarray(path, dtype=float))
    terms["turn"] = float(turn_term(net, scenario.limits.max_turn_deg)[0])
    radius = getattr(getattr(scenario, "vehicle", None), "min_turn_radius", None)
    if polyline and radius is not None:  # the turns of a polyline are at its vertices, between whole legs
        d = np.diff(ground_vertices(path), axis=0)
        terms["radius"] = float(radius_excess(d[:, 0:1], d[:, 1:2], float(radius))[0])
    verdict = decide(proof.proven, proof.reason, terms)
    clear = float(scenario.clearance) + float(getattr(scenario.terrain, "vertical_error", 0.0))  # SPEC 9.10
    return Certification(
        feasible=verdict.feasible, min_clearance=min(float(above.min()), proof.min_clearance),
        terms=terms, spacing=float(spacing), n_checked=int(pts.shape[0]), worst=list(proof.worst),
        clearance_lower_bound=clear + proof.lower["terrain"], proven=proof.proven, status=proof.status,
        lower_bounds=dict(proof.lower), sampled_margins=dict(proof.sampled), reason=verdict.reason,
        n_refined=proof.n_evaluated, depth=proof.depth, proof=proof)
