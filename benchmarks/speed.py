"""Per-run time of pcaoa's optimizers against mealpy's, measured in the same run.

Usage::

    python benchmarks/speed.py            # full: median of 7 runs each
    python benchmarks/speed.py --runs 3   # quicker
    python benchmarks/speed.py --write    # also update the table in BENCHMARKS.md

Settings are equal on both sides: 30-D sphere (F1, [-100, 100]^30), 500 iterations,
population 40, the same algorithm parameters. mealpy 3.x is installed into its own
virtual environment (``.bench-venv``, created on first use, git-ignored) so that its
pinned dependencies never touch the project's environment; it is timed by a child
process that this script starts, right after ours, on the same machine.

Each run is timed twice: wall clock (``perf_counter``) and the process's CPU time
(``process_time``). On a shared, loaded machine the wall time is inflated by waiting
for a core; the CPU time is not (much), so the speed-ups are taken from CPU times and
the load average (``os.getloadavg``) is printed with the table.

The compact optimizers' state size (bytes of NumPy state) is printed for several
dimensions to show that it grows as O(d) and does not depend on a population.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
VENV = ROOT / ".bench-venv"
MEALPY = "mealpy==3.0.3"
DIM, ITER, POP = 30, 500, 40

#: our name -> (mealpy module, class, mealpy kwargs, our params): equal settings on both sides
PEERS = {
    # mealpy refuses moa_max = 1.0 (its open range (0.41, 1.0)); both sides run 0.999
    "aoa": ("AOA", "OriginalAOA", {"alpha": 5, "miu": 0.499, "moa_min": 0.2, "moa_max": 0.999},
            {"moa_max": 0.999}),
    "sca": ("SCA", "OriginalSCA", {}, {}),
    "mvo": ("MVO", "OriginalMVO", {"wep_min": 0.2, "wep_max": 1.0}, {}),
    # mealpy refuses Table 2's w = 1.2 (its range (0, 1)); both sides run w = 0.9
    "pso": ("PSO", "OriginalPSO", {"c1": 2.0, "c2": 2.0, "w": 0.9}, {"w": 0.9}),
    "ssa": ("SSO", "OriginalSSO", {}, {}),  # mealpy's salp swarm is SSO; its SSA is another algorithm
}
#: ``@numpy``: the same optimizer with the numba kernels turned off (``PCAOA_NUMBA=0``), timed in this run too
OURS_ONLY = ["caoa", "pcaoa", "pcaoa@numpy", "pcaoa:elitist", "pcaoa:elitist@numpy"]

CHILD = r"""
import json, sys, time, statistics
import numpy as np
from mealpy import FloatVar
spec = json.loads(sys.argv[1])
out = {}
for name, (mod, cls, kw, _) in spec["peers"].items():
    import mealpy
    Alg = getattr(getattr(mealpy, mod), cls)
    times, cpu = [], []
    for seed in range(spec["runs"]):
        prob = {"obj_func": lambda x: float(np.sum(x * x)),
                "bounds": FloatVar(lb=(-100.0,) * spec["dim"], ub=(100.0,) * spec["dim"]),
                "minmax": "min", "log_to": None}
        alg = Alg(epoch=spec["iter"], pop_size=spec["pop"], **kw)
        t0, c0 = time.perf_counter(), time.process_time()
        alg.solve(prob, seed=seed)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    out[name] = {"median_s": statistics.median(times), "median_cpu_s": statistics.median(cpu), "times": times}
print(json.dumps(out))
"""


def ensure_venv() -> Path:
    py = VENV / "bin" / "python"
    if not py.exists():
        print(f"creating {VENV} with {MEALPY} (first use only) ...", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", MEALPY], check=True)
    return py


def time_ours(names: list[str], runs: int) -> dict[str, dict]:
    import pcaoa

    def sphere(X: np.ndarray) -> np.ndarray:
        return np.sum(X * X, axis=1)

    out = {}
    for label in names:
        spec, _, path = label.partition("@")
        name, _, variant = spec.partition(":")
        if name not in pcaoa.list_optimizers():
            continue
        params = dict(PEERS[name][3]) if name in PEERS else {}
        if variant:
            params["variant"] = variant
        saved = os.environ.pop("PCAOA_NUMBA", None)
        if path == "numpy":
            os.environ["PCAOA_NUMBA"] = "0"
        try:
            # warm-up (30 iterations: every compiled kernel is loaded, communications included)
            pcaoa.minimize(sphere, [(-100, 100)] * DIM, algorithm=name, max_iter=30, rng=0, **params)
            times, cpu, fes, values = [], [], 0, []
            for seed in range(runs):
                t0, c0 = time.perf_counter(), time.process_time()
                res = pcaoa.minimize(sphere, [(-100, 100)] * DIM, algorithm=name, max_iter=ITER, rng=seed, **params)
                times.append(time.perf_counter() - t0)
                cpu.append(time.process_time() - c0)
                fes = res.nfev
                values.append(float(res.fun).hex())
        finally:
            os.environ.pop("PCAOA_NUMBA", None)
            if saved is not None:
                os.environ["PCAOA_NUMBA"] = saved
        out[label] = {"median_s": statistics.median(times), "median_cpu_s": statistics.median(cpu),
                      "times": times, "cpu": cpu, "nfev": fes, "values": values}
    return out


def first_use() -> dict[str, float]:
    """CPU seconds of a new process's first PCAOA run (30-D, 30 iterations), with and without numba.

    With numba the kernels come from numba's on-disk cache (compiled by the runs above);
    the cost is importing numba and loading them. Measured in child processes.
    """
    code = ("import time, numpy as np; c = time.process_time(); import pcaoa; "
            "pcaoa.minimize(lambda X: np.sum(X * X, axis=1), [(-100, 100)] * 30, algorithm='pcaoa', "
            "max_iter=30, rng=0); print(time.process_time() - c)")
    out = {}
    for label, flag in (("numba", "1"), ("numpy", "0")):
        env = dict(os.environ, PCAOA_NUMBA=flag, PYTHONPATH=str(ROOT / "src"))
        runs = [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                                     check=True).stdout.split()[-1]) for _ in range(3)]
        out[label] = statistics.median(runs)
    return out


def state_sizes() -> list[tuple[str, int, int]]:
    import pcaoa

    rows = []
    for name in ("aoa", "caoa", "pcaoa"):
        cls = pcaoa.get_optimizer(name)
        for d in (10, 100, 1000):
            p = pcaoa.Problem(lambda X: np.sum(X * X, axis=1), [(-1, 1)] * d)
            opt = cls(p, max_iter=10, rng=0)
            X = opt.ask()
            opt.tell(X, p(X))  # after initialisation
            rows.append((name, d, opt.state_nbytes()))
    return rows


def render(ours: dict, peers: dict, sizes: list, runs: int, load: tuple[float, float],
           first: dict[str, float] | None = None) -> str:
    lines = [
        f"Per-run time, 30-D sphere, {ITER} iterations, population 40, median of {runs} runs, "
        "measured by `python benchmarks/speed.py` in one invocation (mealpy 3.0.3 in its own venv, timed by a "
        "child process right after ours). Equal settings; where mealpy refuses a value both sides run the "
        "nearest one it accepts (AOA moa_max 0.999, PSO w 0.9). mealpy calls the objective once per "
        "solution (its design); ours evaluates a batch per iteration. Wall = `perf_counter`, CPU = "
        f"`process_time` of the process; 1-min load average {load[0]:.1f} at the start, {load[1]:.1f} at the end "
        "(2 cores): wall times are inflated by the load, the speed-ups use CPU times.",
        "",
        "| algorithm | pcaoa wall (s) | pcaoa CPU (s) | FEs | mealpy class | mealpy wall (s) | mealpy CPU (s) "
        "| speed-up (CPU) |",
        "|---|---:|---:|---:|---|---:|---:|---:|",
    ]
    for name, r in ours.items():
        if name in PEERS and name in peers:
            m = peers[name]
            lines.append(f"| {name} | {r['median_s']:.4f} | {r['median_cpu_s']:.4f} | {r['nfev']} | "
                         f"{PEERS[name][1]} | {m['median_s']:.3f} | {m['median_cpu_s']:.3f} | "
                         f"{m['median_cpu_s'] / r['median_cpu_s']:.0f}x |")
        else:
            lines.append(f"| {name} | {r['median_s']:.4f} | {r['median_cpu_s']:.4f} | {r['nfev']} | - | - | - | - |")
    if "pcaoa" in ours and "aoa" in ours:
        ratio = ours["pcaoa"]["median_cpu_s"] / ours["aoa"]["median_cpu_s"]
        lines += ["", f"PCAOA / AOA per-run CPU time in this invocation: {ratio:.2f}."]
    try:
        import numba

        kernels = f"numba {numba.__version__}"
    except ImportError:  # numba is the optional 'fast' extra
        kernels = "none (numba is not installed: the @numpy rows equal the others)"
    same = all(ours[f"{k}@numpy"]["values"] == ours[k]["values"] for k in ("pcaoa", "pcaoa:elitist")
               if k in ours and f"{k}@numpy" in ours)
    lines += ["", f"Compiled kernels: {kernels}. `@numpy` rows: the same optimizer with `PCAOA_NUMBA=0` (the "
              "NumPy path); the best values of every seed are "
              + ("identical bit for bit on both paths." if same else "**not** identical on both paths.")]
    if first:
        lines += [f"First PCAOA run in a new process (30 iterations, import of pcaoa included, CPU, median "
                  f"of 3): {first['numba']:.2f} s with numba (its import and the cached kernels), "
                  f"{first['numpy']:.2f} s without."]
    lines += ["", "State held by the optimizer after initialisation (bytes of NumPy arrays):", "",
              "| algorithm | d = 10 | d = 100 | d = 1000 |", "|---|---:|---:|---:|"]
    by = {}
    for name, d, b in sizes:
        by.setdefault(name, {})[d] = b
    for name, row in by.items():
        lines.append(f"| {name} | {row[10]} | {row[100]} | {row[1000]} |")
    return "\n".join(lines)


def write_section(text: str, tag: str = "speed") -> None:
    path = ROOT / "BENCHMARKS.md"
    begin, end = f"<!-- {tag}:begin -->", f"<!-- {tag}:end -->"
    doc = path.read_text() if path.exists() else "# Benchmarks\n"
    block = f"{begin}\n{text}\n{end}"
    if begin in doc and end in doc:
        doc = doc[: doc.index(begin)] + block + doc[doc.index(end) + len(end):]
    else:
        doc = doc.rstrip() + "\n\n" + block + "\n"
    path.write_text(doc)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--write", action="store_true", help="update BENCHMARKS.md")
    ap.add_argument("--no-mealpy", action="store_true", help="time pcaoa only")
    args = ap.parse_args()
    names = list(PEERS) + OURS_ONLY
    load0 = os.getloadavg()[0]
    ours = time_ours(names, args.runs)
    peers = {}
    if not args.no_mealpy:
        py = ensure_venv()
        spec = {"peers": {k: v for k, v in PEERS.items() if k in ours}, "runs": args.runs,
                "dim": DIM, "iter": ITER, "pop": POP}
        out = subprocess.run([str(py), "-c", CHILD, json.dumps(spec)], capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"mealpy child failed:\n{out.stderr}")
        peers = json.loads(out.stdout.strip().splitlines()[-1])
    first = first_use()
    text = render(ours, peers, state_sizes(), args.runs, (load0, os.getloadavg()[0]), first)
    print(text)
    if args.write:
        write_section(text)


if __name__ == "__main__":
    main()
