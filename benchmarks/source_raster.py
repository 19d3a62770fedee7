"""Proof against the source raster (SPEC §9.10): error bounds on jacksboro and a mosaic's time and memory.

Run from the repository root (results go to BENCHMARKS.md, section "Source-raster proof")::

    PYTHONPATH=src nice python benchmarks/source_raster.py jacksboro
    PYTHONPATH=src nice python benchmarks/source_raster.py mosaic --km 100

``jacksboro``: (1) what the former approach missed: the former 90 m east-north grid resampled from
the SRTM samples, compared with the samples' own bilinear interpolant along the preset's exported
path and on a dense lattice; (2) the exact per-cell bound of ``|source - working|`` when the source
is coarsened with ``terrain.resolution`` (max, mean, and the band width it costs: twice the node
envelope ``ê``). ``mosaic``: mirrored jacksboro tiles at 1 arc-second (about 30 m), a diagonal
mission of ``--km`` kilometres whose bbox is read through a window; times the load, the proof of
a terrain-following polyline (one vertex per 30 m, 60 m above the upper envelope) and reports the
peak resident memory of the process.
"""

from __future__ import annotations

import argparse
import math
import resource
import statistics
import sys
import tempfile
import time

import numpy as np


def _former_grid(res: float = 90.0):
    """The grid the former sample loader built: ENU tangent plane at the SW sample, bilinear resample."""
    from pcaoa.uav.world.dem import _bilinear
    from pcaoa.uav.world.geo import enu_georef
    from pcaoa.uav.world.sample_dem import read_sample

    d = read_sample("jacksboro")
    z = d["elevation"][::-1]
    rows, cols = z.shape
    lat_s, lon_w = d["lat_n"] - (rows - 1) * d["dy"], d["lon_w"]
    geo = enu_georef(lat_s, lon_w, 0.0)
    xe, _ = geo.from_lonlat(np.array([lon_w + (cols - 1) * d["dx"]]), np.array([lat_s]))
    _, yn = geo.from_lonlat(np.array([lon_w]), np.array([d["lat_n"]]))
    nx, ny = int(float(xe[0]) // res) + 1, int(float(yn[0]) // res) + 1
    xx, yy = np.meshgrid(res * np.arange(nx), res * np.arange(ny))
    lon, lat = geo.to_lonlat(xx, yy)
    grid = _bilinear(z, (lon - lon_w) / d["dx"], (lat - lat_s) / d["dy"])
    return grid, res, geo, z, d, lat_s, lon_w


def jacksboro() -> None:
    from pcaoa.uav.world.dem import _bilinear
    from pcaoa.uav.world.sample_dem import sample_terrain

    grid, res, geo, z, d, lat_s, lon_w = _former_grid()
    rng = np.random.default_rng(0)
    x = rng.uniform(0, (grid.shape[1] - 1) * res, 400_000)
    y = rng.uniform(0, (grid.shape[0] - 1) * res, 400_000)
    lon, lat = geo.to_lonlat(x, y)
    inside = (lon <= lon_w + (z.shape[1] - 1) * d["dx"]) & (lat <= d["lat_n"])
    src = _bilinear(z, (lon - lon_w) / d["dx"], (lat - lat_s) / d["dy"])
    work = _bilinear(grid, x / res, y / res)
    diff = (src - work)[inside]
    print(f"former 90 m ENU resample vs the SRTM interpolant, 400k random points: source - working in "
          f"[{diff.min():.1f}, {diff.max():.1f}] m, |.| 99th percentile {np.percentile(np.abs(diff), 99):.1f} m")
    for r in (90.0, 180.0, 270.0, 450.0):
        times = []
        for _ in range(3):
            t0 = time.process_time()
            t = sample_terrain({"kind": "dem", "sample": "jacksboro", "resolution": r})
            times.append(time.process_time() - t0)
        node = (t.upper_heights - t.heights)
        print(f"resolution {r:5.0f} m: step {t.report['step']}, working grid {t.heights.shape}, per-cell bound "
              f"max {t.source_error_max:.2f} m mean {t.report.get('source_error_mean', 0.0):.2f} m, node envelope "
              f"median {float(np.median(node)):.2f} m, band width lost (2 ê) max {2 * float(node.max()):.1f} m; "
              f"load {statistics.median(times):.3f} s CPU (median of 3)")


def mosaic(km: float, planner: str | None = None) -> None:
    from pcaoa.uav.safety.validity import Validity
    from pcaoa.uav.scenario import scenario_from_dict
    from pcaoa.uav.world.sample_dem import mirrored_tiling, read_sample

    s = read_sample("jacksboro")
    span_lat = km / math.sqrt(2) / 111.0
    span_lon = km / math.sqrt(2) / (111.32 * math.cos(math.radians(s["lat_n"] - span_lat / 2)))
    off_lon, off_lat = max(0.01, 0.25 - span_lon / 2), max(0.01, 0.25 - span_lat / 2)  # across tile corners
    tiles = (math.ceil((off_lon + span_lon + 0.02) / 0.25), math.ceil((off_lat + span_lat + 0.02) / 0.25))
    with tempfile.TemporaryDirectory() as folder:
        t0 = time.perf_counter()
        paths = mirrored_tiling(folder, tiles=tiles, refine=3)
        print(f"{len(paths)} tiles {tiles} of 900 x 900 float32 samples written in {time.perf_counter() - t0:.1f} s")
        west, north = s["lon_w"] + off_lon, s["lat_n"] - off_lat
        doc = {"version": 1, "name": f"mosaic-{km:g}km", "terrain": {"kind": "dem", "path": folder},
               "bbox": [west - 0.005, north - span_lat - 0.01, west + span_lon + 0.01, north + 0.005],
               "start": {"lat": north - 0.005, "lon": west + 0.005, "alt_agl": 60.0},
               "goal": {"lat": north - span_lat, "lon": west + span_lon, "alt_agl": 60.0},
               "clearance": 30.0, "agl_max": 120.0}
        c0 = time.process_time()
        sc = scenario_from_dict(doc)
        load = time.process_time() - c0
        t = sc.terrain
        n = int(np.linalg.norm(sc.goal[:2] - sc.start[:2]) // 30.0) + 1
        xy = np.linspace(sc.start[:2], sc.goal[:2], n)
        poly = np.column_stack([xy, t.envelope(xy[:, 0], xy[:, 1])[1] + 60.0])
        c0 = time.process_time()
        proof = Validity(sc).prove_polyline(poly)
        prove = time.process_time() - c0
        if planner:
            from pcaoa.errors import PcaoaError
            from pcaoa.uav import plan

            cpu = []
            try:
                for _ in range(3):
                    c0 = time.process_time()
                    p = plan(sc, planner, seed=1)
                    cpu.append(time.process_time() - c0)
            except PcaoaError as exc:
                print(f"plan ({planner}): refused: {exc}")
            else:
                print(f"plan ({planner}): {statistics.median(cpu):.2f} s CPU (median of 3; first {cpu[0]:.2f} s), "
                      f"feasible {p.feasible}, "
                      f"certification {p.certification.status}, length {p.length / 1000.0:.2f} km"
                      + ("" if p.feasible else f" ({p.certification.reason})"))
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    length = float(np.linalg.norm(sc.goal[:2] - sc.start[:2])) / 1000.0
    print(f"{length:.1f} km diagonal: window {t.report['source_shape']} samples of {t.report['tiles']} tiles, "
          f"spacing {t.dx:.1f} x {t.dy:.1f} m, scale error {100 * t.report['scale_error']:.2f} %; scenario load "
          f"{load:.2f} s CPU; proof of a {n}-vertex polyline {prove:.2f} s CPU ({proof.status}, lower "
          f"{proof.lower_bound:.2f}); peak RSS {rss:.0f} MB")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("jacksboro", "mosaic"))
    ap.add_argument("--km", type=float, default=100.0)
    ap.add_argument("--plan", default=None, help="also plan the mission with this planner (e.g. corridor)")
    a = ap.parse_args(argv)
    jacksboro() if a.what == "jacksboro" else mosaic(a.km, a.plan)
    return 0


if __name__ == "__main__":
    sys.exit(main())
