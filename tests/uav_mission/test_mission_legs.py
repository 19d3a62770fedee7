"""The mission as flown: per-leg AGL and gradient, checked by hand, in the AMSL and terrain frames."""

from __future__ import annotations

import math
import types

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.export.legs import REPORT_TOL, flown_legs
from pcaoa.uav.safety.validity import scale_of


class _Bowl:
    """T = 0.05 x² (a valley side): slope 0.1 x, at most 2 on x in [0, 20]."""

    slope_bound = 2.0

    def height(self, x, y):
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        return 0.05 * x**2

    def to_dict(self):
        return {"kind": "stand-in"}


class _Hill:
    """T = 40 exp(-((x - 50)² + y²) / 60)."""

    slope_bound = 40 * math.sqrt(2 / 60) * math.exp(-0.5) * 1.01

    def height(self, x, y):
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        return 40.0 * np.exp(-((x - 50.0) ** 2 + y**2) / 60.0)

    def to_dict(self):
        return {"kind": "stand-in"}


def _scenario(terrain, bounds, clearance=2.0, **kw):
    return types.SimpleNamespace(name="s", terrain=terrain, clearance=clearance, threats=(), geo=None,
                                 bounds=np.asarray(bounds, dtype=float), **kw)


BOWL = [[-5.0, 25.0], [-10.0, 10.0], [0.0, 100.0]]  # legs stay in x in [0, 20], where the slope is <= 2


def test_straight_leg_over_a_curved_slope_by_hand():
    # z = 10 + x over T = 0.05 x²: AGL = 10 + x - 0.05 x², 10 at both ends, 15 at x = 10; climb 45 deg
    sc = _scenario(_Bowl(), BOWL)
    f = flown_legs(sc, [[0, 0, 10], [20, 0, 30]], 0.05, "amsl")
    tol = REPORT_TOL * scale_of(sc) + 1e-9
    assert f.margins.clearance[0] == pytest.approx(10.0, abs=1e-9)
    assert f.margins.top[0] == pytest.approx(15.0, abs=1e-3)  # sampled at 0.05 spacing: x = 10 is a sample
    assert 10.0 - tol <= f.agl_min_bound[0] <= 10.0 + 1e-12  # proven bounds: valid, and tight to tol
    assert 15.0 - 1e-12 <= f.agl_max_bound[0] <= 15.0 + tol
    assert f.climb_deg[0] == pytest.approx(45.0) and f.climb_deg_bound[0] == pytest.approx(45.0)
    assert f.descent_deg[0] == 0.0 and f.length[0] == pytest.approx(20.0 * math.sqrt(2.0))
    assert f.horizontal[0] == pytest.approx(20.0)
    # terrain + clearance 2: margin >= 8 over the leg; the box: 5 from its face x = -5 at the start (the minimum)
    assert f.margins.proven[0] == pytest.approx(5.0, abs=tol)


def test_terrain_frame_leg_follows_the_ground_by_hand():
    # the same waypoints in the terrain frame: AGL 10 at both ends, so z = 0.05 x² + 10, gradient 0.1 x
    sc = _scenario(_Bowl(), BOWL)
    f = flown_legs(sc, [[0, 0, 10], [20, 0, 30]], 0.05, "terrain")
    assert f.margins.clearance[0] == pytest.approx(10.0) and f.margins.top[0] == pytest.approx(10.0)
    assert f.agl_min_bound[0] == pytest.approx(10.0) and f.agl_max_bound[0] == pytest.approx(10.0)  # exact: linear
    steepest = math.degrees(math.atan(2.0))  # at x = 20
    assert f.climb_deg[0] == pytest.approx(steepest, abs=0.05) and f.climb_deg[0] <= steepest + 1e-9
    assert steepest - 1e-9 <= f.climb_deg_bound[0] <= steepest + 1e-9  # slope bound 2 (global), AGL constant
    assert f.descent_deg[0] == 0.0
    # the flown curve is longer than the chord: integral of sqrt(1 + (0.1 x)²) over [0, 20]
    exact = 0.5 * (2 * math.sqrt(5) + math.asinh(2.0)) / 0.1
    assert f.length[0] == pytest.approx(exact, rel=1e-5)


def test_terrain_frame_is_proven_against_the_ceiling_the_ground_lifts_it_to():
    # a leg at 10 m AGL across a 40 m hill: straight in AMSL it hits the hill; in the terrain frame it rides
    # over it at up to z = 50, which a ceiling alt_max = 45 forbids and alt_max = 60 allows
    b = [[0.0, 100.0], [-20.0, 20.0], [0.0, 100.0]]
    leg = [[20.0, 0.0, 10.0], [80.0, 0.0, 10.0]]
    amsl = flown_legs(_scenario(_Hill(), b, alt_max=60.0), leg, 0.05, "amsl")
    assert amsl.margins.sampled[0] < 0 and amsl.margins.clearance[0] < 0  # into the hill
    ok = flown_legs(_scenario(_Hill(), b, alt_max=60.0), leg, 0.05, "terrain")
    assert ok.margins.proven[0] >= 0 and ok.margins.clearance[0] == pytest.approx(10.0, abs=1e-4)
    high = flown_legs(_scenario(_Hill(), b, alt_max=45.0), leg, 0.05, "terrain")
    assert high.margins.sampled[0] == pytest.approx(45.0 - 50.0, abs=1e-3) and high.margins.proven[0] < 0


@settings(max_examples=25, deadline=None)
@given(z0=st.floats(5.0, 60.0), z1=st.floats(5.0, 60.0), x1=st.floats(1.0, 20.0), y1=st.floats(-9.0, 9.0))
def test_proven_agl_bounds_enclose_a_dense_sampling(z0, z1, x1, y1):
    sc = _scenario(_Bowl(), BOWL)
    a, b = np.array([0.0, 0.0, z0]), np.array([x1, y1, z1])
    f = flown_legs(sc, [a, b], 0.5, "amsl")
    t = np.linspace(0.0, 1.0, 20001)[:, None]
    p = a + t * (b - a)
    agl = p[:, 2] - 0.05 * p[:, 0] ** 2
    assert f.agl_min_bound[0] <= agl.min() + 1e-9 and f.agl_max_bound[0] >= agl.max() - 1e-9
    tol = REPORT_TOL * scale_of(sc)
    assert f.agl_min_bound[0] >= agl.min() - tol - 1e-6 and f.agl_max_bound[0] <= agl.max() + tol + 1e-6
    ang = math.degrees(math.atan2(z1 - z0, math.hypot(x1, y1)))
    assert f.climb_deg[0] == pytest.approx(max(ang, 0.0)) and f.descent_deg[0] == pytest.approx(max(-ang, 0.0))


def test_terrain_frame_mission_over_terrain_steeper_than_the_climb_limit_is_refused():
    from pcaoa.uav.export import ExportError, build_mission

    # one level leg at z = 60 across the bowl's side, x from 0 to 20: fine in AMSL with a 30 deg limit. In the
    # terrain frame its AGL goes linearly from 60 to 40, so z = 0.05 x² + 60 - x: dz/dx = 0.1 x - 1, a 45 deg
    # descent at x = 0 and a 45 deg climb at x = 20
    limits = types.SimpleNamespace(max_climb_deg=30.0, max_turn_deg=None)
    sc = _scenario(_Bowl(), BOWL, limits=limits)
    x = np.linspace(0.0, 20.0, 201)
    plan = {"scenario": "s", "feasible": True, "path": np.column_stack([x, np.zeros_like(x), np.full_like(x, 60.0)])
            .tolist()}
    kw = {"scenario": sc, "origin": (46.5, 7.5, 0.0), "end": "none", "spacing": 20.0}
    m = build_mission(plan, **kw)
    assert m.report["legs_clear"] and m.report["max_climb_deg"] == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ExportError, match="--altitude amsl"):
        build_mission(plan, altitude="terrain", **kw)
    forced = build_mission(plan, altitude="terrain", force=True, **kw)
    assert forced.report["steep_legs"] == 1 and not forced.report["legs_clear"]
    (leg,) = forced.report["legs"]
    assert leg["agl_min"] == pytest.approx(40.0) and leg["agl_max"] == pytest.approx(60.0)
    assert leg["climb_deg"] == pytest.approx(45.0, abs=0.1) and leg["descent_deg"] == pytest.approx(45.0, abs=0.1)
    assert leg["climb_deg_bound"] >= leg["climb_deg"] - 1e-9 and leg["descent_deg_bound"] >= leg["descent_deg"]
    assert leg["climb_deg_bound"] <= math.degrees(math.atan(2.0 - 1.0)) + 1e-6  # slope bound 2, AGL rate -1


def test_an_unproven_plan_is_refused_naming_the_proofs_reason():
    """QA: a band-top failure printed only 'min_clearance 40.42, terms {... 0.0}', which reads as fine."""
    from pcaoa.uav.export import ExportError, build_mission
    from pcaoa.uav.planner import plan

    doc = plan("paper").to_dict()
    doc["feasible"] = False
    doc["certification"]["proven"] = False
    doc["certification"]["reason"] = "sampled agl margin -37.07 at [1.0, 2.0, 3.0]"
    with pytest.raises(ExportError, match=r"sampled agl margin -37\.07 .*; min_clearance .*--force"):
        build_mission(doc, origin="46.5,7.5,500")


def test_the_return_summary_states_its_flown_legs_clearance():
    """QA: the summary gave the planned return curve's 49.4 m while its flown legs went down to 35.4 m."""
    from pcaoa.cli.export import _return_clearance

    ret = {"clearance_lower_bound": 49.4, "legs": [{"agl_min_bound": 61.0}, {"agl_min_bound": 35.14}]}
    assert _return_clearance(ret) == "legs above ground >= 35.1 m (planned curve 49.4 m)"
    assert _return_clearance({"clearance_lower_bound": 80.0, "legs": []}) == "clearance >= 80.0 m"
