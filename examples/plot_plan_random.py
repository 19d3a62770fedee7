"""
Plan on a generated scenario
============================

``random_scenario`` makes a valid scenario document with random peaks, start and goal anywhere
above the terrain (not on the diagonal) and optional threat cylinders: terrain no test was tuned
on. The same document can be saved and planned with ``pcaoa plan -s FILE``.
"""

import matplotlib.pyplot as plt
import numpy as np

from pcaoa.uav import random_scenario, scenario_from_dict
from pcaoa.uav.planner import plan

doc = random_scenario(7, peaks=8, threats=2)
scenario = scenario_from_dict(doc)
p = plan(scenario, seed=1)
print(p.summary())

x = np.linspace(*scenario.bounds[0], 120)
y = np.linspace(*scenario.bounds[1], 120)
X, Y = np.meshgrid(x, y)
fig, ax = plt.subplots(figsize=(5.5, 5))
cs = ax.contourf(X, Y, scenario.terrain.height(X, Y), levels=20, cmap="terrain")
fig.colorbar(cs, ax=ax, label="terrain height")
for t in scenario.threats:
    ax.add_patch(plt.Circle((t.x, t.y), t.radius, color="red", alpha=0.35))
ax.plot(p.path[:, 0], p.path[:, 1], "k-", lw=2, label=f"plan, length {p.length:.1f}")
ax.plot(*scenario.start[:2], "go", label="start")
ax.plot(*scenario.goal[:2], "r*", ms=12, label="goal")
ax.set_aspect("equal")
ax.legend(loc="lower right")
fig.tight_layout()
