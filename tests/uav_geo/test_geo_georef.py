"""Georeference helpers: tangent-plane and projected frames, UTM zones, origin parsing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.errors import ParameterError
from pcaoa.uav.world.geo import Georef, enu_georef, georef_from_dict, parse_origin, utm_crs_for


@settings(max_examples=60, deadline=None)
@given(lat=st.floats(-75, 75), lon=st.floats(-179, 179), x=st.floats(-20e3, 20e3), y=st.floats(-20e3, 20e3))
def test_enu_round_trip(lat, lon, x, y):
    g = enu_georef(lat, lon, 100.0)
    lo, la = g.to_lonlat(x, y)
    x2, y2 = g.from_lonlat(lo, la)
    assert abs(float(x2) - x) < 1e-4 and abs(float(y2) - y) < 1e-4


def test_enu_axes_and_scale():
    g = enu_georef(46.5, 7.25, 1000.0)
    lon, lat = g.to_lonlat([0.0, 1000.0, 0.0], [0.0, 0.0, 1000.0])
    assert lon[0] == pytest.approx(7.25) and lat[0] == pytest.approx(46.5)
    # 1 km east: latitude unchanged (to 1e-6 deg), longitude grows by 1000 / (N cos(lat))
    n_rad = 6378137.0 / math.sqrt(1 - 0.00669437999014 * math.sin(math.radians(46.5)) ** 2)
    assert lon[1] - 7.25 == pytest.approx(math.degrees(1000.0 / (n_rad * math.cos(math.radians(46.5)))), rel=1e-5)
    assert abs(lat[1] - 46.5) < 1e-6 and lat[2] > 46.5 and lon[2] == pytest.approx(7.25, abs=1e-9)
    assert g.amsl(5.0) == 1005.0


def test_projected_round_trip_and_dict():
    pytest.importorskip("pyproj")
    g = Georef(kind="projected", crs="EPSG:32632", x0=350_000.0, y0=5_100_000.0)
    x = np.array([0.0, 1234.5, 40_000.0])
    y = np.array([0.0, 987.0, 30_000.0])
    lon, lat = g.to_lonlat(x, y)
    x2, y2 = g.from_lonlat(lon, lat)
    np.testing.assert_allclose(x2, x, atol=1e-6)
    np.testing.assert_allclose(y2, y, atol=1e-6)
    assert georef_from_dict(g.to_dict()) == g


def test_utm_zones():
    assert utm_crs_for(7.5, 46.5) == "EPSG:32632"
    assert utm_crs_for(-70.5, -33.5) == "EPSG:32719"
    assert utm_crs_for(180.0, 10.0) == "EPSG:32660"
    assert utm_crs_for(-180.0, 10.0) == "EPSG:32601"
    with pytest.raises(ParameterError):
        utm_crs_for(0.0, 85.0)


@pytest.mark.parametrize("bad", ["46.5,7.2", "a,b,c", "95,7,0", "46,200,0", "46,7,nan"])
def test_parse_origin_errors(bad):
    with pytest.raises(ParameterError, match="origin"):
        parse_origin(bad)


def test_georef_validation():
    with pytest.raises(ParameterError, match="kind"):
        Georef(kind="mercator")
    with pytest.raises(ParameterError, match="crs"):
        Georef(kind="projected")
    with pytest.raises(ParameterError):
        georef_from_dict({"crs": "EPSG:4326"})


def test_missing_extra_names_the_install_command(monkeypatch, tmp_path):
    import sys

    from pcaoa.errors import MissingDependencyError
    from pcaoa.uav.world.dem import DEMTerrain

    monkeypatch.setitem(sys.modules, "pyproj", None)  # import pyproj now raises ImportError
    with pytest.raises(MissingDependencyError, match=r"pip install pcaoa\[geo\]"):
        Georef(kind="projected", crs="EPSG:32632").to_lonlat(0.0, 0.0)
    p = tmp_path / "N46E007.hgt"
    p.write_bytes(b"\x00" * (2 * 1201 * 1201))
    with pytest.raises(MissingDependencyError, match="geo"):
        DEMTerrain.from_file(p)
