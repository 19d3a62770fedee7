"""Plots (matplotlib and plotly, imported inside the plotting functions only: ``pip install pcaoa[plot]``).

* :mod:`pcaoa.viz.uav` — 3-D view, top view, altitude profile and convergence of UAV plans (PNG).
* :mod:`pcaoa.viz.convergence` — convergence panels of benchmark experiments (PNG).
* :mod:`pcaoa.viz.plan_page` — ``plan.html``: one offline interactive page of a plan, with the
  figures of :mod:`pcaoa.viz.plan_html` (:mod:`pcaoa.viz.fleet_html` adds fleets with a time slider).
* :mod:`pcaoa.viz.report_html` — ``report.html`` of a ``pcaoa reproduce`` / ``pcaoa bench`` folder.
* :mod:`pcaoa.viz.html` — the page builder and Markdown renderer both use (it inlines the partial
  plotly.js of ``pcaoa/viz/js`` where it suffices); :mod:`pcaoa.viz.terrain2d` draws the top
  view's terrain ahead of time;
  :mod:`pcaoa.viz.browser` opens the pages in headless Chromium (tests, benchmark).
"""
