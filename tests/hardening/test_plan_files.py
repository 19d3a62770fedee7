"""Issue 25: damaged or hand-edited plan.json files through ``view`` and ``export``, and the export's safety.

Every input gives exit 2 and one line on stderr naming the field or the fix, never a traceback;
hypothesis mutates a real plan.json and checks the same of both commands.
"""

from __future__ import annotations

import copy
import json
import sqlite3
from pathlib import Path

import numpy as np
import pytest
from _support import assert_one_line, run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pcaoa.cli import main
from pcaoa.uav import plan_io

ORIGIN = ["--origin", "46.5,7.5,1000"]


@pytest.fixture(scope="module")
def plan_doc(tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("plan")
    assert main(["plan", "-a", "pcaoa", "-n", "10", "--no-plots", "-q", "--out", str(out)]) == 0
    return json.loads((out / "plan.json").read_text(encoding="utf-8"))


def _with(doc: dict, **kw) -> dict:
    d = copy.deepcopy(doc)
    for k, v in kw.items():
        if v is _DROP:
            d.pop(k)
        else:
            d[k] = v
    return d


_DROP = object()

# (id, change of the document, fragment of the one line)
DOC_CASES = [
    ("string-point", lambda d: _with(d, path=[d["path"][0], "a", *d["path"][2:]]), "'path[1]'"),
    ("2-d-points", lambda d: _with(d, path=[p[:2] for p in d["path"]]), "'path[0]'"),
    ("empty-path", lambda d: _with(d, path=[]), "'path'"),
    ("null-path", lambda d: _with(d, path=None), "'path'"),
    ("dict-path", lambda d: _with(d, path={"x": 1}), "'path'"),
    ("ragged-path", lambda d: _with(d, path=[*d["path"][:5], [1, 2], *d["path"][5:]]), "'path[5]'"),
    ("no-path", lambda d: _with(d, path=_DROP), "no 'path' or 'fleet'"),
    ("one-point", lambda d: _with(d, path=d["path"][:1]), "'path'"),
    ("junk-certification", lambda d: _with(d, certification="junk"), "'certification'"),
    ("junk-history", lambda d: _with(d, history={"nit": 3, "nfev": [], "best": []}), "'history.nit'"),
    ("history-list", lambda d: _with(d, history=[1, 2]), "'history'"),
    ("empty-fleet", lambda d: _with(d, fleet=[], kind="fleet"), "'fleet'"),
    ("junk-trajectory", lambda d: _with(d, fleet=[{"id": "a", "trajectory": [[0, 1]]}]), "'fleet[0].trajectory'"),
    ("nan-trajectory", lambda d: _with(d, fleet=[{"id": "a", "trajectory": [[0, 1, 2, 3], [1, float("nan"), 2, 3]]}]),
     "'fleet[0].trajectory[1]'"),
    ("feasible-string", lambda d: _with(d, feasible="false"), "remove the quotes"),
    ("scenario-doc-list", lambda d: _with(d, scenario_doc=[1]), "'scenario_doc'"),
]


@pytest.mark.parametrize("case", DOC_CASES, ids=[c[0] for c in DOC_CASES])
@pytest.mark.parametrize("command", ["view", "export"])
def test_a_damaged_plan_is_refused_by_view_and_export_alike(case, command, plan_doc, tmp_path, capsys):
    _, change, fragment = case
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(change(plan_doc)), encoding="utf-8")
    extra = ["-f", "wpl", *ORIGIN] if command == "export" else []
    code, err = run_cli([command, str(f), *extra, "-q"], capsys)
    assert_one_line(code, err, fragment)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.json"]  # nothing written


def test_nan_in_the_path_is_refused(plan_doc, tmp_path, capsys):
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(plan_doc).replace('"path": [[', '"path": [[NaN, ', 1).replace("[NaN, 1.0, 1.0, 1.0]",
                                                                                       "[NaN, 1.0, 1.0]"),
                 encoding="utf-8")
    for command in ("view", "export"):
        code, err = run_cli([command, str(f), "-q", *(["-f", "wpl", *ORIGIN] if command == "export" else [])],
                            capsys)
        assert_one_line(code, err, "'path[0]'")


RAW = [
    ("utf-16", lambda d: json.dumps(d).encode("utf-16"), "UTF-16"),
    ("latin-1", lambda d: b'{"path": "\xe9"}', "not UTF-8"),
    ("5000-digit-int", lambda d: b'{"path": [[1, 1, ' + b"9" * 5000 + b"]]}", "5000 digits"),
    ("deep-nesting", lambda d: b"[" * 100_000 + b"]" * 100_000, "nested"),
    ("duplicate-key", lambda d: b'{"path": [], "path": []}', "appears twice"),
    ("not-json", lambda d: b"{", "not JSON"),
]


@pytest.mark.parametrize("case", RAW, ids=[c[0] for c in RAW])
@pytest.mark.parametrize("command", ["view", "export"])
def test_unreadable_plan_files_give_one_line(case, command, plan_doc, tmp_path, capsys):
    _, make, fragment = case
    f = tmp_path / "plan.json"
    f.write_bytes(make(plan_doc))
    code, err = run_cli([command, str(f), "-q", *(["-f", "wpl"] if command == "export" else [])], capsys)
    assert_one_line(code, err, fragment)


@pytest.mark.parametrize("command", ["view", "export"])
def test_devices_and_oversized_files_are_refused_before_reading(command, tmp_path, capsys, monkeypatch):
    extra = ["-f", "wpl"] if command == "export" else []
    code, err = run_cli([command, "/dev/zero", *extra], capsys)
    assert_one_line(code, err, "not a regular file")
    monkeypatch.setattr(plan_io, "MAX_PLAN_BYTES", 1000)
    f = tmp_path / "big.json"
    f.write_text(json.dumps({"path": [[0.0, 0.0, 0.0]] * 200}), encoding="utf-8")
    code, err = run_cli([command, str(f), *extra], capsys)
    assert_one_line(code, err, "MiB")


def test_too_many_path_points_are_refused(monkeypatch):
    monkeypatch.setattr(plan_io, "MAX_PATH_POINTS", 50)
    with pytest.raises(plan_io.PlanFileError, match="2 to 50"):
        plan_io.validate_plan({"path": [[0.0, 0.0, float(i)] for i in range(51)]})


# ------------------------------------------------------------------ export safety
@pytest.mark.parametrize("cut", ["half", "reversed"])
def test_a_cut_or_reversed_path_is_not_exported(cut, plan_doc, tmp_path, capsys):
    p = plan_doc["path"]
    doc = _with(plan_doc, path=p[: len(p) // 2] if cut == "half" else p[::-1])
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(doc), encoding="utf-8")
    code, err = run_cli(["export", str(f), "-f", "wpl", *ORIGIN, "--force"], capsys)
    assert_one_line(code, err, "(a cut, reversed or edited plan)")
    assert not (tmp_path / "plan.waypoints").exists()


@pytest.mark.parametrize(("argv", "fragment"), [
    (["--origin", "46.5,7.5,1e20"], "--origin altitude"),
    (["--origin", "46.5,7.5,1000", "--cruise-speed", "1e308"], "150 m/s"),
])
def test_absurd_origin_altitude_and_cruise_speed_are_refused(argv, fragment, plan_doc, tmp_path, capsys):
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(plan_doc), encoding="utf-8")
    code, err = run_cli(["export", str(f), "-f", "wpl", *argv], capsys)
    assert_one_line(code, err, fragment)
    assert not (tmp_path / "plan.waypoints").exists()


def test_export_out_never_overwrites_its_input_or_a_database(plan_doc, tmp_path, capsys):
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(plan_doc), encoding="utf-8")
    before = f.read_bytes()
    db = tmp_path / "runs.sqlite"
    with sqlite3.connect(db) as con:
        con.execute("create table runs (x)")
    data = db.read_bytes()
    other = tmp_path / "notes.txt"
    other.write_text("keep me", encoding="utf-8")
    for target, fragment in ((f, "input plan itself"), (db, "results database"), (other, "--force")):
        code, err = run_cli(["export", str(f), "-f", "wpl", *ORIGIN, "-o", str(target), "-q"], capsys)
        assert_one_line(code, err, fragment)
    code, err = run_cli(["export", str(f), "-f", "wpl", *ORIGIN, "-o", str(db), "--force", "-q"], capsys)
    assert_one_line(code, err, "results database")  # not even with --force
    assert f.read_bytes() == before and db.read_bytes() == data and other.read_text() == "keep me"
    assert run_cli(["export", str(f), "-f", "wpl", *ORIGIN, "-o", str(other), "--force", "-q"], capsys)[0] == 0
    assert other.read_text().startswith("QGC WPL 110")


def test_library_documents_go_through_the_same_checks(plan_doc):
    from pcaoa.uav.export import ExportError, build_mission

    with pytest.raises(ExportError, match="remove the quotes"):
        build_mission(_with(plan_doc, feasible="false"), origin="46.5,7.5,1000")
    with pytest.raises(ExportError, match="Plan or a plan.json document"):
        build_mission(None)  # type: ignore[arg-type]


# ------------------------------------------------------------------ mutation
def _json_values() -> st.SearchStrategy:
    leaf = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                     st.text(max_size=5))
    return st.recursive(leaf, lambda c: st.lists(c, max_size=4) | st.dictionaries(st.text(max_size=4), c, max_size=3),
                        max_leaves=8)


def _places(doc: dict) -> list[tuple]:
    """Paths (tuples of keys/indices) to a sample of the document's nodes (the first points of lists only)."""
    out: list[tuple] = []
    stack: list[tuple[tuple, object]] = [((), doc)]
    while stack:
        where, v = stack.pop()
        out.append(where)
        if isinstance(v, dict):
            stack.extend(((*where, k), c) for k, c in v.items())
        elif isinstance(v, list):
            stack.extend(((*where, i), c) for i, c in list(enumerate(v))[:3])
    return out


@st.composite
def mutated(draw, doc: dict) -> dict:
    d = copy.deepcopy(doc)
    places = _places(d)
    for _ in range(draw(st.integers(1, 3))):
        where = draw(st.sampled_from(places[1:]))
        parent = d
        try:
            for k in where[:-1]:
                parent = parent[k]
            if draw(st.booleans()) and isinstance(parent, dict):
                parent.pop(where[-1], None)
            else:
                parent[where[-1]] = draw(_json_values())
        except (KeyError, IndexError, TypeError):  # an earlier mutation removed the place
            pass
    return d


@pytest.mark.parametrize("command", ["view", "export"])
def test_mutated_plan_documents_exit_0_or_2_never_a_traceback(command, plan_doc, tmp_path_factory, capsys):
    small = _with(plan_doc, path=plan_doc["path"][::25] + [plan_doc["path"][-1]], control_points=[])

    @settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                     HealthCheck.too_slow])
    @given(doc=mutated(small))
    def check(doc):
        d = tmp_path_factory.mktemp("mut")
        f = d / "plan.json"
        f.write_text(json.dumps(doc), encoding="utf-8")
        extra = ["-f", "wpl", *ORIGIN, "-o", str(d / "m.wpl")] if command == "export" else ["-o", str(d / "p.html")]
        code, err = run_cli([command, str(f), "-q", *extra], capsys)
        assert code in (0, 2), err
        assert "Traceback" not in err
        if code == 2:
            assert len([ln for ln in err.strip().splitlines() if not ln.startswith("pcaoa: warning:")]) == 1, err

    check()


def test_endpoint_check_tolerance_is_relative_to_the_box():
    plan_io.check_endpoints(np.array([[0.0, 0, 0], [1, 1, 1]]), [0, 0, 1e-9], [1, 1, 1], tol=1e-6)
    with pytest.raises(plan_io.PlanFileError, match="first point"):
        plan_io.check_endpoints(np.array([[0.0, 0, 0], [1, 1, 1]]), [0, 0, 1e-3], [1, 1, 1], tol=1e-6)


def test_reader_accepts_what_plan_writes(plan_doc, tmp_path):
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(plan_doc, indent=1), encoding="utf-8")
    assert plan_io.read_plan_file(f) == plan_doc
    assert isinstance(plan_doc.get("run_id"), str) and Path(f).exists()


def test_a_fleet_plan_given_to_export_names_the_command_that_exports_fleets():
    from pcaoa.uav.export import ExportError, build_mission

    doc = {"kind": "fleet", "fleet": [{"id": "a", "trajectory": [[0, 1, 1, 1], [1, 2, 2, 2]]}]}
    with pytest.raises(ExportError, match="fleet plan"):
        build_mission(doc, origin="46.5,7.5,1000")
