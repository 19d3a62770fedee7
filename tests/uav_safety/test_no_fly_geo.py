"""No-fly zones in geographic scenarios: ``polygon_lonlat`` and ``pcaoa plan --no-fly FILE.geojson``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pcaoa.uav.scenario import scenario_from_dict

pytest.importorskip("pyproj")


@pytest.fixture(scope="module")
def hgt(tmp_path_factory):
    n = 1201
    lat = 47 - np.arange(n) / (n - 1)
    lon = 7 + np.arange(n) / (n - 1)
    LON, LAT = np.meshgrid(lon, lat)
    h = 600.0 + 300.0 * (LON - 7.0) + 200.0 * (LAT - 46.0)
    path = tmp_path_factory.mktemp("hgt") / "N46E007.hgt"
    np.round(h).astype(">i2").tofile(path)
    return path


def _doc(hgt, **extra):
    return {"version": 1, "name": "dem-zone", "terrain": {"kind": "dem", "path": str(hgt), "resolution": 200.0},
            "bbox": [7.05, 46.05, 7.15, 46.12], "clearance": 20.0, "z_margin": 100.0,
            "start": {"lat": 46.06, "lon": 7.06, "alt_agl": 80.0}, "goal": {"lat": 46.11, "lon": 7.14, "alt_agl": 80.0},
            **extra}


SQUARE = [[7.09, 46.075], [7.11, 46.075], [7.11, 46.095], [7.09, 46.095]]


def test_polygon_lonlat_is_converted_with_the_terrain_georeference(hgt):
    sc = scenario_from_dict(_doc(hgt, no_fly=[{"name": "park", "polygon_lonlat": SQUARE, "ceiling": 2000.0}]))
    (z,) = sc.no_fly
    x, y = sc.geo.from_lonlat(7.10, 46.085)
    assert z.contains([float(x)], [float(y)], [500.0])[0]
    assert z.ceiling == pytest.approx(2000.0 - sc.geo.alt0)  # AMSL in the document, local z in the model
    lon, lat = sc.geo.to_lonlat(z.vertices[:, 0], z.vertices[:, 1])
    assert np.allclose(np.column_stack([lon, lat]), SQUARE, atol=1e-9)


def test_cli_plan_reads_no_fly_geojson_and_routes_clear(tmp_path, hgt, capsys):
    from pcaoa.cli import main

    scen = tmp_path / "s.json"
    scen.write_text(json.dumps(_doc(hgt)))
    gj = {"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "park"},
          "geometry": {"type": "Polygon", "coordinates": [SQUARE + [SQUARE[0]]]}}]}
    zones = tmp_path / "zones.geojson"
    zones.write_text(json.dumps(gj))
    out = tmp_path / "out"
    assert main(["plan", "--scenario", str(scen), "--no-fly", str(zones), "--no-plots", "--out", str(out),
                 "--seed", "1", "--quiet"]) == 0
    doc = json.loads((out / "plan.json").read_text())
    assert doc["feasible"] and doc["certification"]["lower_bounds"]["no_fly"] >= 0
    assert doc["scenario_doc"]["no_fly"][0]["name"] == "park"
    inside = tmp_path / "bad.geojson"
    big = [[7.0, 46.0], [7.2, 46.0], [7.2, 46.2], [7.0, 46.2], [7.0, 46.0]]
    inside.write_text(json.dumps({"type": "Polygon", "coordinates": [big]}))
    capsys.readouterr()
    code = main(["plan", "--scenario", str(scen), "--no-fly", str(inside), "--no-plots", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "no-fly zone 'zone 0'" in err and len(err.strip().splitlines()) == 1
