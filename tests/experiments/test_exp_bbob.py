"""BBOB suite: problems, trace, grid, ERT / ECDF arithmetic, IOHprofiler files, the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

ioh = pytest.importorskip("ioh")

from pcaoa.errors import ParameterError  # noqa: E402
from pcaoa.experiments.bbob import (  # noqa: E402
    INSTANCE_STRIDE,
    BBOBProblem,
    bbob_fid,
    bbob_grid,
    bbob_problem,
    instance_of,
)
from pcaoa.experiments.bbob_report import (  # noqa: E402
    TARGETS,
    ecdf_auc,
    ecdf_curves,
    ert,
    runtimes,
    write_iohprofiler,
)
from pcaoa.experiments.executors import run_experiment  # noqa: E402
from pcaoa.experiments.runner import execute_run, parse_algorithms  # noqa: E402
from pcaoa.experiments.store import TIMING_COLUMNS, ResultStore  # noqa: E402


def _row(evals, prec, total, label="a", fn="bbob-f1", dim=2, run=1):
    return {"label": label, "function": fn, "dim": dim, "run": run, "run_key": f"{label}{fn}{dim}{run}",
            "f": 1.0 + prec[-1], "f_star": 1.0, "max_evals": total, "nfev": total, "x": "[0.0, 0.0]",
            "extra": json.dumps({"trace": {"evaluations": evals, "precision": prec, "total": total}})}


def test_problem_matches_ioh_and_records_every_target_exactly():
    p = BBOBProblem(3, 2, 5)
    ref = ioh.get_problem(3, instance=2, dimension=5, problem_class=ioh.ProblemClass.BBOB)
    X = np.random.default_rng(1).uniform(-5, 5, (300, 5))
    y = np.concatenate([p.evaluate(X[:100]), p.evaluate(X[100:])])
    assert np.allclose(y, ref(X)) and p.f_star == ref.optimum.y
    tr = p.trace()
    prec = y - p.f_star
    best = np.minimum.accumulate(prec)
    assert tr["total"] == 300 and tr["evaluations"][0] == 1
    for t in TARGETS:  # the first FE at which each target is reached is in the trace
        hit = np.flatnonzero(best <= t)
        if hit.size:
            assert runtimes(_row(tr["evaluations"], tr["precision"], 300), [t])[0] == hit[0] + 1


def test_names_instances_and_grid():
    assert bbob_fid("bbob-f24") == 24 and instance_of(3 + 2 * INSTANCE_STRIDE) == (3, 2)
    with pytest.raises(ParameterError):
        bbob_fid("bbob-f25")
    with pytest.raises(ParameterError):
        bbob_problem("bbob-f1", 2, "shifted", 1, 0)
    algs = parse_algorithms(["pcaoa", "de"])
    g = bbob_grid(algs, fids=[1, 2], dims=[2, 5], instances=[1, 2, 3], evals_per_dim=50)
    assert len(g) == 2 * 2 * 2 * 3 and len({s.key for s in g}) == len(g)
    assert {s.budget.max_evals for s in g} == {100, 250} and {s.run for s in g} == {1, 2, 3}
    more = bbob_grid(algs, fids=[1, 2], dims=[2, 5], instances=[1, 2, 3, 4], evals_per_dim=50)
    assert {s.key for s in g} < {s.key for s in more}  # more instances reuse the stored runs
    for bad in ({"dims": [1]}, {"instances": [0]}, {"fids": [0]}, {"evals_per_dim": 0}):
        with pytest.raises(ParameterError):
            bbob_grid(algs, **bad)


def test_runtimes_and_ert_by_hand():
    a = _row([1, 10, 50], [20.0, 0.5, 1e-9], 100)
    b = _row([1, 30], [20.0, 0.05], 100, run=2)
    assert runtimes(a, [1e2, 1.0, 0.1, 1e-8]).tolist() == [1, 10, 50, 50]
    assert runtimes(b, [1.0, 1e-8]).tolist() == [30, np.inf]
    assert ert([a, b], 1.0) == (20.0, 2, 2)  # (10 + 30) / 2
    assert ert([a, b], 1e-8) == (150.0, 1, 2)  # (50 + 100) / 1
    assert ert([b], 1e-8)[0] == np.inf


def test_ecdf_by_hand():
    # one run, 2-D, reaches 10^2 ... 10^0 (11 of 51 targets) at FE 4 = 2 FEs / D
    r = _row([4], [1.0], 8)
    c = ecdf_curves([r], ["a"], [2], budgets=np.array([1.0, 2.0, 4.0]))[2]["a"]
    assert c["fraction"].tolist() == [0.0, 11 / 51, 11 / 51]
    assert ecdf_auc({"budget": np.array([1.0, 10.0]), "fraction": np.array([1.0, 1.0])}) == 1.0


@pytest.mark.slow
def test_runs_through_the_store_identically_at_any_worker_count(tmp_path):
    algs = parse_algorithms(["pso", "cmaes"])
    grid = bbob_grid(algs, fids=[1, 21], dims=[2], instances=[1, 2], evals_per_dim=100)
    out = []
    for w in (1, 2):
        with ResultStore(tmp_path / f"w{w}.sqlite") as st:
            assert run_experiment(grid, st, workers=w, factory=bbob_problem, quiet=True) == len(grid)
            out.append([{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in st.rows()])
    assert out[0] == out[1]


def test_trace_of_a_run_ends_at_its_best():
    grid = bbob_grid(parse_algorithms(["pso"]), fids=[1], dims=[2], instances=[1], evals_per_dim=100)
    row = execute_run(grid[0], bbob_problem)
    tr = json.loads(row["extra"])["trace"]
    assert tr["total"] == row["nfev"] == 200
    assert tr["precision"][-1] == pytest.approx(row["f"] - row["f_star"], rel=1e-9, abs=1e-12)


def test_iohprofiler_files_have_the_analyzer_layout(tmp_path):
    # what IOHexperimenter's own Analyzer writes for the same evaluations is the reference layout
    X = np.random.default_rng(0).uniform(-5, 5, (30, 3))
    lg = ioh.logger.Analyzer(root=str(tmp_path), folder_name="ioh", algorithm_name="rs")
    ref = ioh.get_problem(1, instance=1, dimension=3, problem_class=ioh.ProblemClass.BBOB)
    ref.attach_logger(lg)
    ref(X)
    lg.close()
    p = BBOBProblem(1, 1, 3)
    p.evaluate(X)
    tr = p.trace()
    row = _row(tr["evaluations"], tr["precision"], tr["total"], label="rs", dim=3, run=1)
    (folder,) = write_iohprofiler([row], tmp_path / "ours", names={1: "Sphere"})
    theirs = json.loads((tmp_path / "ioh" / "IOHprofiler_f1_Sphere.json").read_text())
    ours = json.loads((folder / "IOHprofiler_f1_Sphere.json").read_text())
    assert set(theirs) <= set(ours) and ours["attributes"] == theirs["attributes"]
    assert ours["scenarios"][0]["path"] == theirs["scenarios"][0]["path"]
    assert set(ours["scenarios"][0]["runs"][0]) == set(theirs["scenarios"][0]["runs"][0])
    assert ours["scenarios"][0]["runs"][0]["best"]["y"] == pytest.approx(theirs["scenarios"][0]["runs"][0]["best"]["y"])
    dat = (folder / ours["scenarios"][0]["path"]).read_text().split("\n")
    ref_dat = (tmp_path / "ioh" / theirs["scenarios"][0]["path"]).read_text().split("\n")
    assert dat[0] == ref_dat[0] == "evaluations raw_y"
    # the improvements IOH logs that gain 1/20 decade are ours, at the same evaluations
    theirs_ev = {int(ln.split()[0]): float(ln.split()[1]) for ln in ref_dat[1:] if ln}
    for ln in dat[1:-3]:  # the last two lines: the best candidate, the last evaluation
        n, v = ln.split()
        assert int(n) in theirs_ev and float(v) == pytest.approx(theirs_ev[int(n)], rel=1e-8)


def test_cli_suite_bbob(tmp_path, capsys):
    from pcaoa.cli import main

    args = ["bench", "--suite", "bbob", "--algorithms", "pcaoa,de,pso", "--functions", "F1,F6", "--dims", "2",
            "--instances", "1,2", "--evals-per-dim", "50", "--workers", "1", "--out", str(tmp_path), "--quiet"]
    assert main(args) == 0
    md = (tmp_path / "report.md").read_text()
    assert "ERT / D to f − f* ≤ 1e-08, 2-D" in md and "| f6 |" in md
    assert (tmp_path / "ecdf.png").stat().st_size > 0 and (tmp_path / "cd_2d.png").stat().st_size > 0
    assert "Friedman test over 2 problems and 3 algorithms" in md
    assert (tmp_path / "iohprofiler" / "de" / "IOHprofiler_f6_AttractiveSector.json").is_file()
    with ResultStore(tmp_path / "runs.sqlite") as st:
        assert len(st) == 12
    assert main(args) == 0  # resumes: nothing new to run
    assert main(["bench", "--suite", "bbob", "--functions", "F25", "--out", str(tmp_path)]) == 2
    assert "F1 ... F24" in capsys.readouterr().err
    assert main(["bench", "--suite", "bbob", "--transform", "shifted", "--out", str(tmp_path)]) == 2
    assert main(["bench", "--suite", "bbob", "--algorithms", "de", "--control", "pso", "--out", str(tmp_path)]) == 2
