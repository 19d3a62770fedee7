"""Progress lines (issue 22): the library reports stages, the CLI's ticker shows them, off a terminal too."""

from __future__ import annotations

import io
import time

from pcaoa._progress import listening, report
from pcaoa.cli._progress import ticker


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_off_a_terminal_a_full_line_is_written_every_few_seconds_with_the_stage():
    out = io.StringIO()
    with ticker("planning corridor on 'x'", stream=out, log_every=0.05):
        report("corridor: proof")
        time.sleep(1.0)
    lines = out.getvalue().splitlines()
    assert lines, "no progress line"
    assert all(line.startswith("pcaoa: planning corridor on 'x'") and line.endswith(" s") for line in lines)
    assert "[corridor: proof]" in lines[-1]
    assert "\r" not in out.getvalue()  # a log gets whole lines, no carriage returns


def test_short_work_and_quiet_write_nothing():
    for kw in ({"log_every": 60.0}, {"quiet": True, "log_every": 0.01}):
        out = io.StringIO()
        with ticker("planning", stream=out, **kw):
            time.sleep(0.1)
        assert out.getvalue() == ""


def test_on_a_terminal_the_line_is_redrawn_and_erased():
    out = _Tty()
    with ticker("reference", stream=out, every=0.02):
        time.sleep(0.3)
    text = out.getvalue()
    assert text.startswith("reference ...") and "\r" in text and text.endswith("\r\033[K")


def test_report_without_a_listener_does_nothing_and_listeners_nest():
    report("nobody listens")  # no error, no output
    seen: list[str] = []
    with listening(seen.append):
        report("a")
        inner: list[str] = []
        with listening(inner.append):
            report("b")
        report("c")
    assert seen == ["a", "c"] and inner == ["b"]


def test_plan_reports_its_stages():
    from pcaoa.uav.planner import plan

    seen: list[str] = []
    with listening(seen.append):
        plan("paper", seed=1)
    assert seen[:1] == ["corridor: global search"] and "corridor: proof" in seen and seen[-1] == "proof"
