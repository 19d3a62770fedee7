"""Climb and descent limits kept by ``corridor``: slope-limited profiles, reshaped fits (issue 14, item 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pcaoa.uav.planners.corridor  # noqa: F401  (registers the corridor planner)
from pcaoa.uav.planner import plan
from pcaoa.uav.planners.band_path import SlopeError, band_profile, slope_envelope, taut_string
from pcaoa.uav.planners.corridor.climb import shape_profile
from pcaoa.uav.random_scenarios import random_scenario
from pcaoa.uav.safety.limits import prove_limits, sampled_limits
from pcaoa.uav.scenario import scenario_from_dict
from pcaoa.uav.spline import smooth

RADIUS = 15.0


def _scenario(seed: int, climb: float, agl_max: float | None, *, peaks: int = 6, clearance: float = 1.0,
              radius: float | None = RADIUS) -> object:
    doc = random_scenario(seed, peaks=peaks, clearance=clearance)
    doc["vehicle"] = {"max_climb_deg": climb, "max_descent_deg": climb,
                      **({"min_turn_radius": radius} if radius is not None else {})}
    if agl_max is not None:
        doc["agl_max"] = agl_max
    return scenario_from_dict(doc)


def _dense_check(sc, ctrl: np.ndarray) -> dict[str, float]:
    """Climb, descent (degrees), three-point turn radius, clearance and height above ground of the curve at 0.01."""
    p = smooth(np.asarray(ctrl), sc.start, sc.goal, ds=0.01)
    climb, descent, radius = sampled_limits(p)
    agl = p[:, 2] - sc.terrain.height(p[:, 0], p[:, 1])
    return {"climb": climb, "descent": descent, "radius": radius,
            "agl_min": float(agl.min()), "agl_max": float(agl.max())}


def test_slope_envelope_by_hand():
    s = np.linspace(0.0, 10.0, 11)
    lower = np.zeros(11)
    lower[5] = 2.0  # a post of height 2 at s = 5
    upper = np.full(11, 100.0)
    L, U = slope_envelope(s, lower, upper, 0.0, 0.0, 45.0, 45.0)
    assert np.allclose(L, [0, 0, 0, 0, 1, 2, 1, 0, 0, 0, 0], atol=1e-12)  # climb to it and down at 45 degrees
    assert np.allclose(U, [0, 1, 2, 3, 4, 5, 4, 3, 2, 1, 0], atol=1e-12)  # up from the start, down to the goal
    L, U = slope_envelope(s, lower, upper, 0.0, 0.0, 10.0, None)  # 10 degrees up: the post needs 11.3 from s=0
    assert L[0] > U[0]  # the start itself is too low: no profile exists
    sb, zb = taut_string(s, *slope_envelope(s, lower, upper, 0.0, 0.0, 30.0, 80.0), 0.0, 0.0)
    slopes = np.degrees(np.arctan(np.diff(zb) / np.diff(sb)))
    assert slopes.max() <= 30.0 + 1e-9 and slopes.min() >= -80.0 - 1e-9 and np.interp(5.0, sb, zb) >= 2.0


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-5.0, 5.0), min_size=4, max_size=30), st.floats(5.0, 70.0), st.floats(5.0, 70.0),
       st.floats(0.5, 8.0))
def test_taut_string_in_the_slope_envelope_keeps_the_limits(floor, up, down, width):
    n = len(floor)
    s = np.cumsum(np.r_[0.0, np.full(n - 1, 1.0)])
    lower = np.asarray(floor)
    upper = lower + width
    z0, z1 = float(lower[0] + 0.5 * width), float(lower[-1] + 0.5 * width)
    L, U = slope_envelope(s, lower, upper, z0, z1, up, down)
    if np.any(L > U + 1e-9):
        return  # no slope-feasible profile: band_profile reports it
    sb, zb = taut_string(s, L, np.maximum(U, L), z0, z1)
    z = np.interp(s, sb, zb)
    slope = np.diff(z) / np.diff(s)
    assert slope.max() <= math.tan(math.radians(up)) + 1e-9
    assert -slope.min() <= math.tan(math.radians(down)) + 1e-9
    assert np.all(z[1:-1] >= lower[1:-1] - 1e-9) and np.all(z[1:-1] <= upper[1:-1] + 1e-9)


def _steepest(poly: np.ndarray) -> float:
    d = np.diff(poly, axis=0)
    return float(np.degrees(np.arctan2(np.abs(d[:, 2]), np.hypot(d[:, 0], d[:, 1]))).max())


def test_band_profile_with_slopes_and_a_clear_reason_when_none_fits():
    sc = _scenario(4, 60.0, 40.0, radius=None)
    track = np.asarray([sc.start, sc.goal])  # straight over the peak across the direct line
    plain = band_profile(sc, track, margin=0.2)
    worst = _steepest(plain)  # the taut string also has the smallest steepest slope on its track
    loose = band_profile(sc, track, margin=0.2, slopes=(worst + 0.5, worst + 0.5))
    assert np.allclose(loose, plain)  # a limit that does not bind changes nothing
    with pytest.raises(SlopeError, match=r"climb limit") as err:
        band_profile(sc, track, margin=0.2, slopes=(worst - 0.5, worst - 0.5))
    assert err.value.at is not None
    up = band_profile(sc, track, margin=0.2, slopes=(worst + 0.5, None))  # only the climb limited
    assert _steepest(up) <= worst + 0.5 + 1e-9


def test_shape_profile_makes_a_steep_fit_provable():
    sc = _scenario(2, 35.0, None, radius=None)
    base = plan(sc, "corridor", seed=1).control_points
    ctrl = base.copy()
    k = ctrl.shape[0] // 2
    ctrl[k, 2] += 25.0  # a spike: far steeper than 35 degrees
    assert not prove_limits(sc, ctrl)["proven"]
    shaped, info = shape_profile(sc, ctrl, tol=0.02, ds=0.05)
    assert shaped is not None and info["status"] == "shaped"
    assert np.allclose(shaped[:, :2], ctrl[:, :2])  # the ground track is kept
    lim = prove_limits(sc, shaped)
    assert lim["proven"] and lim["max_climb_deg"] <= 35.0 and lim["max_descent_deg"] <= 35.0
    check = _dense_check(sc, shaped)
    assert check["agl_min"] >= sc.clearance - 1e-9


def _assert_honoured(sc, p, climb: float, radius: float | None) -> None:
    assert p.feasible, p.certification.reason
    assert p.certification.proven and p.certification.limits_proven
    check = _dense_check(sc, p.control_points)  # independently of the proof: the curve at spacing 0.01
    assert check["climb"] <= climb and check["descent"] <= climb
    if radius is not None:
        assert check["radius"] >= radius * (1 - 1e-3)
    assert check["agl_min"] >= sc.clearance - 1e-9
    if sc.agl_max is not None:
        assert check["agl_max"] <= sc.agl_max + 1e-9


@pytest.mark.parametrize("agl_max", [None, 40.0])
@pytest.mark.parametrize("climb", [35.0, 60.0])
@pytest.mark.parametrize("seed", [1, 2, 3, 4])  # about 0.5 s each on an idle machine
def test_corridor_keeps_climb_descent_and_turn_limits(seed, climb, agl_max):
    sc = _scenario(seed, climb, agl_max)
    p = plan(sc, "corridor", seed=1)
    _assert_honoured(sc, p, climb, RADIUS)


def test_corridor_on_steep_generated_terrain_with_a_60_degree_vehicle():
    """``pcaoa scenario random --seed 4`` (10 peaks, clearance 0) in the band [0, 40] with 60 degree limits."""
    sc = _scenario(4, 60.0, 40.0, peaks=10, clearance=0.0, radius=None)
    p = plan(sc, "corridor", seed=1)
    _assert_honoured(sc, p, 60.0, None)
    assert p.to_dict()["certification"]["limits_proven"] is True


def test_no_slope_feasible_profile_is_a_clear_reason():
    sc = _scenario(1, 3.0, 40.0, peaks=10, clearance=0.0, radius=None)  # 3 degrees: the lattice has no route
    p = plan(sc, "corridor", seed=1)
    assert not p.feasible
    assert "no altitude profile within the climb / descent limits" in p.certification.reason
    assert "climb limit (3 deg)" in p.certification.reason
    assert "slope-limited lattice" in "; ".join(p.params["stages"]["global"]["dropped"])


def test_a_slope_limited_lattice_route_when_no_corridor_keeps_the_limits():
    """Seed 1 (10 peaks) at 35 degrees in the band [0, 40]: the goal sits on a flank no corridor can climb."""
    sc = _scenario(1, 35.0, 40.0, peaks=10, clearance=0.0, radius=None)
    p = plan(sc, "corridor", seed=1)
    _assert_honoured(sc, p, 35.0, None)
    assert p.params["stages"]["global"]["slope_lattice_s"] > 0


def test_limits_proven_is_null_without_limits():
    sc = scenario_from_dict(random_scenario(2, peaks=6, clearance=1.0))
    cert = plan(sc, "corridor", seed=1).certification
    assert cert.limits_proven is None and cert.to_dict()["limits_proven"] is None and cert.proven


@pytest.mark.parametrize(("seed", "agl_max"), [(3, None), (6, 40.0)])
def test_fillets_do_not_cut_into_a_threat_the_corridor_passes_beside(seed, agl_max):
    """A turn radius wider than a threat cylinder the corridor hugs: rounded around a virtual cylinder instead."""
    from pcaoa.uav.fillet import fillet_track
    from pcaoa.uav.planners.corridor.rounding import round_corridors
    from pcaoa.uav.planners.corridor.search import find_corridors

    doc = random_scenario(seed, peaks=6, clearance=1.0, threats=2)
    doc["vehicle"] = {"min_turn_radius": RADIUS}
    if agl_max is not None:
        doc["agl_max"] = agl_max
    sc = scenario_from_dict(doc)
    corridors, _ = find_corridors(sc, margin=0.02, threat_margin=0.245, normal_margin=0.15)
    cut = [c for c in corridors if any(
        np.min(np.hypot(*(fillet_track(c.path, 1.5 * RADIUS, step=0.25)[0][:, :2] - (t.x, t.y)).T)) < t.radius
        for t in sc.threats)]
    assert cut  # plain fillets cut into a cylinder here
    rounded = round_corridors(sc, cut, scale=1.0, margin=0.02, threat_margin=0.245, normal_margin=0.15)
    for c in rounded:
        assert c.info["virtual_threats"] >= 1
        for t in sc.threats:
            assert np.min(np.hypot(c.path[:, 0] - t.x, c.path[:, 1] - t.y)) >= t.radius
    p = plan(sc, "corridor", seed=1)
    assert p.feasible and p.certification.limits_proven, p.certification.reason
    curve = smooth(p.control_points, sc.start, sc.goal, ds=0.01)
    for t in sc.threats:  # outside every cylinder, or above it
        inside = np.hypot(curve[:, 0] - t.x, curve[:, 1] - t.y) < t.radius
        assert np.all(curve[inside, 2] >= t.top)
    assert _dense_check(sc, p.control_points)["radius"] >= RADIUS * (1 - 1e-3)


@pytest.mark.parametrize("climb", [20.0, 12.0])
def test_real_preset_with_climb_limits(climb):
    """``jacksboro`` (band [30, 120] m): 20 degrees on the corridors, 12 degrees on the slope-limited lattice route.

    (On the SRTM samples themselves, SPEC §9.10, no profile within 10 degrees fits the tracks tried.)"""
    pytest.importorskip("matplotlib")
    from pcaoa.uav.scenario import load_scenario

    doc = load_scenario("jacksboro").to_dict()
    doc["vehicle"] = {**(doc.get("vehicle") or {}), "max_climb_deg": climb, "max_descent_deg": climb}
    sc = scenario_from_dict(doc)
    p = plan(sc, "corridor", seed=1)
    assert p.feasible and p.certification.limits_proven, p.certification.reason
    curve = smooth(p.control_points, sc.start, sc.goal, ds=1.0)  # metres
    up, down, _ = sampled_limits(curve)
    assert up <= climb and down <= climb
    agl = curve[:, 2] - sc.terrain.height(curve[:, 0], curve[:, 1])
    assert agl.min() >= sc.clearance - 1e-6 and agl.max() <= sc.agl_max + 1e-6
