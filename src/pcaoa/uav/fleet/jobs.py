"""Per-vehicle work of a fleet (single plan and lower bound), inline, on local processes or on Dask.

Every vehicle's job (:func:`vehicle_job`) is independent: its seed comes from
``numpy.random.SeedSequence(seed).spawn(n)[k]`` (:func:`vehicle_seeds`), so the results do not
depend on where or in which order the jobs run, nor on the number of workers. :func:`run_jobs`
returns them in the fleet's order, whatever the executor:

* ``workers=None`` or ``1``: inline, in this process;
* ``workers=N``: a local pool of ``N`` fresh (``spawn``) processes with single-threaded BLAS;
* ``dask_scheduler="tcp://HOST:PORT"`` (or a ``distributed.Client``): a running Dask cluster.

Lower bounds (``bounds``):

* ``"cut"`` (default): the one-plane cut bound of :func:`pcaoa.uav.planners.reference.bound.cut_lower_bound`
  (``two_planes=False`` on a coarser plane grid, :data:`CUT_PLANES`: about a quarter of a second
  a vehicle, certified, never below ``lb0``), with the two-plane search on top for a vehicle whose
  single plan is more than :data:`TIGHTEN_ABOVE` above it (2-3 s more);
* ``"reference"``: ``lb1`` of :func:`pcaoa.uav.planners.reference.compute_reference` (tighter, cached on
  disk, minutes per vehicle on first use);
* ``"lb0"``: the straight start-goal distance; ``"none"``: no bound.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import ParameterError

__all__ = ["VehicleJob", "JobResult", "vehicle_job", "vehicle_seeds", "run_jobs", "BOUNDS"]

BOUNDS = ("cut", "reference", "lb0", "none")
#: positions and angles of the coarse plane grid of the ``cut`` bound (the reference uses 120 x 13; on
#: eight vehicles of ``random_fleet_scenario(1, 50)`` 40 x 7 gave the same bounds in half the time)
CUT_PLANES = (40, 7)
#: a single plan this much above its one-plane bound gets the two-plane bound (2-3 s more; on ``crossing``
#: it lifts the bounds by 0.5-1.5 %, on random fleets the one-plane bound is within 1 % already)
TIGHTEN_ABOVE = 0.015


@dataclass(frozen=True)
class VehicleJob:
    """One vehicle's single plan and bound: what a worker needs (picklable)."""

    index: int
    scenario: Any
    algorithm: str
    seed: int | None
    params: Mapping[str, Any]
    bounds: str = "cut"
    plan_it: bool = True


@dataclass
class JobResult:
    """A job's single plan (``None`` if ``plan_it`` was false), its lower bound and CPU seconds."""

    index: int
    plan: Any
    lower_bound: float | None
    bound_kind: str
    cpu_s: float


def vehicle_seeds(seed: int | None, n: int) -> list[int | None]:
    """Per-vehicle seeds: the first 32-bit word of each child of ``SeedSequence(seed).spawn(n)``."""
    if seed is None:
        return [None] * n
    return [int(c.generate_state(1)[0]) for c in np.random.SeedSequence(seed).spawn(n)]


def lower_bound(scenario: Any, bounds: str, length: float | None = None) -> float | None:
    """A certified lower bound of the length of any feasible path of ``scenario`` (see the module docstring).

    ``length``: the vehicle's single plan; a ``cut`` bound more than :data:`TIGHTEN_ABOVE` below it is
    tightened by the two-plane search.
    """
    if bounds == "none":
        return None
    if bounds == "lb0":
        return float(np.linalg.norm(np.asarray(scenario.goal, float) - np.asarray(scenario.start, float)))
    if bounds == "reference":
        from ..planners.reference import compute_reference

        return float(compute_reference(scenario).lb1)
    from ..planner import scale_of
    from ..planners.reference.bound import cut_lower_bound

    kw = {"n_t": CUT_PLANES[0], "n_theta": CUT_PLANES[1], "scale": scale_of(scenario)}
    lb, _ = cut_lower_bound(scenario, two_planes=False, **kw)
    if length is not None and length > lb * (1 + TIGHTEN_ABOVE):
        lb = max(lb, cut_lower_bound(scenario, two_planes=True, **kw)[0])
    return float(lb)


def vehicle_job(job: VehicleJob) -> JobResult:
    """Plan one vehicle alone (:func:`pcaoa.uav.planner.plan`) and bound it (module level: picklable)."""
    from ..planner import plan

    t0 = time.process_time()
    p = plan(job.scenario, job.algorithm, seed=job.seed, **dict(job.params)) if job.plan_it else None
    lb = lower_bound(job.scenario, job.bounds, None if p is None else float(p.length))
    return JobResult(job.index, p, lb, job.bounds, time.process_time() - t0)


def _execute(job: VehicleJob, _factory: Any) -> JobResult:
    """:func:`vehicle_job` with the ``execute(spec, factory)`` signature of :mod:`pcaoa.experiments.executors`."""
    return vehicle_job(job)


def run_jobs(jobs: Sequence[VehicleJob], *, workers: int | None = None, dask_scheduler: Any = None,
             progress: Callable[[int, int], None] | None = None) -> list[JobResult]:
    """Run the jobs (see the module docstring); results in the jobs' order.

    ``progress(done, total)`` is called after every finished job.
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ParameterError(f"workers must be a positive integer, got {workers!r}")
    for j in jobs:
        if j.bounds not in BOUNDS:
            raise ParameterError(f"unknown bounds {j.bounds!r}; use one of {', '.join(BOUNDS)}")
    count = [0]

    def done(_: JobResult) -> None:
        count[0] += 1
        if progress is not None:
            progress(count[0], len(jobs))

    if dask_scheduler is None and (workers is None or workers == 1 or len(jobs) < 2):
        out = []
        for j in jobs:
            out.append(vehicle_job(j))
            done(out[-1])
        return out
    from ...experiments import executors  # the pools of the experiment grids (spawned processes, Dask)

    if dask_scheduler is not None:  # a missing extra or an unreachable scheduler: one typed error from there
        it = executors._dask(jobs, None, dask_scheduler, _execute)  # type: ignore[arg-type]
    else:
        it = executors._pool(jobs, None, int(workers), _execute)  # type: ignore[arg-type]
    got: dict[int, JobResult] = {}
    for r in it:
        got[r.index] = r
        done(r)
    return [got[j.index] for j in jobs]
