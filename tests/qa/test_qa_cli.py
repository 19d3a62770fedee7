"""QA regressions of the CLI: bad inputs give one line on stderr and exit 2, fast."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = str(Path(__file__).resolve().parents[2] / "src")


def _run(args: list[str], cwd: Path, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=SRC)
    return subprocess.run([sys.executable, "-m", "pcaoa", *args], capture_output=True, text=True, cwd=cwd,
                          env=env, timeout=timeout)


@pytest.mark.parametrize("algo", ["pcaoa", "corridor"])
def test_huge_control_point_count_is_refused(tmp_path: Path, algo: str) -> None:
    # QA: -c 1000000 raised numpy's ArrayMemoryError (a traceback), -c 1000 hung for minutes
    p = _run(["plan", "-a", algo, "-c", "1000000", "-n", "2", "-o", "out", "--no-plots"], tmp_path)
    assert p.returncode == 2, p.stderr
    assert "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    assert "control points" in p.stderr
    assert not (tmp_path / "out").exists()


def test_library_refuses_huge_n_control() -> None:
    from pcaoa.errors import ParameterError
    from pcaoa.uav import UAVProblem

    with pytest.raises(ParameterError, match="at most"):
        UAVProblem("paper", n_control=100_000)  # above the path model's cap (MAX_N_CONTROL_MODEL)


def test_summary_says_proven_not_dense_check(tmp_path: Path) -> None:
    # QA: the summary said "feasible True (dense check at spacing 0.05)" although feasible now means
    # proven over the whole curve (SPEC 9.7); an infeasible plan printed no reason
    p = _run(["plan", "-a", "pcaoa", "-n", "3", "-c", "2", "-o", "out", "--no-plots"], tmp_path, timeout=120)
    assert p.returncode == 0, p.stderr
    line = next(x for x in p.stdout.splitlines() if x.strip().startswith("feasible"))
    assert "dense check" not in line
    assert ("proven: z - terrain >=" in line) if "True" in line else ("proof:" in line)
    if "False" in line:
        assert "reason" in p.stdout


def test_duplicate_key_in_a_scenario_is_refused(tmp_path: Path) -> None:
    # QA: {"clearance": 0, ..., "clearance": 2} was read silently with the last value
    import json

    from pcaoa.uav import get_preset

    text = json.dumps(get_preset("paper").to_dict())[:-1] + ', "clearance": 2}'
    (tmp_path / "dup.json").write_text(text)
    p = _run(["plan", "-s", "dup.json", "-o", "out", "--no-plots"], tmp_path)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert "'clearance' appears twice" in p.stderr
    assert not (tmp_path / "out").exists()
