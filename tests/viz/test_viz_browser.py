"""plan.html and report.html in a real browser: headless Chromium, file:// URL, networking off.

Skips only when no Chromium is installed (``apt-get install chromium``); under CI
(``CI`` set) a missing browser fails instead, since ``.ci/run`` installs it.
"""

from __future__ import annotations

import io
import os

import numpy as np
import pytest
from _viz_support import fleet_doc, quick_plan_doc, wind_doc, write_json

from pcaoa.viz.browser import Browser, find_chromium
from pcaoa.viz.fleet_html import FRAMES, positions_at
from pcaoa.viz.plan_page import write_plan_html
from pcaoa.viz.report_html import write_report_html

pytest.importorskip("plotly")
if find_chromium() is None:
    if os.environ.get("CI"):
        pytest.fail("CI must run the browser tests: .ci/run installs Debian's chromium", pytrace=False)
    pytest.skip("no Chromium on this machine (apt-get install chromium); the browser tests need it",
                allow_module_level=True)
if not os.environ.get("CI"):
    pytest.importorskip("playwright", reason="the browser tests drive Chromium with playwright (pcaoa[test])")


@pytest.fixture(scope="module")
def browser():
    with Browser(viewport=(1000, 760)) as b:
        yield b


@pytest.fixture(scope="module")
def doc():
    return quick_plan_doc()


def _not_blank(png: bytes) -> tuple[float, int]:
    """Share of non-white pixels and number of distinct colours of a screenshot."""
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).reshape(-1, 3)
    return float(np.mean(np.any(img < 245, axis=1))), len(np.unique(img[::7], axis=0))


def _clean(visit):
    assert visit.errors == [], visit.errors
    assert visit.blocked == [] and all(u.startswith("file:") for u in visit.requests), visit.requests
    assert len(visit.requests) == 1  # the page itself, nothing else: everything is inline


def test_plan_html_in_chromium(browser, doc, tmp_path):
    pj = write_json(doc, tmp_path / "plan.json")
    v = browser.open(write_plan_html(pj))
    _clean(v)
    got = v.page.evaluate("""() => { const gd = document.getElementById('fig3d');
        const s = gd.data.find(t => t.type === 'surface' && t.name === 'terrain');
        const p = gd.data.find(t => t.type === 'scatter3d' && t.meta === 'pcaoa');
        return {zs: [s.z.length, s.z[0].length], x0: s.x[0], x1: s.x[s.x.length - 1], px: p.x, py: p.y, pz: p.z,
                gl: !!(gd._fullLayout.scene && gd._fullLayout.scene._scene),
                figs: ['fig3d', 'figtop', 'figprofile', 'figconv']
                    .map(i => !!document.getElementById(i)._fullData)}; }""")
    assert got["gl"] and all(got["figs"])
    assert got["zs"][0] > 50 and got["zs"][1] > 50 and (got["x0"], got["x1"]) == (0.0, 100.0)
    assert np.allclose(np.column_stack([got["px"], got["py"], got["pz"]]), doc["path"], atol=1e-6)
    assert f"{doc['length']:.3f}" in v.page.inner_text("#summary-length")
    share, colours = _not_blank(v.page.locator("#fig3d").screenshot())
    assert share > 0.2 and colours > 100, (share, colours)
    # the partial plotly.js, WebGL at the screen's pixel ratio, the top view's terrain picture drawn, every figure timed
    more = v.page.evaluate("""() => { const gd = document.getElementById('fig3d');
        const img = document.querySelector('#figtop .layer-below image, #figtop image');
        return {gen: document.querySelector('meta[name=generator]').content, ratio: gd._context.plotGlPixelRatio,
                dpr: window.devicePixelRatio, href: img ? img.getAttribute('href') : null,
                times: Object.keys(window.pcaoaTimes.figs), t: window.pcaoaTimes}; }""")
    assert "plotly-gl3d.min.js" in more["gen"] and more["ratio"] == more["dpr"] == 1
    assert more["href"].startswith("data:image/png;base64,")
    assert more["times"] == ["fig3d", "figtop", "figprofile", "figconv"]
    t = more["t"]  # ready only after every figure was drawn and a frame painted
    assert t["script"] <= t["first"] <= t["figs"]["figconv"] <= t["drawn"] <= t["all"]
    assert v.first_s * 1000 == pytest.approx(t["first"]) and v.all_s * 1000 == pytest.approx(t["all"])
    share, colours = _not_blank(v.page.locator("#figtop").screenshot())
    assert share > 0.5 and colours > 100, (share, colours)


def test_fleet_slider_moves_the_vehicles(browser, doc, tmp_path):
    fd = fleet_doc(doc)
    v = browser.open(write_plan_html(write_json(fd, tmp_path / "plan.json")))
    _clean(v)
    trajs = {f["id"]: np.asarray(f["trajectory"]) for f in fd["fleet"]}
    times = np.linspace(min(t[0, 0] for t in trajs.values()), max(t[-1, 0] for t in trajs.values()), FRAMES)
    read = """() => { const gd = document.getElementById('fig3d'); const t = gd.data[gd.layout.meta.vehicles_trace];
        return {x: t.x, y: t.y, z: t.z, active: gd._fullLayout.sliders[0].active}; }"""
    before = v.page.evaluate(read)
    assert np.allclose(np.column_stack([before["x"], before["y"], before["z"]]), positions_at(trajs, times[0])[0],
                       atol=1e-3)
    v.page.locator("#fig3d .slider-rail-rect").scroll_into_view_if_needed()
    rail = v.page.locator("#fig3d .slider-rail-rect").bounding_box()
    # click the slider half way along, as a person would
    v.page.mouse.click(rail["x"] + 0.5 * rail["width"], rail["y"] + rail["height"] / 2)
    v.page.wait_for_function(f"document.getElementById('fig3d')._fullLayout.sliders[0].active >= {FRAMES // 3}",
                             timeout=20_000)
    for _ in range(50):  # the slider's index moves first; the frame's data follows when its transition ends
        now = v.page.evaluate(read)
        want = positions_at(trajs, float(times[now["active"]]))[0]
        if np.allclose(np.column_stack([now["x"], now["y"], now["z"]]), want, atol=1e-3):
            break
        v.page.wait_for_timeout(100)
    assert abs(now["active"] - FRAMES // 2) <= 2
    assert np.allclose(np.column_stack([now["x"], now["y"], now["z"]]), want, atol=1e-3)
    assert not np.allclose(np.column_stack([now["x"], now["y"]]), np.column_stack([before["x"], before["y"]]))
    assert "w2" in v.page.inner_text("#vehicles") and "2.500" in v.page.inner_text("#summary-separation")
    _clean(v)


def test_report_html_of_a_reduced_table3(browser, tmp_path, monkeypatch):
    from pcaoa.experiments import reproduce as rep

    monkeypatch.setattr(rep, "_figures", lambda *a, **k: [])  # the PNGs take most of the time; the page skips them
    rep.reproduce("table3", tmp_path, runs=2, iterations=10, variant="paper", workers=1, quiet=True)
    v = browser.open(write_report_html(tmp_path))
    _clean(v)
    got = v.page.evaluate("""() => { const gd = document.getElementById('conv-none');
        return {n: gd.data.length, names: [...new Set(gd.data.map(t => t.name))],
                titles: gd.layout.annotations.map(a => a.text),
                verdicts: document.querySelectorAll('#md-table3 td.v-good, #md-table3 td.v-bad, #md-table3 td.v-near')
                    .length}; }""")
    assert got["names"] == ["aoa", "caoa", "pcaoa"] and got["n"] == 13 * 3
    assert [f"F{i}" for i in range(1, 14)] == got["titles"][:13]
    assert got["verdicts"] >= 13  # one verdict per function and algorithm beside the paper's
    assert "The paper's numbers beside ours" in v.page.inner_text("#md-table3")
    share, colours = _not_blank(v.page.locator("#conv-none").screenshot())
    assert share > 0.1 and colours > 20, (share, colours)


def test_wind_and_energy_render_without_errors(browser, tmp_path):
    """A plan in the wind with a battery: the wind arrows and the energy axis draw, with no errors (SPEC 9.12)."""
    doc = wind_doc(100.0)
    f = doc["flight"]
    doc = wind_doc((0.5 * f["energy_out_wh"] + f["energy_back_wh"]) / 0.8)  # a point of no return half way
    v = browser.open(write_plan_html(write_json(doc, tmp_path / "plan.json")))
    assert v.errors == [], v.errors
    assert len(v.requests) == 1 and v.blocked == []  # the page itself, nothing fetched
    got = v.page.evaluate("""() => { const top = document.getElementById('figtop');
        const prof = document.getElementById('figprofile');
        const wind = top._fullData.find(t => t.meta && t.meta.wind);
        const metas = prof._fullData.filter(t => t.yaxis === 'y3').map(t => t.meta);
        const y3 = prof._fullLayout.yaxis3;
        return {wind: !!wind, visible: wind && wind.visible, metas: metas, side: y3 && y3.side,
                range: y3 && y3.range, lines: document.querySelectorAll('#figprofile .scatterlayer .trace').length,
                arrows: document.querySelectorAll('#figtop .scatterlayer .trace path.js-line').length}; }""")
    assert got["wind"] and got["visible"] is True
    assert got["metas"] == ["energy", "budget", "back", "pnr"]
    assert got["side"] == "right" and got["range"][0] == 0.0 and got["range"][1] >= doc["flight"]["budget_wh"]
    assert got["lines"] >= 8 and got["arrows"] >= 1
