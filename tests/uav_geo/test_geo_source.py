"""The proof against the source raster (SPEC §9.10): own grid, exact per-cell bound, vertical error."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from _geo_synth import write_geotiff
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.errors import ScenarioError
from pcaoa.uav.safety.validity import Validity
from pcaoa.uav.scenario import scenario_from_dict
from pcaoa.uav.world.dem import DEMError, DEMTerrain, _bilinear, coarse_error

pytest.importorskip("pyproj")


def _coarsened(src: np.ndarray, step: tuple[int, int], d: float = 10.0) -> DEMTerrain:
    return DEMTerrain(np.array(src[::step[0], ::step[1]]), d * step[1], d * step[0], source=src, step=step)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), sy=st.integers(1, 5), sx=st.integers(1, 5),
       ny=st.integers(2, 5), nx=st.integers(2, 5))
def test_per_cell_bound_is_the_supremum_of_a_dense_comparison(seed, sy, sx, ny, nx):
    rng = np.random.default_rng(seed)
    src = rng.normal(0.0, 20.0, size=((ny - 1) * sy + 1, (nx - 1) * sx + 1))
    e = coarse_error(src, (sy, sx))
    w = src[::sy, ::sx]
    # dense comparison: 17 x 17 points per working cell (source samples included), in cell index units
    f = np.linspace(0.0, 1.0, 4 * 4 + 1)
    for j in range(ny - 1):
        for i in range(nx - 1):
            u, v = np.meshgrid(i + f, j + f)
            S = _bilinear(src, u * sx, v * sy)
            W = _bilinear(w, u, v)
            d = np.abs(S - W).max()
            assert d <= e[j, i] + 1e-9  # a bound ...
            if 4 % sx == 0 and 4 % sy == 0:  # ... attained at the source samples, which this lattice holds
                assert d == pytest.approx(e[j, i], abs=1e-9)
    # the envelopes of the proof enclose the source everywhere, also between the samples
    t = _coarsened(src, (sy, sx))
    x, y = rng.uniform(0, t.x_max, 400), rng.uniform(0, t.y_max, 400)
    lo, hi, s = t.envelope(x, y)
    assert np.all(lo <= s + 1e-9) and np.all(s <= hi + 1e-9)
    assert np.allclose(s, t.source_height(x, y))


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_envelope_slope_bound_is_a_lipschitz_constant_of_both_envelopes(seed):
    from pcaoa.uav.world.slopes import slope_bound_of

    rng = np.random.default_rng(seed)
    t = _coarsened(rng.normal(0.0, 15.0, size=(13, 10)), (3, 3))
    p = rng.uniform(0, 1, size=(300, 2)) * [t.x_max, t.y_max]
    q = p + rng.normal(0.0, 3.0, size=p.shape)
    dist = np.hypot(*(p - q).T)
    L = slope_bound_of(t)(0.5 * (p[:, 0] + q[:, 0]), 0.5 * (p[:, 1] + q[:, 1]), 0.5 * dist + 1e-9)
    for k in (0, 1):
        a, b = t.envelope(p[:, 0], p[:, 1])[k], t.envelope(q[:, 0], q[:, 1])[k]
        assert np.all(np.abs(a - b) <= L * dist + 1e-9)


def _valley_tif(tmp_path):
    """A gentle lon/lat slope with a narrow 150 m deep cut one sample wide along a meridian."""
    step = 1 / 1200
    lon = 7.4 + (np.arange(121) + 0.5) * step
    lat = 46.6 - (np.arange(97) + 0.5) * step
    lo, la = np.meshgrid(lon, lat)
    h = 800.0 + 200.0 * (lo - 7.4)
    h[:, 61] -= 150.0  # between the nodes of a grid keeping every 4th sample (columns 60 and 64)
    return write_geotiff(tmp_path / "valley.tif", h, (7.4, 46.6, step, step), "EPSG:4326"), lon[61]


def test_a_valley_the_coarse_grid_hides_is_caught_by_the_proof_against_the_source(tmp_path):
    path, lon_cut = _valley_tif(tmp_path)
    doc = {"version": 1, "name": "valley", "terrain": {"kind": "dem", "path": path.name, "resolution": 250.0},
           "start": {"lat": 46.56, "lon": 7.42, "alt_agl": 60.0}, "goal": {"lat": 46.56, "lon": 7.48, "alt_agl": 60.0},
           "clearance": 30.0, "agl_max": 120.0}
    sc = scenario_from_dict(doc, tmp_path)
    t = sc.terrain
    assert t.step[1] == 4 and t.source_error_max > 100.0  # the cut is inside one working cell
    x = np.linspace(sc.start[0], sc.goal[0], 200)
    y = np.full_like(x, sc.start[1])
    path60 = np.column_stack([x, y, t.height(x, y) + 60.0])  # 60 m above the coarse grid everywhere
    # on the coarse grid alone (what resampling then proving on the copy did) the path is "proven" ...
    coarse_only = dataclasses.replace(sc, terrain=DEMTerrain(t.heights, t.dx, t.dy, georef=t.georef))
    assert Validity(coarse_only).prove_polyline(path60).proven
    # ... against the source, it flies 210 m above the cut's floor: the band's top is not proven
    proof = Validity(sc).prove_polyline(path60)
    assert not proof.proven and proof.lower["agl"] < 0.0
    xc, _ = sc.geo.from_lonlat(lon_cut, 46.56)
    above = Validity(sc).term_margins([[float(xc), y[0], float(t.height(xc, y[0])) + 60.0]])["above"]
    assert above[0] == pytest.approx(60.0 + 150.0, abs=0.5)  # reported against the source (float32 heights)


def _band_doc(**terrain):
    return {"version": 1, "name": "ve", "terrain": {"kind": "dem", "sample": "jacksboro", **terrain},
            "bbox": [-84.345, 36.535, -84.235, 36.635], "start": {"lat": 36.56, "lon": -84.32, "alt_agl": 70.0},
            "goal": {"lat": 36.61, "lon": -84.26, "alt_agl": 70.0}, "clearance": 30.0, "agl_max": 120.0}


def test_vertical_error_changes_the_margins_by_exactly_that_amount():
    pytest.importorskip("matplotlib")
    a, b = scenario_from_dict(_band_doc()), scenario_from_dict(_band_doc(vertical_error=12.5))
    assert b.terrain.vertical_error == 12.5 and b.to_dict()["terrain"]["vertical_error"] == 12.5
    va, vb = Validity(a), Validity(b)
    assert vb.clearance - va.clearance == pytest.approx(12.5) and va.agl_max - vb.agl_max == pytest.approx(12.5)
    rng = np.random.default_rng(0)
    P = np.column_stack([rng.uniform(0, a.terrain.x_max, 50), rng.uniform(0, a.terrain.y_max, 50),
                         rng.uniform(300, 900, 50)])
    ma, mb = va.term_margins(P), vb.term_margins(P)
    for k in ("terrain", "agl"):
        assert np.allclose(ma[k] - mb[k], 12.5, atol=1e-9)
    assert np.array_equal(ma["above"], mb["above"])  # AGL itself is not changed, only what is required of it
    # a leg 40 m above the ground is proven with no vertical error and refused with 12.5 m
    x = np.linspace(a.start[0], a.goal[0], 300)
    y = np.linspace(a.start[1], a.goal[1], 300)
    z = a.terrain.height(x, y) + 40.0
    leg = np.column_stack([x, y, z])
    pa, pb = va.prove_polyline(leg), vb.prove_polyline(leg)
    assert pa.proven and not pb.proven
    assert pa.sampled["terrain"] - pb.sampled["terrain"] == pytest.approx(12.5, abs=1e-6)


def test_jacksboro_is_planned_on_its_own_samples():
    pytest.importorskip("matplotlib")
    from pcaoa.uav.world.sample_dem import read_sample

    sc = scenario_from_dict(_band_doc())
    t, d = sc.terrain, read_sample("jacksboro")
    assert t.heights.shape == d["elevation"].shape and t.source_error_max == 0.0
    assert np.array_equal(t.heights, d["elevation"][::-1])  # the SRTM samples, row 0 south
    lon, lat = sc.geo.to_lonlat(3 * t.dx, 5 * t.dy)
    assert float(lon) == pytest.approx(d["lon_w"] + 3 * d["dx"]) and float(lat) == pytest.approx(
        d["lat_n"] - (d["elevation"].shape[0] - 6) * d["dy"])


def test_bad_vertical_errors_are_typed_and_name_the_field(tmp_path):
    path, _ = _valley_tif(tmp_path)
    base = {"version": 1, "name": "bad", "start": {"lat": 46.56, "lon": 7.42, "alt_agl": 60.0},
            "goal": {"lat": 46.56, "lon": 7.48, "alt_agl": 60.0}, "clearance": 30.0}
    for ve in (-1.0, float("nan"), "16"):
        with pytest.raises(ScenarioError, match="terrain.vertical_error"):
            scenario_from_dict({**base, "terrain": {"kind": "dem", "path": path.name, "vertical_error": ve}}, tmp_path)
    with pytest.raises(DEMError, match="vertical_error must be a number of metres >= 0"):
        DEMTerrain(np.zeros((2, 2)), 1.0, 1.0, vertical_error=-3.0)


def test_vertical_error_is_required_of_the_start_and_goal_and_of_the_band():
    pytest.importorskip("matplotlib")
    doc = _band_doc(vertical_error=16.0)
    doc["start"] = {**doc["start"], "alt_agl": 40.0}  # above clearance 30, below 30 + 16
    with pytest.raises(ScenarioError, match="too low"):
        scenario_from_dict(doc)
    doc = _band_doc(vertical_error=16.0)
    doc["start"] = {**doc["start"], "alt_agl": 110.0}  # inside agl_max 120, above 120 - 16
    with pytest.raises(ScenarioError, match="above the altitude band"):
        scenario_from_dict(doc)
    with pytest.raises(ScenarioError, match="vertical_error 46 leaves no altitude band"):
        scenario_from_dict(_band_doc(vertical_error=46.0))


def test_the_certified_clearance_bound_is_the_same_whatever_the_vertical_error():
    """``clearance_lower_bound`` bounds ``z - terrain`` of the path itself: the vertical error moves the requirement."""
    pytest.importorskip("matplotlib")
    from pcaoa.uav.safety.constraints import certify

    a, b = scenario_from_dict(_band_doc()), scenario_from_dict(_band_doc(vertical_error=12.5))
    x = np.linspace(a.start[0], a.goal[0], 300)
    y = np.linspace(a.start[1], a.goal[1], 300)
    leg = np.column_stack([x, y, a.terrain.height(x, y) + 70.0])
    ca, cb = certify(a, leg, spacing=20.0), certify(b, leg, spacing=20.0)
    assert ca.proven and cb.proven
    assert cb.clearance_lower_bound == pytest.approx(ca.clearance_lower_bound, abs=0.5)
    assert 30.0 + 12.5 <= cb.clearance_lower_bound <= 70.0 + 1e-9
