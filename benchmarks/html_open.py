"""Size of the default plan's ``plan.html`` and its time to open in headless Chromium (issue 16).

Usage::

    PYTHONPATH=src python benchmarks/html_open.py                # 7 opens, prints a JSON summary
    PYTHONPATH=src python benchmarks/html_open.py --opens 11 --screenshot docs/img/plan_html.png

The default plan is the one ``pcaoa plan`` with no arguments writes (the README's
first command: paper preset, the default planner, seed 1); ``pcaoa plan -a pcaoa`` (an
optimizer: its page has the same four figures) is measured beside it, and so is the
default plan's page with the full plotly.js inlined instead of the partial bundle
(what the partial bundle saves). Each open is a fresh tab in one headless Chromium
(Debian's, offline, the flags of :data:`pcaoa.viz.browser.CHROMIUM_FLAGS`), the pages
interleaved: the time runs from the navigation call until every figure is drawn
(``document.body.dataset.ready``) and the page has loaded. Every figure is drawn when
the page opens (none is deferred until scrolled into view). The peers measured in the
same run are pages holding only the inlined plotly.js (partial and full bundle) and one
empty 2-D plot: the library's own start-up. The page's own clock gives when plotly.js
was parsed (``script``), each figure drawn (by its div id; the first, ``fig3d``, is beside
the summary), all of them (``drawn``) and the frame painted after them (``painted``: the
3-D view is rendered then, by software WebGL). Results go to ``benchmarks/results/html_open.json``
with the machine's load average and ``uptime`` before and after.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _uptime() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def _bundle(page_path: Path) -> tuple[str, int]:
    """The plotly.js bundle a page inlines (its generator meta) and its size in characters."""
    text = page_path.read_text(encoding="utf-8")
    name = re.search(r'<meta name="generator" content="pcaoa; ([^"]*)">', text)
    head = text.split("</head>", 1)[0]
    return (name.group(1) if name else "?"), len(head.rsplit("<script>", 1)[-1].removesuffix("</script>"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--opens", type=int, default=7, help="opens of each page (median reported)")
    ap.add_argument("--screenshot", default=None, help="also save a screenshot of the top of plan.html here")
    args = ap.parse_args()

    from pcaoa.cli import main as cli
    from pcaoa.viz.browser import Browser
    from pcaoa.viz.html import Section, page, plotly_modules
    from pcaoa.viz.plan_html import load_plan_doc, plan_page, write_plan_html

    tmp = Path(tempfile.mkdtemp(prefix="pcaoa-html-"))
    t0 = time.perf_counter()
    if cli(["plan", "--out", str(tmp / "default"), "-q"]) != 0:  # exactly the README's first command
        raise SystemExit("pcaoa plan failed")
    t_plan = time.perf_counter() - t0
    html_path = tmp / "default" / "plan.html"
    doc = load_plan_doc(tmp / "default" / "plan.json")
    t0 = time.perf_counter()
    write_plan_html(doc, html_path)
    t_write = time.perf_counter() - t0
    if cli(["plan", "-a", "pcaoa", "--out", str(tmp / "pcaoa"), "-q"]) != 0:  # an optimizer: with convergence
        raise SystemExit("pcaoa plan -a pcaoa failed")
    pcaoa_path = tmp / "pcaoa" / "plan.html"
    full_path = tmp / "default" / "plan_full_bundle.html"
    full_path.write_text(plan_page(doc, full_bundle=True), encoding="utf-8")
    go, _ = plotly_modules()
    peer, peer_full = tmp / "plotly_only.html", tmp / "plotly_full_only.html"
    empty = [Section("", "", [("empty", go.Figure(), "small")])]
    peer.write_text(page("plotly only", empty), encoding="utf-8")
    peer_full.write_text(page("plotly only", empty, full_bundle=True), encoding="utf-8")
    load0, up0 = os.getloadavg(), _uptime()
    pages = (("plan.html", html_path), ("pcaoa_plan.html", pcaoa_path), ("plan_full_bundle.html", full_path),
             ("plotly_only.html", peer), ("plotly_full_only.html", peer_full))
    times: dict[str, list[float]] = {name: [] for name, _ in pages}
    clock: dict[str, list[dict[str, float]]] = {name: [] for name, _ in pages}
    with Browser(viewport=(1280, 900)) as b:
        for _ in range(args.opens):
            for name, p in pages:
                v = b.open(p)
                if v.errors or v.blocked:
                    raise SystemExit(f"{name}: console errors {v.errors} or network requests {v.blocked}")
                times[name].append(v.seconds)
                t = v.page.evaluate("window.pcaoaTimes")
                clock[name].append({"script": t["script"] / 1000, **{k: x / 1000 for k, x in t["figs"].items()},
                                    "drawn": t["drawn"] / 1000, "painted": t["all"] / 1000})
                if args.screenshot and name == "plan.html" and len(times[name]) == 1:
                    out = Path(args.screenshot)
                    out.parent.mkdir(parents=True, exist_ok=True)
                    v.page.screenshot(path=str(out), clip={"x": 0, "y": 0, "width": 1280, "height": 1180},
                                      full_page=True)
                v.page.close()
    res: dict[str, object] = {
        "plan_html_bytes": html_path.stat().st_size, "pcaoa_plan_html_bytes": pcaoa_path.stat().st_size,
        "plan_full_bundle_html_bytes": full_path.stat().st_size,
        "plotly_bundle": _bundle(html_path)[0], "plotly_js_bytes": _bundle(html_path)[1],
        "plotly_full_bundle": _bundle(full_path)[0], "plotly_full_js_bytes": _bundle(full_path)[1],
        "algorithm": doc["algorithm"], "plan_length": doc["length"], "cli_plan_s": round(t_plan, 2),
        "write_html_s": round(t_write, 3), "opens": args.opens, "lazy_figures": False,
    }
    for name, _ in pages:
        key = name.removesuffix(".html")
        res[f"{key}_open_s_median"] = round(statistics.median(times[name]), 3)
        res[f"{key}_open_s_all"] = [round(t, 3) for t in times[name]]
        marks = list(clock[name][0])
        res[f"{key}_clock_s_median"] = {k: round(statistics.median(c[k] for c in clock[name]), 3) for k in marks}
    res.update({
        "loadavg_before": [round(x, 2) for x in load0], "loadavg_after": [round(x, 2) for x in os.getloadavg()],
        "uptime_before": up0, "uptime_after": _uptime(), "chromium": b.executable,
    })
    out = ROOT / "benchmarks" / "results" / "html_open.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(res, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
