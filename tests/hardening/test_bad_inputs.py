"""Issue 13: every bad input ends in exit 2 and one line on stderr, no traceback, nothing written.

Most cases call :func:`pcaoa.cli.main` in-process (fast); a few representative ones run
``python -m pcaoa`` in a subprocess to check the real entry point end to end.
"""

from __future__ import annotations

import json
import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from _support import assert_one_line as _assert_one_line
from _support import run_cli

from pcaoa.uav.presets import preset_doc

pytest.importorskip("pyproj")
from uav_geo._geo_synth import bump_lonlat, hgt_grid, write_hgt  # noqa: E402


@pytest.fixture(scope="module")
def hgt(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("dem")
    lon, lat = hgt_grid()
    return write_hgt(d / "N46E007.hgt", np.round(bump_lonlat(lon, lat)))


def dem_doc(hgt: Path, **kw) -> dict:
    doc = {
        "version": 1, "name": "alps",
        "terrain": {"kind": "dem", "path": str(hgt), "resolution": 300.0},
        "bbox": [7.3, 46.35, 7.7, 46.65],
        "start": {"lat": 46.4, "lon": 7.35, "alt_agl": 60.0},
        "goal": {"lat": 46.6, "lon": 7.65, "alt_amsl": 2100.0},
        "clearance": 30.0,
    }
    doc.update(kw)
    return doc


def analytic(**kw) -> dict:
    doc = preset_doc("paper")
    doc.update(kw)
    return doc


# ------------------------------------------------------------ scenario documents
def _deep() -> str:
    return '{"version": 1, "foo": ' + "[" * 5000 + "]" * 5000 + "}"


def _paper_text(**replace: str) -> str:
    text = json.dumps(analytic(clearance=0.5))
    for key, literal in replace.items():
        text = text.replace(f'"{key}": 0.5', f'"{key}": {literal}')
    return text


# (id, document or raw text, fragment of the one line)
ANALYTIC_TEXT = [
    ("float-overflow", lambda: _paper_text(clearance="1" + "0" * 400), "'clearance'"),
    ("int-4300-digits", lambda: _paper_text(clearance="1" + "0" * 5000), "'clearance'"),
    ("nan-literal", lambda: _paper_text(clearance="NaN"), "'clearance'"),
    ("infinity-literal", lambda: _paper_text(clearance="-Infinity"), "'clearance'"),
    ("deep-nesting", _deep, "nested"),
    ("not-json", lambda: "{", "not valid JSON"),
]


def _peak(**kw):
    def f():
        d = analytic()
        d["terrain"]["peaks"][0].update(kw)
        return d
    return f


def _threat(t):
    return lambda: analytic(threats=[t])


ANALYTIC_DOCS = [
    ("peak-width-1e-200", _peak(sx=1e-200), "terrain.peaks[0].sx"),
    ("peak-width-1e-160", _peak(sy=1e-160), "terrain.peaks[0].sy"),
    ("peak-height-string", _peak(height="95"), "remove the quotes"),
    ("bounds-overflow", lambda: analytic(bounds={"x": [0, 1e308], "y": [0, 100], "z": [0, 100]}), "bounds.x[1]"),
    ("bounds-huge", lambda: analytic(bounds={"x": [-1e300, 1e300], "y": [0, 100], "z": [0, 100]}), "bounds.x[0]"),
    ("bounds-3-values", lambda: analytic(bounds={"x": [0, 100, 5], "y": [0, 100], "z": [0, 100]}), "bounds.x"),
    ("start-equals-goal", lambda: analytic(goal=[1, 1, 1]), "'goal'"),
    ("start-in-threat", _threat({"x": 2, "y": 2, "radius": 5, "top": 50}), "inside threats[0]"),
    ("goal-in-threat", _threat({"x": 99, "y": 99, "radius": 5, "top": 90}), "inside threats[0]"),
    ("threat-negative-radius", _threat({"x": 50, "y": 50, "radius": -5, "top": 90}), "threats[0].radius"),
    ("threat-unknown-key", _threat({"x": 50, "y": 50, "radius": 5, "top": 90, "colour": 1}), "threats[0].colour"),
    ("threats-5", lambda: analytic(threats=5), "'threats'"),
    ("name-5", lambda: analytic(name=5), "'name'"),
    ("no-version", lambda: {k: v for k, v in analytic().items() if k != "version"}, "'version'"),
    ("version-true", lambda: analytic(version=True), "'version'"),
    ("start-bool", lambda: analytic(start=[True, 1, 1]), "start[0]"),
    ("clearance-string", lambda: analytic(clearance="1"), "'clearance'"),
    ("list-document", lambda: [1, 2], "JSON object"),
]


def _empty_dir(hgt: Path) -> Path:
    d = hgt.parent / "no-tiles"
    d.mkdir(exist_ok=True)
    return d


def dem_cases(hgt: Path) -> list[tuple[str, dict, str]]:
    def threat(**t):
        base = {"lat": 46.5, "lon": 7.5, "radius": 800.0, "top": 3000.0}
        base.update(t)
        return dem_doc(hgt, threats=[base])

    no_version = dem_doc(hgt)
    del no_version["version"]
    return [
        ("dem-negative-radius", threat(radius=-800.0), "threats[0].radius"),
        ("dem-zero-radius", threat(radius=0), "threats[0].radius"),
        ("dem-threat-unknown-key", threat(colour="red"), "threats[0].colour"),
        ("dem-threat-string", threat(top="3000"), "threats[0].top"),
        ("dem-threats-5", dem_doc(hgt, threats=5), "'threats'"),
        ("dem-alt-string", dem_doc(hgt, start={"lat": 46.4, "lon": 7.35, "alt_agl": "100"}), "start.alt_agl"),
        ("dem-start-bool", dem_doc(hgt, start=[True, 100, 1100]), "start[0]"),
        ("dem-nan-altitude", dem_doc(hgt, goal={"lat": 46.6, "lon": 7.65, "alt_amsl": float("nan")}),
         "goal.alt_amsl"),  # written as the JSON literal NaN
        ("dem-nan-radius", threat(radius=float("nan")), "threats[0].radius"),
        ("dem-bounds-3", {**{k: v for k, v in dem_doc(hgt).items() if k != "bbox"},
                          "bounds": {"x": [1000, 20000, 5], "y": [1000, 20000]}}, "bounds.x"),
        ("dem-name-5", dem_doc(hgt, name=5), "'name'"),
        ("dem-no-version", no_version, "'version'"),
        ("dem-resolution-true", dem_doc(hgt, terrain={"kind": "dem", "path": str(hgt), "resolution": True}),
         "terrain.resolution"),
        ("dem-crs-garbage", dem_doc(hgt, terrain={"kind": "dem", "path": str(hgt), "crs": "garbage"}),
         "terrain.crs"),
        ("dem-start-in-threat", threat(lat=46.4, lon=7.35), "inside threats[0]"),
        ("dem-path-dev-zero", dem_doc(hgt, terrain={"kind": "dem", "path": "/dev/zero"}), "not a regular file"),
        ("dem-path-empty-folder", dem_doc(hgt, terrain={"kind": "dem", "path": str(_empty_dir(hgt))}),
         "holds no"),  # a folder of tiles is one mosaic; an empty one is refused
        ("dem-start-equals-goal", dem_doc(hgt, goal={"lat": 46.4, "lon": 7.35, "alt_agl": 60.0}), "'goal'"),
        ("dem-geo-bbox-and-bounds", dem_doc(hgt, bounds={"x": [0, 1], "y": [0, 1]}), "not both"),
    ]


def _write(tmp_path: Path, name: str, content) -> Path:
    p = tmp_path / f"{name}.json"
    p.write_text(content if isinstance(content, str) else json.dumps(content), encoding="utf-8")
    return p


def _plan_refused(tmp_path: Path, scenario: Path, fragment: str, capsys) -> None:
    out = tmp_path / f"out-{scenario.stem}"
    code, err = run_cli(["plan", "-s", str(scenario), "-n", "2", "--no-plots", "-o", str(out)], capsys)
    assert_one_line(code, err, fragment)
    assert not out.exists()  # nothing planned, nothing written


@pytest.mark.parametrize("name, make, fragment", ANALYTIC_TEXT + ANALYTIC_DOCS,
                         ids=[c[0] for c in ANALYTIC_TEXT + ANALYTIC_DOCS])
def test_bad_analytic_scenario(tmp_path, capsys, name, make, fragment):
    _plan_refused(tmp_path, _write(tmp_path, name, make()), fragment, capsys)


def test_bad_dem_scenarios(tmp_path, capsys, hgt):
    for name, doc, fragment in dem_cases(hgt):
        _plan_refused(tmp_path, _write(tmp_path, name, doc), fragment, capsys)


def test_the_valid_dem_scenario_still_loads(tmp_path, capsys, hgt):
    f = _write(tmp_path, "ok", dem_doc(hgt, threats=[{"lat": 46.5, "lon": 7.5, "radius": 800.0, "top": 3000.0}]))
    code, err = run_cli(["scenario", "show", str(f)], capsys)
    assert code == 0, err


# ---------------------------------------------------------- the existing malformed cases
def test_existing_malformed_scenarios_through_the_cli(tmp_path, capsys):
    from uav.test_uav_scenario import test_validation_names_the_field as t

    (mark,) = [m for m in t.pytestmark if m.name == "parametrize"]
    cases = mark.args[1]
    assert len(cases) >= 16
    for i, (mutate, field, fragment) in enumerate(cases):
        d = preset_doc("paper")
        mutate(d)
        f = _write(tmp_path, f"case{i}", d)
        code, err = run_cli(["scenario", "show", str(f)], capsys)
        assert_one_line(code, err, f"'{field}'")
        assert fragment in err


GEO_CASES = [  # the cases of tests/uav_geo/test_geo_scenario.py::test_geo_scenario_field_errors
    ({"start": {"lat": 46.4, "lon": 7.35}}, "exactly one of alt_agl"),
    ({"start": {"lat": 46.4, "lon": 7.35, "alt_agl": 1, "alt_amsl": 2}}, "exactly one of alt_agl"),
    ({"bbox": [7.7, 46.3, 7.3, 46.6]}, "empty"),
    ({"bbox": [6.5, 46.3, 7.7, 46.6]}, "leaves the DEM"),
    ({"colour": "red"}, "unknown key"),
    ({"clearance": -1}, ">= 0"),
    ({"limits": {"max_turn_deg": 400}}, "max_turn_deg"),
    ({"start": {"lat": 45.5, "lon": 7.35, "alt_agl": 50.0}}, "outside the DEM"),
    ({"start": {"lat": 46.2, "lon": 7.35, "alt_agl": 50.0}}, "outside the box"),
    ({"start": {"lat": 46.4, "lon": 7.35, "alt_amsl": 500.0}}, "below terrain"),
]


def test_existing_geo_cases_through_the_cli(tmp_path, capsys, hgt):
    for i, (bad, match) in enumerate(GEO_CASES):
        f = _write(tmp_path, f"geo{i}", dem_doc(hgt, **bad))
        code, err = run_cli(["scenario", "show", str(f)], capsys)
        assert_one_line(code, err, match)


# --------------------------------------------------------------------- paths
def test_scenario_path_is_a_directory_or_a_device(tmp_path, capsys):
    d = tmp_path / "x.json"
    d.mkdir()
    code, err = run_cli(["scenario", "show", str(d)], capsys)
    assert_one_line(code, err, "is a directory")
    code, err = run_cli(["scenario", "show", "/dev/zero"], capsys)
    assert_one_line(code, err, "not a regular file")


@pytest.mark.parametrize("command", [
    ["plan", "-n", "2", "--no-plots"],
    ["bench", "-a", "pso", "--functions", "F1", "--dims", "2", "--runs", "1", "-n", "2", "--no-plots"],
    ["reproduce", "table3", "--runs", "1"],
])
def test_out_naming_a_file_or_a_path_under_a_file(tmp_path, capsys, command):
    f = tmp_path / "taken"
    f.write_text("keep me")
    for out, fragment in ((f, "existing file"), (f / "sub", "lies under")):
        code, err = run_cli([*command, "--out", str(out)], capsys)
        assert_one_line(code, err, fragment)
    assert f.read_text() == "keep me"


def _db_damages(tmp_path: Path) -> list[tuple[str, Path, str]]:
    from pcaoa.experiments.store import ResultStore

    good = tmp_path / "good" / "runs.sqlite"
    with ResultStore(good):
        pass
    data = good.read_bytes()
    out = []

    def make(name: str) -> Path:
        d = tmp_path / name
        d.mkdir()
        return d

    d = make("truncated")
    (d / "runs.sqlite").write_bytes(data[: len(data) // 2])
    out.append(("truncated", d, "damaged"))
    d = make("random")
    (d / "runs.sqlite").write_bytes(np.random.default_rng(0).bytes(20000))
    out.append(("random", d, "damaged"))
    d = make("column")
    with ResultStore(d / "runs.sqlite"):
        pass
    con = sqlite3.connect(d / "runs.sqlite")
    con.execute("ALTER TABLE runs DROP COLUMN message")
    con.commit()
    con.close()
    out.append(("column", d, "lacks column"))
    d = make("directory")
    (d / "runs.sqlite").mkdir()
    out.append(("directory", d, "is a directory"))
    if os.geteuid() != 0:  # root writes read-only files anyway
        d = make("readonly")
        with ResultStore(d / "runs.sqlite"):
            pass
        (d / "runs.sqlite").chmod(0o444)
        d.chmod(0o555)
        out.append(("readonly", d, "writable"))
    return out


def test_damaged_results_database_is_refused_and_kept(tmp_path, capsys):
    for _name, folder, fragment in _db_damages(tmp_path):
        db = folder / "runs.sqlite"
        before = db.read_bytes() if db.is_file() else None
        argv = ["bench", "-a", "pso", "--functions", "F1", "--dims", "2", "--runs", "1", "-n", "2", "--no-plots",
                "--out", str(folder)]
        code, err = run_cli(argv, capsys)
        assert_one_line(code, err, fragment)
        assert "another folder" in err
        if before is not None:
            assert db.read_bytes() == before  # never deleted nor rewritten
        assert not (folder / "runs.csv").exists()


@pytest.mark.parametrize("argv, fragment", [
    (["bench", "-a", "pso", "--functions", "F1", "--dims", "2", "--dask-scheduler", "notanaddress"], "Dask"),
    (["reproduce", "table3", "--dask-scheduler", "notanaddress"], "Dask"),
    (["bench", "-a", "pso", "--functions", "F14", "--dims", "5"], "fixed-dimension"),
    (["bench", "-a", "pso,aoa", "--functions", "F1", "--dims", "2", "--control", "nope"], "--control"),
    (["bench", "-a", "pso", "--functions", "F1", "--dims", "2", "-p", "nosuch=1"], "nosuch"),
    (["optimize", "-a", "pso", "-p", "nosuch=1"], "nosuch"),
    (["plan", "--export", "kml"], "--origin"),
    (["plan", "--export", "shp", "--origin", "46,7,0"], "format"),
    (["plan", "--origin", "46,7,0"], "--export"),
    (["plan", "--time-limit", "-1"], "--time-limit"),
    (["plan", "-s", "nosuch"], "presets are"),
])
def test_options_checked_before_work(tmp_path, capsys, argv, fragment):
    out = tmp_path / "o"
    code, err = run_cli([*argv, "--out", str(out)], capsys)
    assert_one_line(code, err, fragment)
    assert not out.exists()


# ------------------------------------------------------------------ library
def test_library_refuses_what_the_cli_refuses():
    from pcaoa import minimize
    from pcaoa.errors import BoundsError, ObjectiveError, ShapeError
    from pcaoa.uav.planner import plan

    with pytest.raises(BoundsError, match="overflow"):
        minimize(lambda X: X.sum(1), [(0, 1e308)] * 2, algorithm="pso", max_iter=2)
    with pytest.raises(BoundsError, match="overflow"):
        minimize(lambda X: X.sum(1), [(-1e300, 1e300)] * 2, algorithm="pso", max_iter=2)
    with pytest.raises(ObjectiveError, match="complex"):
        minimize(lambda X: X.sum(1) + 1j, [(-1, 1)] * 2, algorithm="pso", max_iter=2)
    with pytest.raises(ObjectiveError, match="-inf"):
        minimize(lambda X: np.full(len(X), -np.inf), [(-1, 1)] * 2, algorithm="pso", max_iter=2)
    with pytest.raises(ShapeError, match="vectorized=False"):
        minimize(lambda x: np.array([1.0, 2.0]), [(-1, 1)] * 2, algorithm="pso", max_iter=2, vectorized=False)
    p = plan(preset_doc("paper"), "pcaoa", seed=1, max_iter=2)  # a scenario document is accepted
    assert p.scenario.name == "paper"


@pytest.mark.filterwarnings("ignore:overflow encountered")
def test_default_margin_is_finite_for_absurd_widths():
    import dataclasses

    from pcaoa.uav.cost import default_margin
    from pcaoa.uav.scenario import get_preset
    from pcaoa.uav.world.terrain import AnalyticTerrain, Peak

    s = get_preset("paper")
    for w in (1e-200, 1e-160, 1e-3):
        t = AnalyticTerrain(s.terrain.base, [Peak(50.0, 50.0, 95.0, w, w)])
        m = default_margin(dataclasses.replace(s, terrain=t), 0.5)
        assert np.isfinite(m) and 0 < m <= 2 * (0.5 + 1 + 0.5 + 0.5 + 0.5) + 95


# --------------------------------------------------------------- subprocess
def test_real_entry_point_in_subprocesses(tmp_path):
    """A few cases through ``python -m pcaoa`` (the environment is inherited)."""
    f = tmp_path / "file"
    f.write_text("x")
    deep = tmp_path / "deep.json"
    deep.write_text(_deep())
    huge = tmp_path / "huge.json"
    huge.write_text(_paper_text(clearance="1" + "0" * 5000))
    cases = [
        (["plan", "-s", str(deep), "-o", str(tmp_path / "o1")], "nested", tmp_path / "o1"),
        (["plan", "-s", str(huge), "-o", str(tmp_path / "o2")], "'clearance'", tmp_path / "o2"),
        (["bench", "-a", "pso", "--functions", "F1", "--dims", "2", "--out", str(f / "x")], "lies under", None),
        (["bench", "-a", "pso", "--functions", "F1", "--dims", "2", "--out", str(tmp_path / "o3"),
          "--dask-scheduler", "notanaddress"], "Dask", tmp_path / "o3"),
    ]
    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[2] / "src")
    env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    for argv, fragment, out in cases:
        r = subprocess.run([sys.executable, "-m", "pcaoa", *argv], capture_output=True, text=True, env=env,
                           timeout=120)
        assert_one_line(r.returncode, r.stderr, fragment)
        if out is not None:
            assert not out.exists()


def test_library_dask_address_is_refused_with_a_typed_error(tmp_path):
    pytest.importorskip("distributed")
    from pcaoa.errors import PcaoaError
    from pcaoa.experiments.executors import run_experiment
    from pcaoa.experiments.runner import build_grid, parse_algorithms
    from pcaoa.experiments.store import ResultStore

    grid = build_grid(parse_algorithms(["pso"]), ["F1"], [2], runs=1, iterations=2)
    with ResultStore(tmp_path / "runs.sqlite") as store:
        with pytest.raises(PcaoaError, match="tcp://HOST:PORT"):
            run_experiment(grid, store, dask_scheduler="notanaddress", quiet=True)
        assert len(store) == 0


def assert_one_line(code: int, err: str, fragment: str) -> None:
    _assert_one_line(code, err, fragment, warnings_allowed=False)  # here: no warning line either
