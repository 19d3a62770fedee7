"""`pcaoa bench`: outputs, bad input, and kill-and-resume in a subprocess."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pcaoa.cli import main
from pcaoa.experiments.store import TIMING_COLUMNS, ResultStore

GRID = ["--algorithms", "aoa,caoa", "--functions", "F1,F5,F9", "--dims", "10", "--runs", "10",
        "--iterations", "300", "--seed", "3", "--quiet", "--no-plots"]
TOTAL = 2 * 3 * 10


def _rows(path: Path) -> list[dict]:
    with ResultStore(path / "runs.sqlite") as st:
        return [{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in st.rows()]


def _count(path: Path) -> int:
    db = path / "runs.sqlite"
    if not db.exists():
        return 0
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=1)
        try:
            return int(con.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
        finally:
            con.close()
    except sqlite3.Error:
        return 0


def _start(out: Path, workers: int) -> subprocess.Popen:
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen([sys.executable, "-m", "pcaoa", "bench", *GRID, "--workers", str(workers),
                             "--out", str(out)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)


def _wait_rows(proc: subprocess.Popen, out: Path, n: int, timeout: float = 60.0) -> int:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        c = _count(out)
        if c >= n or proc.poll() is not None:
            return c
        time.sleep(0.02)
    return _count(out)


def test_interrupt_kill_and_resume_equals_uninterrupted(tmp_path):
    ref = tmp_path / "ref"
    assert main(["bench", *GRID, "--workers", "1", "--out", str(ref)]) == 0
    expected = _rows(ref)
    assert len(expected) == TOTAL

    out = tmp_path / "killed"
    # 1) Ctrl-C (SIGINT) with a process pool: exit code 130, finished runs kept
    proc = _start(out, workers=2)
    _wait_rows(proc, out, 3)
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    proc.wait(timeout=60)
    n1 = _count(out)
    assert proc.returncode in (130, 0), proc.stderr.read().decode()
    # 2) kill -9 inline, mid-way
    proc = _start(out, workers=1)
    _wait_rows(proc, out, n1 + 3)
    killed = proc.poll() is None
    if killed:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    n2 = _count(out)
    if killed:
        assert proc.returncode == -signal.SIGKILL
    assert n2 >= n1
    assert n2 < TOTAL or not killed
    # 3) resume: only the missing runs are computed and the database equals the reference
    assert main(["bench", *GRID, "--workers", "2", "--out", str(out)]) == 0
    assert _rows(out) == expected
    for name in ("runs.csv", "summary.csv", "report.md"):
        assert (out / name).stat().st_size > 0


def test_bench_writes_reports_and_plots(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "b"
    argv = ["bench", "--algorithms", "pcaoa,aoa,pso", "--functions", "F1-F2", "--dims", "4", "--runs", "2",
            "--iterations", "10", "--transform", "none,bias", "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    for name in ("runs.csv", "summary.csv", "report.md", "convergence_none_iterations.png",
                 "convergence_bias_fes.png", "cd_none.png"):
        assert (out / name).exists() and name in printed
    report = (out / "report.md").read_text()
    assert "Mean rank (Friedman)" in report and "pcaoa vs aoa" in report and "Transform `bias`" in report
    assert "Friedman test over 2 problems and 3 algorithms" in report and "(cd_none.png)" in report
    lines = (out / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 3 * 2 * 2 * 2


def test_equal_fe_protocol(tmp_path):
    out = tmp_path / "e"
    assert main(["bench", "--algorithms", "aoa,pcaoa", "--functions", "F1", "--dims", "3", "--runs", "1",
                 "--protocol", "equal-fe", "--evals", "500", "--workers", "1", "--quiet", "--no-plots",
                 "--out", str(out)]) == 0
    with ResultStore(out / "runs.sqlite") as st:
        assert {r["nfev"] for r in st.rows()} == {500}


@pytest.mark.parametrize("extra, needle", [
    (["--algorithms", "nosuch", "--functions", "F1"], "unknown algorithm"),
    (["--algorithms", "aoa", "--functions", "F99"], "F99"),
    (["--algorithms", "aoa", "--functions", "F1", "--transform", "sideways"], "transform"),
    (["--algorithms", "aoa", "--functions", "F1", "--evals", "100"], "equal-fe"),
    (["--algorithms", "aoa", "--functions", "F1", "--runs", "0"], "positive"),
    (["--algorithms", "aoa", "--functions", "F1", "--dims", "x"], "integer"),
    (["--algorithms", "aoa", "--functions", "F1", "--protocol", "fast"], "protocol"),
    (["--algorithms", "aoa:fancy", "--functions", "F1"], "variant"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, extra, needle):
    try:
        code = main(["bench", *extra, "--out", str(tmp_path / "x"), "--quiet"])
    except SystemExit as exc:  # argparse errors
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err
