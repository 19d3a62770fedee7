"""Geographic fleets: each vehicle's lat/lon endpoints read by the single scenario reader, one shared box."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "uav_geo"))
pytest.importorskip("pyproj")

from _geo_synth import bump_lonlat, hgt_grid, write_hgt  # noqa: E402

from pcaoa.uav.fleet.scenario import fleet_from_dict  # noqa: E402
from pcaoa.uav.scenario import ScenarioError  # noqa: E402


@pytest.fixture(scope="module")
def hgt(tmp_path_factory: pytest.TempPathFactory) -> Path:
    lon, lat = hgt_grid()
    return write_hgt(tmp_path_factory.mktemp("hgt") / "N46E007.hgt", np.round(bump_lonlat(lon, lat)))


def _doc(hgt: Path, **kw: object) -> dict:
    doc = {"version": 1, "name": "alps-fleet", "terrain": {"kind": "dem", "path": hgt.name, "resolution": 300.0},
           "bbox": [7.3, 46.35, 7.7, 46.65], "clearance": 30.0, "separation": 50.0,
           "fleet": [{"id": "a", "start": {"lat": 46.4, "lon": 7.35, "alt_agl": 60.0},
                      "goal": {"lat": 46.6, "lon": 7.65, "alt_agl": 60.0}},
                     {"id": "b", "start": {"lat": 46.6, "lon": 7.35, "alt_agl": 60.0},
                      "goal": {"lat": 46.4, "lon": 7.65, "alt_agl": 60.0}}]}
    doc.update(kw)
    return doc


def test_a_geographic_fleet_shares_one_projected_world(hgt: Path) -> None:
    fl = fleet_from_dict(_doc(hgt), hgt.parent)
    a, b = fl.vehicles
    assert np.array_equal(a.scenario.bounds, b.scenario.bounds)
    assert a.scenario.geo == b.scenario.geo and a.scenario.geo.kind == "lonlat"  # the tile's own grid
    assert float(np.linalg.norm(a.start - b.start)) > 20_000  # 0.2 degrees of latitude apart, in metres


def test_without_a_bbox_the_vehicles_still_share_one_box(hgt: Path) -> None:
    doc = _doc(hgt)
    doc.pop("bbox")
    a, b = fleet_from_dict(doc, hgt.parent).vehicles
    assert np.array_equal(a.scenario.bounds, b.scenario.bounds)


def test_a_geographic_start_under_ground_names_the_vehicle(hgt: Path) -> None:
    doc = _doc(hgt)
    doc["fleet"][1]["start"] = {"lat": 46.6, "lon": 7.35, "alt_agl": 5.0}  # below the 30 m clearance
    with pytest.raises(ScenarioError, match=r"fleet\[1\]\.start"):
        fleet_from_dict(doc, hgt.parent)
