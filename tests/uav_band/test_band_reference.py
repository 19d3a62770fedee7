"""The reference with an altitude band: ub inside the band, lb1 below every band-feasible plan (SPEC §9.8)."""

from __future__ import annotations

import numpy as np

from pcaoa.uav.planner import plan
from pcaoa.uav.planners.band_path import band_path, taut_string
from pcaoa.uav.planners.reference import compute_reference
from pcaoa.uav.random_scenarios import random_scenario
from pcaoa.uav.safety.constraints import certify, turn_term
from pcaoa.uav.scenario import scenario_from_dict


def test_taut_string_by_hand():
    s = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    lower = np.array([0.0, 0.0, 3.0, 0.0, 0.0])  # a post of height 3 in the middle
    upper = np.full(5, 10.0)
    sb, zb = taut_string(s, lower, upper, 0.0, 0.0)
    assert sb.tolist() == [0.0, 2.0, 4.0] and zb.tolist() == [0.0, 3.0, 0.0]  # over the post
    low2 = np.full(5, -10.0)
    up2 = np.array([10.0, 10.0, -2.0, 10.0, 10.0])  # a ceiling dipping to -2
    sb, zb = taut_string(s, low2, up2, 0.0, 0.0)
    assert sb.tolist() == [0.0, 2.0, 4.0] and zb.tolist() == [0.0, -2.0, 0.0]  # under it
    sb, zb = taut_string(s, np.full(5, -1.0), np.full(5, 1.0), 0.0, 0.0)
    assert sb.tolist() == [0.0, 4.0]  # nothing in the way: a straight line


def _band_scenario():
    """A generated analytic scenario with the band [1, 30] above ground and 75 degree climb / descent limits."""
    doc = random_scenario(4, peaks=6, clearance=1.0)
    ground = scenario_from_dict(doc).terrain
    doc["agl_max"] = 30.0
    doc["start"][2] = 5.0 + float(ground.height(*doc["start"][:2]))
    doc["goal"][2] = 5.0 + float(ground.height(*doc["goal"][:2]))
    doc["vehicle"] = {"max_climb_deg": 75.0, "max_descent_deg": 75.0}
    return scenario_from_dict(doc)


CHEAP = {"n_planes": 40, "maxfev": 600, "n_routes": 1, "two_planes": False}


def test_ub_satisfies_the_band_and_lb1_stays_below_band_feasible_plans(tmp_path):
    sc = _band_scenario()
    ref = compute_reference(sc, cache_dir=tmp_path, **CHEAP)
    assert ref.feasible and ref.certificate["feasible"]  # the proof of the validity model, band included
    cert = certify(sc, ref.path, 0.01)  # the ub path itself, densely, against every term
    assert cert.terms["band"] == 0.0 and cert.terms["climb"] == 0.0 and cert.min_clearance >= sc.clearance - 1e-9
    assert cert.proven and cert.lower_bounds["agl"] >= -1e-9
    import pcaoa.uav.planners.corridor  # noqa: F401  (registers the corridor planner)

    cor = plan(sc, "corridor", seed=1)
    cc = cor.certification
    assert cor.feasible and cc.proven and cc.lower_bounds["agl"] >= -1e-9  # proven inside the band
    assert all(cc.terms[k] == 0.0 for k in ("climb", "turn", "band", "radius"))  # every limit
    assert ref.lb1 <= cor.length
    tf = plan(sc, "terrain-follow")
    assert tf.feasible and tf.certification.proven and tf.certification.lower_bounds["agl"] >= -1e-9
    assert ref.lb1 <= ref.ub and ref.lb1 <= tf.length
    assert tf.certification.terms["climb"] == 0.0
    assert "ignored_terms" not in ref.info  # climb limits are honoured by ub, and nothing else is set
    turny = scenario_from_dict(sc.to_dict() | {"limits": {"max_climb_deg": None, "max_turn_deg": 30.0}})
    rt = compute_reference(turny, cache_dir=tmp_path, **CHEAP)  # the turn limit is honoured by a rounded track
    assert "ignored_terms" not in rt.info and rt.feasible and rt.certificate["max_turn_deg"] <= 30.0 + 1e-9
    assert turn_term(np.asarray(rt.path)[None], 30.0)[0] == 0.0 and rt.lb1 <= rt.ub


def test_band_path_stays_in_the_shrunk_band():
    sc = _band_scenario()
    p = band_path(sc, margin=3.0)
    q = np.vstack([a + np.linspace(0, 1, 50)[:, None] * (b - a) for a, b in zip(p[:-1], p[1:], strict=True)])
    agl = q[:, 2] - sc.terrain.height(q[:, 0], q[:, 1])
    inner = np.hypot(q[:, 0] - sc.start[0], q[:, 1] - sc.start[1]) > 1.0
    inner &= np.hypot(q[:, 0] - sc.goal[0], q[:, 1] - sc.goal[1]) > 1.0
    assert agl[inner].max() <= sc.agl_max - 3.0 + 0.5 and agl[inner].min() >= sc.clearance + 3.0 - 0.5
