"""Issue 11 item 6: a clean first run (no plotting extra), progress on a terminal, licence files."""

from __future__ import annotations

import io
import json
import sys
import time
from pathlib import Path

from pcaoa.cli import main
from pcaoa.cli._progress import ticker

ROOT = Path(__file__).resolve().parents[2]


def test_plan_without_matplotlib_writes_plan_json_and_one_hint(tmp_path, monkeypatch, capsys):
    for name in [m for m in sys.modules if m.split(".")[0] in ("matplotlib", "mpl_toolkits")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib -> ImportError
    monkeypatch.setitem(sys.modules, "mpl_toolkits", None)  # shipped by matplotlib
    monkeypatch.chdir(tmp_path)
    assert main(["plan"]) == 0
    captured = capsys.readouterr()
    out = tmp_path / "pcaoa-out"
    assert sorted(p.name for p in out.iterdir()) == ["plan.json", "run.json"]  # run.json: the manifest
    assert json.loads((out / "plan.json").read_text())["scenario"] == "paper"
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and 'pip install "pcaoa[plot]"' in lines[0] and "Traceback" not in captured.err
    assert "length" in captured.out


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_ticker_shows_elapsed_time_on_a_terminal_only():
    tty = _Tty()
    with ticker("working", stream=tty, every=0.01):
        time.sleep(0.05)
    assert "working ..." in tty.getvalue() and " s " in tty.getvalue()
    assert tty.getvalue().endswith("\r\033[K")  # the line is erased at the end
    pipe = io.StringIO()
    with ticker("working", stream=pipe, every=0.01):
        time.sleep(0.02)
    assert pipe.getvalue() == ""
    with ticker("working", stream=tty, quiet=True):
        pass


def test_licence_and_citation():
    licence = (ROOT / "LICENSE").read_text()
    assert licence.startswith("MIT License") and "WITHOUT WARRANTY OF ANY KIND" in licence
    cff = (ROOT / "CITATION.cff").read_text()
    assert "cff-version: 1.2.0" in cff and "license: MIT" in cff
    assert "UAV path planning in mountain areas based on a hybrid parallel compact arithmetic optimization" in cff
    assert "Neural Computing and Applications" in cff and "2023" in cff
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert 'dev = ["pcaoa[test]", "ruff' in pyproject
