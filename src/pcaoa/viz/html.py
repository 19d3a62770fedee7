"""Self-contained HTML pages with interactive Plotly figures (``pip install pcaoa[plot]``).

Every page written here opens offline: one plotly.js bundle is inlined per page, figures
are embedded as JSON and drawn by an inline script in page order, and nothing refers to
another file or host. The bundle is the smallest that draws every trace of the page
(:func:`plotly_bundle`): the partial ``gl3d`` bundle shipped in ``pcaoa/viz/js`` (1.75 MB;
scatter, 3-D and surface traces, which is all a plan page uses) or else the full one of
the ``plotly`` Python package (4.8 MB). WebGL figures are rendered at the screen's pixel
ratio (Plotly's default is twice that, four times the pixels for software WebGL to fill).
Once every figure is drawn the page sets ``document.body.dataset.ready = "1"`` (the
browser tests and the open-time benchmark wait for it); ``window.pcaoaTimes`` holds when
the inline drawing script started (``script``: plotly.js is parsed by then), when each
figure (``figs[div id]``), the first and the last (``drawn``) were drawn, and when a frame
was painted after them (``all``, when the page is flagged ready), in ms since navigation.

The small Markdown renderer :func:`markdown_to_html` covers the subset the
experiment reports write (headings, paragraphs, lists, pipe tables, code spans,
bold, links and images) and marks verdict cells with CSS classes.
"""

from __future__ import annotations

import html
import json
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import MissingDependencyError

__all__ = ["Section", "plotly_modules", "plotly_bundle", "PARTIAL_BUNDLES", "trace_types", "figure_dict",
           "figure_json", "page", "markdown_to_html", "VERDICT_CLASSES", "rounded", "display_range", "verdict_class",
           "summary_table", "escape_cells"]

#: cell text (or its first word) → CSS class of the verdict colour
VERDICT_CLASSES: dict[str, str] = {
    "match": "v-good", "better": "v-good", "≈": "v-near", "worse": "v-bad", "?": "v-none",
    "+": "v-good", "=": "v-near", "−": "v-bad", "centre-biased": "v-bad", "not biased": "v-good",
    "feasible": "v-good", "infeasible": "v-bad", "INFEASIBLE": "v-bad", "proven": "v-good", "unproven": "v-near",
}

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0 auto;max-width:1300px;
padding:0 18px 40px;color:#1d2330;background:#fff}
h1{font-size:1.5em;margin:18px 0 6px}h2{font-size:1.25em;border-bottom:1px solid #dde;padding-bottom:3px;
margin-top:28px}h3,h4{font-size:1.05em}
table{border-collapse:collapse;margin:8px 0 14px;font-size:13px}
th,td{border:1px solid #d6d9e0;padding:3px 8px;text-align:right;white-space:nowrap}
th{background:#f1f3f7}td:first-child,th:first-child{text-align:left}
.summary td{text-align:left}.summary th{text-align:left;font-weight:600}
.v-good{background:#d9f2dc}.v-near{background:#fdf3c8}.v-bad{background:#f9d6d5}.v-none{background:#eee}
.fig{width:100%;height:560px}.fig.auto{height:auto}.fig.small{height:420px}.fig.tall{height:720px}
.note{color:#555;font-size:13px}code{background:#f3f3f6;padding:0 3px;border-radius:3px}
.tablewrap{overflow-x:auto}.grid2{display:grid;grid-template-columns:1fr 1fr;gap:12px}
.side{display:grid;grid-template-columns:minmax(280px,460px) minmax(0,1fr);gap:14px;align-items:start}
.side>div:first-child{overflow-x:auto}.summary td{white-space:normal}
@media (max-width:900px){.grid2,.side{grid-template-columns:1fr}}
"""


@dataclass
class Section:
    """One part of a page: a heading, HTML text, and figures drawn below it.

    Attributes
    ----------
    title
        Heading (``<h2>``); empty for none.
    body
        HTML placed under the heading (already escaped by the caller).
    figures
        ``(div_id, figure, css_class)`` triples; ``figure`` is a Plotly figure or its dict.
    anchor
        ``id`` of the section element.
    side
        Put ``body`` on the left and the figures on the right (on wide screens).
    """

    title: str
    body: str = ""
    figures: Sequence[tuple[str, Any, str]] = ()
    anchor: str = ""
    side: bool = False


def plotly_modules() -> tuple[Any, Any]:
    """``(plotly.graph_objects, plotly.subplots)``, or a :class:`MissingDependencyError`."""
    try:
        import plotly.graph_objects as go
        import plotly.subplots as sp
    except ImportError:
        raise MissingDependencyError("interactive HTML pages need plotly: pip install pcaoa[plot]") from None
    return go, sp


#: partial plotly.js bundles in ``pcaoa/viz/js`` (npm's ``plotly.js-*-dist-min``, unmodified): file → trace types
PARTIAL_BUNDLES: dict[str, frozenset[str]] = {
    "plotly-gl3d.min.js": frozenset({"scatter", "scatter3d", "surface", "mesh3d", "cone", "streamtube", "isosurface",
                                     "volume"}),
}
_JS_DIR = Path(__file__).with_name("js")
_VERSION = re.compile(r"plotly\.js[^\n]*?v(\d+)\.(\d+)\.(\d+)")


def _full_plotly_js() -> tuple[str, str]:
    try:
        from plotly.offline import get_plotlyjs, get_plotlyjs_version
    except ImportError:
        raise MissingDependencyError("interactive HTML pages need plotly: pip install pcaoa[plot]") from None
    return f"plotly.min.js {get_plotlyjs_version()} (plotly package)", get_plotlyjs()


def plotly_bundle(types: Iterable[str], *, full: bool = False) -> tuple[str, str]:
    """``(name, JavaScript)`` of the smallest plotly.js bundle that draws every trace type given.

    A partial bundle of :data:`PARTIAL_BUNDLES` is used when it holds every type and has
    the major version of the full bundle the installed ``plotly`` package ships (the
    figures are that package's JSON); otherwise, or with ``full``, the full bundle.

    Parameters
    ----------
    types
        Plotly trace types (``"scatter"``, ``"surface"``, …) the page draws.
    full
        Always the full bundle.
    """
    name, js = _full_plotly_js()
    if full:
        return name, js
    want = set(types)
    m = _VERSION.search(js[:400])
    for fname, types in PARTIAL_BUNDLES.items():
        p = _JS_DIR / fname
        if not want <= types or not p.is_file():
            continue
        text = p.read_text(encoding="utf-8")
        v = _VERSION.search(text[:400])
        if m is not None and v is not None and v.group(1) == m.group(1):
            return f"{fname} {'.'.join(v.groups())} (pcaoa/viz/js)", text
    return name, js


def trace_types(fig: Mapping[str, Any]) -> set[str]:
    """Trace types of a figure dict, its animation frames included (a trace without ``type`` is a scatter)."""
    traces = list(fig.get("data") or [])
    for fr in fig.get("frames") or []:
        traces += list(fr.get("data") or [])
    return {str(t.get("type", "scatter")) for t in traces}


def rounded(a: Any, decimals: int = 4) -> list[Any]:
    """A numeric array as nested lists rounded to ``decimals`` (NaN/inf become ``None``), for small JSON."""
    arr = np.round(np.asarray(a, dtype=float), decimals)
    out = arr.astype(object)
    out[~np.isfinite(arr)] = None
    return out.tolist()


def figure_dict(fig: Any) -> dict[str, Any]:
    """A Plotly figure as its dict (a dict is returned as it is)."""
    return fig.to_plotly_json() if hasattr(fig, "to_plotly_json") else dict(fig)


def figure_json(fig: Any) -> str:
    """A figure (or its dict) as compact JSON safe to place inside ``<script>``."""
    d = figure_dict(fig)
    text = json.dumps(d, separators=(",", ":"), default=_json_default, allow_nan=False)
    return text.replace("</", "<\\/")


def _json_default(o: Any) -> Any:
    if isinstance(o, np.ndarray):
        return rounded(o, 6)
    if isinstance(o, np.generic):
        v = o.item()
        return None if isinstance(v, float) and not np.isfinite(v) else v
    raise TypeError(f"cannot write {type(o).__name__} as JSON")


def display_range(values: Sequence[Any], head: float = 0.02, headroom: float = 1.6) -> tuple[float, float] | None:
    """A y range that shows what a run converged to rather than its first, far worse values.

    Each curve's values after its first ``head`` fraction of records (at least one
    record is skipped) set the range; the range's top is their largest value times
    ``headroom``. Values above it are off scale (callers mark them). Returns ``None``
    when nothing would be cut off or no value is finite.

    Parameters
    ----------
    values
        One array of (best-so-far) values per curve.
    head
        Fraction of the records treated as the start of the run.
    headroom
        Factor above the largest later value.
    """
    lows, tails, tops = [], [], []
    for v in values:
        y = np.asarray(v, dtype=float)
        y = y[np.isfinite(y)]
        if y.size == 0:
            continue
        k = min(y.size - 1, max(1, int(np.ceil(head * y.size))))
        lows.append(y.min())
        tails.append(y[k:].max())
        tops.append(y.max())
    if not tails:
        return None
    lo, top, cut = float(min(lows)), float(max(tops)), float(max(tails))
    span = cut - lo
    hi = lo + span * headroom if lo <= 0 else max(cut * headroom, lo + span * headroom)
    if hi >= top:
        return None
    return lo, hi


# ------------------------------------------------------------------ page
def page(title: str, sections: Sequence[Section], *, subtitle: str = "", full_bundle: bool = False) -> str:
    """A whole HTML document: inline plotly.js once, then each section with its figures.

    Parameters
    ----------
    title
        Page title and ``<h1>``.
    sections
        The parts, in order.
    subtitle
        HTML shown under the title.
    full_bundle
        Inline the full plotly.js even where a partial bundle draws every figure (see :func:`plotly_bundle`).
    """
    figs = [(div_id, figure_dict(fig)) for sec in sections for div_id, fig, _ in sec.figures]
    bundle, js = plotly_bundle(set().union(*(trace_types(d) for _, d in figs)), full=full_bundle)
    parts = ["<!DOCTYPE html>", "<html lang=\"en\"><head><meta charset=\"utf-8\">",
             "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">",
             f"<meta name=\"generator\" content=\"pcaoa; {html.escape(bundle)}\">",
             f"<title>{html.escape(title)}</title><style>{_CSS}</style>",
             f"<script>{js}</script></head><body>", f"<h1>{html.escape(title)}</h1>"]
    if subtitle:
        parts.append(f"<p class=\"note\">{subtitle}</p>")
    for sec in sections:
        anchor = f" id=\"{html.escape(sec.anchor)}\"" if sec.anchor else ""
        parts.append(f"<section{anchor}>")
        if sec.title:
            parts.append(f"<h2>{html.escape(sec.title)}</h2>")
        if sec.side:
            parts.append("<div class=\"side\"><div>")
        if sec.body:
            parts.append(sec.body)
        if sec.side:
            parts.append("</div><div>")
        for div_id, _, css in sec.figures:
            parts.append(f"<div id=\"{html.escape(div_id)}\" class=\"fig {html.escape(css)}\"></div>")
        parts.append("</div></div></section>" if sec.side else "</section>")
    calls = [f"[{json.dumps(div_id)},{figure_json(d)}]" for div_id, d in figs]
    # draw every figure in page order at once (none waits to be scrolled into view), note when each was drawn
    # (ms since navigation), then wait for a frame to be painted (WebGL renders the 3-D views then: software
    # WebGL spends most of its time there) before the page is flagged ready; errors go to the console.
    # Yielding to the browser between figures (to paint the first view sooner) made the whole page slower.
    parts.append("<script>(function(){var figs=[" + ",".join(calls) + "];"
                 "var cfg={responsive:true,displaylogo:false,showLink:false,"
                 "plotGlPixelRatio:Math.max(1,Math.min(2,window.devicePixelRatio||1))};"
                 "var T=window.pcaoaTimes={script:performance.now(),figs:{}};"
                 "figs.reduce(function(p,f,i){return p.then(function(){var d=f[1];"
                 "return Plotly.newPlot(f[0],d.data,d.layout||{},cfg).then(function(gd){"
                 "T.figs[f[0]]=performance.now();if(i===0){T.first=T.figs[f[0]];}"
                 "if(d.frames&&d.frames.length){return Plotly.addFrames(gd,d.frames);}});});},Promise.resolve())"
                 ".then(function(){T.drawn=performance.now();return new Promise(function(r){"
                 "requestAnimationFrame(function(){setTimeout(r,0);});});})"
                 ".then(function(){T.all=performance.now();document.body.dataset.ready='1';},"
                 "function(e){console.error('pcaoa: a figure failed: '+e);document.body.dataset.ready='error';});"
                 "})();</script>")
    parts.append("</body></html>")
    return "\n".join(parts)


# -------------------------------------------------------------- markdown
_INLINE_CODE = re.compile(r"`([^`]+)`")
_BOLD = re.compile(r"\*\*([^*]+)\*\*")
_EM = re.compile(r"(?<![\w*])_([^_]+)_(?![\w*])")
_IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)\s]+)\)")
_LINK = re.compile(r"\[([^\]]+)\]\(([^)\s]+)\)")


def _inline(text: str) -> str:
    codes: list[str] = []

    def keep(m: re.Match[str]) -> str:
        codes.append(f"<code>{html.escape(m.group(1))}</code>")
        return f"\x00{len(codes) - 1}\x00"

    t = _INLINE_CODE.sub(keep, text)
    t = html.escape(t, quote=False)
    # pictures are linked, not loaded: the page must not fetch anything
    t = _IMAGE.sub(lambda m: f"<a href=\"{html.escape(m.group(2))}\">[figure: {m.group(1) or m.group(2)}]</a>", t)
    t = _LINK.sub(lambda m: f"<a href=\"{html.escape(m.group(2))}\">{m.group(1)}</a>", t)
    t = _BOLD.sub(r"<strong>\1</strong>", t)
    t = _EM.sub(r"<em>\1</em>", t)
    return re.sub("\x00(\\d+)\x00", lambda m: codes[int(m.group(1))], t)


def verdict_class(cell: str) -> str:
    """CSS class for a table cell whose text is (or starts with) a verdict, else ``""``."""
    t = cell.strip()
    if t in VERDICT_CLASSES:
        return VERDICT_CLASSES[t]
    first = t.split(" ", 1)[0]
    return VERDICT_CLASSES.get(first, "") if first in ("+", "=", "−") else ""


def _split_row(line: str) -> list[str]:
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|"):
        s = s[:-1]
    return [c.strip() for c in s.split("|")]


def _table(lines: list[str]) -> str:
    head = _split_row(lines[0])
    aligns = ["left" if a.strip().startswith(":") and not a.strip().endswith(":") else "right"
              for a in _split_row(lines[1])] if len(lines) > 1 else []
    out = ["<div class=\"tablewrap\"><table><thead><tr>"
           + "".join(f"<th>{_inline(h)}</th>" for h in head) + "</tr></thead><tbody>"]
    for line in lines[2:]:
        cells = _split_row(line)
        tds = []
        for i, c in enumerate(cells):
            cls = verdict_class(c)
            style = " style=\"text-align:left\"" if i < len(aligns) and aligns[i] == "left" and i else ""
            tds.append(f"<td{f' class={chr(34)}{cls}{chr(34)}' if cls else ''}{style}>{_inline(c)}</td>")
        out.append("<tr>" + "".join(tds) + "</tr>")
    out.append("</tbody></table></div>")
    return "".join(out)


def markdown_to_html(text: str, *, heading_offset: int = 1) -> str:
    """Render the Markdown the experiment reports write as HTML.

    Parameters
    ----------
    text
        Markdown: ``#`` headings, paragraphs, ``-`` lists, pipe tables, fenced code,
        inline code, ``**bold**``, ``_emphasis_``, links and images (images become
        links, so the page loads nothing).
    heading_offset
        Added to every heading level (a report's ``#`` becomes ``<h2>``).
    """
    lines = text.splitlines()
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        s = line.strip()
        if not s:
            i += 1
            continue
        if s.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].strip().startswith("```"):
                j += 1
            out.append("<pre><code>" + html.escape("\n".join(lines[i + 1:j])) + "</code></pre>")
            i = j + 1
            continue
        m = re.match(r"(#{1,6})\s+(.*)", s)
        if m:
            level = min(6, len(m.group(1)) + heading_offset)
            out.append(f"<h{level}>{_inline(m.group(2))}</h{level}>")
            i += 1
            continue
        if s.startswith("|"):
            j = i
            while j < len(lines) and lines[j].strip().startswith("|"):
                j += 1
            out.append(_table(lines[i:j]))
            i = j
            continue
        if re.match(r"[-*]\s+", s):
            items = []
            while i < len(lines) and re.match(r"\s*[-*]\s+", lines[i]):
                item = re.sub(r"^\s*[-*]\s+", "", lines[i])
                i += 1
                while i < len(lines) and lines[i].startswith("  ") and lines[i].strip() \
                        and not re.match(r"\s*[-*]\s+", lines[i]):
                    item += " " + lines[i].strip()
                    i += 1
                items.append(f"<li>{_inline(item)}</li>")
            out.append("<ul>" + "".join(items) + "</ul>")
            continue
        para = [s]
        i += 1
        while i < len(lines) and lines[i].strip() and not re.match(r"(#{1,6}\s|\||```|[-*]\s)", lines[i].strip()):
            para.append(lines[i].strip())
            i += 1
        out.append("<p>" + _inline(" ".join(para)) + "</p>")
    return "\n".join(out)


def summary_table(rows: Sequence[tuple[str, str, str]], *, table_id: str = "summary") -> str:
    """A two-column key/value table; each row is ``(key id, label, HTML value)``.

    The value cell gets ``id="{table_id}-{key}"`` so tests and scripts can find it.
    """
    body = "".join(f"<tr><th>{html.escape(label)}</th><td id=\"{table_id}-{html.escape(key)}\">{value}</td></tr>"
                   for key, label, value in rows)
    return f"<table class=\"summary\" id=\"{table_id}\">{body}</table>"


def escape_cells(rows: Sequence[Sequence[Any]], header: Sequence[str], *, table_id: str = "",
                 classes: Mapping[tuple[int, int], str] | None = None) -> str:
    """An HTML table of plain values (escaped), with optional per-cell CSS classes."""
    tid = f" id=\"{html.escape(table_id)}\"" if table_id else ""
    out = [f"<div class=\"tablewrap\"><table{tid}><thead><tr>"
           + "".join(f"<th>{html.escape(str(h))}</th>" for h in header) + "</tr></thead><tbody>"]
    for i, r in enumerate(rows):
        tds = []
        for j, c in enumerate(r):
            cls = (classes or {}).get((i, j), "")
            tds.append(f"<td{f' class={chr(34)}{cls}{chr(34)}' if cls else ''}>{html.escape(str(c))}</td>")
        out.append("<tr>" + "".join(tds) + "</tr>")
    out.append("</tbody></table></div>")
    return "".join(out)
