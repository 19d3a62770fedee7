"""The deconfliction alone at scale: same single plans, CPU of ``deconflict`` and of the separation proof.

The single plans of a fleet (``corridor`` per vehicle, no bounds) are made once and pickled in
``--cache`` (``KIND-N-SEED.pkl``); every later run of the same fleet deconflicts those very plans,
so two versions of the code are compared on the same input. A row: CPU seconds of
``deconflict(...)`` (``negotiate``, the feasibility callback of ``plan_fleet``: the proof of SPEC
§9.7 at half the scale) and of ``prove_separation``, rounds, moves, conflicts left, whether the
separation is proven, the added length and the makespan over the longest single flight.

Run::

    nice python benchmarks/fleet_deconfliction_scale.py random:100 random:200 depot:100 depot:200 \\
        random:1000 --cache /tmp/fleet-singles
"""

from __future__ import annotations

import argparse
import json
import pickle
import sys
import time
from pathlib import Path
from typing import Any


def _singles(kind: str, n: int, seed: int, cache: Path) -> dict[str, Any]:
    from pcaoa.uav.fleet import fleet_from_dict
    from pcaoa.uav.fleet.jobs import VehicleJob, run_jobs, vehicle_seeds
    from pcaoa.uav.fleet.presets import depot_fleet_doc, random_fleet_scenario

    f = cache / f"{kind}-{n}-{seed}.pkl"
    if f.exists():
        return pickle.loads(f.read_bytes())
    doc = random_fleet_scenario(seed, n) if kind == "random" else depot_fleet_doc(n, seed=seed)
    fl = fleet_from_dict(doc)
    seeds = vehicle_seeds(seed, n)
    jobs = [VehicleJob(k, v.scenario, "corridor", seeds[k], {}, "none", True) for k, v in enumerate(fl.vehicles)]
    got = {"doc": doc, "singles": [r.plan for r in run_jobs(jobs)]}
    cache.mkdir(parents=True, exist_ok=True)
    f.write_bytes(pickle.dumps(got))
    return got


def row(kind: str, n: int, seed: int, cache: Path) -> dict[str, Any]:
    from pcaoa.uav.fleet import fleet_from_dict, prove_separation
    from pcaoa.uav.fleet.deconflict import deconflict
    from pcaoa.uav.fleet.trajectory import Trajectory
    from pcaoa.uav.planner import scale_of
    from pcaoa.uav.safety.constraints import certify

    d = _singles(kind, n, seed, cache)
    fl = fleet_from_dict(d["doc"])
    base = [Trajectory.at_cruise(v.id, p.path, v.cruise_speed, v.departure_s) for v, p in zip(fl.vehicles, d["singles"],
                                                                                            strict=True)]
    memo: dict[tuple[int, bytes], bool] = {}

    def feasible(i: int, tr: Trajectory) -> bool:
        key = (i, tr.path.tobytes())
        if key not in memo:
            sc = fl.vehicles[i].scenario
            memo[key] = bool(certify(sc, tr.path, 0.5 * scale_of(sc)).feasible)
        return memo[key]

    c0 = time.process_time()
    dec = deconflict(base, fl.separation, limits=fl.limits, rng=seed, feasible=feasible)
    c1 = time.process_time()
    proof = prove_separation(dec.trajectories, fl.separation)
    c2 = time.process_time()
    trs = dec.trajectories
    return {"kind": kind, "n": n, "seed": seed, "cpu_deconflict_s": c1 - c0, "cpu_proof_s": c2 - c1,
            "rounds": dec.rounds, "moves": len(dec.moves), "conflicts_left": len(dec.conflicts_left),
            "proven": proof.proven, "min_separation": proof.min_separation, "certified_paths": len(memo),
            "added_length": sum(t.length for t in trs) / sum(t.length for t in base) - 1,
            "makespan_ratio": (max(t.t_arr for t in trs) - min(t.t_dep for t in trs))
            / max(t.flight_time for t in base)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="+", help="KIND:N[:SEED], KIND random or depot")
    ap.add_argument("--cache", default="benchmarks/results/fleet_singles")
    a = ap.parse_args(argv)
    for c in a.cases:
        kind, n, *s = c.split(":")
        print(json.dumps(row(kind, int(n), int(s[0]) if s else 1, Path(a.cache))), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
