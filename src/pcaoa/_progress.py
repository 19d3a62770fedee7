"""Progress of long work, reported by the library and shown by whoever listens (the CLI's ticker).

The library calls :func:`report` with a short stage name (``"corridor: proof"``) at the start of
each long stage; that is all it knows about progress. Nothing is printed unless a listener is
installed with :func:`listening` (the CLI's :func:`pcaoa.cli._progress.ticker` does), so a
library user sees nothing and pays one context-variable lookup per stage.

Examples
--------
>>> seen = []
>>> with listening(seen.append):
...     report("fit")
>>> seen
['fit']
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar

__all__ = ["report", "listening"]

_LISTENER: ContextVar[Callable[[str], None] | None] = ContextVar("pcaoa_progress", default=None)


def report(stage: str) -> None:
    """Tell the current listener (if any) that the work is now at ``stage``."""
    fn = _LISTENER.get()
    if fn is not None:
        fn(stage)


@contextmanager
def listening(fn: Callable[[str], None]) -> Iterator[None]:
    """Send every :func:`report` made inside the block (in this thread or context) to ``fn``."""
    token = _LISTENER.set(fn)
    try:
        yield
    finally:
        _LISTENER.reset(token)
