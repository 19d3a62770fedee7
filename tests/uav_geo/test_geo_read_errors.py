"""A user's broken DEM inputs give one clear error naming the fix (truncated, mislabelled, scaled, overlapping)."""

from __future__ import annotations

import numpy as np
import pytest
from _geo_synth import write_geotiff

from pcaoa.errors import ScenarioError
from pcaoa.uav.scenario import scenario_from_dict
from pcaoa.uav.world.raster import DEMError, read_mosaic


def test_truncated_geotiff_names_the_file_and_the_fix(tmp_path):
    pytest.importorskip("rasterio")
    rng = np.random.default_rng(0)
    good = write_geotiff(tmp_path / "good.tif", 500.0 + 50.0 * rng.random((300, 300)), (7.0, 46.3, 0.001, 0.001),
                         "EPSG:4326")
    data = good.read_bytes()
    bad = tmp_path / "cut.tif"
    bad.write_bytes(data[: len(data) // 3])
    with pytest.raises(DEMError, match=r"cut\.tif could not be read .*truncated or corrupt: copy or download it again"):
        read_mosaic([bad])


def test_window_off_a_mislabelled_dem_gives_the_extent_and_the_crs_hint(tmp_path):
    pytest.importorskip("pyproj")
    # degrees written as if they were UTM metres: the lon/lat window then lies far off the "metres"
    p = write_geotiff(tmp_path / "mislabelled.tif", np.full((20, 20), 300.0), (-85.0, 37.0, 0.01, 0.01), "EPSG:32617")
    with pytest.raises(DEMError) as info:
        read_mosaic([p], window=(-84.97, 36.73, -84.88, 36.78))
    msg = str(info.value)
    assert "which cover lon" in msg and "EPSG:32617" in msg and "set terrain.crs if the file's CRS is wrong" in msg


def test_window_off_a_geographic_dem_gives_its_extent_in_degrees(tmp_path):
    pytest.importorskip("rasterio")
    p = write_geotiff(tmp_path / "ll.tif", np.full((11, 11), 300.0), (7.0, 46.1, 0.01, 0.01), "EPSG:4326")
    with pytest.raises(DEMError, match=r"which cover lon 7\.005\.\.7\.105, lat 45\.995\.\.46\.095"):
        read_mosaic([p], window=(8.0, 45.0, 8.1, 45.1))


def test_goal_straight_above_the_start_is_refused():
    from pcaoa.uav.presets import preset_doc

    doc = preset_doc("paper")
    doc["goal"] = [doc["start"][0], doc["start"][1], doc["start"][2] + 15.0]
    with pytest.raises(ScenarioError, match="straight above or below the start"):
        scenario_from_dict(doc)


def test_overlapping_tiles_that_disagree_are_refused(tmp_path):
    """QA: two versions of one area (the second 100 m higher) were merged silently, the first tile winning."""
    pytest.importorskip("rasterio")
    z = 400.0 + 30.0 * np.random.default_rng(1).random((40, 40))
    a = write_geotiff(tmp_path / "a.tif", z, (7.0, 46.4, 0.001, 0.001), "EPSG:4326")
    b = write_geotiff(tmp_path / "b.tif", z[:, 20:] + 100.0, (7.02, 46.4, 0.001, 0.001), "EPSG:4326")
    with pytest.raises(DEMError, match=r"b\.tif overlaps a\.tif on 800 samples whose heights differ by up to 100 m"):
        read_mosaic([a, b])


def test_tiles_sharing_equal_samples_join_and_a_void_is_filled_from_the_other_tile(tmp_path):
    pytest.importorskip("rasterio")
    z = 400.0 + 30.0 * np.random.default_rng(2).random((40, 40))
    za = z.copy()
    za[5, 30] = np.nan  # a void in the first tile, over the shared part
    a = write_geotiff(tmp_path / "a.tif", za, (7.0, 46.4, 0.001, 0.001), "EPSG:4326")
    b = write_geotiff(tmp_path / "b.tif", z[:, 20:], (7.02, 46.4, 0.001, 0.001), "EPSG:4326")
    r = read_mosaic([a, b])
    np.testing.assert_allclose(r.heights, z.astype(np.float32), atol=1e-3)


def test_a_scaled_integer_geotiff_is_read_in_metres(tmp_path):
    """QA: decimetres stored as int32 with band scale 0.1 were taken as metres (terrain 10x too high)."""
    rasterio = pytest.importorskip("rasterio")
    from affine import Affine

    metres = 400.0 + 50.0 * np.random.default_rng(3).random((20, 20))
    p = tmp_path / "dm.tif"
    with rasterio.open(p, "w", driver="GTiff", height=20, width=20, count=1, dtype="int32", crs="EPSG:4326",
                       transform=Affine(0.001, 0.0, 7.0, 0.0, -0.001, 46.4)) as ds:
        ds.write(np.round((metres - 100.0) * 10.0).astype("int32"), 1)
        ds.scales, ds.offsets = (0.1,), (100.0,)
    np.testing.assert_allclose(read_mosaic([p]).heights, metres, atol=0.051)


def test_undeclared_void_markers_are_refused_naming_the_fix(tmp_path):
    """QA: -32768 voids in a file without a nodata tag were read as a 32 km deep pit (a 5 km plan took minutes)."""
    pytest.importorskip("rasterio")
    z = np.full((20, 20), 300.0)
    z[5:8, 5:8] = -32768.0
    p = write_geotiff(tmp_path / "untagged.tif", z, (7.0, 46.4, 0.001, 0.001), "EPSG:4326")
    with pytest.raises(DEMError, match=r"9 samples at -32768 m, below any height on Earth, and declares no nodata.*"
                                       r"gdal_edit\.py -a_nodata -32768"):
        read_mosaic([p])
    # a real deep-sea floor is a height, not a void
    z[5:8, 5:8] = -10_900.0
    q = write_geotiff(tmp_path / "trench.tif", z, (7.0, 46.4, 0.001, 0.001), "EPSG:4326")
    assert float(np.nanmin(read_mosaic([q]).heights)) == pytest.approx(-10_900.0)
