"""Issue 22: a path model whose cost grows with the mission, with no cap; ``-c N`` honoured or refused up front."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from pcaoa.errors import ParameterError
from pcaoa.uav.planner import plan
from pcaoa.uav.problem import MAX_N_CONTROL, MAX_N_CONTROL_MODEL
from pcaoa.uav.scenario import load_scenario


def _write_ridges(tmp_path: Path, *, length_m: float = 55_000.0, res: float = 150.0) -> Path:
    """A UTM GeoTIFF of rolling ridges (slopes up to ~22 degrees) long enough for a ``length_m`` mission."""
    rasterio = pytest.importorskip("rasterio")
    from affine import Affine

    e0, n_top = 400_000.0, 4_100_000.0
    cols, rows = int((length_m + 8000.0) / res), 90
    x, y = np.meshgrid((np.arange(cols) + 0.5) * res, (np.arange(rows) + 0.5) * res)
    h = (500.0 + 140.0 * np.sin(2 * np.pi * x / 5000.0) * np.cos(2 * np.pi * y / 7000.0)
         + 50.0 * np.sin(2 * np.pi * x / 1700.0 + y / 1100.0))
    path = tmp_path / "ridges.tif"
    with rasterio.open(path, "w", driver="GTiff", height=rows, width=cols, count=1, dtype="float32",
                       crs="EPSG:32616", transform=Affine(res, 0.0, e0, 0.0, -res, n_top)) as ds:
        ds.write(h.astype("float32"), 1)
    return path


def test_a_55_km_band_mission_with_a_climb_limit_is_planned_and_proven(tmp_path):
    _write_ridges(tmp_path)
    from pcaoa.uav.world.dem import DEMTerrain

    t = DEMTerrain.from_file(tmp_path / "ridges.tif")
    x0, y0 = 2000.0, 0.5 * t.y_max
    x1, y1 = x0 + 55_000.0, y0 + 1000.0
    doc = {"version": 1, "name": "ridges-55km", "terrain": {"kind": "dem", "path": "ridges.tif"},
           "start": [x0, y0, float(t.height(x0, y0)) + 75.0], "goal": [x1, y1, float(t.height(x1, y1)) + 75.0],
           "clearance": 30.0, "agl_max": 120.0, "limits": {"max_climb_deg": 20.0}}
    (tmp_path / "sc.json").write_text(json.dumps(doc))
    sc = load_scenario(str(tmp_path / "sc.json"))
    p = plan(sc)
    straight = float(np.linalg.norm(sc.goal - sc.start))
    assert straight > 50_000.0
    assert p.feasible and p.certification.proven, p.certification.reason
    assert p.certification.lower_bounds["agl"] >= 0.0  # proven inside the band over the whole curve
    assert straight <= p.length <= 1.05 * straight
    n = p.control_points.shape[0]
    assert n > MAX_N_CONTROL  # more control points than the old cap of 200: the terrain needs them
    assert p.params["waypoints_per_km"] == pytest.approx(n / (p.params["length"] / 1000.0))
    assert "per km" in p.summary()


def test_fixed_control_points_are_honoured_by_corridor():
    p = plan("paper", n_control=7)
    assert p.control_points.shape == (7, 3)
    assert p.params["n_control"] == 7 and p.feasible


def test_too_many_control_points_are_refused_before_any_work(monkeypatch):
    import pcaoa.uav.planners.corridor.planner as cp

    def boom(*a, **k):
        raise AssertionError("planning started")

    monkeypatch.setattr(cp, "find_corridors", boom)
    with pytest.raises(ParameterError, match="at most"):
        plan("paper", n_control=MAX_N_CONTROL_MODEL + 1)
    with pytest.raises(ParameterError, match="optimizer searches over"):
        plan("paper", "pcaoa", n_control=MAX_N_CONTROL + 1, max_iter=1)


def test_cli_refuses_too_many_control_points_in_one_line(capsys):
    from pcaoa.cli import main

    assert main(["plan", "--no-plots", "-q", "-c", str(MAX_N_CONTROL_MODEL + 1)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("pcaoa: error:") and "control points" in err[0]


def test_a_long_fixed_count_is_planned_with_that_count():
    sc = load_scenario("ridge")
    p = plan(sc, n_control=250)  # above the old cap: the local basis keeps the cost linear
    assert p.control_points.shape == (250, 3)
    assert math.isfinite(p.length)
