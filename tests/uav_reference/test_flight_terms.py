"""Flight-constraint terms of SPEC §9.3 (pcaoa.uav.safety.constraints): each one violated and satisfied.

The terms are computed by the UAV core; these tests pin, for every term, one path that violates it
(positive term, certification fails) and one that satisfies it (term zero, certification passes).
"""

from __future__ import annotations

import numpy as np
import pytest

constraints = pytest.importorskip("pcaoa.uav.safety.constraints")
scenario_mod = pytest.importorskip("pcaoa.uav.scenario")

from pcaoa.uav.planners.reference.hull import polyline_certificate  # noqa: E402

FLAT = {"a": 0, "b": 0, "c": 0, "d": 0, "e": 0, "f": 0, "g": 0}  # leaves sin(y): ground within [-1, 1]


def _scenario(*, clearance=0.0, threats=(), climb=None, turn=None, peaks=()):
    doc = {"version": 1, "name": "flat", "bounds": {"x": [0, 50], "y": [0, 50], "z": [0, 50]},
           "start": [5, 5, 10], "goal": [45, 45, 10],
           "terrain": {"kind": "analytic", "combine": "sum", "base": FLAT, "peaks": list(peaks)},
           "clearance": clearance, "threats": list(threats),
           "limits": {"max_climb_deg": climb, "max_turn_deg": turn}}
    return scenario_mod.scenario_from_dict(doc)


def _terms(sc, path):
    cert = constraints.certify(sc, np.asarray(path, dtype=float))
    return cert.feasible, cert.terms, cert


STRAIGHT = [[5, 5, 10], [45, 45, 10]]


def test_terrain_term():
    hill = [{"x": 25, "y": 25, "height": 20, "sx": 5, "sy": 5}]
    sc = _scenario(peaks=hill)
    ok, terms, _ = _terms(sc, STRAIGHT)
    assert not ok and terms["terrain"] > 0
    ok, terms, _ = _terms(sc, [[5, 5, 10], [25, 25, 25], [45, 45, 10]])
    assert ok and terms["terrain"] == 0


def test_minimum_clearance_term():
    sc = _scenario(clearance=5.0)
    low = [[5, 5, 10], [25, 25, 3], [45, 45, 10]]  # about 3 above the ground, 5 required
    ok, terms, cert = _terms(sc, low)
    assert not ok and terms["terrain"] > 0 and cert.min_clearance < 5.0
    ok, terms, cert = _terms(sc, STRAIGHT)
    assert ok and terms["terrain"] == 0 and cert.min_clearance >= 5.0


def test_box_term():
    sc = _scenario()
    ok, terms, _ = _terms(sc, [[5, 5, 10], [25, 60, 10], [45, 45, 10]])
    assert not ok and terms["box"] > 0
    ok, terms, _ = _terms(sc, [[5, 5, 10], [25, 49, 10], [45, 45, 10]])
    assert ok and terms["box"] == 0


def test_threat_cylinder_term():
    sc = _scenario(threats=[{"x": 25, "y": 25, "radius": 4, "top": 30}])
    ok, terms, _ = _terms(sc, STRAIGHT)
    assert not ok and terms["threat"] > 0
    ok, terms, _ = _terms(sc, [[5, 5, 10], [15, 15, 35], [35, 35, 35], [45, 45, 10]])  # over the top
    assert ok and terms["threat"] == 0
    ok, terms, _ = _terms(sc, [[5, 5, 10], [15, 35, 10], [45, 45, 10]])  # around it
    assert ok and terms["threat"] == 0


def test_climb_angle_term():
    sc = _scenario(climb=20.0)
    steep = [[5, 5, 10], [10, 10, 30], [45, 45, 10]]  # climbs ~70 deg on the first leg
    ok, terms, _ = _terms(sc, steep)
    assert not ok and terms["climb"] > 0
    ok, terms, _ = _terms(sc, [[5, 5, 10], [25, 25, 15], [45, 45, 10]])  # ~7 deg
    assert ok and terms["climb"] == 0
    assert _terms(_scenario(), steep)[1]["climb"] == 0  # no limit: no term


def test_turn_angle_term():
    sc = _scenario(turn=45.0)
    sharp = [[5, 5, 10], [45, 5, 10], [45, 45, 10]]  # a 90 deg heading change
    ok, terms, _ = _terms(sc, sharp)
    assert not ok and terms["turn"] > 0
    ok, terms, _ = _terms(sc, [[5, 5, 10], [30, 20, 10], [45, 45, 10]])  # gentle
    assert ok and terms["turn"] == 0
    assert _terms(_scenario(), sharp)[1]["turn"] == 0


def test_reference_certificate_reports_the_angles_the_reference_ignores():
    sc = _scenario(climb=20.0, turn=45.0)
    c = polyline_certificate(sc, [[5, 5, 10], [10, 10, 30], [45, 5, 10], [45, 45, 10]])
    assert c["max_climb_deg"] > 20.0 and c["max_turn_deg"] > 45.0
