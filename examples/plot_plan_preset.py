"""
Plan a mission on a preset
==========================

``plan`` runs a planner on a scenario and proves the smoothed path clear of the terrain (plus
clearance), the threats and the box. The figures are the ones ``pcaoa plan`` writes.
"""

import tempfile
from pathlib import Path

import matplotlib.image as mpimg
import matplotlib.pyplot as plt

from pcaoa.uav.planner import plan
from pcaoa.viz.uav import write_plan_figures

p = plan("paper", seed=1)
print(p.summary())

out = Path(tempfile.mkdtemp())
files = write_plan_figures(p, out)
fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
for ax, name in zip(axes, ("plan.png", "profile.png"), strict=True):
    ax.imshow(mpimg.imread(out / name))
    ax.set_axis_off()
fig.tight_layout()
