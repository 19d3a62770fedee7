"""Executors of experiment grids: inline, a local process pool, or a Dask cluster (SPEC §8).

:func:`run_experiment` sends every run of a grid not yet stored to one of three
executors: inline (``workers=1``), a local process pool created once per
experiment, or an existing Dask cluster. Only the driving process writes to the
:class:`~pcaoa.experiments.store.ResultStore`, one committed row per finished run.
What a run computes is the ``execute`` function (default
:func:`~pcaoa.experiments.runner.execute_run`, a benchmark function minimised);
other experiment kinds (the UAV planner's Table 6) pass their own.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TextIO

import numpy as np

from ..errors import MissingDependencyError, ParameterError
from .runner import ExperimentError, ProblemFactory, RunExecutor, RunSpec, execute_run
from .store import ResultStore

__all__ = ["Progress", "BLAS_THREAD_VARS", "run_experiment", "default_workers"]


# -------------------------------------------------------------------- progress
class Progress:
    """Runs done / total with an ETA on one stderr line (silent when not a TTY)."""

    def __init__(self, total: int, *, done: int = 0, label: str = "runs", quiet: bool = False,
                 stream: TextIO | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = not quiet and bool(getattr(self.stream, "isatty", lambda: False)())
        self.total, self.done, self.label = int(total), int(done), label
        self._start_done = self.done
        self._t0 = time.perf_counter()
        self._last = 0.0

    def update(self, n: int = 1) -> None:
        self.done += n
        now = time.perf_counter()
        if self.enabled and (now - self._last > 0.2 or self.done >= self.total):
            self._last = now
            self.stream.write("\r" + self.line(now) + "\x1b[K")
            self.stream.flush()

    def line(self, now: float | None = None) -> str:
        now = time.perf_counter() if now is None else now
        el = now - self._t0
        new = self.done - self._start_done
        pct = 100.0 * self.done / self.total if self.total else 100.0
        eta = el / new * (self.total - self.done) if new > 0 else float("nan")
        return (f"{self.label}: {self.done}/{self.total} ({pct:5.1f}%)  elapsed {_hms(el)}"
                f"  ETA {_hms(eta) if np.isfinite(eta) else '?'}")

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


def _hms(seconds: float) -> str:
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


# ------------------------------------------------------------------- executors
def _inline(specs: Sequence[RunSpec], factory: ProblemFactory | None,
            execute: RunExecutor) -> Iterator[dict[str, Any]]:
    for spec in specs:
        yield execute(spec, factory)


#: thread-count variables of the BLAS libraries; worker processes get 1 unless the user set them
BLAS_THREAD_VARS: tuple[str, ...] = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _pool(specs: Sequence[RunSpec], factory: ProblemFactory | None, workers: int,
          execute: RunExecutor) -> Iterator[dict[str, Any]]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # Fresh ("spawn") workers with single-threaded BLAS: N processes each running a
    # multi-threaded BLAS oversubscribe the cores (CMA-ES ran 4x slower on 2 cores).
    saved = {k: os.environ.get(k) for k in BLAS_THREAD_VARS}
    for k in BLAS_THREAD_VARS:
        os.environ.setdefault(k, "1")
    try:  # one pool per experiment; its processes start during the submissions
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
        futures = [pool.submit(execute, spec, factory) for spec in specs]
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    try:
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _dask(specs: Sequence[RunSpec], factory: ProblemFactory | None, scheduler: Any,
          execute: RunExecutor) -> Iterator[dict[str, Any]]:
    try:
        import distributed
    except ImportError:
        raise MissingDependencyError(
            "--dask-scheduler needs Dask distributed: pip install pcaoa[distributed]"
        ) from None
    own = isinstance(scheduler, str)
    try:
        client = distributed.Client(scheduler, timeout=30) if own else scheduler
    except (OSError, ValueError, TypeError) as exc:  # ValueError/TypeError: not an address at all
        raise ExperimentError(f"cannot reach the Dask scheduler at {scheduler!r}: {exc}; give tcp://HOST:PORT"
                              ) from None
    futures: list[Any] = []
    try:
        futures = [client.submit(execute, spec, factory, pure=False) for spec in specs]
        for fut in distributed.as_completed(futures):
            yield fut.result()
    finally:
        for fut in futures:
            fut.cancel()
        if own:
            client.close()


def run_experiment(
    specs: Sequence[RunSpec],
    store: ResultStore,
    *,
    workers: int | None = None,
    dask_scheduler: str | Any | None = None,
    factory: ProblemFactory | None = None,
    quiet: bool = False,
    label: str = "runs",
    on_row: Callable[[dict[str, Any]], None] | None = None,
    execute: RunExecutor = execute_run,
) -> int:
    """Run every spec not yet in ``store``, writing each row as it finishes.

    Parameters
    ----------
    specs
        The experiment's runs (see :func:`build_grid`).
    store
        Where finished runs go; runs already stored are skipped (resume).
    workers
        Local processes (default: every core); 1 runs inline in this process.
    dask_scheduler
        Address ``tcp://HOST:PORT`` of a running Dask scheduler (or a
        ``distributed.Client``); overrides ``workers``.
    factory
        Problem factory (default :func:`benchmark_problem`); must be picklable.
    quiet
        No progress line.
    label
        Name shown on the progress line.
    on_row
        Called with every row once it is stored.
    execute
        ``execute(spec, factory) -> row``: what one run computes (default
        :func:`~pcaoa.experiments.runner.execute_run`); must be picklable (a
        module-level function) for worker processes.

    Returns
    -------
    int
        Number of runs computed now (0 when everything was already stored).

    Notes
    -----
    The local pool starts its workers with ``spawn`` and single-threaded BLAS
    (``OPENBLAS_NUM_THREADS`` etc. = 1 unless already set); start Dask workers with
    the same variables set. Workers compute; only this process writes the store.

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> from pcaoa import Problem
    >>> def sphere(function, dim, transform, instance, master):
    ...     return Problem(lambda X: np.sum(X**2, axis=1), [(-5, 5)] * dim, name=function, f_star=0.0)
    >>> from pcaoa.experiments.runner import AlgorithmSpec, build_grid
    >>> grid = build_grid([AlgorithmSpec("aoa", "paper")], ["sphere"], [3], runs=2, iterations=5,
    ...                   factory=sphere)
    >>> with tempfile.TemporaryDirectory() as d, ResultStore(pathlib.Path(d) / "r.sqlite") as st:
    ...     run_experiment(grid, st, workers=1, factory=sphere, quiet=True), len(st)
    (2, 2)
    """
    done = store.finished_keys()
    todo = [s for s in specs if s.key not in done]
    progress = Progress(len(specs), done=len(specs) - len(todo), label=label, quiet=quiet)
    if not todo:
        progress.close()
        return 0
    if dask_scheduler is not None or workers != 1:
        import pickle

        for what, obj in (("problem factory", factory), ("run executor", execute)):
            try:
                pickle.dumps(obj)
            except Exception as exc:  # lambdas, closures, local functions
                raise ParameterError(f"the {what} cannot be sent to worker processes ({exc}); use a "
                                     "module-level function, or workers=1") from None
    if dask_scheduler is not None:
        results = _dask(todo, factory, dask_scheduler, execute)
    else:
        n = default_workers() if workers is None else int(workers)
        if n < 1:
            raise ParameterError(f"--workers must be a positive integer, got {workers}")
        n = min(n, len(todo))
        results = _inline(todo, factory, execute) if n == 1 else _pool(todo, factory, n, execute)
    count = 0
    try:
        for row in results:
            store.add(row)
            count += 1
            if on_row is not None:
                on_row(row)
            progress.update()
    finally:
        close = getattr(results, "close", None)
        if close is not None:
            close()
        progress.close()
    return count


def default_workers() -> int:
    """All cores of this machine."""
    return os.cpu_count() or 1

