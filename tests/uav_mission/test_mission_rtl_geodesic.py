"""The return to launch is proven on the geodesic home as well as on the local frame's straight line.

QA: on a 30 km lon/lat mission the lon/lat-linear line home cleared the terrain, the great circle
(which PX4 flies) came 0.8 m too close. Here a hill stands beside the parallel home, where the
geodesic bends towards the pole (by about 380 m over 100 km at 60° N), not on the straight line.
"""

from __future__ import annotations

import numpy as np
import pytest
from uav_geo._geo_synth import write_geotiff

pytest.importorskip("rasterio")
pytest.importorskip("pyproj")


def _scenario(tmp_path, hill_north_m):
    from pcaoa.uav.scenario import scenario_from_dict

    lon0, lat0, dlon, dlat = 10.0, 60.02, 0.001, 0.0005
    lon = lon0 + dlon * np.arange(1850)
    lat = lat0 - dlat * np.arange(80)
    LON, LAT = np.meshgrid(lon, lat)
    north = (LAT - 60.0) * 111_400.0
    east = (LON - 10.9) * 55_800.0
    z = 100.0 + 600.0 * np.exp(-((east / 150.0) ** 2 + ((north - hill_north_m) / 150.0) ** 2))
    write_geotiff(tmp_path / "dem.tif", z, (lon0 - dlon / 2, lat0 + dlat / 2, dlon, dlat), "EPSG:4326")
    doc = {"version": 1, "name": "geodesic", "terrain": {"kind": "dem", "path": "dem.tif"},
           "start": {"lat": 60.0, "lon": 10.02, "alt_agl": 40.0}, "goal": {"lat": 60.0, "lon": 11.78, "alt_agl": 40.0},
           "clearance": 30.0}
    return scenario_from_dict(doc, tmp_path)


def test_a_hill_beside_the_straight_line_but_on_the_geodesic_raises_the_return(tmp_path):
    from pcaoa.uav.export.home import rtl_return

    sc = _scenario(tmp_path, hill_north_m=380.0)
    ret = rtl_return(sc, sc.goal, sc.start, spacing=20.0)
    assert ret.proven
    hill_top = 700.0  # the hill's peak, local z = AMSL here
    assert ret.return_z >= hill_top - 60.0  # the geodesic passes near the top: the return clears the hill
    # the straight line alone would stay low: the hill is 380 m from it, the flat is at 100 m
    from pcaoa.uav.export.return_line import lowest_return, return_validity

    v = return_validity(sc)
    straight, _ = lowest_return(v, np.array([sc.goal[:2], sc.start[:2]]), 20.0, 1e-3)
    assert straight < 200.0 < ret.return_z


def test_without_the_hill_both_lines_agree(tmp_path):
    from pcaoa.uav.export.home import rtl_return

    sc = _scenario(tmp_path, hill_north_m=5000.0)  # off the DEM's strip: flat everywhere
    ret = rtl_return(sc, sc.goal, sc.start, spacing=20.0)
    assert ret.proven and ret.required_z == pytest.approx(130.0, abs=1.0)  # flat 100 + clearance 30
