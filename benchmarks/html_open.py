"""Size of the default plan's ``plan.html`` and its time to open in headless Chromium (issue 16).

Usage::

    PYTHONPATH=src python benchmarks/html_open.py                # 7 opens, prints a JSON summary
    PYTHONPATH=src python benchmarks/html_open.py --opens 11 --screenshot docs/img/plan_html.png

The default plan is the one ``pcaoa plan`` with no arguments writes (the README's
first command: paper preset, the default planner, seed 1); ``pcaoa plan -a pcaoa`` (an
optimizer, so the page also has a convergence curve) is measured beside it. Each open
is a fresh tab in one headless Chromium (Debian's, offline, the flags of
:data:`pcaoa.viz.browser.CHROMIUM_FLAGS`): the time runs from navigation to every
figure drawn (``document.body.dataset.ready``). The peer measured in the same run is a
page holding only the inlined plotly.js and one empty 2-D plot: the part of the time
that is the library's own start-up. ``first_figure_s`` is the page's own clock when
the summary and the 3-D view (the first figure) were drawn. Results go to
``benchmarks/results/html_open.json`` with the machine's load average.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--opens", type=int, default=7, help="opens of each page (median reported)")
    ap.add_argument("--screenshot", default=None, help="also save a screenshot of the top of plan.html here")
    args = ap.parse_args()

    from pcaoa.cli import main as cli
    from pcaoa.viz.browser import Browser
    from pcaoa.viz.html import Section, page, plotly_modules
    from pcaoa.viz.plan_html import load_plan_doc, write_plan_html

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
    go, _ = plotly_modules()
    peer = tmp / "plotly_only.html"
    peer.write_text(page("plotly only", [Section("", "", [("empty", go.Figure(), "small")])]), encoding="utf-8")
    load0 = os.getloadavg()
    pages = (("plan.html", html_path), ("pcaoa_plan.html", pcaoa_path), ("plotly_only.html", peer))
    times: dict[str, list[float]] = {name: [] for name, _ in pages}
    first: dict[str, list[float]] = {name: [] for name, _ in pages}
    with Browser(viewport=(1280, 900)) as b:
        for _ in range(args.opens):
            for name, p in pages:
                v = b.open(p)
                if v.errors or v.blocked:
                    raise SystemExit(f"{name}: console errors {v.errors} or network requests {v.blocked}")
                times[name].append(v.seconds)
                first[name].append(v.first_s)
                if args.screenshot and name == "plan.html" and len(times[name]) == 1:
                    out = Path(args.screenshot)
                    out.parent.mkdir(parents=True, exist_ok=True)
                    v.page.screenshot(path=str(out), clip={"x": 0, "y": 0, "width": 1280, "height": 1180},
                                      full_page=True)
                v.page.close()
    res: dict[str, object] = {
        "plan_html_bytes": html_path.stat().st_size, "pcaoa_plan_html_bytes": pcaoa_path.stat().st_size,
        "plotly_js_bytes": len(__import__("plotly.offline", fromlist=["get_plotlyjs"]).get_plotlyjs()),
        "algorithm": doc["algorithm"], "plan_length": doc["length"], "cli_plan_s": round(t_plan, 2),
        "write_html_s": round(t_write, 3), "opens": args.opens,
    }
    for name, _ in pages:
        key = name.removesuffix(".html")
        res[f"{key}_open_s_median"] = round(statistics.median(times[name]), 3)
        res[f"{key}_open_s_all"] = [round(t, 3) for t in times[name]]
        res[f"{key}_first_figure_s_median"] = round(statistics.median(first[name]), 3)
    res.update({
        "loadavg_before": [round(x, 2) for x in load0], "loadavg_after": [round(x, 2) for x in os.getloadavg()],
        "chromium": b.executable,
    })
    out = ROOT / "benchmarks" / "results" / "html_open.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(res, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
