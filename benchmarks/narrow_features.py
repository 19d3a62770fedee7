"""BENCHMARKS.md "Narrow features": ``corridor`` against the reference on generated narrow passages (issue 22).

Usage::

    PYTHONPATH=src nice python benchmarks/narrow_features.py [out.json] [--seeds 0,1,2,3,4]
        [--families saddle,slalom,...] [--repeat 3] [--refs earlier.json]

Worlds: the generator of ``tests/benchmarks/narrow_features.py`` (walls of threat cylinders with
offset gaps, a ridge with a narrow saddle, a slalom between peaks, a box ceiling below a massif,
a 400 x 400 DEM of 1 m cells), each with several seeds.

Per world: ``plan(scenario, "corridor", seed=1)`` (its proof is the plan's own, SPEC §9.7), its CPU
time (``time.process_time``, median of ``--repeat`` runs in this process after one warm-up plan),
and the reference (:func:`~pcaoa.uav.planners.reference.compute_reference`: ``ub`` the certified feasible
path's length, ``lb1`` the cut lower bound), cached in ``PCAOA_REF_CACHE`` (default: the reference's
own cache). The reference's default lattice (spacing 2) finds no route through the walls of threats
(``ub = inf``); for that family it is also run with ``lattice_spacing = 1`` (``ub1``). The gap is
``corridor / ub - 1`` (negative: corridor is shorter than the reference's path), and
``corridor / lb1 - 1`` bounds the distance to the optimum from above. ``--refs`` takes ``lb1``, ``ub``
(and ``ub1``) from an earlier output of this script instead of the reference (to measure a corridor
change against the same numbers when the reference's cache was invalidated by a new reference version).

Where corridor loses is shown per world by its stages: the lattice route after shortcutting, the
tightened corridor, the shortest fitted (smooth) curve and the candidate the proof chose.
"""

from __future__ import annotations

import json
import math
import os
import statistics
import sys
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "benchmarks"))

FAMILIES = ("threat_walls", "saddle", "slalom", "low_ceiling", "fine_dem")


def _scenario(family: str, seed: int) -> Any:
    from narrow_features import GENERATORS

    from pcaoa.uav.scenario import Scenario, scenario_from_dict

    sc = GENERATORS[family](seed)
    return sc if isinstance(sc, Scenario) else scenario_from_dict(sc)


def _stages(p: Any) -> dict[str, Any]:
    """Lengths along corridor's stages: where it loses against the reference."""
    st = p.params.get("stages", {})
    g = st.get("global", {})
    routes = g.get("routes", [])
    fits = [f["length"] for f in st.get("fit", {}).get("corridors", []) if "length" in f]
    return {"shortcut": min((r["shortcut_length"] for r in routes), default=math.nan),
            "corridor": min(g.get("lengths", []) or [math.nan]),
            "fit": min(fits, default=math.nan),
            "chosen": p.params.get("chosen"), "n_control": p.params.get("n_control_used"),
            "reason": p.params.get("reason")}


def _corridor(sc: Any, repeat: int) -> tuple[Any, float]:
    from pcaoa.uav.planner import plan

    cpu = []
    for _ in range(repeat):
        t = time.process_time()
        p = plan(sc, "corridor", seed=1)
        cpu.append(time.process_time() - t)
    return p, statistics.median(cpu)


def _reference(sc: Any, cache: Path | None, **kw: Any) -> tuple[Any, float]:
    from pcaoa.uav.planners.reference import compute_reference

    t = time.process_time()
    ref = compute_reference(sc, cache_dir=cache, **kw)
    return ref, (math.nan if ref.cached else time.process_time() - t)


def run(family: str, seed: int, *, repeat: int, cache: Path | None, refs: dict[tuple[str, int], Any] | None = None
        ) -> dict[str, Any]:
    """One world: corridor, the reference (or its numbers from ``refs``), and the gaps."""
    sc = _scenario(family, seed)
    p, cpu = _corridor(sc, repeat)
    row: dict[str, Any] = {"family": family, "seed": seed, "feasible": bool(p.feasible),
                           "proven": bool(p.certification.proven), "length": float(p.length) if p.feasible else None,
                           "cpu_s": cpu, **_stages(p)}
    if refs is not None:
        row.update({k: refs[family, seed][k] for k in ("lb1", "ub", "ub1") if k in refs[family, seed]})
    else:
        ref, ref_cpu = _reference(sc, cache)
        row.update(lb1=ref.lb1, ub=ref.ub, ref_cpu_s=ref_cpu)
        if family == "threat_walls":  # the default lattice misses the gaps: a finer one for a finite ub
            ref1, ref1_cpu = _reference(sc, cache, lattice_spacing=1.0)
            row.update(ub1=ref1.ub, ref1_cpu_s=ref1_cpu)
    best_ub = min(row["ub"], row.get("ub1", math.inf))
    L = row["length"]
    row["gap_ub"] = (L / best_ub - 1.0) if L is not None and math.isfinite(best_ub) else None
    row["gap_lb1"] = (L / row["lb1"] - 1.0) if L is not None and math.isfinite(row["lb1"]) else None
    return row


def _pct(v: float | None) -> str:
    return "—" if v is None or not math.isfinite(v) else f"{100.0 * v:+.2f} %"


def table(rows: list[dict[str, Any]]) -> str:
    """The per-world table and the per-family summary (markdown)."""
    out = ["| world | corridor | proven | ub | corridor / ub − 1 | corridor / lb1 − 1 | chosen | CPU s |",
           "|---|---:|:---:|---:|---:|---:|---|---:|"]
    for r in rows:
        ub = min(r["ub"], r.get("ub1", math.inf))
        L = "infeasible" if r["length"] is None else f"{r['length']:.3f}"
        out.append(f"| {r['family']}-{r['seed']} | {L} | {'yes' if r['proven'] else 'no'} | "
                   f"{ub:.3f} | {_pct(r['gap_ub'])} | {_pct(r['gap_lb1'])} | {r['chosen']} | {r['cpu_s']:.2f} |")
    out += ["", "| family | worlds | proven | worst corridor / ub − 1 | median | median CPU s |",
            "|---|---:|---:|---:|---:|---:|"]
    for fam in dict.fromkeys(r["family"] for r in rows):
        rs = [r for r in rows if r["family"] == fam]
        gaps = [r["gap_ub"] for r in rs if r["gap_ub"] is not None]
        out.append(f"| {fam} | {len(rs)} | {sum(r['proven'] for r in rs)} | {_pct(max(gaps, default=None))} | "
                   f"{_pct(statistics.median(gaps) if gaps else None)} | "
                   f"{statistics.median(r['cpu_s'] for r in rs):.2f} |")
    gaps = [r["gap_ub"] for r in rows if r["gap_ub"] is not None]
    if gaps:
        out.append(f"| all | {len(rows)} | {sum(r['proven'] for r in rows)} | {_pct(max(gaps))} | "
                   f"{_pct(statistics.median(gaps))} | {statistics.median(r['cpu_s'] for r in rows):.2f} |")
    return "\n".join(out)


def _arg(argv: list[str], name: str, default: str) -> str:
    return argv[argv.index(name) + 1] if name in argv else default


def main(argv: list[str]) -> None:
    import pcaoa.uav.planners.corridor  # noqa: F401  (registers the corridor planner)

    out = next((a for i, a in enumerate(argv) if a.endswith(".json") and (i == 0 or argv[i - 1] != "--refs")),
               str(HERE / "results" / "narrow_features.json"))
    seeds = [int(s) for s in _arg(argv, "--seeds", "0,1,2,3,4").split(",")]
    families = _arg(argv, "--families", ",".join(FAMILIES)).split(",")
    repeat = int(_arg(argv, "--repeat", "3"))
    cache = Path(os.environ["PCAOA_REF_CACHE"]) if "PCAOA_REF_CACHE" in os.environ else None
    refs = None
    if "--refs" in argv:
        refs = {(r["family"], r["seed"]): r for r in json.loads(Path(_arg(argv, "--refs", "")).read_text())["rows"]}
    load0 = os.getloadavg()
    _corridor(_scenario("low_ceiling", 99), 1)  # warm-up: imports, the LP solver
    rows = []
    for fam in families:
        for seed in seeds:
            r = run(fam, seed, repeat=repeat, cache=cache, refs=refs)
            rows.append(r)
            print(f"{fam}-{seed}: corridor {r['length']} proven {r['proven']} ub {r['ub']} "
                  f"{'ub1 ' + str(r['ub1']) + ' ' if 'ub1' in r else ''}gap {_pct(r['gap_ub'])} "
                  f"[shortcut {r['shortcut']:.3f} corridor {r['corridor']:.3f} fit {r['fit']:.3f} "
                  f"chosen {r['chosen']}] cpu {r['cpu_s']:.2f} s", flush=True)
    doc = {"load": [load0, os.getloadavg()], "seeds": seeds, "repeat": repeat, "rows": rows}
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(doc, indent=1, default=float))
    print(table(rows))
    print(f"load {load0[0]:.1f} -> {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main(sys.argv[1:])
