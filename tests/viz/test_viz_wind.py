"""plan.html's wind arrows (top view) and energy along the path (profile), checked against plan.json."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from _viz_support import WIND, quick_plan_doc, wind_doc

from pcaoa.uav.planner import plan
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import load_scenario
from pcaoa.viz.plan_page import plan_page

pytest.importorskip("plotly")

@pytest.fixture(scope="module")
def docs():
    fits = wind_doc(100.0)
    f = fits["flight"]
    # a battery with which the point of no return falls half way: out to there and back fit, the whole does not
    short = wind_doc((0.5 * f["energy_out_wh"] + f["energy_back_wh"]) / 0.8)
    return fits, short


def figures(text: str) -> dict:
    block = re.search(r"var figs=\[(.*)\];var cfg", text, re.S).group(1)
    return dict(json.loads("[" + block.replace("<\\/", "</") + "]"))


def _by_meta(fig: dict, meta: str) -> list[dict]:
    return [t for t in fig["data"] if t.get("meta") == meta]


def test_wind_arrows_point_where_the_air_goes(docs):
    doc, _ = docs
    top = figures(plan_page(doc))["figtop"]
    (arrows,) = [t for t in top["data"] if isinstance(t.get("meta"), dict) and "wind" in t["meta"]]
    w = arrows["meta"]["wind"]
    assert w["speed"] == pytest.approx(WIND["speed"]) and w["from_deg"] == pytest.approx(WIND["from_deg"])
    assert "5 m/s from 270°" in arrows["name"]
    tails = np.asarray(w["tails"])
    assert tails.shape == (25, 2)
    b = np.asarray(doc["scenario_doc"]["bounds"]["x"]), np.asarray(doc["scenario_doc"]["bounds"]["y"])
    assert np.all((tails[:, 0] > b[0][0]) & (tails[:, 0] < b[0][1]) & (tails[:, 1] > b[1][0]) & (tails[:, 1] < b[1][1]))
    # each arrow's shaft: its tail, then the tail + the arrow; the arrow points east, 0.6 of the grid spacing long
    x, y = np.asarray(arrows["x"], dtype=object), np.asarray(arrows["y"], dtype=object)
    shafts = np.array([[x[7 * k], y[7 * k], x[7 * k + 1], y[7 * k + 1]] for k in range(25)], dtype=float)
    assert np.allclose(shafts[:, :2], tails, atol=1e-3)
    d = shafts[:, 2:] - shafts[:, :2]
    spacing = (b[0][1] - b[0][0]) / 6
    assert np.allclose(d, [0.6 * spacing, 0.0], atol=1e-3)
    assert w["arrow"] == pytest.approx([0.6 * spacing, 0.0], abs=1e-9)


def test_energy_profile_matches_the_flight_report(docs):
    for doc in docs:
        f = doc["flight"]
        prof = figures(plan_page(doc))["figprofile"]
        (used,) = _by_meta(prof, "energy")
        assert used["yaxis"] == "y3" and prof["layout"]["yaxis3"]["overlaying"] == "y"
        e = np.asarray(used["y"], dtype=float)
        assert e[0] == 0.0 and np.all(np.diff(e) >= -1e-9)
        # the page's path is the plan's ds path, the report's the denser proof curve: the same energy within 1 %
        assert e[-1] == pytest.approx(f["energy_out_wh"], rel=1e-2)
        assert used["x"][-1] == pytest.approx(doc["length"], rel=1e-3)
        (budget,) = _by_meta(prof, "budget")
        assert budget["y"] == pytest.approx([f["budget_wh"]] * 2)
        assert "reserve 20 %" in budget["name"]
        (back,) = _by_meta(prof, "back")
        assert back["y"][0] == pytest.approx(e[-1] + f["energy_back_wh"], abs=1e-4)
        assert f"({f['end']})" in back["name"]
    fits, short = docs
    assert fits["flight"]["point_of_no_return"]["at_goal"]
    assert not _by_meta(figures(plan_page(fits))["figprofile"], "pnr")
    pnr = short["flight"]["point_of_no_return"]
    assert not short["feasible"] and not pnr["at_goal"] and 0.2 < pnr["s"] / short["length"] < 0.9
    (line,) = _by_meta(figures(plan_page(short))["figprofile"], "pnr")
    assert line["x"] == pytest.approx([pnr["s"], pnr["s"]])
    # and at the point of no return, the energy so far plus the way home is within the budget
    assert pnr["energy_so_far_wh"] + pnr["energy_home_wh"] <= short["flight"]["budget_wh"] + 1e-12


def test_nothing_is_added_without_wind_or_battery():
    doc = quick_plan_doc()
    figs = figures(plan_page(doc))
    assert not any(isinstance(t.get("meta"), dict) and "wind" in t["meta"] for t in figs["figtop"]["data"])
    assert not any(t.get("meta") in ("energy", "budget", "back", "pnr") for t in figs["figprofile"]["data"])
    assert "yaxis3" not in figs["figprofile"]["layout"]


def test_energy_without_a_battery_has_no_budget():
    """A wind alone: the energy curve, no budget, no energy back marker, no point of no return."""
    d = preset_doc("paper")
    d["wind"] = dict(WIND)
    doc = json.loads(json.dumps(plan(load_scenario(d), "pcaoa", seed=1, max_iter=40).to_dict()))
    prof = figures(plan_page(doc))["figprofile"]
    assert len(_by_meta(prof, "energy")) == 1
    assert not any(t.get("meta") in ("budget", "back", "pnr") for t in prof["data"])
    assert math.isfinite(doc["flight"]["energy_out_wh"])


def test_a_wind_the_vehicle_cannot_fly_in_draws_arrows_but_no_energy():
    """A head wind above the airspeed: the plan is infeasible by the wind, its energy unknown (null)."""
    d = preset_doc("paper")
    d["wind"] = {"speed": 12.0, "from_deg": 45.0}  # from the goal's side, above the 10 m/s airspeed
    doc = json.loads(json.dumps(plan(load_scenario(d), "pcaoa", seed=1, max_iter=20).to_dict()))
    assert not doc["feasible"] and doc["flight"]["energy_out_wh"] is None
    figs = figures(plan_page(doc))
    assert any(isinstance(t.get("meta"), dict) and "wind" in t["meta"] for t in figs["figtop"]["data"])
    assert not any(t.get("meta") == "energy" for t in figs["figprofile"]["data"])
