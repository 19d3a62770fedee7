"""Open pcaoa's HTML pages in headless Chromium, offline (tests, benchmark, screenshots).

Drives Debian's ``chromium`` through Playwright (``pip install playwright``; its own
browser download is not used: :func:`find_chromium` locates the system browser,
``PCAOA_CHROMIUM`` overrides it). The browser gets a fresh profile folder, runs with
networking off (an offline context, every ``http(s)``/``ws`` request aborted and
recorded) and the flags in :data:`CHROMIUM_FLAGS`.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import MissingDependencyError

__all__ = ["CHROMIUM_FLAGS", "find_chromium", "Browser", "Visit"]

CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-default-apps", "--disable-extensions")


def find_chromium() -> str | None:
    """Path of a Chromium executable (``$PCAOA_CHROMIUM``, ``chromium``, ``chromium-browser``), or ``None``."""
    env = os.environ.get("PCAOA_CHROMIUM")
    if env and Path(env).is_file():
        return env
    for name in ("chromium", "chromium-browser"):
        p = shutil.which(name)
        if p:
            return p
    return None


@dataclass
class Visit:
    """A page opened by :meth:`Browser.open`.

    Attributes
    ----------
    page
        The Playwright page (still open until the browser closes).
    console
        ``(type, text)`` of every console message.
    errors
        Uncaught page errors and console messages of type ``error``.
    requests
        URL of every request the page made (the page's own ``file://`` URL included).
    blocked
        Requests to the network that were aborted.
    seconds
        From the navigation call until the page has loaded and every figure was drawn and painted
        (``document.body.dataset.ready``).
    first_s, all_s
        The page's own clock (since navigation start): first figure drawn; every figure drawn and a
        frame painted after them (see :mod:`pcaoa.viz.html`).
    """

    page: Any
    console: list[tuple[str, str]] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)
    blocked: list[str] = field(default_factory=list)
    seconds: float = float("nan")
    first_s: float = float("nan")
    all_s: float = float("nan")


class Browser:
    """Headless Chromium with a fresh profile and no network; a context manager.

    Parameters
    ----------
    executable
        Chromium to run (default :func:`find_chromium`).
    viewport
        Window size in pixels.
    """

    def __init__(self, executable: str | None = None, viewport: tuple[int, int] = (1280, 900)) -> None:
        self.executable = executable or find_chromium()
        if self.executable is None:
            raise MissingDependencyError("no Chromium found: apt-get install chromium (or set PCAOA_CHROMIUM)")
        self.viewport = viewport
        self._pw: Any = None
        self._ctx: Any = None
        self._profile: str | None = None

    def __enter__(self) -> Browser:
        try:
            from playwright.sync_api import sync_playwright
        except ImportError:
            raise MissingDependencyError("browser checks need playwright: pip install pcaoa[test]") from None
        self._profile = tempfile.mkdtemp(prefix="pcaoa-chromium-")
        self._pw = sync_playwright().start()
        try:
            self._ctx = self._pw.chromium.launch_persistent_context(
                self._profile, executable_path=self.executable, headless=True, args=list(CHROMIUM_FLAGS),
                offline=True, viewport={"width": self.viewport[0], "height": self.viewport[1]})
        except Exception:
            self._pw.stop()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        try:
            if self._ctx is not None:
                self._ctx.close()
        finally:
            if self._pw is not None:
                self._pw.stop()
            if self._profile:
                shutil.rmtree(self._profile, ignore_errors=True)

    def open(self, path: str | Path, *, timeout_s: float = 60.0) -> Visit:
        """Open a local HTML file from its ``file://`` URL and wait until every figure is drawn."""
        page = self._ctx.new_page()
        visit = Visit(page)

        def on_console(msg: Any) -> None:
            visit.console.append((msg.type, msg.text))
            if msg.type == "error":
                visit.errors.append(msg.text)

        def on_route(route: Any) -> None:
            visit.blocked.append(route.request.url)
            route.abort()

        page.on("console", on_console)
        page.on("pageerror", lambda e: visit.errors.append(f"page error: {e}"))
        page.on("request", lambda r: visit.requests.append(r.url))
        page.route("**/*", lambda route: route.continue_() if route.request.url.startswith("file:")
                   else on_route(route))
        url = Path(path).resolve().as_uri()
        t0 = time.perf_counter()
        page.goto(url, wait_until="load", timeout=timeout_s * 1000)
        page.wait_for_function("document.body && document.body.dataset.ready", timeout=timeout_s * 1000)
        visit.seconds = time.perf_counter() - t0
        state = page.evaluate("document.body.dataset.ready")
        times = page.evaluate("window.pcaoaTimes || {}")
        visit.first_s = float(times.get("first", float("nan"))) / 1000
        visit.all_s = float(times.get("all", float("nan"))) / 1000
        if state != "1":
            visit.errors.append(f"figures not drawn: ready={state!r}")
        return visit
