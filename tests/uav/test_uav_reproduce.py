"""experiments/uav.py: Table 6 and Figures 6-8 with a tiny budget, through the experiment store."""

import csv
import json
from types import SimpleNamespace

import pytest

import pcaoa.experiments.uav as R
from pcaoa.experiments.store import TIMING_COLUMNS, ResultStore


def stand_in(name):
    # the real reference takes ~10 s; a stand-in with known bounds checks the gap arithmetic
    return SimpleNamespace(lb0=160.0, lb1=161.0, ub=162.0)


TINY = {"iterations": 4, "reference": stand_in, "quiet": True, "workers": 1}


def test_table6_and_figures(tmp_path):
    files = R.run("table6", tmp_path, runs=2, seed=0, variant="paper", **TINY)
    assert [f.name for f in files] == ["table6.md", "table6.csv"]
    rows = list(csv.DictReader((tmp_path / "table6.csv").open()))
    algos = [(r["algorithm"], r["variant"]) for r in rows]
    assert algos == [("pcaoa", "paper"), ("aoa", "paper"), ("pso", "-"), ("aca", "-"), ("pcaoa", "elitist"),
                     ("pcaoa", "paper, equal FEs")]
    published = R.paper_table6()
    assert float(rows[0]["paper_length"]) == published["pcaoa"]["length"] == 162.14
    assert rows[4]["paper_length"] == ""  # the elitist variant is not the paper's PCAOA
    assert all(int(r["runs"]) == 2 for r in rows)
    eq = [r for r in rows if r["variant"] == "paper, equal FEs"]
    aoa = [r for r in rows if r["algorithm"] == "aoa"][0]
    assert len(eq) == 1 and 0.8 * float(aoa["mean_nfev"]) <= float(eq[0]["mean_nfev"]) <= float(aoa["mean_nfev"])
    for r in rows:  # mean gap over the feasible runs, against the stand-in ub = 162
        if r["mean_length_feasible"] not in ("", "nan"):
            assert float(r["mean_gap_to_ub"]) == pytest.approx((float(r["mean_length_feasible"]) - 162) / 162)
            assert float(r["mean_gap_bound"]) == pytest.approx((float(r["mean_length_feasible"]) - 161) / 161)
    md = (tmp_path / "table6.md").read_text()
    assert "mean gap to ub" in md and "lb1 = 161.000" in md
    assert "| pcaoa | paper |" in md and "162.14" in md and "| pcaoa | elitist |" in md
    with ResultStore(tmp_path / "runs.sqlite") as st:
        n = len(st)
        assert n == 6 * 2 and {r["function"] for r in st.rows()} == {"paper"}
        row = st.rows(algorithm="aca")[0]
        extra = json.loads(row["extra"])
        assert {"length", "feasible", "min_clearance", "seed"} <= set(extra) and row["max_iter"] == 4
    # fig6 and fig7 reuse the stored runs (no new planning for run 0 / the same runs)
    for name in ("fig6", "fig7"):
        out = R.run(name, tmp_path, runs=2, seed=0, variant="paper", **TINY)
        assert all(f.exists() and f.stat().st_size > 0 for f in out)
    with ResultStore(tmp_path / "runs.sqlite") as st:
        assert len(st) == n


def test_rows_are_a_declared_list(tmp_path):
    files = R.run("table6", tmp_path, runs=1, seed=0, variant="both", rows=(("pso", ""), ("aoa", "*")), **TINY)
    rows = list(csv.DictReader(files[1].open()))
    assert [(r["algorithm"], r["variant"]) for r in rows] == [("pso", "-"), ("aoa", "paper"), ("aoa", "authors")]
    files = R.run("table6", tmp_path, runs=1, seed=0, variant="paper", rows=(("nosuch", ""), ("pso", "fancy")),
                  **TINY)
    md = files[0].read_text()
    assert "`nosuch` is not registered" in md and "`pso` has no variant `fancy`" in md


def test_same_seed_same_rows_at_any_worker_count(tmp_path):
    kw = {**TINY, "rows": (("pcaoa", "*"), ("aca", ""))}
    stores = []
    for w in (1, 2):
        R.run("table6", tmp_path / f"w{w}", runs=2, seed=3, variant="paper", **{**kw, "workers": w})
        with ResultStore(tmp_path / f"w{w}" / "runs.sqlite") as st:
            stores.append([{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in st.rows()])
    assert stores[0] == stores[1] and len(stores[0]) == 2 * 2  # no aoa row: no equal-FE row
    assert (tmp_path / "w1" / "table6.csv").read_text().split("\n")[1].split(",")[:6] == \
        (tmp_path / "w2" / "table6.csv").read_text().split("\n")[1].split(",")[:6]


def test_fig8_and_errors(tmp_path):
    out = R.run("fig8", tmp_path, runs=1, seed=0, variant="paper", **TINY)
    assert out[0].name == "fig8.md" and out[1].name == "fig8_paper.png"
    text = out[0].read_text()
    for preset in ("paper", "ridge", "pass", "dense"):
        assert f"| {preset} | pcaoa (paper) |" in text
    with pytest.raises(Exception, match="unknown UAV target"):
        R.run("table9", tmp_path, runs=1, seed=0, variant=None, quiet=True)
    with pytest.raises(Exception, match="iterations"):
        R.run("table6", tmp_path, runs=1, seed=0, variant=None, quiet=True, iterations=0)
