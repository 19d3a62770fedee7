"""``pcaoa reference``: certified lower bound and reference optimum of a scenario (SPEC §9.5)."""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

from ._args import add_json, add_quiet, add_scenario, check_out_dir
from ._progress import ticker


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "reference",
        help="lower bounds and a certified near-optimal path of a scenario",
        description="Compute lb0 = |SG|, the certified cut lower bound lb1 and the length ub of a certified "
        "feasible near-optimal path, so that lb0 <= lb1 <= optimum <= ub. Results are cached per "
        "scenario (cache directory: $PCAOA_CACHE_DIR, else $XDG_CACHE_HOME/pcaoa, else ~/.cache/pcaoa). "
        "The first computation of a preset takes 10-30 s; where routes twist between obstacles and a "
        "chain of planes is grown, up to about 3 min.",
    )
    add_scenario(p)
    add_json(p, "print JSON (with the ub path) instead of text")
    add_quiet(p, "no progress line on the terminal")
    p.add_argument("--no-cache", action="store_true", help="recompute and do not write the cache")
    p.add_argument("--cache-dir", default=None, type=lambda t: check_out_dir(t, "--cache-dir"),
                   help="cache directory (overrides $PCAOA_CACHE_DIR)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..uav.planners.reference import compute_reference
    from ..uav.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    t0 = time.perf_counter()
    with ticker(f"reference of {scenario.name!r} (10 s to a few minutes the first time, cached after)",
                quiet=args.quiet or args.json):
        ref = compute_reference(scenario, cache_dir=args.cache_dir, use_cache=not args.no_cache)
    wall = time.perf_counter() - t0
    if args.json:
        doc = ref.to_dict()
        doc["cached"] = ref.cached
        doc["wall_s"] = wall
        print(json.dumps(doc, indent=2))
        return 0
    cert = ref.certificate
    print(f"reference for scenario {ref.scenario!r}" + ("  (from cache)" if ref.cached else ""))
    if ref.infeasible:
        print(f"  lb0 = |SG|          {ref.lb0:.6f}")
        print("  no feasible path exists: a vertical plane between start and goal has no point above the "
              "terrain + clearance inside the box (certified)")
        print(f"  time: {ref.time_s:.2f} s computed")
        return 0
    print(f"  lb0 = |SG|          {ref.lb0:.6f}")
    print(f"  lb1 (cut bound)     {ref.lb1:.6f}")
    ub = f"{ref.ub:.6f}" if ref.feasible else "none found"
    print(f"  ub  (certified)     {ub}   feasible: {ref.feasible}, "
          f"min clearance {cert.get('min_clearance', float('nan')):.3g}")
    print(f"  bracket (ub-lb1)/lb1  {100 * ref.bracket:.4f} %")
    print(f"  ub path: {len(ref.path)} vertices, max climb {cert.get('max_climb_deg', float('nan')):.1f} deg, "
          f"max turn {cert.get('max_turn_deg', float('nan')):.1f} deg (honours the climb, descent and turn limits set)")
    print(f"  time: {ref.time_s:.2f} s computed" + (f", {wall:.3f} s to load" if ref.cached else ""))
    return 0
