"""
Compare planners on one scenario
================================

Every planner goes through the same path model and the same proof of feasibility, so lengths and
times compare directly. ``corridor``, the default, searches a lattice for distinct corridors, fits
each with as many control points as it needs and proves the result; the others optimise five
control points. ``benchmarks/planners.py`` does this over many scenarios and seeds.
"""

import matplotlib.pyplot as plt

from pcaoa.uav import get_preset
from pcaoa.uav.planner import plan

scenario = get_preset("ridge")
rows = []
for name in ("corridor", "pcaoa", "aoa", "pso", "de"):
    p = plan(scenario, name, seed=2)
    rows.append((name, p.length, p.time_s, p.feasible))
    print(f"{name:6s} length {p.length:8.2f}  time {p.time_s:5.2f} s  feasible {p.feasible}")

fig, ax = plt.subplots(figsize=(6, 3.5))
for name, length, t, ok in rows:
    ax.scatter(t, length, s=60, marker="o" if ok else "x", label=name)
ax.set_xlabel("wall time (s)")
ax.set_ylabel("path length")
ax.legend()
fig.tight_layout()
