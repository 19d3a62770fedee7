"""DEM terrain: SRTM .hgt and GeoTIFF round trips, void filling, slope bound, bad inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _geo_synth import bump_lonlat, hgt_grid, write_geotiff, write_hgt
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.errors import PcaoaError, ScenarioError
from pcaoa.uav.scenario import terrain_from_dict
from pcaoa.uav.world.dem import DEMError, DEMTerrain, fill_voids, read_hgt

pytest.importorskip("pyproj")


def _random_local(t: DEMTerrain, n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, t.x_max, n), rng.uniform(0, t.y_max, n)


def test_read_hgt_layout(hgt_bump):
    h, lon_w, lat_n, step = read_hgt(hgt_bump)
    assert h.shape == (1201, 1201) and (lon_w, lat_n) == (7.0, 47.0) and step == pytest.approx(1 / 1200)
    # row 0 is the north edge, column 0 the west edge
    assert h[0, 0] == np.round(bump_lonlat(7.0, 47.0))
    assert h[-1, 0] == np.round(bump_lonlat(7.0, 46.0))
    assert h[600, 600] == np.round(bump_lonlat(7.5, 46.5))


def test_hgt_round_trip_full_resolution(hgt_bump):
    t = DEMTerrain.from_file(hgt_bump)
    assert t.georef.kind == "lonlat"  # the tile's own grid, not a resampled copy (SPEC 9.10)
    assert not t.report["reprojected"] and t.report["filled"] == 0 and t.heights.shape == (1201, 1201)
    assert 60 < t.dx < 70 and 90 < t.dy < 95  # 1/1200 degree east-west (about 64 m) and north-south at 46.5 N
    assert t.source_error_max == 0.0 and t.report["scale_error"] < 0.01
    x, y = _random_local(t, 3000)
    lon, lat = t.georef.to_lonlat(x, y)
    assert np.all((lon > 7) & (lon < 8) & (lat > 46) & (lat < 47))
    err = t.height(x, y) - bump_lonlat(lon, lat)
    # int16 rounding (0.5 m) + one bilinear stage (about 0.1 m for this hill on 64-93 m cells)
    assert np.max(np.abs(err)) < 0.65


def test_hgt_coarse_resolution_and_shapes(hgt_bump):
    t = DEMTerrain.from_file(hgt_bump, resolution=500.0)
    assert t.step == (5, 8)  # every 5th row (92.6 m) and 8th column (64 m): nodes are source samples
    assert t.dx == pytest.approx(8 * t.report["source_spacing"][0]) and 450 < t.dx < 550 and 450 < t.dy < 500
    x, y = _random_local(t, 500, seed=1)
    lon, lat = t.georef.to_lonlat(x, y)
    # bilinear error bound on 500 m cells: max|h''| d^2 / 8 per axis, a few metres for this hill
    assert np.max(np.abs(t.height(x, y) - bump_lonlat(lon, lat))) < 12.0
    # vectorised, any shape, broadcasting
    assert t.height(x.reshape(20, 25), y.reshape(20, 25)).shape == (20, 25)
    assert t.height(x[:5, None], y[None, :7]).shape == (5, 7)
    assert np.ndim(t.height(1000.0, 2000.0)) == 0
    assert t.to_dict() == {"kind": "dem", "path": str(hgt_bump.resolve()), "fill": "nearest", "resolution": 500.0}


def test_hgt_voids_filled_and_reported(tmp_path):
    lon, lat = hgt_grid()
    h = np.round(bump_lonlat(lon, lat)).astype(np.int16)
    h[400:420, 500:530] = -32768
    h[0, 0] = -32768
    p = write_hgt(tmp_path / "N46E007.hgt", h)
    for fill in ("nearest", "idw"):
        t = terrain_from_dict({"kind": "dem", "path": p.name, "fill": fill, "resolution": 200.0}, tmp_path)
        assert t.report["voids"] == t.report["filled"] == 20 * 30 + 1
        x, y = _random_local(t, 2000, seed=2)
        lon2, lat2 = t.georef.to_lonlat(x, y)
        # the 20x30-cell void spans ~2 km; the filled surface stays within slope x distance of the truth
        assert np.max(np.abs(t.height(x, y) - bump_lonlat(lon2, lat2))) < 60.0
    with pytest.raises(DEMError, match="void"):
        terrain_from_dict({"kind": "dem", "path": p.name, "fill": "none"}, tmp_path)


def test_fill_voids_methods_exact_on_constant():
    h = np.full((30, 40), 7.0)
    h[10:15, 3:9] = np.nan
    for m in ("nearest", "idw"):
        out, n = fill_voids(h, m)
        assert n == 30 and np.all(out == pytest.approx(7.0))
    with pytest.raises(DEMError, match="unknown"):
        fill_voids(h, "bicubic")


def test_all_void_tile_is_an_error(tmp_path):
    p = write_hgt(tmp_path / "S10W070.hgt", np.full((1201, 1201), -32768, dtype=np.int16))
    with pytest.raises(DEMError, match="no valid height"):
        DEMTerrain.from_file(p)


def test_bad_hgt_files(tmp_path):
    p = tmp_path / "N46E007.hgt"
    p.write_bytes(b"\x00" * 1000)
    with pytest.raises(DEMError, match="not an SRTM tile"):
        DEMTerrain.from_file(p)
    q = tmp_path / "elevation.hgt"
    q.write_bytes(b"\x00" * (2 * 1201 * 1201))
    with pytest.raises(DEMError, match="south-west corner"):
        DEMTerrain.from_file(q)
    with pytest.raises(DEMError, match="does not exist"):
        DEMTerrain.from_file(tmp_path / "missing.tif")


def test_south_west_hemisphere_tile(tmp_path):
    lon, lat = hgt_grid(lat_sw=-34, lon_sw=-71)
    p = write_hgt(tmp_path / "S34W071.hgt", np.round(100.0 + 50.0 * (lon + 71.0) + 20.0 * (lat + 34.0)))
    t = DEMTerrain.from_file(p, resolution=400.0)
    assert t.georef.kind == "lonlat" and t.georef.lat0 == pytest.approx(-34.0)
    x, y = _random_local(t, 300, seed=3)
    lo, la = t.georef.to_lonlat(x, y)
    assert np.all((lo > -71) & (lo < -70) & (la > -34) & (la < -33))
    assert np.max(np.abs(t.height(x, y) - (100.0 + 50.0 * (lo + 71.0) + 20.0 * (la + 34.0)))) < 0.6


# ------------------------------------------------------------------ GeoTIFF


def test_geotiff_geographic_round_trip(tmp_path):
    pytest.importorskip("rasterio")
    step = 1 / 1200
    lon = 7.4 + (np.arange(241) + 0.5) * step
    lat = 46.6 - (np.arange(181) + 0.5) * step
    lo, la = np.meshgrid(lon, lat)
    write_geotiff(tmp_path / "dem4326.tif", bump_lonlat(lo, la), (7.4, 46.6, step, step), "EPSG:4326")
    t = terrain_from_dict({"kind": "dem", "path": "dem4326.tif"}, tmp_path)
    assert t.report["format"] == "geotiff" and t.georef.kind == "lonlat"
    x, y = _random_local(t, 2000, seed=4)
    lo2, la2 = t.georef.to_lonlat(x, y)
    assert np.all((lo2 >= lon[0]) & (lo2 <= lon[-1]) & (la2 >= lat[-1]) & (la2 <= lat[0]))
    assert np.max(np.abs(t.height(x, y) - bump_lonlat(lo2, la2))) < 0.3  # float32 + interpolation only


def test_geotiff_utm_plane_is_exact_and_nodata_filled(tmp_path):
    pytest.importorskip("rasterio")
    e0, n_top, res = 350_000.0, 5_160_000.0, 30.0
    cols, rows = 120, 80
    e = e0 + (np.arange(cols) + 0.5) * res
    n = n_top - (np.arange(rows) + 0.5) * res
    ee, nn = np.meshgrid(e, n)
    plane = 1200.0 + 0.05 * (ee - e0) - 0.02 * (nn - n_top)
    h = plane.copy()
    h[30:33, 40:45] = -9999.0
    p = write_geotiff(tmp_path / "utm.tif", h, (e0, n_top, res, res), "EPSG:32632", nodata=-9999.0)
    t = DEMTerrain.from_file(p)
    assert t.report["reprojected"] is False and t.report["filled"] == 15
    assert (t.dx, t.dy) == (30.0, 30.0) and t.heights.shape == (rows, cols)
    # local (0, 0) is the SW cell centre
    assert t.georef.x0 == pytest.approx(e[0]) and t.georef.y0 == pytest.approx(n[-1])
    x, y = _random_local(t, 1000, seed=5)
    truth = 1200.0 + 0.05 * (x + t.georef.x0 - e0) - 0.02 * (y + t.georef.y0 - n_top)
    ok = ~((x > 38 * res) & (x < 46 * res) & (y > (rows - 35) * res) & (y < (rows - 29) * res))  # away from the void
    assert np.max(np.abs(t.height(x, y) - truth)[ok]) < 1e-3  # float32 storage; bilinear is exact on planes
    assert t.slope_bound >= math.hypot(0.05, 0.02) * (1 - 1e-4)  # the nodata patch may steepen it


def test_geotiff_in_us_feet_is_refused(tmp_path):
    pytest.importorskip("rasterio")
    p = write_geotiff(tmp_path / "ca_feet.tif", np.ones((10, 10)), (6.4e6, 1.9e6, 100.0, 100.0),
                      "EPSG:2229")
    with pytest.raises(DEMError, match="foot"):
        DEMTerrain.from_file(p)


def test_non_raster_renamed_tif_is_refused(tmp_path):
    pytest.importorskip("rasterio")
    p = tmp_path / "notes.tif"
    p.write_text("this is not a raster\n")
    with pytest.raises(DEMError, match="not a readable raster") as info:
        terrain_from_dict({"kind": "dem", "path": str(p)})
    assert isinstance(info.value, PcaoaError) and isinstance(info.value, ValueError)


def test_geotiff_without_crs_needs_one(tmp_path):
    pytest.importorskip("rasterio")
    p = write_geotiff(tmp_path / "nocrs.tif", np.arange(100.0).reshape(10, 10), (0, 1000, 100, 100), None)
    with pytest.raises(DEMError, match="terrain.crs"):
        DEMTerrain.from_file(p)
    t = DEMTerrain.from_file(p, crs="EPSG:32632")
    assert t.georef.crs == "EPSG:32632" and t.to_dict()["crs"] == "EPSG:32632"


def test_terrain_spec_errors(tmp_path):
    with pytest.raises(ScenarioError, match="'terrain.colour': unknown key"):
        terrain_from_dict({"kind": "dem", "path": "a.hgt", "colour": 1}, tmp_path)
    with pytest.raises(ScenarioError, match="'terrain.path': is required"):
        terrain_from_dict({"kind": "dem"}, tmp_path)


# ------------------------------------------------------------------ slope bound


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), dx=st.floats(0.5, 50.0), dy=st.floats(0.5, 50.0))
def test_slope_bound_is_a_lipschitz_constant(seed, dx, dy):
    rng = np.random.default_rng(seed)
    h = rng.normal(0.0, 10.0, size=(rng.integers(2, 12), rng.integers(2, 12)))
    t = DEMTerrain(h, dx, dy)
    span = np.array([t.x_max + 2 * dx, t.y_max + 2 * dy])
    p = rng.uniform(0, 1, size=(500, 2)) * span - [dx, dy]  # includes the constant extension outside
    q = p + rng.normal(0.0, 0.3 * min(dx, dy), size=p.shape)
    lhs = np.abs(t.height(p[:, 0], p[:, 1]) - t.height(q[:, 0], q[:, 1]))
    assert np.all(lhs <= t.slope_bound * np.hypot(*(p - q).T) + 1e-9)
    assert t.report["diagonal_slope"] <= t.slope_bound + 1e-12
    assert t.slope_bound <= math.sqrt(2) * max(t.report["slope_x"], t.report["slope_y"]) + 1e-12


def test_local_grid_validation():
    with pytest.raises(DEMError, match="2x2"):
        DEMTerrain(np.ones((1, 5)), 1.0, 1.0)
    with pytest.raises(DEMError, match="NaN"):
        DEMTerrain(np.array([[1.0, np.nan], [1.0, 1.0]]), 1.0, 1.0)
