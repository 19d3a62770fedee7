"""
The reference bound and the optimality gap
==========================================

``compute_reference`` brackets the optimum of a scenario: a certified lower bound ``lb1`` (no
feasible path is shorter) and ``ub``, the length of the best feasible path it finds. A plan's gap
to ``lb1`` is therefore an upper bound on how far it is from optimal.
"""

import matplotlib.pyplot as plt

from pcaoa.uav import get_preset
from pcaoa.uav.planner import plan
from pcaoa.uav.planners.reference import compute_reference

ref = compute_reference(get_preset("paper"))
print(f"lb0 = {ref.lb0:.3f} <= lb1 = {ref.lb1:.3f} <= optimum <= ub = {ref.ub:.3f}")

lengths = {}
for name in ("corridor", "pcaoa", "pso"):
    p = plan("paper", name, seed=1)
    lengths[name] = p.length
    print(f"{name:6s} length {p.length:.2f}, gap to lb1 <= {100 * (p.length / ref.lb1 - 1):.2f} %")

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.axhspan(ref.lb1, ref.ub, color="green", alpha=0.3, label="optimum lies here")
ax.bar(list(lengths), list(lengths.values()), color="steelblue")
ax.set_ylim(ref.lb1 * 0.98, max(lengths.values()) * 1.02)
ax.set_ylabel("path length")
ax.legend()
fig.tight_layout()
