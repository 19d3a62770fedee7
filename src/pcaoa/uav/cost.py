"""Batch path cost: smooth a population of control nets and score it (SPEC §9.3).

``cost = L + penalty · V`` where ``L`` is the length (Eq. 3) and ``V`` the weighted sum
of the violation terms of :mod:`pcaoa.uav.safety.constraints` (Eq. 4 and the optional
threat / climb / turn terms). Feasible paths are thus ranked by length and
infeasible ones by violation.

Candidates are grouped by the sample count their speed bound demands (one cached
basis matrix per count, see :func:`pcaoa.uav.spline.sample_counts`), and each group
is smoothed with one matrix product and scored with array operations only.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from .safety import kinds
from .safety.constraints import TERMS, path_terms, turn_term
from .spline import LOCAL_MIN_CONTROL, SplineKind, curve_points, grid_basis, grid_params, sub_counts
from .vehicle import climb_limits

if TYPE_CHECKING:
    from .scenario import Scenario

__all__ = ["PathCost", "default_weights", "default_margin", "CHUNK_SAMPLES"]

#: samples scored per group of array operations. Small enough that the temporaries stay
#: in cache and that the smoothing product ``(S, m) @ (m, 3k)`` stays under OpenBLAS's
#: multithreading threshold (``M N K <= 262144``): on a busy machine a threaded product of
#: this tiny inner size is many times slower than a single-threaded one.
CHUNK_SAMPLES = 1 << 16
_BLAS_SINGLE_THREAD_MNK = 262144


def _groups(counts: NDArray[np.int64], min_group: int = 16, ratio: float = 1.3,
            chunk: int = CHUNK_SAMPLES) -> Iterator[NDArray[np.intp]]:
    """Split candidates into groups sharing one sample count (the group's largest).

    Candidates are sorted by the count their speed bound needs; a group grows while its
    largest count stays within ``ratio`` of its smallest (or while it has fewer than
    ``min_group`` members, since tiny groups cost more in overhead than padding does)
    and while its samples fit in ``chunk``.
    """
    order = np.argsort(counts, kind="stable")
    c = counts[order]
    i, n = 0, c.size
    while i < n:
        j = i + 1
        while j < n and (j + 1 - i) * int(c[j]) <= chunk and (c[j] <= ratio * c[i] or j - i < min_group):
            j += 1
        yield order[i:j]
        i = j


def default_weights(scenario: Scenario) -> dict[str, float]:
    """Term weights: 1 for each constraint kind the scenario has (terrain and box always) and each set limit.

    The constraint kinds are those of :func:`pcaoa.uav.safety.kinds` (terrain, box, threat, band,
    no_fly, ...); the limit terms are ``climb``, ``turn`` and ``radius``.
    """
    veh = getattr(scenario, "vehicle", None)
    w = {k.term: 1.0 if k.active(scenario) else 0.0 for k in kinds()}
    w.update({
        "climb": 1.0 if any(v is not None for v in climb_limits(scenario)) else 0.0,
        "turn": 1.0 if scenario.limits.max_turn_deg is not None else 0.0,
        "radius": 1.0 if getattr(veh, "min_turn_radius", None) is not None else 0.0,
    })
    return {k: w[k] for k in TERMS}


def default_margin(scenario: Scenario, ds: float) -> float:
    """Safety margin added to the clearance in the cost: ``κ ds² / 8``.

    Between two samples ``h <= ds`` apart, a path that just touches the terrain at both
    samples can dip below a terrain of curvature ``κ`` by about ``κ h² / 8``. ``κ``
    is estimated as the base model's curvature bound plus that of the sharpest single
    peak (``2 |H| / min(sx, sy)²``), i.e. assuming peaks do not stack. This is a
    heuristic; the dense certification is what decides feasibility.

    The margin never exceeds the terrain's total relief (the base model's oscillation
    ``2 (|a| + 1 + |c| + |e| + |g|)`` plus the peaks' summed ``|H|``): no dip between
    two samples can be deeper than that. This cap, and the computation in floating
    point without division by a vanishing width, keep the margin finite for absurd
    peak widths (``1e-200``) instead of raising ``ZeroDivisionError`` or turning the
    cost into NaN.
    """
    t = scenario.terrain
    base = getattr(t, "base", None)
    peaks = getattr(t, "peaks", None)
    if base is None or peaks is None:
        L = float(getattr(t, "slope_bound", 1.0))
        return min(0.5, 0.05 * L * ds)
    a, c, d, e, f, g = (abs(base[k]) for k in ("a", "c", "d", "e", "f", "g"))
    relief = 2.0 * (a + 1.0 + c + e + g) + sum(abs(p.height) for p in peaks)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        widths = np.array([min(p.sx, p.sy) for p in peaks], dtype=float)
        heights = np.array([abs(p.height) for p in peaks], dtype=float)
        sharp = np.where(heights > 0, 2.0 * heights / np.square(widths), 0.0)
        kappa = a + 1.0 + g + c * d * d + e * f * f + float(np.max(sharp, initial=0.0))
        margin = kappa * ds * ds / 8.0
    if not np.isfinite(margin) or margin > relief:
        return float(relief)
    return float(margin)


@dataclass
class PathCost:
    """Cost of control nets on one scenario.

    Parameters
    ----------
    scenario
        The scenario.
    n_control
        Interior control points per path.
    ds
        Largest arc spacing of the cost's samples.
    kind
        Spline kind (``"bspline"`` or ``"interp"``).
    penalty
        Multiplier of the violation.
    margin
        Extra clearance required by the cost (``None``: :func:`default_margin`).
    weights
        Term weights (missing names take :func:`default_weights`).
    """

    scenario: Scenario
    n_control: int = 5
    ds: float = 0.5
    kind: SplineKind = "bspline"
    penalty: float = 1e3
    margin: float | None = None
    weights: Mapping[str, float] | None = None

    def __post_init__(self) -> None:
        if not self.ds > 0:
            raise ParameterError(f"ds must be > 0, got {self.ds!r}")
        if not self.penalty >= 0:
            raise ParameterError(f"penalty must be >= 0, got {self.penalty!r}")
        w = default_weights(self.scenario)
        for k, v in dict(self.weights or {}).items():
            if k not in TERMS:
                raise ParameterError(f"unknown cost term {k!r}; terms are {', '.join(TERMS)}")
            if not v >= 0:
                raise ParameterError(f"weight of {k!r} must be >= 0, got {v!r}")
            w[k] = float(v)
        self.w = w
        self.active = tuple(k for k in TERMS if w[k] > 0)
        if self.margin is None:
            self.margin = default_margin(self.scenario, self.ds)
        self._height = getattr(self.scenario.terrain, "height_fast", self.scenario.terrain.height)
        self._start = np.asarray(self.scenario.start, dtype=float)
        self._goal = np.asarray(self.scenario.goal, dtype=float)

    def nets(self, ctrl: NDArray[np.float64]) -> NDArray[np.float64]:
        """``(N, n+2, 3)`` control nets from interior control points ``(N, n, 3)``."""
        N = ctrl.shape[0]
        net = np.empty((N, self.n_control + 2, 3))
        net[:, 0] = self._start
        net[:, 1:-1] = ctrl
        net[:, -1] = self._goal
        return net

    def details(self, ctrl: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
        """Cost, length and every weighted term for a batch of control points ``(N, n, 3)``.

        Returns
        -------
        dict
            ``cost``, ``length``, ``violation`` and one entry per active term, each ``(N,)``.
        """
        ctrl = np.asarray(ctrl, dtype=float).reshape(-1, self.n_control, 3)
        N = ctrl.shape[0]
        net = self.nets(ctrl)
        sub = sub_counts(net, self.ds, self.kind)  # (N, n_sub) steps per sub-interval
        out = {k: np.zeros(N) for k in ("length", *self.active)}
        chunk = min(CHUNK_SAMPLES, _BLAS_SINGLE_THREAD_MNK // (3 * (self.n_control + 2)))
        for part in _groups(sub.sum(axis=1) + 1, chunk=chunk):
            length, viol = self._score(net[part], sub[part].max(axis=0))
            out["length"][part] = length
            for k, v in viol.items():
                out[k][part] = v
        V = np.zeros(N)
        for k in self.active:
            V += self.w[k] * out[k]
        out["violation"] = V
        out["cost"] = out["length"] + self.penalty * V
        return out

    def _score(self, net: NDArray[np.float64], counts: NDArray[np.int64]
               ) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]]]:
        if self.kind == "bspline" and self.n_control >= LOCAL_MIN_CONTROL:  # a long curve: its local basis
            X = curve_points(net, grid_params(self.n_control, counts, self.kind))  # (k, S, 3)
            x, y, z = (np.ascontiguousarray(X[:, :, j].T) for j in range(3))
        else:
            B = grid_basis(self.n_control, counts, self.kind)  # (S, m), cached per grid
            P = np.ascontiguousarray(net.transpose(2, 1, 0))  # (3, m, k)
            x, y, z = (B @ P[j] for j in range(3))  # the group smoothed by matrix products; (S, k) each
        terms = self.active
        if self.kind == "bspline" and "box" in terms:
            # a B-spline stays in its control polygon's convex hull, so it is inside the box
            # whenever every control point is
            lo, hi = self.scenario.lower, self.scenario.upper
            if np.all((net >= lo) & (net <= hi)):
                terms = tuple(t for t in terms if t != "box")
        length, viol, _ = path_terms(x, y, z, self.scenario, height=self._height,
                                     margin=float(self.margin or 0.0), terms=terms)
        viol.setdefault("box", np.zeros(net.shape[0]))
        if "turn" in self.active:
            viol["turn"] = turn_term(net, self.scenario.limits.max_turn_deg)
        return length, viol

    def __call__(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """Cost of candidates ``X`` of shape ``(N, 3 n)`` (rows ``x1, y1, z1, x2, ...``)."""
        return self.details(X)["cost"]
