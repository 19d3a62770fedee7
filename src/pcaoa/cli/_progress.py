"""A progress line on stderr for long steps: on a terminal a line redrawn in place, elsewhere a line every few seconds.

API (for every command that runs long work, e.g. ``plan``, ``reference``, the fleets)::

    from ._progress import ticker

    with ticker("planning", quiet=args.quiet):
        result = plan(...)

While the block runs, the library's :func:`pcaoa._progress.report` calls name the current stage
(``corridor: proof``), shown in brackets after the label. On a terminal the line
``label [stage] ... N s`` is redrawn every ``every`` seconds and erased when the block ends; when
stderr is not a terminal (a log, a pipe, CI) one full line ``pcaoa: label [stage] ... N s`` is
written every ``log_every`` seconds, the first after ``log_every`` seconds (short work writes
nothing). ``quiet`` turns both off.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

from .._progress import listening

__all__ = ["ticker", "LOG_EVERY"]

#: seconds between two progress lines when stderr is not a terminal
LOG_EVERY = 5.0


@contextmanager
def ticker(label: str, *, quiet: bool = False, stream: TextIO | None = None, every: float = 0.5,
           log_every: float = LOG_EVERY) -> Iterator[None]:
    """Show ``label [stage] ... N s`` (elapsed time) on ``stream`` (default stderr) while the block runs.

    Parameters
    ----------
    label
        What runs (``"planning corridor on 'jacksboro'"``).
    quiet
        Show nothing.
    stream
        Where to write (default ``sys.stderr``).
    every
        Seconds between redraws on a terminal.
    log_every
        Seconds between lines when ``stream`` is not a terminal.
    """
    out = stream if stream is not None else sys.stderr
    if quiet:
        yield
        return
    tty = bool(getattr(out, "isatty", lambda: False)())
    stop = threading.Event()
    stage = [""]
    t0 = time.monotonic()

    def line() -> str:
        return f"{label}{f' [{stage[0]}]' if stage[0] else ''} ... {time.monotonic() - t0:.0f} s"

    def tick() -> None:
        while not stop.wait(every if tty else log_every):
            try:
                out.write(f"\r{line()} \033[K" if tty else f"pcaoa: {line()}\n")
                out.flush()
            except (OSError, ValueError):  # the stream went away: stop reporting, never fail the work
                return

    thread = threading.Thread(target=tick, daemon=True)
    if tty:
        out.write(f"{label} ...")
        out.flush()
    thread.start()
    try:
        with listening(lambda s: stage.__setitem__(0, s)):
            yield
    finally:
        stop.set()
        thread.join()
        if tty:
            out.write("\r\033[K")
            out.flush()
