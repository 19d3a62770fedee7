"""`pcaoa reproduce`: targets, the paper's transcribed tables, reports and plots."""

from __future__ import annotations

import pytest

from pcaoa.cli import main
from pcaoa.errors import ParameterError
from pcaoa.experiments.paper import agreement, paper_table, paper_tables, paper_value
from pcaoa.experiments.reproduce import TARGETS, available_specs, reproduce
from pcaoa.experiments.store import ResultStore

# every number SPEC §10 quotes from the paper: (table, algorithm, function, Ave)
SPEC_10 = [
    ("table3", "aoa", "F1", 2.58e-06), ("table3", "aoa", "F5", 2.78e01), ("table3", "aoa", "F6", 2.57),
    ("table3", "aoa", "F8", -5.65e03), ("table3", "aoa", "F12", 0.692), ("table3", "aoa", "F13", 2.95),
    ("table3", "caoa", "F1", 2.66e-03), ("table3", "caoa", "F5", 2.89e01), ("table3", "caoa", "F8", -3.69e03),
    ("table3", "pcaoa", "F1", 4.38e-08), ("table3", "pcaoa", "F2", 1.81e-08), ("table3", "pcaoa", "F3", 5.55e-06),
    ("table3", "pcaoa", "F4", 4.54e-06), ("table3", "pcaoa", "F5", 1.55e-02), ("table3", "pcaoa", "F6", 6.33e-04),
    ("table3", "pcaoa", "F7", 2.41e-04), ("table3", "pcaoa", "F8", -9.00e03), ("table3", "pcaoa", "F9", 0.0),
    ("table3", "pcaoa", "F10", 4.45e-07), ("table3", "pcaoa", "F11", 1.33e-06), ("table3", "pcaoa", "F12", 7.45e-05),
    ("table3", "pcaoa", "F13", 2.82e-05),
    ("table4", "pcaoa", "F14", 0.998), ("table4", "pcaoa", "F15", 1.32e-02), ("table4", "pcaoa", "F16", -1.00),
    ("table4", "pcaoa", "F17", 0.443), ("table4", "pcaoa", "F18", 5.47), ("table4", "pcaoa", "F19", -2.19),
    ("table4", "pcaoa", "F20", -1.27), ("table4", "pcaoa", "F21", -10.1), ("table4", "pcaoa", "F22", -10.4),
    ("table4", "pcaoa", "F23", -10.5),
    ("table5", "pcaoa", "F1", 3.06e-10), ("table5", "pcaoa", "F5", 0.354), ("table5", "pcaoa", "F8", -2.98e04),
    ("table5", "pcaoa", "F13", 1.63e-04),
]


@pytest.mark.parametrize("table, alg, fn, ave", SPEC_10)
def test_transcription_agrees_with_spec_10(table, alg, fn, ave):
    assert paper_value(table, alg, fn) == pytest.approx(ave, rel=6e-3, abs=1e-300)


def test_transcription_is_complete_and_consistent():
    t3, t4, t5, t6 = (paper_table(n) for n in ("table3", "table4", "table5", "table6"))
    for t, fns in ((t3, range(1, 14)), (t4, range(14, 24))):
        assert set(t["algorithms"]) == {"aoa", "caoa", "pcaoa"}
        for cells in t["algorithms"].values():
            assert set(cells) == {f"F{i}" for i in fns}
            assert all(set(c) == {"ave", "std", "time"} and 0.3 < c["time"] < 1.0 for c in cells.values())
    assert set(t5["algorithms"]) == {"pcaoa", "apaoa", "pcsca", "sca", "ssa", "mvo"}
    for alg, cells in t5["algorithms"].items():
        assert len(cells) == 13
        ranks = [c["rank"] for c in cells.values()]
        assert sum(ranks) / 13 == pytest.approx(t5["mean_rank"][alg], abs=0.006)  # printed with 2 decimals
    for i in range(1, 14):  # per function, the six ranks are a permutation of 1..6 (F5 is misprinted)
        ranks = sorted(t5["algorithms"][a][f"F{i}"]["rank"] for a in t5["algorithms"])
        assert ranks == ([1, 2, 3, 3, 4, 5] if i == 5 else [1, 2, 3, 4, 5, 6])
    assert t6["algorithms"]["pcaoa"] == {"length": 162.14, "time": 15.3}
    assert t6["algorithms"]["aca"]["length"] == 200.2
    assert {s["function"] for s in paper_tables()["suspect"]} == {"F19", "F9", "F5"}
    with pytest.raises(ParameterError):
        paper_table("table9")
    assert paper_value("table3", "nosuch", "F1") is None


def test_agreement_verdicts():
    assert agreement(0.0, 0.0, 0.0) == "match"
    assert agreement(None, 1.0, 0.0) == "?"
    assert agreement(1e-3, 1e-9, 0.0) == "worse"
    assert agreement(-9.0e3, -5.65e3, -12569.5, ours_std=30.0, paper_std=414.0) == "\u2248"  # same decade
    assert agreement(-12569.0, -5.65e3, -12569.5, ours_std=1.0, paper_std=414.0) == "better"
    assert agreement(28.0, 27.8, 0.0, ours_std=0.3, paper_std=0.33) == "match"
    assert agreement(9.4e37, 0.396, 0.0, ours_std=3.2e38, paper_std=0.275) == "worse"  # a huge Std is no excuse


def test_available_specs_reports_missing():
    specs, missing = available_specs(["aoa", "nosuch"], ["paper"], optional=["alsonot"])
    assert [s.label for s in specs] == ["aoa"]
    assert missing == ["nosuch (not registered)"]


def test_reduced_table4_writes_every_file(tmp_path):
    pytest.importorskip("matplotlib")
    files = reproduce("table4", tmp_path, runs=2, iterations=20, variant="paper", workers=1, quiet=True,
                      command="test", algorithms=["caoa", "pcaoa"])
    names = {p.name for p in files}
    assert {"table4.md", "table4_runs.csv", "table4_summary.csv", "table4_paper_iterations.png",
            "table4_paper_fes.png"} <= names
    md = (tmp_path / "table4.md").read_text()
    assert "Reduced run: 20 iterations" in md and "The paper's numbers beside ours" in md
    assert "#### PCAOA" in md and "| F14 | 9.98e-01 |" in md
    # fig5 reuses the stored runs of table4 (same experiment, same keys)
    again = reproduce("fig5", tmp_path, runs=2, iterations=20, variant="paper", workers=1, quiet=True,
                      algorithms=["caoa", "pcaoa"])
    assert {p.name for p in again} >= {"fig5_paper_iterations.png", "fig5_runs.csv"}
    with ResultStore(tmp_path / "runs.sqlite") as st:
        assert len(st) == 2 * 10 * 2
    assert "aoa (left out by request)" in md


def test_bias_report(tmp_path):
    files = reproduce("bias", tmp_path, runs=2, iterations=20, variant="both", workers=1, quiet=True,
                      algorithms=["pcaoa", "caoa"])
    md = (tmp_path / "bias.md").read_text()
    assert tmp_path / "bias.md" in files
    assert "indicator" in md and "| pcaoa |" in md and "| pcaoa[authors] |" in md and "What it shows" in md


def test_reproduce_errors(tmp_path, capsys):
    with pytest.raises(ParameterError):
        reproduce("table9", tmp_path)
    with pytest.raises(ParameterError):
        reproduce("table3", tmp_path, runs=0)
    with pytest.raises(SystemExit) as exc:
        main(["reproduce", "table9"])
    assert exc.value.code == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_uav_targets_dispatch_with_the_executor_options(tmp_path, monkeypatch):
    import sys
    import types

    calls = []
    fake = types.ModuleType("pcaoa.experiments.uav")
    fake.run = lambda name, out, **kw: calls.append((name, out, kw)) or [out / "x.md"]
    monkeypatch.setitem(sys.modules, "pcaoa.experiments.uav", fake)
    import pcaoa.experiments as experiments

    monkeypatch.setattr(experiments, "uav", fake, raising=False)
    assert reproduce("table6", tmp_path, quiet=True) == [tmp_path / "x.md"]
    assert calls[0][0] == "table6" and calls[0][2]["runs"] is None and calls[0][1] == tmp_path
    reproduce("fig7", tmp_path, runs=3, variant="paper", quiet=True)
    assert calls[1][2] == {"runs": 3, "seed": 0, "variant": "paper", "quiet": True, "workers": None,
                           "dask_scheduler": None}


def test_targets_have_the_paper_settings():
    assert TARGETS["table3"].functions == tuple(f"F{i}" for i in range(1, 14)) and TARGETS["table3"].dim == 30
    assert TARGETS["table4"].functions == tuple(f"F{i}" for i in range(14, 24))
    assert TARGETS["table5"].algorithms == ("pcaoa", "apaoa", "pcsca", "sca", "ssa", "mvo")
    assert TARGETS["table5"].dim == 100 and "rank" in TARGETS["table5"].fields


def test_table3_smoke_at_real_settings(tmp_path):
    """The issue's CI command `pcaoa reproduce table3 --runs 2`: 6 algorithms (both variants) x 13
    functions x 2 runs x 500 iterations; about 15 s on 2 idle cores."""
    assert main(["reproduce", "table3", "--runs", "2", "--out", str(tmp_path), "--workers", "2", "--quiet"]) == 0
    md = (tmp_path / "table3.md").read_text()
    assert "500 iterations" in md and "Reduced" not in md and "`authors` variant" in md
    for name in ("table3_runs.csv", "table3_summary.csv", "table3_paper_iterations.png", "table3_authors_fes.png"):
        assert (tmp_path / name).exists()
    with ResultStore(tmp_path / "runs.sqlite") as st:
        rows = st.rows()
    assert len(rows) == 6 * 13 * 2 and {r["nit"] for r in rows} == {500}


@pytest.mark.slow
@pytest.mark.parametrize("target", ["table3", "table4", "table5", "bias"])
def test_full_size(tmp_path, target):
    assert main(["reproduce", target, "--out", str(tmp_path), "--quiet"]) == 0
    assert (tmp_path / f"{target}.md").exists()
