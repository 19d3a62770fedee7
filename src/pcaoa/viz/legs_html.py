"""The plan page's table of the mission legs as flown and of the way home (``plan.json``'s ``mission``)."""

from __future__ import annotations

import html
import math
from typing import Any

from .html import escape_cells

__all__ = ["legs_section_body", "LEG_HEADER"]

LEG_HEADER = ("leg", "length (m)", "AGL min", "AGL max", "AGL proven min", "AGL proven max", "steepest climb (°)",
              "steepest descent (°)", "proven")


def _v(x: Any, nd: int = 1) -> str:
    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(float(x)):
        return "—"
    return f"{float(x):.{nd}f}"


def legs_section_body(mission: Any) -> str:
    """HTML of the legs table (id ``legs``) and a line on the way home (id ``return``).

    Parameters
    ----------
    mission
        ``plan.json``'s ``mission`` section (:func:`pcaoa.uav.export.mission_section`).

    Returns
    -------
    str
        The escaped HTML; a note when the section has no legs or is not as written by pcaoa.
    """
    try:
        return _body(mission)
    except (TypeError, ValueError, KeyError, AttributeError):  # a hand-edited plan.json: the rest of the page stands
        return "<p class=\"note\">The mission section of this plan.json is not as pcaoa writes it.</p>"


def _body(mission: dict[str, Any]) -> str:
    legs = mission.get("legs") or []
    ret = mission.get("return") or {}
    if not legs:
        return f"<p class=\"note\">{html.escape(str(mission.get('error', 'no mission legs')))}</p>"
    rows, classes = [], {}
    every = list(legs) + [dict(r, leg=f"return {r['leg']}") for r in ret.get("legs", [])]
    for i, r in enumerate(every):
        rows.append([r["leg"], _v(r["length_m"]), _v(r["agl_min"]), _v(r["agl_max"]), _v(r["agl_min_bound"]),
                     _v(r["agl_max_bound"]), _v(r["climb_deg"]), _v(r["descent_deg"]), "yes" if r["proven"] else "NO"])
        classes[(i, 8)] = "v-good" if r["proven"] else "v-bad"
    frame = html.escape(str(mission.get("altitude", "amsl")))
    text = (f"<p class=\"note\">Each leg as the autopilot flies it in the {frame} frame: the lowest and highest "
            "height above the DEM (sampled, and proven bounds over the whole leg) and the steepest climb and "
            "descent.</p>")
    if ret:
        state = "proven safe" if ret.get("safe") else "NOT SAFE"
        how = (f"climb to {_v(ret.get('return_alt_amsl'))} m AMSL ({_v(ret.get('rtl_alt_above_home'))} m above home), "
               "then return to launch" if ret.get("end") == "rtl" else "a planned return through the band, then land")
        text += (f"<p id=\"return\">Way home ({html.escape(str(ret.get('end')))}): {html.escape(how)}; "
                 f"<span class=\"{'v-good' if ret.get('safe') else 'v-bad'}\">{state}</span>, proven clearance ≥ "
                 f"{_v(ret.get('clearance_lower_bound'))} m, {_v(ret.get('length_m'), 0)} m, "
                 f"{_v(ret.get('time_s'), 0)} s."
                 + (f" {html.escape(str(ret['reason']))}" if ret.get("reason") else "") + "</p>")
    return text + escape_cells(rows, LEG_HEADER, table_id="legs", classes=classes)
