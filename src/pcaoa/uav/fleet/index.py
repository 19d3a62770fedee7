"""A space-time index of a fleet: which pairs can come close, slab by slab of time (SPEC §9.9).

Time is cut into slabs of width ``w``; in each slab every vehicle that is airborne at some
instant of it is placed at its position at the slab's centre ``c``. Two vehicles ``a``, ``b``
with speeds bounded by ``v_a + v_b <= V`` that are more than ``r`` apart at ``c`` stay more than
``r - V w / 2`` apart over the whole slab (``|d'(t)| <= V``), so only the pairs within ``reach =
threshold + V w / 2`` at some centre (a :class:`scipy.spatial.cKDTree` ball query per slab) can
come within ``threshold``: every other pair is cleared with that bound. Positions before a
departure and after an arrival are clamped to the start and the goal, which keeps the speed
bound, and a vehicle counts in a slab only if it is airborne during it.

* :func:`candidate_pairs`: the pairs that may come within ``threshold`` at some instant (used
  by :func:`~pcaoa.uav.fleet.separation.prove_separation` and
  :func:`~pcaoa.uav.fleet.separation.find_conflicts`, instead of every pair);
* :class:`SlabIndex`: the same for one vehicle against all others on a fixed slab grid,
  updated in place as the deconfliction changes trajectories.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from .trajectory import Trajectory

__all__ = ["candidate_pairs", "SlabIndex"]

IntArray = NDArray[np.int64]
#: slabs per block of the index's coarse level (a box of the slab centres per row and block)
BLOCK = 16


def _span(trs: Sequence[Trajectory]) -> tuple[float, float]:
    return min(t.t_dep for t in trs), max(t.t_arr for t in trs)


def candidate_pairs(trajectories: Sequence[Trajectory], threshold: float, *, width: float | None = None
                    ) -> tuple[IntArray, float]:
    """Pairs ``(i, j)``, ``i < j``, that may be closer than ``threshold`` while both are airborne.

    Parameters
    ----------
    trajectories
        The fleet.
    threshold
        Distance of interest.
    width
        Slab width in seconds (default ``threshold / v_max``: the reach is then twice the threshold).

    Returns
    -------
    pairs : (k, 2) int array
        Sorted, unique.
    cleared : float
        A proven lower bound of the distance of every other pair while both are airborne
        (``threshold``; ``inf`` when fewer than two vehicles fly at once).
    """
    from scipy.spatial import cKDTree

    trs = list(trajectories)
    if len(trs) < 2:
        return np.zeros((0, 2), dtype=np.int64), float("inf")
    vmax = max(t.max_speed for t in trs)
    w = float(threshold / vmax) if width is None else float(width)
    lo, hi = _span(trs)
    n_slabs = max(1, int(np.ceil((hi - lo) / w)))
    centres = lo + (np.arange(n_slabs) + 0.5) * w
    reach = threshold + vmax * w  # V w / 2 with V <= 2 v_max
    dep = np.array([t.t_dep for t in trs])
    arr = np.array([t.t_arr for t in trs])
    P = np.stack([t.position(centres) for t in trs])  # (n, slabs, 3)
    airborne = (arr[:, None] >= centres - w / 2) & (dep[:, None] <= centres + w / 2)
    found: list[IntArray] = []
    for s in range(n_slabs):
        up = np.flatnonzero(airborne[:, s])
        if up.size < 2:
            continue
        pr = cKDTree(P[up, s]).query_pairs(reach, output_type="ndarray")
        if pr.size:
            found.append(np.sort(up[pr], axis=1))
    if not found:
        return np.zeros((0, 2), dtype=np.int64), float(threshold)
    pairs = np.unique(np.concatenate(found), axis=0)
    return pairs.astype(np.int64), float(threshold)


class SlabIndex:
    """Slab-centre positions of a fleet on a fixed time grid, for one-against-all queries.

    Parameters
    ----------
    grid
        The uniform time grid of the conflict detection.
    steps
        Grid steps per slab.
    threshold
        Distance of interest (the conflict threshold).
    vmax
        Largest speed of any vehicle (the slabs' reach uses ``2 vmax``).
    """

    def __init__(self, grid: NDArray[np.float64], steps: int, threshold: float, vmax: float) -> None:
        self.grid = np.asarray(grid, dtype=float)
        dt = float(self.grid[1] - self.grid[0]) if self.grid.size > 1 else 0.0
        self.starts = np.arange(0, self.grid.size, steps)
        self.lo = self.grid[self.starts]
        self.hi = self.grid[np.minimum(self.starts + steps - 1, self.grid.size - 1)]
        self.centres = 0.5 * (self.lo + self.hi)
        self.reach = float(threshold) + 2.0 * float(vmax) * 0.5 * (steps - 1) * dt
        self.steps = int(steps)
        self.rows: list[Trajectory | None] = []
        self.off = np.zeros(0, dtype=bool)  # row flies before the grid's start or after its end
        self.C = np.zeros((0, self.centres.size, 3))
        self.U = np.zeros((0, self.centres.size), dtype=bool)
        nb = -(-self.centres.size // BLOCK)
        self.B = np.zeros((0, nb, 2, 3))  # per block of BLOCK slabs: box of the airborne slab centres (lo, hi)

    def _row(self, tr: Trajectory) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        return tr.position(self.centres), (self.hi >= tr.t_dep) & (self.lo <= tr.t_arr)

    def _boxes(self, c: NDArray[np.float64], u: NDArray[np.bool_]) -> NDArray[np.float64]:
        """Per block, the box ``(lo, hi)`` of the airborne slab centres (empty: ``lo = inf > hi = -inf``)."""
        nb = self.B.shape[1]
        pad = nb * BLOCK - c.shape[0]
        cc = np.concatenate([c, np.zeros((pad, 3))]).reshape(nb, BLOCK, 3)
        uu = np.concatenate([u, np.zeros(pad, dtype=bool)]).reshape(nb, BLOCK, 1)
        return np.stack([np.where(uu, cc, np.inf).min(axis=1), np.where(uu, cc, -np.inf).max(axis=1)], axis=1)

    def set(self, j: int, t: Trajectory) -> None:
        """Make row ``j`` the slab-centre positions of ``t``."""
        self.C[j], self.U[j] = self._row(t)
        self.B[j] = self._boxes(self.C[j], self.U[j])
        self.rows[j] = t
        self.off[j] = t.t_dep < self.grid[0] or t.t_arr > self.grid[-1]

    def sync(self, trs: Sequence[Trajectory], skip: int | None = None) -> None:
        """Make row ``j`` the slab-centre positions of ``trs[j]`` (recomputed only for changed rows; not ``skip``)."""
        n = len(trs)
        if n > len(self.rows):
            grow = n - len(self.rows)
            self.rows += [None] * grow
            self.off = np.concatenate([self.off, np.zeros(grow, dtype=bool)])
            self.C = np.concatenate([self.C, np.zeros((grow, self.centres.size, 3))])
            self.U = np.concatenate([self.U, np.zeros((grow, self.centres.size), dtype=bool)])
            self.B = np.concatenate([self.B, np.zeros((grow,) + self.B.shape[1:])])
        rows = self.rows
        for j in [j for j, t in enumerate(trs) if rows[j] is not t]:
            if j != skip:
                self.set(j, trs[j])

    def outside(self, n: int, skip: int | None = None) -> bool:
        """Whether one of the first ``n`` rows (but ``skip``) flies outside the grid."""
        off = self.off[:n]
        return bool(off.any() if skip is None or skip >= n else off[:skip].any() or off[skip + 1:].any())

    def near(self, i: int, tr: Trajectory, n: int) -> IntArray:
        """Rows ``j != i`` among the first ``n`` that come within the reach of ``tr`` at some slab centre."""
        return self.close_slabs(i, tr, n)[0]

    def close_slabs(self, i: int, tr: Trajectory, n: int) -> tuple[IntArray, NDArray[np.bool_], int]:
        """:meth:`near` with, per row found, the slabs ``s0 + k`` at whose centre it is within reach.

        Returns ``(rows, close, s0)``, ``close[r, k]`` for row ``rows[r]`` and slab ``s0 + k``. Only in
        those slabs can the row come within ``threshold`` of ``tr`` (the bound of the module
        docstring), so a conflict search need not look anywhere else. A coarse level (the boxes of
        the slab centres per block of :data:`BLOCK` slabs, grown by the reach) picks the rows whose
        centres are compared.
        """
        empty = (np.zeros(0, dtype=np.int64), np.zeros((0, 0), dtype=bool), 0)
        c, u = self._row(tr)
        s = np.flatnonzero(u)
        if s.size == 0 or n == 0:
            return empty
        s0, s1 = int(s[0]), int(s[-1]) + 1
        b0, b1 = s0 // BLOCK, (s1 - 1) // BLOCK + 1
        q = self._boxes(c, u)[b0:b1]
        B = self.B[:n, b0:b1]
        r = self.reach
        touch = ((B[:, :, 0] <= q[None, :, 1] + r) & (B[:, :, 1] >= q[None, :, 0] - r)).all(axis=2)
        cand = np.flatnonzero(touch.any(axis=1))
        cand = cand[cand != i]
        if cand.size == 0:
            return empty
        diff = self.C[cand, s0:s1] - c[None, s0:s1]
        d2 = np.einsum("jsk,jsk->js", diff, diff)
        close = (d2 <= r**2) & self.U[cand, s0:s1] & u[None, s0:s1]
        hit = close.any(axis=1)
        return cand[hit].astype(np.int64), close[hit], s0
