"""Fleets at scale: cold runs of 8 to 1,000 vehicles, proven, exported as flown (issue 24).

Every case runs in a **new process** with an **empty cache** (``PCAOA_CACHE_DIR`` a fresh folder):
plan the fleet (``corridor`` per vehicle, the fast cut bounds, ``negotiate``), then export every
vehicle's mission as flown (``qgc-plan`` at ``--origin 46.5,7.25,1200``) and prove the separation
again on the missions replayed from their items. A row records

* ``feasible`` (every vehicle proven, separation proven), ``export_proven`` (separation of the
  replayed missions) and the largest timing error of a replay;
* ``gap`` = total length / sum of the per-vehicle cut bounds - 1, and ``makespan_ratio`` =
  makespan / longest single flight;
* CPU seconds (``time.process_time`` of the planning process, plus the CPU of the Dask workers
  when on a cluster, from ``os.times`` on each worker), wall seconds and peak memory (``ru_maxrss``
  of the process and of each worker).

Cases: ``crossing`` (the 8-vehicle preset), ``random`` (``random_fleet_scenario(seed, N)``) and
``depot`` (``depot_fleet_doc(N, seed=seed)``). ``--dask N`` runs the cases of N or more vehicles on a
local cluster this script starts (a scheduler and ``--workers`` single-threaded worker processes,
default 2, on 127.0.0.1) and closes at the end; the missions of the export are built on it too.

Run (about an hour on a loaded 2-core machine)::

    nice python benchmarks/fleet_scale.py --cases crossing:8,random:50,random:100,random:200,depot:50,depot:100,\\
depot:200,random:1000 --seeds 1,2,3 --dask 1000 --out benchmarks/results/fleet_scale.json

The growth exponent is the slope of log(CPU) against log(N) over the random fleets (least squares).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ORIGIN = "46.5,7.25,1200"


def _doc(kind: str, n: int, seed: int) -> dict[str, Any]:
    from pcaoa.uav.fleet.presets import crossing_doc, depot_fleet_doc, random_fleet_scenario

    if kind == "crossing":
        return crossing_doc(n)
    if kind == "random":
        return random_fleet_scenario(seed, n)
    return depot_fleet_doc(n, seed=seed)


def _worker_usage(client: Any) -> tuple[float, float]:
    """Summed CPU seconds and largest peak memory (MB) of the cluster's workers."""
    def usage() -> tuple[float, float]:
        t = os.times()
        return t.user + t.system, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    got = client.run(usage).values()
    return float(sum(c for c, _ in got)), float(max((m for _, m in got), default=0.0))


def child(kind: str, n: int, seed: int, scheduler: str | None, bounds: str = "cut") -> dict[str, Any]:
    """One cold case (this process is new and its cache empty); returns the row."""
    from pcaoa.uav.export.fleet import export_fleet
    from pcaoa.uav.fleet import fleet_from_dict, plan_fleet

    client = None
    if scheduler:
        import distributed

        client = distributed.Client(scheduler, timeout=60)
        w0, _ = _worker_usage(client)
    c0, t0 = time.process_time(), time.perf_counter()
    fl = fleet_from_dict(_doc(kind, n, seed))
    fp = plan_fleet(fl, seed=seed, dask_scheduler=client, bounds=bounds,
                    progress=lambda line: print(f"[{kind}-{n} seed {seed}] {line}", file=sys.stderr, flush=True))
    c_plan, t_plan = time.process_time() - c0, time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as d:
        c1 = time.process_time()
        ex = export_fleet(fp, d, "qgc-plan", origin=ORIGIN, force=True, client=client)  # force: report, not stop
        c_export = time.process_time() - c1
    row = {"kind": kind, "n": n, "seed": seed, "bounds": bounds, "feasible": fp.feasible,
           "separation_proven": fp.proof.proven,
           "export_proven": ex.report["separation_proven"], "export_timing_s": ex.report["max_timing_error_s"],
           "export_refinements": ex.report["refinements"],
           "gap": fp.total_length / fp.lower_bound_total - 1 if fp.lower_bound_total else None,
           "makespan_ratio": fp.makespan_s / fp.longest_single_flight_s, "min_separation": fp.proof.min_separation,
           "separation": fl.separation, "moves": len(fp.deconfliction.moves),
           "pairs_listed": len(fp.proof.pairs), "pairs_total": fp.proof.n_pairs or len(fp.proof.pairs),
           "cpu_plan_s": c_plan, "cpu_export_s": c_export, "wall_plan_s": t_plan, "timings": fp.timings,
           "maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    if client is not None:
        w1, mem = _worker_usage(client)
        row.update({"dask": True, "cpu_workers_s": w1 - w0, "worker_maxrss_mb": mem})
        client.close()
    row["cpu_s"] = row["cpu_plan_s"] + row.get("cpu_workers_s", 0.0)
    ru = resource.getrusage(resource.RUSAGE_SELF)
    row["cpu_process_s"] = ru.ru_utime + ru.ru_stime  # with the imports and the export
    return row


def _run_case(kind: str, n: int, seed: int, scheduler: str | None, bounds: str) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, PCAOA_CACHE_DIR=cache, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
        cmd = [sys.executable, __file__, "--child", f"{kind}:{n}:{seed}", "--bounds", bounds] + (
            ["--scheduler", scheduler] if scheduler else [])
        out = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, text=True, check=True)  # progress: stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def _exponent(rows: list[dict[str, Any]], kind: str) -> float | None:
    pts = [(r["n"], r["cpu_s"]) for r in rows if r["kind"] == kind]
    if len({n for n, _ in pts}) < 2:
        return None
    x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="crossing:8,random:50,random:100,depot:50,depot:100")
    ap.add_argument("--seeds", default="1")
    ap.add_argument("--dask", type=int, default=None, metavar="N", help="cases of N or more vehicles on Dask")
    ap.add_argument("--workers", type=int, default=2, help="worker processes of the local Dask cluster")
    ap.add_argument("--bounds", default="cut", help="per-vehicle lower bounds (plan_fleet's bounds)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--scheduler", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        kind, n, seed = a.child.split(":")
        print(json.dumps(child(kind, int(n), int(seed), a.scheduler, a.bounds)))
        return 0
    cases = [(c.split(":")[0], int(c.split(":")[1])) for c in a.cases.split(",")]
    seeds = [int(s) for s in a.seeds.split(",")]
    rows: list[dict[str, Any]] = []
    cluster = None
    if a.dask is not None and any(n >= a.dask for _, n in cases):
        import distributed

        cluster = distributed.LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                           host="127.0.0.1", dashboard_address=None, silence_logs=40)
    try:
        for kind, n in cases:
            for seed in seeds if kind != "crossing" else seeds[:3]:
                on = cluster.scheduler_address if cluster is not None and n >= (a.dask or 0) else None
                if on is not None:  # fresh workers for every case: their memory is the case's
                    cluster.scale(0)
                    cluster.scale(a.workers)
                    with distributed.Client(cluster) as c:
                        c.wait_for_workers(a.workers)
                r = _run_case(kind, n, seed, on, a.bounds)
                r["load_avg"] = os.getloadavg()[0]
                rows.append(r)
                print(json.dumps({k: r[k] for k in ("kind", "n", "seed", "feasible", "export_proven", "gap",
                                                    "makespan_ratio", "cpu_s", "wall_plan_s", "maxrss_mb")}),
                      flush=True)
    finally:
        if cluster is not None:
            cluster.close()
    summary = {"random": _exponent(rows, "random"), "depot": _exponent(rows, "depot")}
    print("growth exponent of CPU in N:", summary)
    if a.out:
        Path(a.out).write_text(json.dumps({"rows": rows, "growth_exponent": summary}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
