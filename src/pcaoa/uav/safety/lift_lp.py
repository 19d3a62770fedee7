"""The smallest total lift: ``min 1·x`` subject to ``A x >= need``, ``0 <= x <= room``, with ``A >= 0``.

The lifts of :mod:`pcaoa.uav.safety.lift` and :func:`pcaoa.uav.planners.corridor.fit.lift_control_points`
raise control points by ``x`` so that every listed curve sample rises by at least its deficit
(``A`` holds the non-negative B-spline basis rows). On the presets these programmes are tiny (a few
rows, 20–30 columns) and their optimum raises one control point; importing scipy's LP solver costs
more CPU (about 0.13 s) than the whole lift. :func:`smallest_lift` therefore first tries the
one-column solution and keeps it only with a certificate that it is the **unique** optimum, so it is
the solution HiGHS returns too (to rounding); in every other case it asks HiGHS, as before.

The certificate (LP duality): with ``x = t e_j`` where ``t = max_i need_i / A_ij`` attained at row
``r`` (``A_rj > 0``), the dual point ``y = e_r / A_rj`` is feasible when ``A_rk <= A_rj`` for every
column ``k`` and has the primal's value ``t``, so ``x`` is optimal. When moreover
``A_rk < A_rj`` for every ``k != j``, every other column has a positive reduced cost, so it is zero
in every optimum (complementary slackness), and the smallest ``x_j`` meeting the rows is ``t``:
the optimum is unique.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["smallest_lift"]

FloatArray = NDArray[np.float64]

#: at most this many matrix entries are examined for the one-column certificate (else HiGHS directly)
_DENSE_MAX = 200_000
#: ``A_rk <= (1 - _STRICT) A_rj`` for every other column: the strict margin of the uniqueness certificate,
#: well above HiGHS's dual feasibility tolerance (1e-7), so HiGHS sees no second optimal vertex either
_STRICT = 1e-6
#: the one-column path only when every positive need and every entry of the chosen column on those rows is
#: at least this: far from HiGHS's primal feasibility tolerance (1e-7) and its dropped small entries (1e-9),
#: where HiGHS may treat a tiny requirement as met and return another point
_SMALLEST = 1e-6


def smallest_lift(A: Any, need: FloatArray, room: FloatArray) -> FloatArray | None:
    """The ``x`` of ``min sum(x)`` with ``A x >= need`` and ``0 <= x <= room`` (``None``: infeasible).

    Parameters
    ----------
    A
        Non-negative matrix ``(m, n)``, dense or scipy sparse.
    need
        Required rise of each row ``(m,)``.
    room
        Upper bound of each variable ``(n,)`` (non-negative).

    Returns
    -------
    ndarray or None
        The optimal lift ``(n,)``: the certified unique one-column optimum when there is one,
        otherwise scipy's HiGHS solution; ``None`` when HiGHS finds no feasible lift.
    """
    need = np.asarray(need, dtype=float).ravel()
    room = np.asarray(room, dtype=float).ravel()
    n = room.size
    single = _one_column(A, need, room)
    if single is not None:
        return single
    from scipy.optimize import linprog  # only when the one-column certificate fails (0.13 s to import)

    res = linprog(np.ones(n), A_ub=-A, b_ub=-need, bounds=np.column_stack([np.zeros(n), room]), method="highs")
    if res.status != 0:
        return None
    return np.asarray(res.x, dtype=float)


def _one_column(A: Any, need: FloatArray, room: FloatArray) -> FloatArray | None:
    """The unique optimum when it raises a single variable and the certificate above holds, else ``None``."""
    m, n = int(A.shape[0]), int(A.shape[1])
    if m * n > _DENSE_MAX or need.size != m:
        return None
    D = np.asarray(A.toarray() if hasattr(A, "toarray") else A, dtype=float)
    if not (np.all(np.isfinite(D)) and np.all(D >= 0.0) and np.all(np.isfinite(need))):
        return None
    rows = need > 0.0
    if not np.any(rows):
        return np.zeros(n)  # x = 0 meets every row; any other x costs more
    Dr, nr = D[rows], need[rows]
    if nr.min() < _SMALLEST:
        return None
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = np.where(Dr > 0.0, nr[:, None] / Dr, np.inf)
    t = ratio.max(axis=0)  # the smallest value of each single variable that meets every row
    ok = np.isfinite(t) & (t <= room)
    if not np.any(ok):
        return None
    j = int(np.flatnonzero(ok)[np.argmin(t[ok])])
    if Dr[:, j].min() < _SMALLEST:
        return None
    r = int(np.argmax(ratio[:, j]))
    others = np.delete(Dr[r], j)
    if others.size and not np.all(others <= (1.0 - _STRICT) * Dr[r, j]):
        return None  # not certified unique: HiGHS decides
    x = np.zeros(n)
    x[j] = t[j]
    return x
