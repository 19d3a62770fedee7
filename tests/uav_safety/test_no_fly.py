"""No-fly zones (SPEC §9.11): margin, reader, cost, proof, corridor, refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pcaoa.errors import ScenarioError
from pcaoa.uav.cost import default_weights
from pcaoa.uav.planner import plan
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.safety.constraints import TERMS, certify
from pcaoa.uav.safety.validity import validity_of
from pcaoa.uav.safety.zones import NoFlyZone, NoFlyZones, polygon_distance, with_zones, zones_from_geojson
from pcaoa.uav.scenario import scenario_from_dict

shapely = pytest.importorskip("shapely")
from shapely.geometry import Point, Polygon  # noqa: E402

QUAD = [[40.0, 30.0], [70.0, 40.0], [60.0, 75.0], [35.0, 60.0]]


def _doc(**zone):
    doc = preset_doc("paper")
    doc["no_fly"] = [{"name": "airfield", "polygon": QUAD, "floor": None, "ceiling": None, **zone}]
    return doc


def _star(radii, cx=50.0, cy=50.0):
    a = np.linspace(0, 2 * np.pi, len(radii), endpoint=False)
    return np.column_stack([cx + np.asarray(radii) * np.cos(a), cy + np.asarray(radii) * np.sin(a)])


stars = st.lists(st.floats(3.0, 30.0), min_size=3, max_size=9).map(_star)
coords = st.tuples(st.floats(0.0, 100.0), st.floats(0.0, 100.0), st.floats(0.0, 100.0))


@settings(max_examples=60, deadline=None)
@given(stars, st.lists(coords, min_size=1, max_size=20))
def test_polygon_distance_and_inside_match_shapely(V, pts):
    P = np.asarray(pts)
    d, inside = polygon_distance(V, P[:, 0], P[:, 1])
    poly = Polygon(V)
    for k, (x, y, _) in enumerate(pts):
        assert d[k] == pytest.approx(poly.exterior.distance(Point(x, y)), abs=1e-9)
        if d[k] > 1e-9:  # away from the boundary, where rounding decides
            assert inside[k] == poly.contains(Point(x, y))


@settings(max_examples=60, deadline=None)
@given(stars, st.one_of(st.none(), st.floats(0.0, 40.0)), st.one_of(st.none(), st.floats(50.0, 90.0)),
       coords, coords)
def test_margin_is_signed_distance_and_1_lipschitz(V, floor, ceiling, p, q):
    zones = NoFlyZones([NoFlyZone("z", tuple(map(tuple, V)), floor, ceiling)])
    P = np.array([p, q])
    m = zones.margin(P[:, 0], P[:, 1], P[:, 2], math.inf)
    assert abs(m[0] - m[1]) <= np.linalg.norm(P[0] - P[1]) + 1e-9  # what the proof uses (K = 1)
    poly = Polygon(V)
    x, y, z = p
    lo, hi = -math.inf if floor is None else floor, math.inf if ceiling is None else ceiling
    dh = poly.exterior.distance(Point(x, y))
    ins = poly.covers(Point(x, y))
    dv = max(lo - z, z - hi, 0.0)
    want = -min(dh, z - lo, hi - z) if ins and dv == 0 else math.hypot(0.0 if ins else dh, dv)
    assert m[0] == pytest.approx(want, abs=1e-7)


def test_reader_builds_zones_and_the_document_round_trips():
    sc = scenario_from_dict(_doc(ceiling=60.0, active=[0, 100]))
    (z,) = sc.no_fly
    assert z.name == "airfield" and z.ceiling == 60.0 and z.floor is None and z.active == (0.0, 100.0)
    assert z.active_at(50.0) and not z.active_at(150.0) and z.intervals() == [(0.0, 100.0)]
    again = scenario_from_dict(sc.to_dict())
    assert again.no_fly == sc.no_fly
    assert "no_fly" not in scenario_from_dict(preset_doc("paper")).to_dict()  # old documents unchanged


@pytest.mark.parametrize("zone, fragment", [
    ({"polygon": [[0, 0], [1, 1]]}, "at least 3"),
    ({"polygon": [[0, 0], [10, 10], [10, 0], [0, 10]]}, "not simple"),
    ({"floor": 50.0, "ceiling": 40.0}, "above the floor"),
    ({"polygon_lonlat": [[7, 46], [7.1, 46], [7.1, 46.1]]}, "exactly one of"),
    ({"colour": "red"}, "unknown key"),
])
def test_reader_refuses_bad_zones(zone, fragment):
    with pytest.raises(ScenarioError, match=fragment):
        scenario_from_dict(_doc(**zone))


def test_endpoint_inside_a_zone_is_refused_with_its_name():
    doc = _doc(polygon=[[-5, -5], [10, -5], [10, 10], [-5, 10]])
    with pytest.raises(ScenarioError, match="no-fly zone 'airfield'"):
        scenario_from_dict(doc)
    doc["no_fly"][0]["floor"] = 20.0  # the start (z = 1) is under the zone's floor: allowed
    assert len(scenario_from_dict(doc).no_fly) == 1
    sc = scenario_from_dict(preset_doc("paper"))
    with pytest.raises(ScenarioError, match="goal lies inside the no-fly zone 'home'"):
        with_zones(sc, [NoFlyZone("home", ((95.0, 95.0), (101.0, 95.0), (101.0, 101.0)))])


def test_cost_term_weight_and_proof_term():
    sc = scenario_from_dict(_doc())
    assert "no_fly" in TERMS and default_weights(sc)["no_fly"] == 1.0
    assert default_weights(scenario_from_dict(preset_doc("paper")))["no_fly"] == 0.0
    straight = np.array([sc.start, [50, 50, 99], sc.goal], dtype=float)  # through the zone (no top)
    cert = certify(sc, straight, 0.5)
    assert not cert.feasible and cert.status == "violated" and cert.terms["no_fly"] > 0
    assert cert.lower_bounds["no_fly"] < 0 and "no_fly" in (cert.reason or "")
    assert validity_of(sc).floor(50.0, 50.0) > sc.bounds[2, 1]  # the lattice planners cannot enter


def _dense_outside(sc, path, n=20):
    polys = [(Polygon(z.vertices), z) for z in sc.no_fly]
    P = np.asarray(path, dtype=float)
    t = np.linspace(0.0, 1.0, n, endpoint=False)
    X = np.vstack([P[i] + t[:, None] * (P[i + 1] - P[i]) for i in range(len(P) - 1)] + [P[-1:]])
    for poly, z in polys:
        lo = -math.inf if z.floor is None else z.floor
        hi = math.inf if z.ceiling is None else z.ceiling
        for x, y, h in X:
            assert not (poly.covers(Point(x, y)) and lo <= h <= hi), (z.name, x, y, h)


def test_corridor_goes_around_a_zone_and_proves_its_margin():
    sc = scenario_from_dict(_doc())
    p = plan(sc, "corridor", seed=1)
    assert p.feasible and p.certification.proven
    assert p.certification.lower_bounds["no_fly"] >= 0.0
    _dense_outside(sc, p.path)


def test_corridor_flies_over_a_zone_whose_ceiling_allows():
    wide = [[20.0, -10.0], [80.0, -10.0], [80.0, 110.0], [20.0, 110.0]]  # across the box: no way around
    sc = scenario_from_dict(_doc(polygon=wide, ceiling=70.0))
    p = plan(sc, "corridor", seed=1)
    assert p.feasible and p.certification.lower_bounds["no_fly"] >= 0.0
    inside = (p.path[:, 0] > 20) & (p.path[:, 0] < 80)
    assert np.all(p.path[inside, 2] > 70.0)
    _dense_outside(sc, p.path)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.floats(2, 98), st.floats(2, 98), st.floats(30, 99)), min_size=1, max_size=3),
       stars, st.one_of(st.none(), st.floats(40.0, 90.0)))
def test_a_path_reported_feasible_never_enters_a_zone(mid, V, ceiling):
    base = scenario_from_dict(preset_doc("paper"))
    zone = NoFlyZone("z", tuple(map(tuple, V)), None, ceiling)
    try:
        sc = with_zones(base, [zone])
    except ScenarioError:
        return
    path = np.vstack([base.start, np.asarray(mid, dtype=float), base.goal])
    cert = certify(sc, path, 0.5)
    if cert.feasible:
        _dense_outside(sc, path, n=200)


def test_geojson_polygons_need_a_georeference_and_read_properties():
    gj = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "park", "ceiling_m": 900.0},
         "geometry": {"type": "MultiPolygon", "coordinates": [[[[7.0, 46.0], [7.01, 46.0], [7.01, 46.01],
                                                                 [7.0, 46.0]]]]}}]}
    with pytest.raises(ScenarioError, match="geographic"):
        zones_from_geojson(gj, None)

    class Geo:  # a flat georeference: 1 degree = 1000 m, datum 400 m
        alt0 = 400.0

        @staticmethod
        def from_lonlat(lon, lat):
            return (np.asarray(lon) - 7.0) * 1e5, (np.asarray(lat) - 46.0) * 1e5

    (z,) = zones_from_geojson(gj, Geo())
    assert z.name == "park" and z.ceiling == pytest.approx(500.0) and z.floor is None
    assert np.allclose(z.vertices, [[0, 0], [1000, 0], [1000, 1000]])
    bad = {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [7, 46]}}
    with pytest.raises(ScenarioError, match="only Polygon"):
        zones_from_geojson(bad, Geo())


def test_zones_are_exported_as_qgc_exclusion_polygons():
    import json

    from pcaoa.uav.export import export_plan

    doc = _doc(ceiling=60.0)
    doc["no_fly"].append({"name": "far", "polygon": [[80, 5], [95, 5], [95, 20]], "floor": None, "ceiling": None})
    sc = scenario_from_dict(doc)
    p = plan(sc, "corridor", seed=1)
    qgc = json.loads(export_plan(p, "qgc-plan", origin="46.5,7.25,1000", scenario=sc))
    polys = qgc["geoFence"]["polygons"]
    excl = [q for q in polys if not q["inclusion"]]
    assert [q["inclusion"] for q in polys][0] is True and len(excl) >= 1
    lats = [pt[0] for q in excl for pt in q["polygon"]]
    assert all(45 < a < 48 for a in lats)  # [lat, lon], near the origin
    assert len(excl[-1]["polygon"]) == 3  # the zone "far" (never crossed) is fenced


def test_viewer_draws_zones_and_marks_samples_inside_them():
    pytest.importorskip("plotly")
    from pcaoa.viz.plan_page import plan_page
    from pcaoa.viz.uav import violations

    sc = scenario_from_dict(_doc(ceiling=60.0))
    p = plan(sc, "corridor", seed=1)
    page = plan_page(p.to_dict())
    assert "no-fly zone" in page and "airfield" in page
    through = np.array([[55.0, 60.0, 30.0], [55.0, 60.0, 65.0]])  # inside the zone, then above its ceiling
    assert violations(sc, through).tolist() == [True, False]


def test_an_edited_copy_of_the_validity_model_proves_what_it_says():
    import copy

    doc = preset_doc("paper")
    doc["agl_max"] = 90.0
    v = validity_of(scenario_from_dict(doc))
    assert "agl" in [c.name for c in v.constraints]
    w = copy.copy(v)  # as the export's way home does: the band dropped, the box ceiling lifted
    w.agl_max = None
    w.hi = np.array([v.hi[0], v.hi[1], np.inf])
    assert [c.name for c in w.constraints] == ["terrain", "box"] and "agl" in [c.name for c in v.constraints]
    high = np.array([[62.0, 60.0, 99.0]])  # 98.7 above the ground there: above the band, inside the box
    assert w.margins(high, box=True)[0] > 0 > v.margins(high, box=True)[0]
