"""Markdown / CSV reports and convergence plots from hand-made rows."""

from __future__ import annotations

import csv
import json

import pytest

from pcaoa.experiments.report import (
    bias_md,
    bias_table,
    convergence_curves,
    fmt,
    function_order,
    paper_layout_md,
    side_by_side_md,
    summarize_rows,
    wilcoxon_md,
    write_runs_csv,
    write_summary_csv,
)
from pcaoa.experiments.store import COLUMN_NAMES


def row(label, fn, run, f, *, transform="none", f_star=0.0, nfev=100, dim=30):
    best = [f * 100, f * 10, f]
    return {
        "run_key": json.dumps([label, fn, dim, transform, run]), "algorithm": label.split("[")[0],
        "variant": "authors" if "[" in label else "paper", "label": label, "function": fn, "dim": dim,
        "transform": transform, "run": run, "protocol": "paper", "max_iter": 2, "max_evals": None, "master": 0,
        "seed_keys": json.dumps([fn, dim, transform, run]), "params": "{}", "x": "[0.0]", "f": f,
        "f_star": f_star, "error": None if f_star is None else max(f - f_star, 0.0), "nfev": nfev, "nit": 2,
        "time_s": 0.5, "message": "max_iter reached", "finished_at": 0.0,
        "history": json.dumps({"nit": [0, 1, 2], "nfev": [nfev // 3, 2 * nfev // 3, nfev], "best": best}),
    }


@pytest.fixture
def rows():
    out = []
    for r in range(3):
        out += [row("a", "F1", r, 1.0 + r), row("b", "F1", r, 1.0 + r), row("c", "F1", r, 10.0 + r)]
        out += [row("a", "F10", r, 5.0 + r), row("b", "F10", r, 1.0 + r), row("c", "F10", r, 3.0 + r)]
    return out


def test_summary_and_paper_layout(rows):
    cells = summarize_rows(rows)
    c = cells[("a", "F1", 30, "none", "paper")]
    assert c.f["mean"] == 2.0 and c.f["std"] == 1.0 and c.n == 3 and c.time_mean == 0.5
    md = paper_layout_md(cells, ["a", "b", "c"])
    lines = md.splitlines()
    assert lines[0].startswith("| F | a Ave | a Std | a Time (s) | b Ave")
    assert lines[2].startswith("| F1 | 2.00e+00 | 1.00e+00 | 0.500 |")
    assert lines[3].startswith("| F10 |")  # F10 after F1 ... natural order
    # F1: a = b tie (1.5, 1.5, 3); F10: b 1, c 2, a 3 -> mean ranks a 2.25, b 1.25, c 2.5
    assert "| Mean rank (Friedman) | 2.25 |" in md and "| 1.25 |" in md and "| 2.50 |" in md
    rank_line = next(line for line in lines if line.startswith("| Rank |"))
    assert rank_line.split("|")[2].strip() == "2" and rank_line.split("|")[5].strip() == "1"
    per_fn = paper_layout_md(cells, ["a", "b", "c"], fields=("ave", "std", "rank"))
    assert "| F1 | 2.00e+00 | 1.00e+00 | 1.5 |" in per_fn
    assert paper_layout_md(cells, ["zzz"]) == "_no runs_\n"


def test_csv_files(tmp_path, rows):
    p = write_runs_csv(rows, tmp_path / "runs.csv")
    data = list(csv.DictReader(p.open()))
    assert len(data) == len(rows) and "history" not in data[0]
    assert set(data[0]) == set(COLUMN_NAMES) - {"history", "extra"}
    s = write_summary_csv(summarize_rows(rows), tmp_path / "summary.csv")
    srows = list(csv.DictReader(s.open()))
    assert len(srows) == 6 and {"f_mean", "error_median", "nfev_mean", "time_mean_s"} <= set(srows[0])


def test_wilcoxon_md_marks(rows):
    md = wilcoxon_md(rows, "a", ["a", "b", "c"])
    assert "a vs b" in md and "a vs c" in md
    assert "| + / = / − |" in md  # three pairs cannot reach p < 0.05: everything '='
    assert "0 / 2 / 0" in md


def test_side_by_side_uses_the_paper_numbers(rows):
    pcaoa_rows = [dict(r, label="pcaoa", algorithm="pcaoa") for r in rows if r["label"] == "a"]
    cells = summarize_rows(pcaoa_rows)
    md = side_by_side_md(cells, "table3", {"pcaoa": ["pcaoa"]})
    assert "#### PCAOA" in md and "| F1 | 4.38e-08 | 2.40e-07 | 2.00e+00 |" in md
    assert "worse" in md
    assert side_by_side_md(cells, "table3", {}) == "_nothing to compare_\n"


def test_convergence_curves_and_plot(tmp_path, rows):
    curves = convergence_curves(rows, ["a", "b"])
    assert list(curves) == ["F1", "F10"] and set(curves["F1"]) == {"a", "b"}
    assert curves["F1"]["a"]["value"].tolist() == pytest.approx([200.0, 20.0, 2.0])
    assert curves["F1"]["a"]["nfev"].tolist() == [33, 66, 100]
    pytest.importorskip("matplotlib")
    from pcaoa.viz.convergence import plot_convergence

    for axis in ("nit", "nfev"):
        p = plot_convergence(curves, tmp_path / f"c_{axis}.png", xaxis=axis, title="t")
        assert p.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(ValueError):
        plot_convergence(curves, tmp_path / "x.png", xaxis="time")


def test_bias_table_and_md():
    rows = []
    for r in range(2):
        rows += [row("biased", "F1", r, 0.0), row("biased", "F1", r, 1.0, transform="bias"),
                 row("fair", "F1", r, 1.0), row("fair", "F1", r, 2.0, transform="bias")]
    t = bias_table(rows, ["biased", "fair"], functions=("F1",))
    assert t["biased"]["ratios"]["F1"] == pytest.approx(1e8)  # 1 / 1e-8 (floor)
    assert t["fair"]["indicator"] == pytest.approx(2.0)
    md = bias_md(t, functions=("F1",))
    assert md.index("| biased |") < md.index("| fair |")
    assert "centre-biased" in md and "not biased" in md


def test_small_helpers():
    assert fmt(None) == "—" and fmt(0.0) == "0" and fmt(0.6354, "t") == "0.635" and fmt(1.234, "r") == "1.23"
    assert sorted(["F10", "F2", "F6_yao", "F6", "F1"], key=function_order) == ["F1", "F2", "F6", "F6_yao", "F10"]


def test_friedman_md_reports_p_posthoc_and_groups(rows):
    from scipy.stats import friedmanchisquare

    from pcaoa.experiments.report import friedman_md

    cells = summarize_rows(rows)
    rep = friedman_md(cells, ["a", "b", "c"], control="b")
    # Ave: F1 a 2, b 2, c 11; F10 a 6, b 2, c 4 -> ranks (1.5, 1.5, 3), (3, 1, 2)
    assert rep.mean_ranks == {"a": 2.25, "b": 1.25, "c": 2.5}
    expected = friedmanchisquare([1.5, 3.0], [1.5, 1.0], [3.0, 2.0]).pvalue
    assert rep.p == pytest.approx(expected) and rep.n == 2
    assert f"p = {expected:.3g}" in rep.markdown and "Nemenyi critical difference" in rep.markdown
    assert "| b | 1.25 | control |" in rep.markdown
    assert rep.groups == [("b", "a", "c")]  # two problems cannot separate anything
    assert friedman_md(cells, ["a", "b"]) is None
