"""The loiter end item's circle, georeferenced for the export (``--end loiter``, SPEC §9.12)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..world.geo import Georef
from ._common import ExportError

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["loiter_of"]


def loiter_of(plan: Any, scenario: Scenario, path: NDArray[np.float64], geo: Georef, force: bool
              ) -> dict[str, Any]:
    """The plan's proven loiter circle (``extra.loiter``; found and proven now if the plan has none), georeferenced.

    Returns
    -------
    dict
        ``lat``, ``lon`` of the centre, ``radius`` (m), ``clockwise``, ``proven`` and ``climb`` (the
        height change from the goal to the loiter, 0 when it loiters at the goal's height).

    Raises
    ------
    ExportError
        No loiter circle could be proven (and not ``force``).
    """
    extra = plan.get("extra") if isinstance(plan, Mapping) else getattr(plan, "extra", None)
    lo = extra.get("loiter") if isinstance(extra, Mapping) else None
    if not isinstance(lo, Mapping) or not {"center", "radius", "proven"} <= set(lo):
        from ..loiter import find_loiter

        lo = find_loiter(scenario, path)
    if not lo["proven"] and not force:
        raise ExportError(f"{lo.get('reason') or 'the loiter circle is not proven'}; plan with --end loiter, end "
                          "with another item, or export anyway with --force")
    lon, lat = geo.to_lonlat(np.array([float(lo["center"][0])]), np.array([float(lo["center"][1])]))
    climb = float(lo["z"]) - float(lo["entry_z"]) if lo.get("entry_z") is not None else 0.0
    return {"lat": float(lat[0]), "lon": float(lon[0]), "radius": float(lo["radius"]),
            "clockwise": bool(lo.get("clockwise", False)), "proven": bool(lo["proven"]), "climb": climb}
