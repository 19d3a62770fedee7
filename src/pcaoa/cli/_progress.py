"""A progress line on a terminal for long steps that report no progress of their own."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

__all__ = ["ticker"]


@contextmanager
def ticker(label: str, *, quiet: bool = False, stream: TextIO | None = None, every: float = 0.5) -> Iterator[None]:
    """Show ``label ... N s`` (elapsed time) on ``stream`` while the block runs.

    Only on a terminal (``stream.isatty()``) and not ``quiet``; the line is erased
    when the block ends, so logs and pipes see nothing.
    """
    out = stream if stream is not None else sys.stderr
    if quiet or not getattr(out, "isatty", lambda: False)():
        yield
        return
    stop = threading.Event()
    t0 = time.monotonic()

    def tick() -> None:
        while not stop.wait(every):
            out.write(f"\r{label} ... {time.monotonic() - t0:.0f} s ")
            out.flush()

    thread = threading.Thread(target=tick, daemon=True)
    out.write(f"{label} ...")
    out.flush()
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
        out.write("\r\033[K")
        out.flush()
