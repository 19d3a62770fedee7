"""What every part of the mission export shares: its error and the MAVLink item limits."""

from __future__ import annotations

from ...errors import PcaoaError

__all__ = ["ExportError", "MAX_MISSION_ITEMS", "EXTRA_ITEMS"]

#: a MAVLink mission holds at most 65,535 items (``MISSION_COUNT.count`` is a uint16)
MAX_MISSION_ITEMS = 65_535
#: items besides the waypoints after the start: WPL home row, take-off, speed change, end item
EXTRA_ITEMS = 4
_TOL = 1e-9


class ExportError(PcaoaError, ValueError):
    """A plan cannot be exported as asked (no georeference, infeasible, bad option)."""
