"""``pcaoa plan --export``: mission files written beside plan.json."""

import json

import pytest

from pcaoa.cli import main


def test_plan_export_writes_every_format(tmp_path, capsys):
    out = tmp_path / "o"
    code = main(["plan", "-n", "40", "--no-plots", "--out", str(out), "--export", "all",
                 "--origin", "46.5,7.5,1000", "--quiet"])
    assert code == 0
    for name in ("plan.json", "plan.plan", "plan.waypoints", "plan.geojson", "plan.kml"):
        assert (out / name).stat().st_size > 0
    qgc = json.loads((out / "plan.plan").read_text())
    assert qgc["fileType"] == "Plan" and qgc["mission"]["items"]
    assert (out / "plan.waypoints").read_text().startswith("QGC WPL 110")


def test_plan_export_without_origin_fails_before_planning(tmp_path, capsys):
    out = tmp_path / "o"
    code = main(["plan", "-n", "20", "--no-plots", "--out", str(out), "--export", "kml", "--quiet"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert "--origin" in err and len(err.splitlines()) == 1
    assert not out.exists()  # refused before any work


@pytest.mark.parametrize("argv, msg", [(["--export", ""], "no export format"),
                                       (["--export", "wpl", "--export-spacing", "1e-6"], "65535 items"),
                                       (["--export", "wpl", "--cruise-speed", "-3"], "cruise speed")])
def test_plan_refuses_bad_export_options_before_planning(tmp_path, capsys, argv, msg):
    import time

    out = tmp_path / "o"
    t0 = time.perf_counter()
    code = main(["plan", "--no-plots", "--out", str(out), "--origin", "46.5,7.5,1000", "--quiet", *argv])
    assert code == 2 and time.perf_counter() - t0 < 5.0
    err = capsys.readouterr().err.strip()
    assert msg in err and len(err.splitlines()) == 1 and "Traceback" not in err
    assert not out.exists()


@pytest.mark.parametrize("fmt", ["shp", "kml,xyz"])
def test_plan_export_unknown_format(tmp_path, capsys, fmt):
    code = main(["plan", "-n", "10", "--no-plots", "--out", str(tmp_path), "--export", fmt,
                 "--origin", "0,0,0", "--quiet"])
    assert code == 2
    assert "format" in capsys.readouterr().err
