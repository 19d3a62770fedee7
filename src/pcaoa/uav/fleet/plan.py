"""Plan a fleet: single plans, deconfliction, proofs, the fleet ``plan.json`` (SPEC §9.9).

:func:`plan_fleet` plans every vehicle alone with :func:`pcaoa.uav.planner.plan` (a black box),
flies each path at cruise speed from its earliest departure, resolves the conflicts by local
changes (:mod:`~pcaoa.uav.fleet.deconflict`), then proves

* every vehicle's own feasibility on the polyline it actually flies (changed by deconfliction),
  with the proof of SPEC §9.7 (:func:`pcaoa.uav.safety.constraints.certify`, ``feasible`` = proven), and
* the separation of every pair (:func:`~pcaoa.uav.fleet.separation.prove_separation`), and
* with a battery, every vehicle's energy on its trajectory (:mod:`~pcaoa.uav.fleet.energy`).

In a wind, the trajectories fly each leg at its ground speed (``cruise_speed`` is the airspeed).
A no-fly zone with a time window (``active: [t0, t1]``) holds only during it: a vehicle may cross
it at other times, proven on its trajectory (:mod:`~pcaoa.uav.fleet.windows`).
The plan is ``feasible`` only if all of these hold.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import ParameterError
from ...result import _jsonable
from ..planner import Plan, scale_of
from ..safety.constraints import Certification, certify
from .deconflict import DeconflictionLimits, DeconflictionResult, deconflict
from .energy import energy_reason, vehicle_energy
from .scenario import FleetScenario, load_fleet
from .separation import SeparationProof, prove_separation
from .trajectory import Trajectory
from .windows import relaxed, violated_zones, window_certification, windowed, with_zones_always_active

__all__ = ["FleetPlan", "VehiclePlan", "plan_fleet", "DEFAULT_ALGORITHM", "DEFAULT_PARAMS"]

#: single-vehicle planner used for each vehicle, and its default parameters
DEFAULT_ALGORITHM = "corridor"
DEFAULT_PARAMS: dict[str, dict[str, Any]] = {"reference": {"max_iter": 1, "polish_fev": 500}}


@dataclass
class VehiclePlan:
    """One vehicle of a :class:`FleetPlan`."""

    id: str
    trajectory: Trajectory
    single_length: float
    lb1: float | None
    own: Certification
    moves: list[str]
    energy: dict[str, Any] | None = None

    @property
    def proven(self) -> bool:
        """The vehicle's own flown polyline is proven feasible (:func:`pcaoa.uav.safety.constraints.certify`) and,
        with a battery, its trajectory's energy fits (:func:`~pcaoa.uav.fleet.energy.vehicle_energy`)."""
        return bool(self.own.feasible) and (self.energy is None or self.energy.get("fits") is not False)

    def to_dict(self) -> dict[str, Any]:
        tr = self.trajectory
        return {
            "id": self.id, "feasible": self.proven, "proof": self.own.to_dict(),
            "length": tr.length, "single_length": self.single_length, "lb1": self.lb1,
            "flight_time_s": tr.flight_time, "delay_s": tr.delay, "departure_s": tr.t_dep, "arrival_s": tr.t_arr,
            "cruise_speed": tr.cruise_speed, "slow_segments": tr.slow_segments(), "moves": list(self.moves),
            "clearance_lower_bound": self.own.clearance_lower_bound, "min_clearance": self.own.min_clearance,
            "trajectory": np.round(tr.samples(), 9).tolist(),
            **({} if self.energy is None else {"energy": dict(self.energy)}),
            **({} if tr.wind is None else {"ground_speeds": np.round(tr.speeds, 6).tolist()}),
        }


@dataclass
class FleetPlan:
    """A deconflicted, proven fleet plan. ``to_dict()`` is the fleet ``plan.json``.

    Made by :func:`plan_fleet`.

    Attributes
    ----------
    fleet : FleetScenario
        The fleet that was planned.
    algorithm : str
        Name of the single-vehicle planner used for every vehicle.
    method : str
        Deconfliction method: ``"negotiate"``, ``"prioritized"`` or ``"none"``.
    seed : int or None
        Seed of the run (vehicle ``k``'s single plan used the ``k``-th child of
        ``SeedSequence(seed).spawn(n)``, :func:`~pcaoa.uav.fleet.jobs.vehicle_seeds`; also the
        deconfliction's seed).
    vehicles : list of VehiclePlan
        Per vehicle, in the fleet's order: its flown trajectory after deconfliction, the
        length of its single plan, its lower bound ``lb1`` (of the kind ``bounds``), the proof of its own
        feasibility and the deconfliction moves applied to it.
    proof : SeparationProof
        The separation proof of every pair of the deconflicted trajectories.
    deconfliction : DeconflictionResult
        What the deconfliction did: the trajectories, the moves and the conflicts left.
    limits : DeconflictionLimits
        The limits deconfliction was allowed to use.
    longest_single_flight_s : float
        Flight time (s) of the longest single plan flown at cruise speed, before
        deconfliction.
    scheduled_makespan_s : float
        Makespan (s) of the single plans flown at cruise speed from their earliest
        departures, before deconfliction (latest arrival minus earliest departure).
    timings : dict of str to float
        Wall-clock seconds of the stages: ``single_plans_s``, ``deconfliction_s``,
        ``proofs_s``, ``reference_s`` (the lower bounds, when computed apart from the plans) and ``total_s``.
    singles : list of Plan
        The single-vehicle plans, one per vehicle (reusable as ``plan_fleet(singles=...)``).
    bounds : str
        The kind of per-vehicle lower bound (``"cut"``, ``"reference"``, ``"lb0"`` or ``"none"``;
        see :func:`plan_fleet`).
    """

    fleet: FleetScenario
    algorithm: str
    method: str
    seed: int | None
    vehicles: list[VehiclePlan]
    proof: SeparationProof
    deconfliction: DeconflictionResult
    limits: DeconflictionLimits
    longest_single_flight_s: float
    scheduled_makespan_s: float
    timings: dict[str, float] = field(default_factory=dict)
    singles: list[Plan] = field(default_factory=list)
    bounds: str = "cut"

    @property
    def feasible(self) -> bool:
        return self.proof.proven and all(v.proven for v in self.vehicles)

    @property
    def total_length(self) -> float:
        return float(sum(v.trajectory.length for v in self.vehicles))

    @property
    def lower_bound_total(self) -> float | None:
        lbs = [v.lb1 for v in self.vehicles]
        return None if any(lb is None for lb in lbs) else float(sum(lbs))  # type: ignore[misc]

    @property
    def makespan_s(self) -> float:
        trs = [v.trajectory for v in self.vehicles]
        return max(t.t_arr for t in trs) - min(t.t_dep for t in trs)

    def reason(self) -> str | None:
        """Why the plan is not feasible (naming the vehicles), or ``None``."""
        parts = []
        for p in self.proof.failures():
            if p.violated:
                why = ("no deconfliction was asked for (method 'none')" if self.method == "none" else
                       f"no allowed change (limits {self.limits.to_dict()}) resolves it")
                parts.append(f"vehicles {p.a!r} and {p.b!r} come within {p.min_sampled:.4g} of each other at "
                             f"t = {p.t_min:.3f} s (separation {self.proof.separation:g}) and {why}")
            else:
                parts.append(f"the separation of vehicles {p.a!r} and {p.b!r} is not proven (bound "
                             f"{p.lower_bound:.4g} < {self.proof.separation:g})")
        for v in self.vehicles:
            if not v.own.feasible:
                parts.append(f"vehicle {v.id!r}: its own path is not proven feasible ({v.own.reason})")
            why = energy_reason(v.id, v.energy)
            if why is not None:
                parts.append(why)
        return "; ".join(parts) or None

    def to_dict(self) -> dict[str, Any]:
        lbt = self.lower_bound_total
        ms = self.proof.min_separation
        return _jsonable({
            "scenario": self.fleet.name, "scenario_doc": self.fleet.to_dict(), "kind": "fleet",
            "algorithm": self.algorithm, "method": self.method, "seed": self.seed,
            "feasible": self.feasible, "reason": self.reason(),
            "separation": self.fleet.separation, "min_separation": float(ms) if np.isfinite(ms) else None,
            "separation_proven": self.proof.proven,
            "total_length": self.total_length, "lower_bound_total": lbt, "lower_bound_kind": self.bounds,
            "gap_to_lower_bound": None if not lbt else self.total_length / lbt - 1,
            "makespan_s": self.makespan_s, "longest_single_flight_s": self.longest_single_flight_s,
            "scheduled_makespan_s": self.scheduled_makespan_s,
            "total_delay_s": float(sum(v.trajectory.delay for v in self.vehicles)),
            "total_flight_time_s": float(sum(v.trajectory.flight_time for v in self.vehicles)),
            "limits": self.limits.to_dict(), "timings": dict(self.timings),
            "conflicts_left": [{"a": self.vehicles[c.a].id, "b": self.vehicles[c.b].id, "t0": c.t0, "t1": c.t1,
                                "d_min": c.d_min} for c in self.deconfliction.conflicts_left],
            "fleet": [v.to_dict() for v in self.vehicles],
            "pairs": [p.to_dict() for p in self.proof.pairs],
        })

    def to_json(self, **kw: Any) -> str:
        return json.dumps(self.to_dict(), **kw)

    def summary(self) -> str:
        lbt = self.lower_bound_total
        gap = f", {100 * (self.total_length / lbt - 1):.2f} % above lower_bound_total {lbt:.2f}" if lbt else ""
        return (f"{len(self.vehicles)} vehicles, {self.method}: {'FEASIBLE' if self.feasible else 'INFEASIBLE'}, "
                f"min separation {self.proof.min_separation:.4g} (required {self.fleet.separation:g}), total length "
                f"{self.total_length:.2f}{gap}, makespan {self.makespan_s:.2f} s (longest single flight "
                f"{self.longest_single_flight_s:.2f} s)")


def _keep_windows(fl: FleetScenario, singles: list[Plan], seeds: Sequence[int | None], algorithm: str,
                  kw: Mapping[str, Any], scales: Sequence[float], say: Callable[[str], None]) -> list[Trajectory]:
    """The vehicles' trajectories at cruise speed; a vehicle inside a windowed zone during its window at that
    timing is planned again with the zone always active (``singles`` is updated in place)."""
    from ..planner import plan

    base = []
    for k, v in enumerate(fl.vehicles):
        wind = v.scenario.vehicle.wind
        tr = Trajectory.at_cruise(v.id, singles[k].path, v.cruise_speed, v.departure_s, wind)  # ground speeds
        held: tuple[Any, ...] = ()
        for _ in range(len(windowed(v.scenario))):
            bad = violated_zones(v.scenario, tr, 0.05 * scales[k])
            if not bad:
                break
            held += bad
            say(f"vehicle {v.id!r} crosses {', '.join(repr(z.name) for z in bad)} while active: planned around it")
            singles[k] = plan(with_zones_always_active(v.scenario, held), algorithm, seed=seeds[k], **dict(kw))
            tr = Trajectory.at_cruise(v.id, singles[k].path, v.cruise_speed, v.departure_s, wind)
        base.append(tr)
    return base


def plan_fleet(
    fleet: FleetScenario | str,
    algorithm: str = DEFAULT_ALGORITHM,
    *,
    method: str = "negotiate",
    seed: int | None = 1,
    limits: DeconflictionLimits | None = None,
    bounds: str = "cut",
    singles: Sequence[Plan] | None = None,
    options: Mapping[str, Any] | None = None,
    workers: int | None = None,
    dask_scheduler: Any = None,
    progress: Callable[[str], None] | None = None,
    end: str = "rtl",
    **params: Any,
) -> FleetPlan:
    """Plan, deconflict and prove a fleet.

    Parameters
    ----------
    fleet
        A :class:`FleetScenario`, a fleet preset name or a fleet JSON file.
    algorithm
        Single-vehicle planner for each vehicle (any name of :func:`pcaoa.uav.planner.list_planners`;
        default ``corridor``).
    method
        Deconfliction: ``"negotiate"`` (default), ``"prioritized"`` or ``"none"``.
    seed
        Seed of the single plans (vehicle ``k`` gets the ``k``-th child of ``SeedSequence(seed).spawn(n)``,
        whatever the executor) and of the deconfliction.
    limits
        Deconfliction limits (default: the document's ``deconfliction`` object).
    bounds
        Each vehicle's lower bound for ``lower_bound_total``: ``"cut"`` (default, the one-plane cut
        bound, well under a second), ``"reference"`` (``lb1`` of
        :func:`pcaoa.uav.planners.reference.compute_reference`, cached on disk, minutes the first time),
        ``"lb0"`` or ``"none"`` (see :mod:`~pcaoa.uav.fleet.jobs`).
    singles
        The vehicles' single plans if already made (e.g. ``FleetPlan.singles`` of another method's run);
        their time is then not counted.
    options
        More keyword arguments of :func:`~pcaoa.uav.fleet.deconflict.deconflict` (``depth``, ``beam``,
        ``max_rounds``, ...).
    workers, dask_scheduler
        Where the per-vehicle plans and bounds run (:func:`~pcaoa.uav.fleet.jobs.run_jobs`): inline
        (default), ``workers`` local processes, or a Dask scheduler address / client. Same results.
    progress
        Called with one line of text at every stage and every tenth of the vehicles planned.
    end
        What follows each vehicle's goal, for its energy back (:func:`~pcaoa.uav.fleet.energy.vehicle_energy`;
        only with a battery or a wind).
    **params
        Passed to :func:`pcaoa.uav.planner.plan` (default for ``reference``: one polish restart of 500
        evaluations).
    """
    from .jobs import BOUNDS, VehicleJob, run_jobs, vehicle_seeds

    if bounds not in BOUNDS:
        raise ParameterError(f"unknown bounds {bounds!r}; use one of {', '.join(BOUNDS)}")
    fl = load_fleet(fleet)
    lim = limits if limits is not None else fl.limits
    kw = {**DEFAULT_PARAMS.get(algorithm, {}), **params}
    say = progress or (lambda _: None)
    n = len(fl.vehicles)
    t0 = time.perf_counter()
    seeds = vehicle_seeds(seed, n)
    jobs = [VehicleJob(k, relaxed(v.scenario), algorithm, seeds[k], kw, bounds, singles is None)
            for k, v in enumerate(fl.vehicles)]  # windowed zones: planned through, then checked in time
    step = max(1, n // 10)

    def tick(done: int, total: int) -> None:
        if done % step == 0 or done == total:
            say(f"planned {done}/{total} vehicles ({algorithm}, {bounds} bounds) in {time.perf_counter() - t0:.1f} s")

    say(f"planning {n} vehicles ({algorithm}) and their {bounds} lower bounds")
    results = run_jobs(jobs, workers=workers, dask_scheduler=dask_scheduler, progress=tick)
    singles = list(singles) if singles is not None else [r.plan for r in results]
    lbs = [r.lower_bound for r in results]
    t_plan = time.perf_counter() - t0
    scales = [scale_of(v.scenario) for v in fl.vehicles]
    base = _keep_windows(fl, singles, seeds, algorithm, kw, scales, say)
    cache: dict[tuple[int, bytes, float, bytes], Certification] = {}
    open_sky = [relaxed(v.scenario) for v in fl.vehicles]  # built once: certify's validity model follows it

    def cert(i: int, tr: Trajectory, spacing: float = 0.05) -> Certification:
        """The proof of SPEC 9.7 of vehicle ``i``'s polyline (``spacing``: of its initial samples, x scale),
        and of its keeping out of every windowed zone during the window (:mod:`~pcaoa.uav.fleet.windows`)."""
        key = (i, tr.path.tobytes(), spacing, tr.times.tobytes() if windowed(fl.vehicles[i].scenario) else b"")
        if key not in cache:
            c = certify(open_sky[i], tr.path, spacing * scales[i])
            if c.feasible:
                c = window_certification(fl.vehicles[i].scenario, tr, spacing * scales[i]) or c
            cache[key] = c
        return cache[key]

    say(f"deconfliction ({method}) of {n} vehicles")
    t1 = time.perf_counter()
    dec = deconflict(base, fl.separation, method=method, limits=lim, rng=seed,
                     feasible=lambda i, tr: cert(i, tr, 0.5).feasible, **dict(options or {}))
    t_dec = time.perf_counter() - t1
    say(f"proving separation and every vehicle's flown path ({t_dec:.1f} s of deconfliction, "
        f"{len(dec.conflicts_left)} conflict(s) left)")
    t2 = time.perf_counter()
    proof = prove_separation(dec.trajectories, fl.separation)
    certs = [cert(i, tr) for i, tr in enumerate(dec.trajectories)]  # the final proof at the plan's spacing
    t_proof = time.perf_counter() - t2
    vehicles = []
    for i, (v, tr) in enumerate(zip(fl.vehicles, dec.trajectories, strict=True)):
        vehicles.append(VehiclePlan(v.id, tr, base[i].length, lbs[i], certs[i],
                                    [m["move"] for m in dec.moves if m["vehicle"] == v.id],
                                    vehicle_energy(v.scenario, tr, end)))
    return FleetPlan(fleet=fl, algorithm=algorithm, method=method, seed=seed, vehicles=vehicles, proof=proof,
                     deconfliction=dec, limits=lim, longest_single_flight_s=max(t.flight_time for t in base),
                     scheduled_makespan_s=max(t.t_arr for t in base) - min(t.t_dep for t in base),
                     timings={"single_plans_s": t_plan, "deconfliction_s": t_dec, "proofs_s": t_proof,
                              "reference_s": 0.0, "total_s": time.perf_counter() - t0}, singles=singles,
                     bounds=bounds)
