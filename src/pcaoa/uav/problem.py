"""UAV path planning as a box-bounded :class:`pcaoa.Problem` (SPEC §9.3)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError
from ..problem import Problem
from .cost import PathCost
from .safety.constraints import Certification, certify
from .safety.settings import DS_FACTOR
from .safety.validity import scale_of
from .scenario import Scenario, load_scenario
from .spline import SplineKind, smooth

__all__ = ["UAVProblem", "scale_of", "MAX_N_CONTROL", "MAX_N_CONTROL_MODEL", "check_n_control_cap"]


#: largest number of interior control points an *optimizer* searches over (``d = 3 n`` decision variables:
#: population-based optimizers hold ``population x d`` numbers; QA found ``-c 1000`` exhausting memory)
MAX_N_CONTROL = 200

#: largest number of interior control points of a path model (a planner's output, e.g. ``corridor -c N``).
#: The curve, its cost and its proof are evaluated through the B-spline's local basis
#: (:mod:`pcaoa.uav.spline_local`), so their work grows with the number of samples and of points, not
#: with their product; 20,000 is one point per 10 m over a 200 km mission, three times what ``corridor``'s
#: own count reaches there (one per 30 m cell). Larger requests are refused before any work: QA found
#: ``-c 1000000`` still proving after minutes.
MAX_N_CONTROL_MODEL = 20_000


def check_n_control_cap(n_control: int, *, optimizer: bool = True) -> None:
    """Raise :class:`~pcaoa.errors.ParameterError` if ``n_control`` exceeds the cap.

    ``optimizer``: the cap of a search over the control points (:data:`MAX_N_CONTROL`), else that
    of the path model (:data:`MAX_N_CONTROL_MODEL`, e.g. ``corridor -c N``).
    """
    cap = MAX_N_CONTROL if optimizer else MAX_N_CONTROL_MODEL
    if n_control > cap:
        what = "an optimizer searches over" if optimizer else "the path model supports"
        hint = "use fewer, 'auto', or the corridor planner" if optimizer else "use fewer, or 'auto'"
        raise ParameterError(f"n_control = {n_control} is more control points than {what} (at most {cap}); {hint}")


class UAVProblem(Problem):
    """Minimise ``length + penalty · violation`` over ``n_control`` control points.

    The decision vector is ``x = (x_1, y_1, z_1, ..., x_n, y_n, z_n)``, ``d = 3 n``, each
    control point bounded by the scenario's box. Any registered optimizer minimises it
    through :func:`pcaoa.minimize`.

    Parameters
    ----------
    scenario
        A :class:`~pcaoa.uav.scenario.Scenario`, a preset name or a JSON file path.
    n_control
        Number of interior control points ``n`` (default 5).
    ds
        Largest arc spacing of the cost's samples (default 0.5, times :func:`scale_of`
        for boxes larger than the 100 × 100 presets).
    kind
        ``"bspline"`` (clamped uniform cubic B-spline, default) or ``"interp"``.
    penalty
        Violation multiplier (default 1e3).
    margin
        Extra clearance demanded by the cost (default: :func:`~pcaoa.uav.cost.default_margin`).
    weights
        Per-term weights (``terrain``, ``box``, ``threat``, ``climb``, ``turn``).

    Examples
    --------
    >>> import numpy as np
    >>> p = UAVProblem("paper")
    >>> p.dim
    15
    >>> X = np.tile(np.linspace([10, 10, 90], [90, 90, 90], 5).ravel(), (3, 1))
    >>> p(X).shape
    (3,)
    """

    def __init__(self, scenario: Scenario | str, n_control: int = 5, ds: float | None = None, *,
                 kind: SplineKind = "bspline", penalty: float = 1e3, margin: float | None = None,
                 weights: Mapping[str, float] | None = None) -> None:
        sc = load_scenario(scenario) if not isinstance(scenario, Scenario) else scenario
        if isinstance(n_control, bool) or not isinstance(n_control, (int, np.integer)) or n_control < 1:
            raise ParameterError(f"n_control must be a positive integer, got {n_control!r}")
        check_n_control_cap(int(n_control), optimizer=False)
        if kind not in ("bspline", "interp"):
            raise ParameterError(f"kind must be 'bspline' or 'interp', got {kind!r}")
        self.scenario = sc
        self.n_control = int(n_control)
        self.ds = DS_FACTOR * scale_of(sc) if ds is None else float(ds)
        self.kind: SplineKind = kind
        self.cost = PathCost(sc, self.n_control, self.ds, kind, float(penalty), margin, weights)
        b = np.asarray(sc.bounds, dtype=float)
        bounds = np.tile(b, (self.n_control, 1))  # (3n, 2): x, y, z of each control point
        super().__init__(self.cost, bounds, name=f"uav:{sc.name}",
                         meta={"scenario": sc.name, "n_control": self.n_control, "ds": self.ds, "kind": kind,
                               "penalty": float(penalty), "margin": float(self.cost.margin or 0.0),
                               "weights": dict(self.cost.w)})

    def control_points(self, x: ArrayLike) -> NDArray[np.float64]:
        """Interior control points ``(n, 3)`` of one decision vector (``(N, n, 3)`` for a batch)."""
        a = np.asarray(x, dtype=float)
        return a.reshape(self.n_control, 3) if a.ndim == 1 else a.reshape(-1, self.n_control, 3)

    def encode(self, ctrl: ArrayLike) -> NDArray[np.float64]:
        """Decision vector(s) from control points (inverse of :meth:`control_points`)."""
        c = np.asarray(ctrl, dtype=float)
        return c.reshape(-1) if c.ndim == 2 else c.reshape(c.shape[0], -1)

    def path(self, x: ArrayLike, ds: float | None = None) -> NDArray[np.float64]:
        """The smoothed path of one decision vector, sampled at spacing ``<= ds``."""
        return smooth(self.control_points(x), self.scenario.start, self.scenario.goal,
                      ds=self.ds if ds is None else ds, kind=self.kind)

    def details(self, X: ArrayLike) -> dict[str, Any]:
        """Cost, length and per-term violations of a batch (see :meth:`PathCost.details`)."""
        arr = np.atleast_2d(np.asarray(X, dtype=float))
        return self.cost.details(arr)

    def certify(self, x: ArrayLike, spacing: float = 0.05) -> Certification:
        """Proof of the curve of ``x`` itself (SPEC §9.7; initial samples at ``<= spacing``)."""
        ctrl = self.control_points(x)
        return certify(self.scenario, self.path(x, ds=spacing), spacing, control_points=ctrl, kind=self.kind)

    def __repr__(self) -> str:
        return f"UAVProblem(scenario={self.scenario.name!r}, n_control={self.n_control}, ds={self.ds})"
