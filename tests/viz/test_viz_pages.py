"""plan.html and report.html without a browser: content, self-containment, size, the CLI."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from _viz_support import fleet_doc, quick_plan_doc, write_json
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.cli import main
from pcaoa.viz.fleet_html import FRAMES, min_separation_over_time, positions_at
from pcaoa.viz.html import display_range, markdown_to_html, page, plotly_bundle, verdict_class
from pcaoa.viz.plan_html import PlanViewError
from pcaoa.viz.plan_page import plan_page, write_plan_html
from pcaoa.viz.report_html import ReportError, report_page

pytest.importorskip("plotly")


@pytest.fixture(scope="module")
def doc():
    return quick_plan_doc()


def _figures(text):
    """The JSON of every figure the page draws."""
    block = re.search(r"var figs=\[(.*)\];var cfg", text, re.S).group(1)
    return json.loads("[" + block.replace("<\\/", "</") + "]")


def test_plan_page_is_self_contained_and_carries_the_plan(doc, tmp_path):
    out = write_plan_html(doc, tmp_path / "plan.html")
    text = out.read_text(encoding="utf-8")
    name, js = plotly_bundle({"scatter", "scatter3d", "surface"})
    assert name.startswith("plotly-gl3d.min.js") and f"<script>{js}</script>" in text  # the partial bundle, once
    ours = text.replace(js, "")  # the inlined library (the browser test checks it loads nothing)
    assert len(ours) < len(text) - 1_500_000
    # nothing of ours loads from elsewhere: no src= / href= to a host, no <link>, no import
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", ours)
    assert "<link" not in ours and "@import" not in ours and "<script src" not in ours
    assert out.stat().st_size < 3_000_000  # the goal is 10 MB; the partial plotly.js keeps it near 2 MB
    figs = dict((k, v) for k, v in _figures(text))
    assert set(figs) == {"fig3d", "figtop", "figprofile", "figconv"}
    # the top view's terrain is a picture drawn here (a PNG data URI, nothing fetched) under contour lines
    top = figs["figtop"]
    assert {t.get("type", "scatter") for t in top["data"]} == {"scatter"}
    (img,) = top["layout"]["images"]
    assert img["source"].startswith("data:image/png;base64,") and img["layer"] == "below"
    assert any(t.get("name") == "contours" and len(t["x"]) > 500 for t in top["data"])
    traces = figs["fig3d"]["data"]
    assert traces[0]["type"] == "surface" and traces[0]["name"] == "terrain"
    path = next(t for t in traces if t.get("meta") == "pcaoa")
    assert np.allclose(np.column_stack([path["x"], path["y"], path["z"]]), doc["path"], atol=1e-6)
    assert f"{doc['length']:.3f}" in re.search(r'id="summary-length">([^<]*)<', text).group(1)


def test_plan_page_shows_proof_band_flight_when_present(doc):
    d = json.loads(json.dumps(doc))
    d["certification"].update({"proven": True, "clearance_lower_bound": 0.125})
    d["flight"] = {"time_s": 16.25, "energy_wh": 3.5, "climb_m": 81.0, "descent_m": 2.0}
    d["reference"], d["gap_to_ub"], d["gap_bound"] = {"lb0": 160.7, "lb1": 161.0, "ub": 161.9}, 0.01, 0.02
    text = plan_page(d)
    for key, want in (("proven", "proven"), ("bound", "0.125"), ("flight_time", "16.2"), ("energy", "3.50"),
                      ("gap", "1.000 %"), ("gap_bound", "2.000 %")):
        assert want in re.search(rf'id="summary-{key}">(.*?)</td>', text).group(1)


def test_band_is_drawn_when_the_scenario_has_one(doc):
    from pcaoa.uav.scenario import scenario_from_dict

    sc = scenario_from_dict(doc["scenario_doc"])
    object.__setattr__(sc, "agl_max", 30.0)  # the band fields come with another issue; the viewer reads getattr
    object.__setattr__(sc, "alt_max", 90.0)
    figs = dict(_figures(plan_page(doc, sc)))
    names = [t.get("name", "") for t in figs["fig3d"]["data"]]
    assert "terrain + agl_max 30" in names and "alt_max 90" in names
    assert any("agl_max" in t.get("name", "") for t in figs["figprofile"]["data"])


def test_fleet_page_has_every_vehicle_and_a_time_slider(doc):
    fd = fleet_doc(doc)
    figs = dict(_figures(plan_page(fd)))
    f3 = figs["fig3d"]
    assert len(f3["frames"]) == FRAMES and len(f3["layout"]["sliders"][0]["steps"]) == FRAMES
    names = [t.get("name") for t in f3["data"]]
    assert {"e1", "e2", "w1", "w2 (infeasible)", "vehicles"} <= set(names)
    trajs = {v["id"]: np.asarray(v["trajectory"]) for v in fd["fleet"]}
    last = f3["frames"][-1]["data"][0]
    p, _ = positions_at(trajs, max(tr[-1, 0] for tr in trajs.values()))
    assert np.allclose(np.column_stack([last["x"], last["y"], last["z"]]), p, atol=1e-3)
    assert np.allclose(p, [tr[-1, 1:] for tr in trajs.values()])  # everyone has arrived at the end


def test_fleet_positions_and_separation():
    tr = {"a": np.array([[0, 0, 0, 0], [10, 10, 0, 0]], float), "b": np.array([[5, 0, 3, 0], [15, 10, 3, 0]], float)}
    p, air = positions_at(tr, 2.0)
    assert np.allclose(p, [[2, 0, 0], [0, 3, 0]]) and air.tolist() == [True, False]
    sep = min_separation_over_time(tr, np.array([2.0, 7.0, 12.0]))
    assert np.isnan(sep[0]) and np.isclose(sep[1], np.hypot(5, 3)) and np.isnan(sep[2])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(1e-3, 1e6), min_size=3, max_size=60))
def test_display_range_keeps_the_tail_visible(vals):
    y = np.minimum.accumulate(np.asarray(vals))  # a best-so-far curve
    r = display_range([y])
    if r is not None:
        lo, hi = r
        k = max(1, int(np.ceil(0.02 * y.size)))
        assert lo == y.min() and hi >= y[k:].max() and hi < y.max()


def test_markdown_tables_get_verdict_colours():
    md = "# T\n\n| F | paper | ours | verdict |\n|:--|--:|--:|--:|\n| F1 | 1 | 1 | match |\n| F2 | 1 | 9 | worse |\n" \
         "| F3 | 1 | 2 | ≈ |\n\n- a `code` item\n\n![fig](x.png)\n"
    h = markdown_to_html(md)
    assert '<td class="v-good"' in h and '<td class="v-bad"' in h and '<td class="v-near"' in h
    assert "<h2>T</h2>" in h and "<code>code</code>" in h and "<img" not in h and 'href="x.png"' in h
    assert verdict_class("+ (p=0.01)") == "v-good" and verdict_class("− (p=0.02)") == "v-bad"
    assert verdict_class("1.2e-03") == ""


def test_cli_view_and_errors(doc, tmp_path, capsys):
    pj = write_json(doc, tmp_path / "plan.json")
    assert main(["view", str(pj), "-q"]) == 0 and (tmp_path / "plan.html").is_file()
    (tmp_path / "bad.json").write_text("{", encoding="utf-8")
    assert main(["view", str(tmp_path / "bad.json")]) == 2
    assert "not JSON" in capsys.readouterr().err
    broken = dict(doc, scenario_doc={"version": 1, "name": "x"}, scenario="nope")
    with pytest.raises(PlanViewError, match="--scenario"):
        plan_page(broken)
    assert main(["view", str(write_json(broken, tmp_path / "b2.json")), "--scenario", "paper", "-q"]) == 0


def test_report_of_an_empty_folder_is_an_error(tmp_path, capsys):
    with pytest.raises(ReportError, match="pcaoa reproduce"):
        report_page(tmp_path)
    assert main(["report", str(tmp_path / "missing")]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_smallest_plotly_bundle_that_draws_the_page(monkeypatch, tmp_path):
    from plotly.offline import get_plotlyjs

    from pcaoa.viz import html as H

    full = get_plotlyjs()
    gl3d, js = plotly_bundle({"scatter", "surface", "scatter3d"})
    assert gl3d.startswith("plotly-gl3d.min.js") and 1_000_000 < len(js) < len(full) / 2
    assert plotly_bundle({"scatter", "bar"})[1] == full  # a bar chart needs the full bundle
    assert plotly_bundle({"scatter"}, full=True)[1] == full
    go = pytest.importorskip("plotly.graph_objects")
    from pcaoa.viz.html import Section

    assert f"<script>{full}</script>" in page("b", [Section("", "", [("f", go.Figure(go.Bar(y=[1, 2])), "")])])
    assert f"<script>{js}</script>" in page("s", [Section("", "", [("f", go.Figure(go.Scatter(y=[1])), "")])])
    # a partial bundle of another major version than the plotly package's is not used
    (tmp_path / "plotly-gl3d.min.js").write_text("/**\n* plotly.js (gl3d - minified) v1.0.0\n*/", encoding="utf-8")
    monkeypatch.setattr(H, "_JS_DIR", tmp_path)
    assert plotly_bundle({"scatter"})[1] == full
    monkeypatch.setattr(H, "_JS_DIR", tmp_path / "missing")  # and without the folder: the full bundle
    assert plotly_bundle({"scatter"})[1] == full
