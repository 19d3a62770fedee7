"""ACA: a layered-graph ant colony planner (SPEC §6, the paper's Table 2 parameters).

The start–goal corridor is cut by ``n_control`` vertical planes perpendicular to the
horizontal line S→D, at equal spacing. Each plane (a *layer*) carries a grid of nodes:
``lateral`` positions across the box and, at each, ``vertical`` altitudes from just
above the terrain to the box top. An ant walks S → layer 1 → … → layer n → D choosing
the next node with probability ``∝ τ^α η^β``, ``η = 1 / distance`` (Dorigo's Ant
System rule); its nodes become the control points of a path, smoothed and scored by
the same cost as every other planner (:class:`~pcaoa.uav.cost.PathCost`). Pheromone
evaporates by ``ρ`` and each ant deposits ``Q / cost`` on the edges it used.

References
----------
.. [1] M. Dorigo, V. Maniezzo, A. Colorni, "Ant system: optimization by a colony of
   cooperating agents", IEEE Trans. SMC-B 26(1), 1996.
.. [2] W. Wang et al., Neural Comput. Appl. (2023), Table 2 (40 ants, α = 10, β = 1,
   ρ = 0.1, Q = 1).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import BudgetError
from ...optimizers.params import Choice, Float, Int, Param
from ...result import History
from ..problem import UAVProblem
from ..safety.validity import validity_of
from ..scenario import Scenario
from .registry import PlannerOutput, check_planner_params, register_planner

__all__ = ["layer_nodes", "aca_planner", "ACA_DEFAULTS", "ACA_PARAMS"]

ACA_DEFAULTS: dict[str, Any] = {"ants": 40, "alpha": 10.0, "beta": 1.0, "rho": 0.1, "q": 1.0,
                                "lateral": 15, "vertical": 10, "default_iter": 100}


def layer_nodes(scenario: Scenario, n_layers: int, lateral: int = 15, vertical: int = 10,
                lift: float = 1.0) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Node grid of every layer.

    Returns
    -------
    nodes : ndarray (n_layers, lateral * vertical, 3)
    valid : ndarray of bool, same leading shape
        False where the terrain (plus clearance and ``lift``) reaches the box top.
    """
    b = np.asarray(scenario.bounds, dtype=float)
    S, D = np.asarray(scenario.start, float), np.asarray(scenario.goal, float)
    e = D[:2] - S[:2]
    if np.hypot(*e) == 0:
        e = np.array([1.0, 0.0])
    e = e / np.hypot(*e)
    nrm = np.array([-e[1], e[0]])
    frac = np.arange(1, n_layers + 1) / (n_layers + 1)
    centres = S[:2] + frac[:, None] * (D[:2] - S[:2])  # (L, 2)
    # lateral extent of each layer's line inside the box: c + t n, per axis
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (b[:2, 0] - centres) / nrm
        t2 = (b[:2, 1] - centres) / nrm
    lo = np.where(np.isfinite(t1), np.minimum(t1, t2), -np.inf).max(axis=1)
    hi = np.where(np.isfinite(t2), np.maximum(t1, t2), np.inf).min(axis=1)
    u = np.linspace(0.0, 1.0, lateral)
    t = lo[:, None] + (hi - lo)[:, None] * u  # (L, lateral)
    xy = centres[:, None, :] + t[..., None] * nrm  # (L, lateral, 2)
    xy[..., 0] = np.clip(xy[..., 0], b[0, 0], b[0, 1])
    xy[..., 1] = np.clip(xy[..., 1], b[1, 0], b[1, 1])
    z_lo = np.maximum(validity_of(scenario).terrain_floor(xy[..., 0], xy[..., 1]) + lift, b[2, 0])
    z_hi = b[2, 1]
    v = np.linspace(0.0, 1.0, vertical) if vertical > 1 else np.array([0.0])
    z = z_lo[..., None] + (z_hi - z_lo)[..., None] * v  # (L, lateral, vertical)
    valid = np.broadcast_to((z_lo <= z_hi)[..., None], z.shape)
    nodes = np.concatenate([np.broadcast_to(xy[..., None, :], (*z.shape, 2)), z[..., None]], axis=-1)
    L = n_layers
    return nodes.reshape(L, -1, 3), valid.reshape(L, -1).copy()


def _choose(logw: NDArray[np.float64], rng: np.random.Generator) -> NDArray[np.intp]:
    """One roulette draw per row of unnormalised log-weights (rows = ants)."""
    w = np.exp(logw - logw.max(axis=1, keepdims=True))
    c = np.cumsum(w, axis=1)
    r = rng.random(logw.shape[0]) * c[:, -1]
    return np.minimum((c < r[:, None]).sum(axis=1), logw.shape[1] - 1)


def aca_planner(scenario: Scenario, *, n_control: int = 5, rng: Any = None, max_iter: int | None = None,
                time_limit: float | None = None, ants: int = 40, alpha: float = 10.0, beta: float = 1.0,
                rho: float = 0.1, q: float = 1.0, lateral: int = 15, vertical: int = 10,
                ds: float | None = None, **cost_options: Any) -> PlannerOutput:
    """Ant colony on the layered graph; see the module docstring.

    Parameters
    ----------
    scenario
        The scenario.
    n_control
        Number of layers (= control points).
    rng
        Generator or seed.
    max_iter
        Colony iterations (default 100); FEs = ``ants × iterations``.
    time_limit
        Seconds (checked per iteration).
    ants, alpha, beta, rho, q
        Colony size, pheromone and heuristic exponents, evaporation, deposit (Table 2).
    lateral, vertical
        Node grid of each layer.
    ds
        Cost sample spacing (default 0.5 × scenario scale).
    **cost_options
        ``kind``, ``penalty``, ``margin``, ``weights`` of :class:`UAVProblem`.
    """
    checked = check_planner_params("aca", {"ants": ants, "alpha": alpha, "beta": beta, "rho": rho, "q": q,
                                           "lateral": lateral, "vertical": vertical, **cost_options})
    ants, alpha, beta, rho, q = (checked[k] for k in ("ants", "alpha", "beta", "rho", "q"))
    lateral, vertical = checked["lateral"], checked["vertical"]
    T = ACA_DEFAULTS["default_iter"] if max_iter is None else max_iter
    if isinstance(T, bool) or not isinstance(T, (int, np.integer)) or T < 1:
        raise BudgetError(f"max_iter must be a positive integer, got {max_iter!r}")
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    problem = UAVProblem(scenario, n_control, ds, **cost_options)
    nodes, valid = layer_nodes(scenario, n_control, lateral, vertical)
    L, K = valid.shape
    S = np.asarray(scenario.start, float)
    # heuristic eta = 1 / distance, as log eta; invalid nodes get -inf
    neg = np.where(valid, 0.0, -np.inf)
    log_eta0 = -np.log(np.maximum(np.linalg.norm(nodes[0] - S, axis=1), 1e-12)) + neg[0]  # (K,)
    log_eta = [-np.log(np.maximum(np.linalg.norm(nodes[i][:, None] - nodes[i + 1][None], axis=2), 1e-12))
               + neg[i + 1][None, :] for i in range(L - 1)]  # (K, K) each
    tau0 = np.ones(K)
    tau = [np.ones((K, K)) for _ in range(L - 1)]
    best_f, best_ctrl = np.inf, nodes[:, 0].copy()
    nits, fes, bests = [], [], []
    t_start = time.perf_counter()
    nfev = 0
    for it in range(1, T + 1):
        path_idx = np.empty((ants, L), dtype=np.intp)
        path_idx[:, 0] = _choose(np.broadcast_to(alpha * np.log(tau0) + beta * log_eta0, (ants, K)), gen)
        for i in range(L - 1):
            cur = path_idx[:, i]
            path_idx[:, i + 1] = _choose(alpha * np.log(tau[i][cur]) + beta * log_eta[i][cur], gen)
        ctrl = nodes[np.arange(L)[None, :], path_idx]  # (ants, L, 3)
        cost = problem.details(ctrl.reshape(ants, -1))["cost"]
        nfev += ants
        k = int(np.argmin(cost))
        if cost[k] < best_f:
            best_f, best_ctrl = float(cost[k]), ctrl[k].copy()
        # evaporation, then deposit Q / cost on every edge each ant used
        dep = q / np.maximum(cost, 1e-12)
        tau0 *= 1.0 - rho
        np.add.at(tau0, path_idx[:, 0], dep)
        for i in range(L - 1):
            tau[i] *= 1.0 - rho
            np.add.at(tau[i], (path_idx[:, i], path_idx[:, i + 1]), dep)
        floor = 1e-300  # keep log(tau) finite
        np.maximum(tau0, floor, out=tau0)
        for ti in tau:
            np.maximum(ti, floor, out=ti)
        nits.append(it)
        fes.append(nfev)
        bests.append(best_f)
        if time_limit is not None and time.perf_counter() - t_start >= time_limit:
            break
    history = History(np.asarray(nits, dtype=np.int64), np.asarray(fes, dtype=np.int64), np.asarray(bests))
    params = {"ants": ants, "alpha": alpha, "beta": beta, "rho": rho, "q": q, "lateral": lateral,
              "vertical": vertical, "max_iter": T}
    return PlannerOutput(control_points=best_ctrl, path=None, nfev=nfev, history=history, params=params)


#: parameters of the ``aca`` planner (Table 2 defaults) and the cost options it passes to :class:`UAVProblem`
ACA_PARAMS: dict[str, Param] = {
    "ants": Int(40, "colony size", low=1),
    "alpha": Float(10.0, "pheromone exponent", low=0.0),
    "beta": Float(1.0, "heuristic (1 / distance) exponent", low=0.0),
    "rho": Float(0.1, "evaporation rate", low=0.0, high=1.0, low_open=True, high_open=True),
    "q": Float(1.0, "pheromone deposit Q (each ant deposits Q / cost)", low=0.0),
    "lateral": Int(15, "lateral node positions per layer", low=1),
    "vertical": Int(10, "altitudes per lateral position", low=1),
    "ds": Param(None, "cost sample spacing (default 0.5 x scenario scale)"),
    "kind": Choice("bspline", "spline kind", choices=("bspline", "interp")),
    "penalty": Float(1e3, "violation multiplier of the cost", low=0.0),
    "margin": Param(None, "extra clearance demanded by the cost"),
    "weights": Param(None, "per-term weights of the cost"),
}

register_planner("aca", aca_planner, "ant colony on a layered graph of nodes above the terrain (Table 2 parameters)",
                 "Dorigo et al., IEEE Trans. SMC-B (1996); Wang et al. (2023) Table 2", ACA_PARAMS)
