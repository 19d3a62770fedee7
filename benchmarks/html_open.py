"""Size of the default plan's ``plan.html`` and its time to open in headless Chromium (issue 16).

Usage::

    PYTHONPATH=src python benchmarks/html_open.py                # 7 opens, prints a JSON summary
    PYTHONPATH=src python benchmarks/html_open.py --opens 11 --screenshot docs/img/plan_html.png

The default plan is ``pcaoa plan`` with no arguments (paper preset, PCAOA, seed 1,
500 iterations). Each open is a fresh tab in one headless Chromium (Debian's, offline,
the flags of :data:`pcaoa.viz.browser.CHROMIUM_FLAGS`): the time runs from navigation
to every figure drawn (``document.body.dataset.ready``). The peer measured in the same
run is a page holding only the inlined plotly.js and one empty 2-D plot: the part of
the time that is the library's own start-up. ``first_figure_s`` is the page's own
clock when the summary and the 3-D view (the first figure) were drawn. Results go to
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

    from pcaoa.uav.planner import plan
    from pcaoa.viz.browser import Browser
    from pcaoa.viz.html import Section, page, plotly_modules
    from pcaoa.viz.plan_html import write_plan_html

    tmp = Path(tempfile.mkdtemp(prefix="pcaoa-html-"))
    t0 = time.perf_counter()
    doc = plan("paper", "pcaoa", seed=1).to_dict()
    t_plan = time.perf_counter() - t0
    t0 = time.perf_counter()
    html_path = write_plan_html(doc, tmp / "plan.html")
    t_write = time.perf_counter() - t0
    go, _ = plotly_modules()
    peer = tmp / "plotly_only.html"
    peer.write_text(page("plotly only", [Section("", "", [("empty", go.Figure(), "small")])]), encoding="utf-8")
    load0 = os.getloadavg()
    times: dict[str, list[float]] = {"plan.html": [], "plotly_only.html": []}
    first: list[float] = []
    with Browser(viewport=(1280, 900)) as b:
        for _ in range(args.opens):
            for name, p in (("plan.html", html_path), ("plotly_only.html", peer)):
                v = b.open(p)
                if v.errors or v.blocked:
                    raise SystemExit(f"{name}: console errors {v.errors} or network requests {v.blocked}")
                times[name].append(v.seconds)
                if name == "plan.html":
                    first.append(v.first_s)
                if args.screenshot and name == "plan.html" and len(times[name]) == 1:
                    out = Path(args.screenshot)
                    out.parent.mkdir(parents=True, exist_ok=True)
                    v.page.screenshot(path=str(out), clip={"x": 0, "y": 0, "width": 1280, "height": 1180},
                                      full_page=True)
                v.page.close()
    res = {
        "plan_html_bytes": html_path.stat().st_size,
        "plotly_js_bytes": len(__import__("plotly.offline", fromlist=["get_plotlyjs"]).get_plotlyjs()),
        "plan_length": doc["length"], "plan_s": round(t_plan, 2), "write_html_s": round(t_write, 3),
        "opens": args.opens,
        "open_s_median": round(statistics.median(times["plan.html"]), 3),
        "open_s_all": [round(t, 3) for t in times["plan.html"]],
        "first_figure_s_median": round(statistics.median(first), 3),
        "first_figure_s_all": [round(t, 3) for t in first],
        "plotly_only_open_s_median": round(statistics.median(times["plotly_only.html"]), 3),
        "plotly_only_open_s_all": [round(t, 3) for t in times["plotly_only.html"]],
        "loadavg_before": [round(x, 2) for x in load0], "loadavg_after": [round(x, 2) for x in os.getloadavg()],
        "chromium": b.executable,
    }
    out = ROOT / "benchmarks" / "results" / "html_open.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(res, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
