"""BENCHMARKS.md "Real missions": corridor on real-DEM missions of 10 to 200 km (issue 22).

Usage::

    PYTHONPATH=src nice python benchmarks/real_missions.py [out.json] [--quick]

Terrain: matplotlib's SRTM sample (the ``jacksboro`` DEM, Cumberland Mountains) resampled to
30 m cells, tiled by mirroring for areas larger than the sample (``_real_dem.py``). Every
mission is a straight line between start and goal at mid-band, band ``[clearance, 120]`` m
above ground, clearance 30 or 40 m, climb and descent limited to 20 degrees, at several
headings. Each mission runs in a fresh process (``cold``: planning + proof, imports and the
DEM's construction excluded, then the same plan again in that process, ``warm``), which also
gives the peak resident memory of that process.

Checked per run: proven feasible (the plan's own proof, SPEC 9.7: curve and output polyline,
band, climb limits); the length against the straight line; the waypoint count of the plan's
curve simplified greedily into proven legs (``waypoints``) against a greedy minimal proven
waypoint polyline on the same ground track with the altitudes free in the band (``baseline``,
:func:`greedy_band_polyline`); with ``--reference`` also the length against the reference's
``ub`` (10 km only: the reference lattice covers the whole box).
"""

from __future__ import annotations

import json
import math
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

LENGTHS = (10.0, 30.0, 100.0, 200.0)
HEADINGS = (0.0, 30.0, 60.0, 90.0)
CLEARANCES = (30.0, 40.0)


def greedy_legs(validity: Any, points: np.ndarray, max_slope: float) -> list[int]:
    """Greedy waypoints among ``points`` (indices): from each, the farthest later point whose straight leg is proven.

    A leg is accepted when :meth:`~pcaoa.uav.safety.validity.Validity.prove_segments` proves it (terrain +
    clearance, band, box) and its slope is within ``max_slope`` (tangent). The farthest point is found
    by doubling then bisection on the index (the usual greedy simplification; provability is not
    monotone in the index, so this is a greedy baseline, not the minimum).
    """
    n = points.shape[0]

    def ok(i: int, j: int) -> bool:
        d = points[j] - points[i]
        h = math.hypot(d[0], d[1])
        if h > 0 and abs(d[2]) > max_slope * h:
            return False
        p = validity.prove_segments(points[i][None], points[j][None])
        return bool(p.status == "proven")

    out, i = [0], 0
    while i < n - 1:
        step, good = 1, i + 1
        while i + step < n and ok(i, i + step):
            good = i + step
            step *= 2
        lo, hi = good, min(i + step, n - 1)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if ok(i, mid):
                lo = mid
            else:
                hi = mid
        if hi == n - 1 and hi > lo and ok(i, hi):
            lo = hi
        out.append(lo)
        i = lo
    return out


def greedy_band_polyline(scenario: Any, track_xy: np.ndarray, *, step: float = 30.0, levels: int = 7) -> int:
    """Waypoint count of a greedy minimal proven polyline over a ground track, altitudes free in the band.

    The track is sampled every ``step`` metres and each sample offers ``levels`` altitudes evenly inside
    the band (``clearance`` to ``agl_max`` above ground, 5 % in from each side). From the current
    waypoint the greedy step takes the farthest sample (any of its altitudes) reachable by a proven leg
    within the climb / descent limits; the next search starts from the altitude it reached.
    """
    from pcaoa.uav.safety.validity import validity_of
    from pcaoa.uav.vehicle import climb_limits

    v = validity_of(scenario)
    up, down = climb_limits(scenario)
    slope = math.tan(math.radians(min(a for a in (up, down, 89.0) if a is not None)))
    seg = np.linalg.norm(np.diff(track_xy, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    at = np.linspace(0.0, s[-1], max(2, int(math.ceil(s[-1] / step)) + 1))
    xy = np.column_stack([np.interp(at, s, track_xy[:, j]) for j in range(2)])
    ground = np.asarray(scenario.terrain.height(xy[:, 0], xy[:, 1]), dtype=float)
    lo_, hi_ = float(scenario.clearance), float(scenario.agl_max)
    pad = 0.05 * (hi_ - lo_)
    agl = np.linspace(lo_ + pad, hi_ - pad, levels)
    cur = np.asarray(scenario.start, dtype=float)
    count, i, n = 1, 0, xy.shape[0]
    goal = np.asarray(scenario.goal, dtype=float)

    def reach(j: int) -> np.ndarray | None:
        cands = goal[None] if j == n - 1 else np.column_stack(
            [np.repeat(xy[j][None], levels, 0), ground[j] + agl])
        d = cands - cur
        h = np.hypot(d[:, 0], d[:, 1])
        keep = np.abs(d[:, 2]) <= slope * np.maximum(h, 1e-9)
        if not keep.any():
            return None
        cands = cands[keep]
        okk = v.prove_segments(np.repeat(cur[None], cands.shape[0], 0), cands).seg_lower
        good = cands[okk >= -1e-9]
        if good.shape[0] == 0:
            return None
        return good[np.argmin(np.abs(good[:, 2] - cur[2]))]  # the level nearest the current altitude

    while i < n - 1:
        step_, best, best_j = 1, None, i + 1
        while i + step_ < n:
            r = reach(i + step_)
            if r is None:
                break
            best, best_j = r, i + step_
            step_ *= 2
        lo, hi = best_j, min(i + step_, n - 1)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            r = reach(mid)
            if r is not None:
                best, lo = r, mid
            else:
                hi = mid
        if best is None:  # not even the next sample: take it at its nearest level (counts a waypoint)
            best = np.array([xy[i + 1, 0], xy[i + 1, 1], ground[i + 1] + agl[levels // 2]])
            lo = i + 1
        cur, i = best, lo
        count += 1
    return count


def run_one(length: float, heading: float, clearance: float, *, reference: bool = False) -> dict[str, Any]:
    """One mission in this process: cold and warm plan, proof, waypoints, memory."""
    from _real_dem import mission

    from pcaoa.uav.planner import plan
    from pcaoa.uav.safety.validity import validity_of

    sc = mission(length, clearance=clearance, angle_deg=heading)
    t = time.process_time()
    p = plan(sc)
    cold = time.process_time() - t
    t = time.process_time()
    plan(sc)
    warm = time.process_time() - t
    c = p.certification
    row: dict[str, Any] = {
        "length_km": length, "heading": heading, "clearance": clearance, "cold_cpu_s": cold, "warm_cpu_s": warm,
        "proven": bool(p.feasible and c.proven), "reason": c.reason, "length": p.length,
        "straight": float(np.linalg.norm(sc.goal - sc.start)), "n_control": int(p.control_points.shape[0]),
        "waypoints_per_km": p.params.get("waypoints_per_km"),
        "chosen": p.params.get("chosen"), "agl_lower": c.lower_bounds.get("agl") if c.lower_bounds else None,
    }
    row["length_over_straight"] = row["length"] / row["straight"] - 1.0
    v = validity_of(sc)
    up = 20.0
    dense = np.asarray(p.path, dtype=float)
    legs = greedy_legs(v, dense, math.tan(math.radians(up)))
    row["waypoints"] = len(legs)
    row["baseline_waypoints"] = greedy_band_polyline(sc, dense[:, :2])
    row["waypoint_ratio"] = row["waypoints"] / row["baseline_waypoints"]
    if reference:
        from pcaoa.uav.planners.reference import compute_reference

        t = time.process_time()
        ref = compute_reference(sc, use_cache=False)
        row["ref"] = {"lb1": ref.lb1, "ub": ref.ub, "cpu_s": time.process_time() - t}
        row["gap_ub"] = p.length / ref.ub - 1.0 if ref.ub and math.isfinite(ref.ub) else None
    row["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return row


def fit_exponent(rows: list[dict[str, Any]], key: str) -> float:
    """Least-squares slope of log(cost) against log(length) over the median cost per length."""
    by: dict[float, list[float]] = {}
    for r in rows:
        by.setdefault(r["length_km"], []).append(r[key])
    L = np.log(sorted(by))
    c = np.log([statistics.median(by[k]) for k in sorted(by)])
    return float(np.polyfit(L, c, 1)[0])


def main(argv: list[str]) -> None:
    out = next((a for a in argv if not a.startswith("--")), str(HERE / "results" / "real_missions.json"))
    quick = "--quick" in argv
    lengths = (10.0, 30.0) if quick else LENGTHS
    headings = HEADINGS[:2] if quick else HEADINGS
    load0 = os.getloadavg()
    rows = []
    for length in lengths:
        for heading in headings:
            for clearance in CLEARANCES:
                ref = "--reference" in argv and length <= 10.0
                cmd = [sys.executable, __file__, "--one", str(length), str(heading), str(clearance)] + (
                    ["--ref"] if ref else [])
                res = subprocess.run(cmd, capture_output=True, text=True, check=False)
                if res.returncode != 0:
                    rows.append({"length_km": length, "heading": heading, "clearance": clearance, "proven": False,
                                 "error": res.stderr.strip().splitlines()[-1:]})
                else:
                    rows.append(json.loads(res.stdout.strip().splitlines()[-1]))
                print({k: (round(v, 4) if isinstance(v, float) else v) for k, v in rows[-1].items()}, flush=True)
    ok = [r for r in rows if "cold_cpu_s" in r]
    summary: dict[str, Any] = {
        "load_before": load0, "load_after": os.getloadavg(), "runs": len(rows),
        "proven": sum(bool(r.get("proven")) for r in rows),
        "per_length": {}, "rows": rows,
    }
    for length in lengths:
        rs = [r for r in ok if r["length_km"] == length]
        if not rs:
            continue
        summary["per_length"][str(length)] = {
            "proven": f"{sum(r['proven'] for r in rs)}/{len(rs)}",
            "median_cold_cpu_s": statistics.median(r["cold_cpu_s"] for r in rs),
            "median_warm_cpu_s": statistics.median(r["warm_cpu_s"] for r in rs),
            "cold_cpu_s_per_10km": statistics.median(r["cold_cpu_s"] for r in rs) / (length / 10.0),
            "max_peak_rss_mb": max(r["peak_rss_mb"] for r in rs),
            "median_length_over_straight": statistics.median(r["length_over_straight"] for r in rs),
            "median_waypoints_per_km": statistics.median(r["waypoints"] / length for r in rs),
            "max_waypoint_ratio": max(r["waypoint_ratio"] for r in rs),
            "median_waypoint_ratio": statistics.median(r["waypoint_ratio"] for r in rs),
            "gap_ub": [r.get("gap_ub") for r in rs if "gap_ub" in r],
        }
    if len(summary["per_length"]) >= 2:
        summary["exponent_cold"] = fit_exponent(ok, "cold_cpu_s")
        summary["exponent_warm"] = fit_exponent(ok, "warm_cpu_s")
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps({k: v for k, v in summary.items() if k != "rows"}, indent=1))


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--one":
        r = run_one(float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), reference="--ref" in sys.argv)
        print(json.dumps(r))
    else:
        main(sys.argv[1:])
