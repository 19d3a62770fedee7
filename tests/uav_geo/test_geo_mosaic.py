"""Several tiles as one terrain: GeoTIFF and .hgt mosaics, windows, large areas, bad tile sets."""

from __future__ import annotations

import numpy as np
import pytest
from _geo_synth import bump_lonlat, hgt_grid, write_geotiff, write_hgt

from pcaoa.uav.scenario import scenario_from_dict
from pcaoa.uav.world.dem import DEMError, load_dem
from pcaoa.uav.world.raster import read_hgt

pytest.importorskip("pyproj")
pytest.importorskip("rasterio")


@pytest.fixture(scope="module")
def four_tiles(tmp_path_factory):
    pytest.importorskip("matplotlib")
    from pcaoa.uav.world.sample_dem import mirrored_tiling, read_sample

    d = tmp_path_factory.mktemp("tiles")
    paths = mirrored_tiling(d, tiles=(2, 2), tile_samples=70)
    return d, paths, read_sample("jacksboro")


def _diagonal_doc(folder, s, **kw):
    west, north, span = s["lon_w"], s["lat_n"], 140 / 1200  # two tiles of 70 samples
    doc = {"version": 1, "name": "mosaic", "terrain": {"kind": "dem", "path": str(folder)},
           "start": {"lat": north - 0.12 * span, "lon": west + 0.12 * span, "alt_agl": 60.0},
           "goal": {"lat": north - 0.88 * span, "lon": west + 0.88 * span, "alt_agl": 60.0},
           "clearance": 30.0, "agl_max": 120.0}
    doc.update(kw)
    return doc


def test_four_tiles_are_one_terrain_equal_to_the_mirrored_sample(four_tiles):
    folder, paths, s = four_tiles
    t = load_dem(folder)
    assert len(paths) == 4 and t.report["tiles"] == 4 and t.report["format"] == "mosaic"
    assert t.heights.shape == (140, 140) and t.georef.kind == "lonlat"
    z = s["elevation"]  # row 0 north; the mosaic's north-west 70 x 70 samples are the sample's own
    assert np.allclose(t.heights[::-1][:70, :70], z[:70, :70], atol=1e-3)  # float32 tiles
    assert np.allclose(t.heights[::-1][:70, 70:140], z[:70, 70:140], atol=1e-3)  # across the tile border


def test_a_mosaic_of_four_tiles_is_crossed_diagonally_and_proven(four_tiles):
    from pcaoa.uav import plan

    folder, _, s = four_tiles
    sc = scenario_from_dict(_diagonal_doc(folder, s))
    p = plan(sc, "corridor", seed=1)
    assert p.feasible and p.certification.status == "proven", p.certification.reason
    x_border, y_border = 70 * sc.terrain.dx, sc.terrain.y_max - 70 * sc.terrain.dy
    xs, ys = np.asarray(p.path)[:, 0], np.asarray(p.path)[:, 1]
    assert xs.min() < x_border < xs.max() and ys.min() < y_border < ys.max()  # crosses both tile borders


def test_a_bbox_reads_only_a_window_and_round_trips(four_tiles):
    folder, _, s = four_tiles
    west, north = s["lon_w"], s["lat_n"]
    bbox = [west + 0.01, north - 0.09, west + 0.07, north - 0.02]
    sc = scenario_from_dict(_diagonal_doc(folder, s, bbox=bbox, start={"lat": north - 0.03, "lon": west + 0.02,
                                                                      "alt_agl": 60.0},
                                          goal={"lat": north - 0.08, "lon": west + 0.06, "alt_agl": 60.0}))
    shape = sc.terrain.heights.shape
    assert shape[0] < 140 and shape[1] < 140 and sc.terrain.report["window"] == bbox
    again = scenario_from_dict(sc.to_dict())
    assert again.geo == sc.geo and np.allclose(again.start, sc.start) and again.terrain.heights.shape == shape


def test_hgt_tiles_read_as_one_mosaic(tmp_path):
    lon, lat = hgt_grid(lat_sw=46, lon_sw=7)
    write_hgt(tmp_path / "N46E007.hgt", np.round(bump_lonlat(lon, lat)))
    lon, lat = hgt_grid(lat_sw=46, lon_sw=8)
    write_hgt(tmp_path / "N46E008.hgt", np.round(bump_lonlat(lon, lat)))
    t = load_dem(tmp_path, resolution=1000.0)
    assert t.report["tiles"] == 2 and t.report["source_shape"][1] == 2401  # the shared column once
    h0 = read_hgt(tmp_path / "N46E007.hgt")[0]
    h1 = read_hgt(tmp_path / "N46E008.hgt")[0]
    assert np.array_equal(h0[:, -1], h1[:, 0])
    x = np.linspace(0.0, t.x_max, 300)
    y = np.full_like(x, 0.5 * t.y_max)
    lo, la = t.georef.to_lonlat(x, y)
    assert np.all(np.abs(t.source_height(x, y) - bump_lonlat(lo, la)) < 0.6)  # int16 rounding + bilinear
    lower, upper, src = t.envelope(x, y)
    assert np.all((lower <= src + 1e-9) & (src <= upper + 1e-9))


def test_a_start_near_a_corner_of_a_large_dem_is_accepted(tmp_path):
    step = 0.01  # 1.1 x 1.1 degrees: about 85 x 122 km at 46 N
    lon = 7.0 + (np.arange(111) + 0.5) * step
    lat = 47.1 - (np.arange(111) + 0.5) * step
    lo, la = np.meshgrid(lon, lat)
    write_geotiff(tmp_path / "big.tif", 500.0 + 100.0 * np.sin(3 * lo) * np.cos(2 * la), (7.0, 47.1, step, step),
                  "EPSG:4326")
    e, n, w, s = lon[-1], lat[0], lon[0], lat[-1]
    start = {"lat": n - 0.03 * (n - s), "lon": e - 0.03 * (e - w), "alt_agl": 50.0}  # 3 % inside the NE corner
    goal = {"lat": s + 0.03 * (n - s), "lon": w + 0.03 * (e - w), "alt_agl": 50.0}
    sc = scenario_from_dict({"version": 1, "name": "corner", "terrain": {"kind": "dem", "path": "big.tif"},
                             "start": start, "goal": goal, "clearance": 30.0}, tmp_path)
    lon_s, lat_s = sc.geo.to_lonlat(sc.start[0], sc.start[1])
    assert float(lon_s) == pytest.approx(start["lon"], abs=1e-9) and float(lat_s) == pytest.approx(start["lat"])
    assert sc.terrain.y_max > 120_000 and sc.terrain.report["scale_error"] < 0.02


def _tile(tmp_path, name, west, north, crs="EPSG:4326", step=1 / 1200, n=40):
    return write_geotiff(tmp_path / name, np.full((n, n), 300.0), (west, north, step, step), crs)


def test_bad_tile_sets_give_typed_errors_naming_the_fix(tmp_path):
    a = _tile(tmp_path, "a.tif", 7.0, 46.5)
    with pytest.raises(DEMError, match="does not exist.*remove it from the list"):
        load_dem([a, tmp_path / "b.tif"])
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(DEMError, match="holds no"):
        load_dem(empty)
    with pytest.raises(DEMError, match="empty list"):
        load_dem([])
    utm = write_geotiff(tmp_path / "utm.tif", np.full((40, 40), 300.0), (350_000.0, 5_150_000.0, 90.0, 90.0),
                        "EPSG:32632")
    with pytest.raises(DEMError, match="different CRSs.*gdalwarp -t_srs"):
        load_dem([a, utm])
    fine = _tile(tmp_path, "fine.tif", 7.0, 46.5, step=1 / 3600)
    with pytest.raises(DEMError, match="different sample spacings"):
        load_dem([a, fine])
    c = _tile(tmp_path, "c.tif", 7.0 + 80 / 1200, 46.5)  # a one-tile gap east of a
    with pytest.raises(DEMError, match="no tile covers.*add the missing tile"):
        load_dem([a, c])
    t = load_dem([a, c], window=(7.001, 46.48, 7.02, 46.49))  # a window inside one tile does not need the gap
    assert t.report["tiles"] == 2
    with pytest.raises(Exception, match="terrain.path"):
        scenario_from_dict({"version": 1, "name": "x", "terrain": {"kind": "dem", "path": []},
                            "start": [0, 0, 400], "goal": [100, 100, 400]}, tmp_path)


def test_mirrored_tiling_writes_srtm_tiles_that_join(tmp_path):
    pytest.importorskip("matplotlib")
    from pcaoa.uav.world.sample_dem import mirrored_tiling

    paths = mirrored_tiling(tmp_path, tiles=(2, 1), fmt="hgt")
    assert [p.name for p in paths] == ["N36W085.hgt", "N36W084.hgt"]
    a, b = (read_hgt(p)[0] for p in paths)
    assert np.array_equal(a[:, -1], b[:, 0])  # mirrored at the seam: the shared column agrees
    t = load_dem(tmp_path, resolution=2000.0)
    assert t.report["tiles"] == 2 and t.report["source_shape"][1] <= 2401
    with pytest.raises(DEMError, match="refine"):
        mirrored_tiling(tmp_path, fmt="hgt", refine=2)
    with pytest.raises(DEMError, match="fmt"):
        mirrored_tiling(tmp_path, fmt="png")


def test_projected_tiles_form_one_mosaic_and_a_degree_window_is_projected(tmp_path):
    res, n = 90.0, 60
    plane = lambda e, nn: 1000.0 + 0.02 * (e - 350_000.0) - 0.01 * (nn - 5_150_000.0)  # noqa: E731
    paths = []
    for k, e0 in enumerate((350_000.0, 350_000.0 + n * res)):
        e = e0 + (np.arange(n) + 0.5) * res
        nn = 5_150_000.0 - (np.arange(n) + 0.5) * res
        paths.append(write_geotiff(tmp_path / f"utm{k}.tif", plane(*np.meshgrid(e, nn)), (e0, 5_150_000.0, res, res),
                                   "EPSG:32632"))
    t = load_dem(paths)
    assert t.heights.shape == (n, 2 * n) and t.georef.kind == "projected" and t.georef.crs == "EPSG:32632"
    x, y = np.linspace(0, t.x_max, 50), np.linspace(0, t.y_max, 50)
    assert np.allclose(t.height(x, y), plane(x + t.georef.x0, y + t.georef.y0), atol=1e-3)  # float32, exact planes
    lon, lat = t.georef.to_lonlat(np.array([2000.0, 8000.0]), np.array([1500.0, 4000.0]))
    w = load_dem(paths, window=(float(lon[0]), float(lat[0]), float(lon[1]), float(lat[1])))
    assert w.heights.shape[1] < 2 * n and w.heights.shape[0] < n
    assert w.georef.x0 > t.georef.x0 and w.georef.y0 > t.georef.y0
