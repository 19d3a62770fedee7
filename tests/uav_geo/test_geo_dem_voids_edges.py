"""DEM reading on its edges: filled voids stated in the plan, points on the last sample, real extents."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _geo_synth import write_geotiff

from pcaoa.cli import main
from pcaoa.errors import PcaoaError
from pcaoa.uav.scenario import scenario_from_dict
from pcaoa.uav.world.voids import length_over_voids, void_cells

pytest.importorskip("rasterio")
pytest.importorskip("pyproj")

STEP = 1 / 1200  # 3 arc-seconds
N = 61  # the last sample's lat, typed 36.6825, maps to y = -7.9e-10 m here: rounding, not outside
WEST, NORTH = -84.40333333333333, 36.7325 + 0.5 * STEP  # sample centres from lon WEST + STEP/2, lat 36.7325 down


def _heights(n: int = N) -> np.ndarray:
    j, i = np.mgrid[0:n, 0:n]
    return 400.0 + 2.0 * i + 40.0 * np.exp(-((i - 20) ** 2 + (j - 35) ** 2) / 60.0)


def _centre(i: float, j: float) -> tuple[float, float]:
    """lon, lat of sample column ``i``, row ``j`` (row 0 north), as a user types them (10 decimals)."""
    return round(WEST + (i + 0.5) * STEP, 10), round(NORTH - (j + 0.5) * STEP, 10)


def _doc(path, start_ij, goal_ij, bbox=None):
    (lo0, la0), (lo1, la1) = _centre(*start_ij), _centre(*goal_ij)
    doc = {"version": 1, "name": "edge", "terrain": {"kind": "dem", "path": str(path)},
           "start": {"lat": la0, "lon": lo0, "alt_agl": 60.0}, "goal": {"lat": la1, "lon": lo1, "alt_agl": 60.0},
           "clearance": 35.0, "agl_max": 120.0}
    if bbox is not None:
        doc["bbox"] = bbox
    return doc


def test_length_over_voids_counts_the_cells_a_segment_crosses():
    void = np.zeros((5, 6), bool)
    void[2, 3] = True  # one void sample: the four cells around it depend on it
    cells = void_cells(void)
    assert cells.sum() == 4 and cells[1:3, 2:4].all()
    # along y = 1.5 (cells row 1) from x = 0 to 5: cells 2 and 3 are marked, each 10 m wide
    got = length_over_voids(cells, 10.0, 10.0, [[0.0, 15.0, 0.0], [50.0, 15.0, 0.0]])
    assert got == pytest.approx(20.0, abs=0.5)
    assert length_over_voids(cells, 10.0, 10.0, [[0.0, 45.0], [50.0, 45.0]]) == 0.0


@pytest.mark.parametrize("export", [False, True])
def test_a_void_under_the_path_is_stated_not_silently_proven(tmp_path, capsys, export):
    z = _heights()
    z[25:35, 25:35] = -32768.0  # a 10 x 10 nodata block on the diagonal
    tif = write_geotiff(tmp_path / "hole.tif", z, (WEST, NORTH, STEP, STEP), "EPSG:4326", nodata=-32768.0)
    scen = tmp_path / "s.json"
    scen.write_text(json.dumps(_doc(tif, (5, 54), (54, 5))))
    out = tmp_path / "out"
    args = ["plan", "-s", str(scen), "-o", str(out), "--no-plots", "-q"]
    if export:
        args += ["--export", "geojson", "--end", "land"]
    assert main(args) == 0
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if "void/nodata" in ln]
    assert len(lines) == 1 and "100 void/nodata samples, filled by 'nearest'" in lines[0]
    assert "proven against the filled surface" in lines[0]
    doc = json.loads((out / "plan.json").read_text())
    cert = doc["certification"]
    assert cert["voids"] == {"count": 100, "filled": 100, "fill": "nearest"}
    # the block is ~10 samples (~75-93 m each) wide; the diagonal path crosses it, plus the cells around it
    assert 600.0 < cert["over_voids"] < 2500.0
    warnings = doc["mission"]["warnings"]
    assert any("filled surface" in w for w in warnings) and doc["mission"]["voids"]["count"] == 100


def test_no_void_no_statement(tmp_path, capsys):
    tif = write_geotiff(tmp_path / "full.tif", _heights(), (WEST, NORTH, STEP, STEP), "EPSG:4326")
    scen = tmp_path / "s.json"
    scen.write_text(json.dumps(_doc(tif, (5, 54), (54, 5))))
    assert main(["plan", "-s", str(scen), "-o", str(tmp_path / "o"), "--no-plots", "-q"]) == 0
    assert "void" not in capsys.readouterr().err
    cert = json.loads((tmp_path / "o" / "plan.json").read_text())["certification"]
    assert "voids" not in cert and "over_voids" not in cert


def _on_corner(s, p, x, y):
    """``p`` is the corner ``(x, y)`` up to rounding, and inside the box and the grid (never outside)."""
    assert p[0] == pytest.approx(x, abs=1e-4) and p[1] == pytest.approx(y, abs=1e-4)  # 1e-10 deg typed
    assert s.bounds[0, 0] <= p[0] <= s.bounds[0, 1] and s.bounds[1, 0] <= p[1] <= s.bounds[1, 1]
    assert bool(s.terrain.contains(p[0], p[1], tol=0.0))


def test_a_goal_on_the_last_sample_is_accepted_and_snapped(tmp_path):
    tif = write_geotiff(tmp_path / "d.tif", _heights(), (WEST, NORTH, STEP, STEP), "EPSG:4326")
    lo0, la0 = _centre(0, 0)
    lo1, la1 = _centre(N - 1, N - 1)
    for i0, j0 in ((10, 10), (2, 40), (30, 3)):  # the box's south-east corner is the DEM's last sample
        s = scenario_from_dict(_doc(tif, (i0, j0), (N - 1, N - 1), bbox=[lo0, la1, lo1, la0]), None)
        _on_corner(s, s.goal, s.terrain.x_max, 0.0)
        s = scenario_from_dict(_doc(tif, (N - 1, N - 1), (i0, j0), bbox=[lo0, la1, lo1, la0]), None)
        _on_corner(s, s.start, s.terrain.x_max, 0.0)
    s = scenario_from_dict(_doc(tif, (0, 0), (N - 1, N - 1)), None)  # north-west corner, whole DEM
    _on_corner(s, s.start, 0.0, s.terrain.y_max)
    for off in ((0.01, 0.0), (0.0, -0.01)):  # really outside (a few cm is not rounding): refused
        doc = _doc(tif, (10, 10), (N - 1 + off[0], N - 1 - off[1]))
        with pytest.raises(PcaoaError, match="outside"):
            scenario_from_dict(doc, None)


def test_out_of_dem_errors_name_the_dems_extent_not_the_window(tmp_path):
    south = write_geotiff(tmp_path / "s.tif", _heights(), (WEST, NORTH - N * STEP, STEP, STEP), "EPSG:4326")
    north = write_geotiff(tmp_path / "n.tif", _heights(), (WEST, NORTH, STEP, STEP), "EPSG:4326")
    lo0, la_n = _centre(0, 0)
    lo1, _ = _centre(N - 1, 0)
    la_s = NORTH - (2 * N - 0.5) * STEP
    doc = _doc(tmp_path, (5, 30), (40, 10), bbox=[lo0, la_n - 0.04, lo1, la_n + 0.01])
    doc["terrain"]["path"] = [str(south), str(north)]
    with pytest.raises(PcaoaError, match="leaves the DEM") as info:
        scenario_from_dict(doc, None)
    msg = str(info.value)
    assert f"lat [{la_s:.4f}, {la_n:.4f}]" in msg  # the mosaic's south edge, not the window's
    assert "area read" in msg
