"""Run grids: seeds, executors (inline, process pool, Dask), storage and resume."""

from __future__ import annotations

import json
import sqlite3

import numpy as np
import pytest

from pcaoa.errors import ParameterError, UnknownAlgorithmError
from pcaoa.experiments.executors import run_experiment
from pcaoa.experiments.runner import (
    AlgorithmSpec,
    build_grid,
    execute_run,
    make_budget,
    parse_algorithms,
    seed_keys,
)
from pcaoa.experiments.store import SCHEMA_VERSION, TIMING_COLUMNS, ResultStore, StoreError


def small_grid(**kw):
    algs = [AlgorithmSpec("aoa", "paper"), AlgorithmSpec("pcaoa", "paper")]
    kw.setdefault("iterations", 15)
    return build_grid(algs, ["F1", "F5", "F9"], [5], runs=3, master=7, **kw)


def comparable(store: ResultStore) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in store.rows()]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    path = tmp_path_factory.mktemp("ref") / "runs.sqlite"
    with ResultStore(path) as st:
        assert run_experiment(small_grid(), st, workers=1, quiet=True) == 18
        return comparable(st)


def test_seed_keys_do_not_depend_on_the_algorithm():
    grid = small_grid()
    by_cell: dict = {}
    for s in grid:
        by_cell.setdefault((s.function, s.dim, s.transform, s.run), set()).add(s.seed_keys)
    assert all(len(v) == 1 for v in by_cell.values())
    assert len({s.seed_keys for s in grid}) == 9  # 3 functions x 3 runs
    assert seed_keys("F1", 5, "none", 0) != seed_keys("F1", 5, "none", 1)
    assert seed_keys("F1", 5, "none", 0) != seed_keys("F1", 5, "bias", 0)
    assert len({s.key for s in grid}) == len(grid) == 18


def test_same_algorithm_same_stream_same_result(reference):
    rows = {(r["label"], r["function"], r["run"]): r for r in reference}
    assert rows[("aoa", "F1", 0)]["seed_keys"] == rows[("pcaoa", "F1", 0)]["seed_keys"]
    assert rows[("aoa", "F1", 0)]["f"] != rows[("aoa", "F1", 1)]["f"]
    again = execute_run(small_grid()[0])
    first = next(r for r in reference if r["run_key"] == again["run_key"])
    assert again["f"] == first["f"] and again["x"] == first["x"] and again["history"] == first["history"]


def test_two_workers_and_reversed_order_give_identical_rows(tmp_path, reference):
    with ResultStore(tmp_path / "a.sqlite") as st:
        run_experiment(small_grid(), st, workers=2, quiet=True)
        assert comparable(st) == reference
    with ResultStore(tmp_path / "b.sqlite") as st:
        run_experiment(list(reversed(small_grid())), st, workers=2, quiet=True)
        assert comparable(st) == reference


def test_dask_local_cluster_gives_identical_rows(tmp_path, reference):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cl:
        with ResultStore(tmp_path / "d.sqlite") as st:
            n = run_experiment(small_grid(), st, dask_scheduler=cl.scheduler_address, quiet=True)
            assert n == 18
            assert comparable(st) == reference


def test_resume_skips_finished_runs(tmp_path, reference):
    grid = small_grid()
    with ResultStore(tmp_path / "r.sqlite") as st:
        assert run_experiment(grid[:5], st, workers=1, quiet=True) == 5
    with ResultStore(tmp_path / "r.sqlite") as st:
        assert run_experiment(grid, st, workers=1, quiet=True) == 13
        assert run_experiment(grid, st, workers=2, quiet=True) == 0
        assert comparable(st) == reference


def test_row_contents(reference):
    r = next(r for r in reference if r["label"] == "pcaoa" and r["function"] == "F9")
    assert r["protocol"] == "paper" and r["max_iter"] == 15 and r["max_evals"] is None and r["nit"] == 15
    assert json.loads(r["params"])["variant"] == "paper"
    assert len(json.loads(r["x"])) == 5
    h = json.loads(r["history"])
    assert h["nit"][0] == 0 and h["nit"][-1] == 15 and h["nfev"][-1] == r["nfev"]
    assert r["f_star"] == 0.0 and r["error"] == (0.0 if r["f"] < 1e-8 else r["f"])


def test_equal_fe_budget_is_never_exceeded(tmp_path):
    algs = [AlgorithmSpec("aoa", "paper"), AlgorithmSpec("caoa", "paper")]
    grid = build_grid(algs, ["F1"], [4], runs=1, protocol="equal-fe", evals=333)
    with ResultStore(tmp_path / "e.sqlite") as st:
        run_experiment(grid, st, workers=1, quiet=True)
        rows = st.rows()
    assert {r["max_evals"] for r in rows} == {333}
    assert all(r["nfev"] == 333 for r in rows)
    assert make_budget("equal-fe", 30).max_evals == 300000
    assert make_budget("paper", 30).max_iter == 500


def test_fixed_dimension_functions_run_at_their_dimension():
    grid = build_grid([AlgorithmSpec("aoa", "paper")], ["F14", "F1"], [10, 30], runs=1)
    assert sorted((s.function, s.dim) for s in grid) == [("F1", 10), ("F1", 30), ("F14", 2)]


def test_bad_inputs_raise_clear_errors():
    algs = [AlgorithmSpec("aoa", "paper")]
    with pytest.raises(ParameterError, match="transform"):
        build_grid(algs, ["F1"], [5], transforms=["sideways"])
    with pytest.raises(ParameterError, match="runs"):
        build_grid(algs, ["F1"], [5], runs=0)
    with pytest.raises(ParameterError, match="protocol"):
        make_budget("fast", 5)
    with pytest.raises(ParameterError, match="evals"):
        make_budget("paper", 5, evals=100)
    with pytest.raises(UnknownAlgorithmError):
        parse_algorithms(["nosuch"])
    with pytest.raises(ParameterError, match="variant"):
        parse_algorithms(["aoa:fancy"])
    with pytest.raises(KeyError):
        build_grid(algs, ["F99"], [5])


def test_parse_algorithms_variants():
    both = parse_algorithms(["aoa", "pcaoa"], "both")
    assert [s.label for s in both] == ["aoa", "aoa[authors]", "pcaoa", "pcaoa[authors]"]
    assert [s.label for s in parse_algorithms(["pcaoa:authors"])] == ["pcaoa[authors]"]


def test_store_schema_is_versioned(tmp_path):
    path = tmp_path / "s.sqlite"
    with ResultStore(path) as st:
        assert st.schema_version == SCHEMA_VERSION == st.get_meta("schema_version")
        assert len(st) == 0
    con = sqlite3.connect(path)
    with con:
        con.execute("UPDATE meta SET value = '999' WHERE key = 'schema_version'")
    con.close()
    with pytest.raises(StoreError, match="schema version 999"):
        ResultStore(path)
    other = tmp_path / "other.sqlite"
    con = sqlite3.connect(other)
    with con:
        con.execute("CREATE TABLE runs (a)")
    con.close()
    with pytest.raises(StoreError, match="not written by pcaoa"):
        ResultStore(other)


def test_store_keeps_the_first_row_of_a_key(tmp_path, reference):
    row = dict(reference[0], time_s=1.0, finished_at=2.0)
    with ResultStore(tmp_path / "k.sqlite") as st:
        st.add(row)
        st.add(dict(row, f=-1.0))
        assert len(st) == 1 and st.rows()[0]["f"] == row["f"]
        assert st.rows(label="nosuch") == []
        with pytest.raises(KeyError):
            st.add({"run_key": "x"})


def test_noisy_f7_is_reproducible():
    grid = build_grid([AlgorithmSpec("caoa", "paper")], ["F7"], [3], runs=1, iterations=5)
    a, b = execute_run(grid[0]), execute_run(grid[0])
    assert a["f"] == b["f"] and np.isfinite(a["f"])


def test_unpicklable_factory_is_refused_for_workers(tmp_path):
    from pcaoa import Problem

    def local(function, dim, transform, instance, master):  # a closure-free local function: not picklable
        return Problem(lambda X: np.sum(X**2, axis=1), [(-1, 1)] * dim, name=function, f_star=0.0)

    grid = build_grid([AlgorithmSpec("aoa", "paper")], ["s"], [2], runs=2, iterations=3, factory=local)
    with ResultStore(tmp_path / "p.sqlite") as st:
        with pytest.raises(ParameterError, match="module-level"):
            run_experiment(grid, st, workers=2, factory=local, quiet=True)
        assert run_experiment(grid, st, workers=1, factory=local, quiet=True) == 2


def test_version_1_store_is_upgraded_in_place_and_keeps_its_runs(tmp_path, reference):
    from pcaoa.experiments.store import RUN_COLUMNS

    path = tmp_path / "v1.sqlite"
    con = sqlite3.connect(path)
    v1 = [(n, t) for n, t in RUN_COLUMNS if n != "extra"]
    with con:
        con.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        con.execute("INSERT INTO meta VALUES ('schema_version', '1')")
        con.execute(f"CREATE TABLE runs ({', '.join(f'{n} {t}' for n, t in v1)})")
        row = {**reference[0], "time_s": 0.1, "finished_at": 0.0}  # the fixture leaves timings out
        con.execute(f"INSERT INTO runs VALUES ({', '.join('?' * len(v1))})", tuple(row[n] for n, _ in v1))
    con.close()
    with ResultStore(path) as st:
        assert st.schema_version == 2 and len(st) == 1
        (got,) = st.rows()
        assert got["extra"] == "{}" and got["f"] == row["f"] and got["run_key"] == row["run_key"]
        # a row may omit extra
        st.add({**{k: v for k, v in reference[1].items() if k != "extra"}, "time_s": 0.1, "finished_at": 0.0})
        assert len(st) == 2
