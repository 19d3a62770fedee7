"""Heading change: the one formula behind the turn limits, the fillets and the exported turns.

The horizontal heading turns from leg ``a`` to leg ``b`` by the signed angle
``atan2(a × b, a · b)`` (counter-clockwise positive, in ``[-π, π]``), which is 0 when either leg has
no horizontal extent. The turn term of the cost (:func:`pcaoa.uav.safety.constraints.turn_term`), the
turn-radius term (:func:`pcaoa.uav.vehicle.radius_excess`), the fillets
(:mod:`pcaoa.uav.fillet`) and the export's turn checks (:mod:`pcaoa.uav.export.waypoints`) use it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["heading_change", "vertex_turns"]


def heading_change(ax: ArrayLike, ay: ArrayLike, bx: ArrayLike, by: ArrayLike) -> NDArray[np.float64]:
    """Signed horizontal heading change (radians) from leg ``(ax, ay)`` to leg ``(bx, by)``, elementwise.

    Examples
    --------
    >>> float(heading_change(1.0, 0.0, 0.0, 1.0))  # a left turn of 90 degrees
    1.5707963267948966
    """
    ax, ay, bx, by = (np.asarray(v, dtype=float) for v in (ax, ay, bx, by))
    return np.arctan2(ax * by - ay * bx, ax * bx + ay * by)  # type: ignore[no-any-return]


def vertex_turns(points: ArrayLike) -> NDArray[np.float64]:
    """Absolute heading change (radians) at the interior vertices of polylines ``(..., m, >=2)`` (``(..., m-2)``)."""
    leg = np.diff(np.asarray(points, dtype=float)[..., :2], axis=-2)
    a, b = leg[..., :-1, :], leg[..., 1:, :]
    return np.abs(heading_change(a[..., 0], a[..., 1], b[..., 0], b[..., 1]))
