"""BENCHMARKS.md "Start-up of pcaoa plan": cold new-process CPU of ``pcaoa plan`` on every preset (issue 22).

Usage::

    PYTHONPATH=src nice python benchmarks/startup.py [out.json] [--runs N] [--bytecode cached|env]

Each run is a new process ``python -m pcaoa plan [-s PRESET] [--no-plots] -q -o TMP`` with
``PCAOA_CACHE_DIR`` pointing at an empty temporary folder (nothing cached from an earlier plan);
its CPU is the child's user + system time (``os.wait4``). The peer in the same run, interleaved
with the plans, is ``python -c "import numpy"`` (interpreter start and numpy, the least any
numpy program pays), so the ratio ``plan / peer`` is comparable across machines and loads.

Bytecode: a pip-installed pcaoa has its ``.pyc`` files. ``--bytecode cached`` (default) sets
``PYTHONPYCACHEPREFIX`` to a private folder filled by one untimed warm-up run, so no module is
compiled in the timed runs; ``--bytecode env`` keeps the environment as it is (with
``PYTHONDONTWRITEBYTECODE=1`` and a source checkout every pcaoa module is compiled in every run,
about 0.3 s more).

Besides the totals, one extra run per preset reports the phases inside the process
(``time.process_time``): the CLI import, ``_plan`` (planner and proof, with the modules they import
lazily), the mission report (``_mission``), the outputs (``_write``: plan.json, PNGs, plan.html),
and the import alone of every module that run had loaded (a separate process).

Last, the fixed first-plan costs of a 10 km real-DEM mission (:func:`mission_10km`): its first
plan in a new process as ``real_missions.py`` times it, and with the imports excluded.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PRESETS = (None, "paper", "ridge", "pass", "dense", "jacksboro")  # None: the no-argument default run

_PHASES = r"""
import json, sys, time
t0 = time.process_time()
marks = {}
import pcaoa.cli as cli
import pcaoa.cli.plan as P
marks["cli import"] = time.process_time() - t0
def wrap(name):
    f = getattr(P, name)
    def w(*a, **k):
        t = time.process_time()
        try:
            return f(*a, **k)
        finally:
            marks[name] = marks.get(name, 0.0) + time.process_time() - t
    setattr(P, name, w)
for name in ("_plan", "_mission", "_write"):
    wrap(name)
cli.main(sys.argv[2:])
marks["in process"] = time.process_time() - t0
open(sys.argv[1], "w").write(json.dumps({"marks": marks, "modules": sorted(sys.modules)}))
"""

_IMPORTS = r"""
import importlib, json, sys, time
t0 = time.process_time()
for m in json.load(open(sys.argv[1]))["modules"]:
    if not m.endswith("__main__") and not m.startswith("_"):
        try:
            importlib.import_module(m)
        except Exception:
            pass
print(time.process_time() - t0)
"""


def child_cpu(cmd: list[str], env: dict[str, str]) -> float:
    """User + system CPU seconds of one child process (it must exit 0)."""
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    err = p.stderr.read().decode(errors="replace") if p.stderr else ""
    if status != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {err[-400:]}")
    return usage.ru_utime + usage.ru_stime


def plan_cmd(preset: str | None, plots: bool, out: str) -> list[str]:
    cmd = [sys.executable, "-m", "pcaoa", "plan"] + ([] if preset is None else ["-s", preset])
    return cmd + ([] if plots else ["--no-plots"]) + ["-q", "-o", out]


def environment(bytecode: str, pyc_dir: str) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src")] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep)
                                                              if p])
    if bytecode == "cached":
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = pyc_dir
    return env


def measure(preset: str | None, plots: bool, runs: int, env: dict[str, str]) -> dict[str, Any]:
    """Median CPU of ``runs`` cold plans and of the peer, interleaved."""
    plan_s, peer_s = [], []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as d:
            e = dict(env, PCAOA_CACHE_DIR=os.path.join(d, "cache"))
            peer_s.append(child_cpu([sys.executable, "-c", "import numpy"], e))
            plan_s.append(child_cpu(plan_cmd(preset, plots, os.path.join(d, "out")), e))
    med, peer = statistics.median(plan_s), statistics.median(peer_s)
    return {"preset": preset or "(default)", "plots": plots, "runs": runs, "cpu_median_s": med,
            "cpu_min_s": min(plan_s), "cpu_max_s": max(plan_s), "peer_median_s": peer, "ratio_to_peer": med / peer}


def phases(preset: str | None, plots: bool, env: dict[str, str]) -> dict[str, float]:
    """The in-process phases of one cold plan and the import-only CPU of the modules it loaded."""
    with tempfile.TemporaryDirectory() as d:
        e = dict(env, PCAOA_CACHE_DIR=os.path.join(d, "cache"))
        rec = os.path.join(d, "phases.json")
        args = plan_cmd(preset, plots, os.path.join(d, "out"))[3:]
        subprocess.run([sys.executable, "-c", _PHASES, rec, *args], env=e, check=True, stdout=subprocess.DEVNULL)
        marks = json.loads(Path(rec).read_text())["marks"]
        out = subprocess.run([sys.executable, "-c", _IMPORTS, rec], env=e, check=True, capture_output=True, text=True)
        marks["imports alone"] = float(out.stdout.strip())
    return {k: round(v, 3) for k, v in marks.items()}


_MISSION = r"""
import importlib, json, sys, time
sys.path.insert(0, sys.argv[1])
from _real_dem import mission
from pcaoa.uav.planner import plan
mode, heading, rec = sys.argv[2], float(sys.argv[3]), sys.argv[4]
if mode == "imports excluded":
    for m in json.load(open(rec))["modules"]:
        if not m.endswith("__main__") and not m.startswith("_"):
            try:
                importlib.import_module(m)
            except Exception:
                pass
sc = mission(10.0, clearance=30.0, angle_deg=heading)
t = time.process_time(); p = plan(sc); first = time.process_time() - t
t = time.process_time(); plan(sc); again = time.process_time() - t
out = {"first_s": first, "again_s": again, "proven": bool(p.feasible and p.certification.proven), "length": p.length}
if mode == "as is":
    out["modules"] = sorted(sys.modules)
    json.dump(out, open(rec, "w"))
print(json.dumps({k: v for k, v in out.items() if k != "modules"}))
"""


def mission_10km(env: dict[str, str], headings: tuple[float, ...] = (0.0, 30.0, 60.0, 90.0)) -> list[dict[str, Any]]:
    """A 10 km jacksboro band mission (``benchmarks/_real_dem.py``, clearance 30, 20° limits) per heading.

    ``as is``: the first plan in a new process with the scenario built (as in ``real_missions.py``'s
    ``cold``: it includes the modules the plan imports lazily, scipy's among them); ``imports
    excluded``: the same after importing every module the first run had loaded (the goal's "imports
    excluded"); ``again_s``: a second plan of the same scenario in that process.
    """
    rows = []
    for heading in headings:
        with tempfile.TemporaryDirectory() as d:
            rec = os.path.join(d, "mods.json")
            for mode in ("as is", "imports excluded"):
                out = subprocess.run([sys.executable, "-c", _MISSION, str(HERE), mode, str(heading), rec], env=env,
                                     check=True, capture_output=True, text=True)
                rows.append({"heading": heading, "mode": mode, **json.loads(out.stdout.strip().splitlines()[-1])})
    return rows


def table(rows: list[dict[str, Any]]) -> str:
    lines = ["| preset | outputs | CPU median (min–max) s | peer `import numpy` s | ratio |",
             "|---|---|---:|---:|---:|"]
    for r in rows:
        what = "PNGs + plan.html" if r["plots"] else "`--no-plots`"
        lines.append(f"| {r['preset']} | {what} | {r['cpu_median_s']:.2f} ({r['cpu_min_s']:.2f}–{r['cpu_max_s']:.2f}) "
                     f"| {r['peer_median_s']:.2f} | {r['ratio_to_peer']:.1f} |")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    runs = int(argv[argv.index("--runs") + 1]) if "--runs" in argv else 5
    bytecode = argv[argv.index("--bytecode") + 1] if "--bytecode" in argv else "cached"
    if bytecode not in ("cached", "env"):
        raise SystemExit("--bytecode is cached or env")
    rest = [a for i, a in enumerate(argv) if not a.startswith("--") and (i == 0 or argv[i - 1] not in
                                                                       ("--runs", "--bytecode"))]
    out = Path(rest[0]) if rest else HERE / "results" / "startup.json"
    with tempfile.TemporaryDirectory() as pyc:
        env = environment(bytecode, pyc)
        with tempfile.TemporaryDirectory() as d:  # the warm-up run writes the .pyc files (cached mode)
            for preset in ("paper", "jacksboro"):
                subprocess.run(plan_cmd(preset, True, os.path.join(d, str(preset))), env=env, check=True,
                               stdout=subprocess.DEVNULL)
        load0 = os.getloadavg()
        t0 = time.time()
        rows = [measure(p, plots, runs, env) for plots in (False, True) for p in PRESETS]
        detail = {f"{p or '(default)'}{'' if plots else ' --no-plots'}": phases(p, plots, env)
                  for plots in (False, True) for p in PRESETS}
        missions = mission_10km(env)
        load1 = os.getloadavg()
    doc = {"bytecode": bytecode, "python": sys.version.split()[0], "runs": runs, "load_start": load0,
           "load_end": load1, "wall_s": time.time() - t0, "rows": rows, "phases": detail, "mission_10km": missions}
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    print(f"bytecode {bytecode}, {runs} runs each, load {load0[0]:.1f} -> {load1[0]:.1f}")
    print(table(rows))
    for k, v in detail.items():
        print(f"  {k}: " + ", ".join(f"{n} {s:.3f}" for n, s in v.items()))
    for mode in ("as is", "imports excluded"):
        rs = [r for r in missions if r["mode"] == mode]
        print(f"10 km mission, {mode}: first plan median {statistics.median(r['first_s'] for r in rs):.3f} s "
              f"(max {max(r['first_s'] for r in rs):.3f}), again {statistics.median(r['again_s'] for r in rs):.3f} s, "
              f"proven {sum(r['proven'] for r in rs)}/{len(rs)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
