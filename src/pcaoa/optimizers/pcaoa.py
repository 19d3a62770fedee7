"""PCAOA: parallel compact AOA (paper Algorithm 2, SPEC §5)."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..registry import register
from .aoa import AOA_PARAMS, check_moa, resolve_phase_rule
from .base import Choice, Float, Int, Optimizer, Param, Step
from .caoa import COMPACT_PARAMS, COMPACT_VARIANT, elitist_pair
from .compact import init_pv, sample_pv, update_pv
from .operators import aoa_move, moa, mop

__all__ = ["PCAOA", "merge_modules"]


def merge_modules(
    U: NDArray[np.float64], f: NDArray[np.float64], s_min: float, rebuild: str = "mean"
) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Build a module from pooled individuals (SPEC §5.3).

    Parameters
    ----------
    U
        Individuals in ``[-1, 1]`` space, shape ``(k, d)``.
    f
        Their objective values (``+inf`` marks individuals that were not evaluated).
    s_min
        Floor of the new standard deviation.
    rebuild
        ``"mean"`` (SPEC §5.3): the new mean is the kept individuals' mean;
        ``"best"`` (SPEC §5.5 option): it is the best kept individual.

    Returns
    -------
    m, s, best
        Mean (or best, see ``rebuild``) and standard deviation of the kept
        individuals (those strictly better than the mean fitness of the pool, at
        least the two best), and the index of the best individual in ``U``.
    """
    order = np.argsort(f, kind="stable")
    finite = np.isfinite(f)
    mean_f = float(np.mean(f[finite])) if finite.any() else np.inf
    keep = order[f[order] < mean_f]
    if keep.size < 2:
        keep = order[:2]
    kept = U[keep]
    m = kept.mean(axis=0) if rebuild == "mean" else U[order[0]].copy()
    s = np.maximum(kept.std(axis=0), s_min)
    return m, s, int(order[0])


@register
class PCAOA(Optimizer):
    """Parallel compact Arithmetic Optimization Algorithm.

    ``modules`` compact AOA modules (each a PV and an elite, SPEC §4) advance in
    lock-step, so one iteration is one batch of ``2 * modules`` candidates. Every
    ``t_c`` iterations each module communicates with a random other module (the
    two pools of individuals are merged and the better half re-estimates the
    module's PV); every ``2 * t_c`` iterations a reinforced merge of two random
    modules is perturbed and replaces the worse one; after a communication, the
    module with the worst elite receives the global best.

    Parameters
    ----------
    modules : int, default 4
        Number of compact modules ``G``.
    t_c : int, default 10
        Communication period.
    n_p : int, default 40
        Virtual population size; each module's *individuals* in a communication are
        its elite plus ``n_p / modules - 1`` fresh PV samples (evaluated; they count).
    lam : float, default 10
    s_min : float, default 1e-3
        Floor of a rebuilt module's standard deviation.
    moa_min, moa_max, alpha, mu, phase_rule
        As for :class:`~pcaoa.optimizers.aoa.AOA`.
    variant : {"paper", "authors", "elitist"}, default "paper"
        ``"authors"`` runs the faithful port of the authors' ``PCAOA.m`` (SPEC §5.4).
        ``"elitist"`` (beyond the paper, SPEC §5.5): in each module the better of the
        PV sample and the AOA candidate competes with the module's elite, and the PV
        is updated with that winner/loser pair (persistent elitism, as compact DE).
    rebuild : {"mean", "best"}, default "mean"
        Mean of a module rebuilt by a communication or the reinforced strategy: the
        mean of the kept individuals (SPEC §5.3) or the best kept one (SPEC §5.5
        option). Not used by ``variant="authors"`` (it raises there).

    Notes
    -----
    The paper speaks of a module's *individuals*, which a compact module does not
    have; SPEC §5.3 decides that they are the elite plus fresh samples. Within one
    communication event all modules' individuals are drawn at the event's start and
    every module is rebuilt from that snapshot. The reinforced strategy draws fresh
    individuals from the two (already communicated) modules it merges.

    References
    ----------
    .. [1] W. Wang et al., "UAV path planning in mountain areas based on a hybrid
       parallel compact arithmetic optimization algorithm", Neural Comput. Appl. (2023).

    Examples
    --------
    >>> import numpy as np, pcaoa
    >>> res = pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-10, 10)] * 5,
    ...                      algorithm="pcaoa", max_iter=200, rng=0)
    >>> res.nit
    200
    """

    name: ClassVar[str] = "pcaoa"
    description: ClassVar[str] = "parallel compact AOA: 4 compact modules with communication strategies"
    reference: ClassVar[str] = "Wang et al., Neural Comput. Appl. (2023), Algorithm 2"
    params: ClassVar[dict[str, Param]] = {
        "modules": Int(4, "number of compact modules G", low=2),
        "t_c": Int(10, "communication period (iterations)", low=1),
        **COMPACT_PARAMS,
        "s_min": Float(1e-3, "floor of a rebuilt module's standard deviation", low=0.0, low_open=True),
        **AOA_PARAMS,
        "variant": COMPACT_VARIANT,
        "rebuild": Choice("mean", "centre of a rebuilt module: 'mean' of the kept individuals "
                          "(SPEC §5.3) or the 'best' kept one (SPEC §5.5)", choices=("mean", "best")),
    }
    variant_impls: ClassVar[dict[str, str]] = {"authors": "pcaoa.optimizers.authors.pcaoa:PCAOAAuthors"}

    @classmethod
    def _check_params(cls, p: dict[str, Any]) -> None:
        check_moa(p)
        if p["variant"] == "authors" and p["rebuild"] != "mean":
            raise ParameterError("rebuild applies to variant 'paper' or 'elitist'; the authors' code "
                                 "has no rebuild step (drop rebuild or choose another variant)")
        if p["variant"] != "authors" and p["n_p"] < 2 * p["modules"]:
            raise ParameterError(
                f"n_p ({p['n_p']}) must be at least 2 * modules ({2 * p['modules']}) so that each "
                "module has at least one sample besides its elite in a communication"
            )

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        return int(p["modules"])

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        G, K = p["modules"], p["n_p"] // p["modules"] - 1
        return 2 * G + G * K / p["t_c"] + 2 * K / (2 * p["t_c"])

    @property
    def phase_rule(self) -> str:
        return resolve_phase_rule(self.p)

    # ---------------------------------------------------------------- state
    def _setup(self) -> None:
        G = self.p["modules"]
        self.K = self.p["n_p"] // G - 1
        self.m, self.s = init_pv((G, self.dim), self.p["lam"])  # Eq. (9)
        self._half, self._mid = (self.upper - self.lower) / 2.0, (self.upper + self.lower) / 2.0

    def _samples(self, m: NDArray[np.float64], s: NDArray[np.float64], k: int) -> NDArray[np.float64]:
        """``k`` unit-space samples of every PV in ``m, s`` (shape ``(G, k, d)``)."""
        r = self.rng.random((m.shape[0], k, self.dim))
        return sample_pv(m[:, None, :], s[:, None, :], r)  # Eq. (14)

    def _box(self, U: NDArray[np.float64]) -> NDArray[np.float64]:
        return U * self._half + self._mid  # Eq. (15), as compact.to_box with cached half-width and centre

    def _unit(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        return (X - self._mid) / self._half  # inverse of Eq. (15), as compact.to_unit

    def _initialize(self) -> Step:
        self.elite = self._box(self._samples(self.m, self.s, 1)[:, 0, :])
        self.elite_f = np.asarray((yield self.elite), dtype=float).copy()
        self._update_global()

    def _update_global(self) -> None:
        g = int(np.argmin(self.elite_f))
        if not hasattr(self, "best_f") or self.elite_f[g] < self.best_f:
            self.best_x, self.best_f = self.elite[g].copy(), float(self.elite_f[g])

    # ------------------------------------------------------------ iteration
    def _iterate(self, t: int) -> Step:
        p, T, G = self.p, self.max_iter, self.p["modules"]
        # 1. one CAOA step per module, all modules in one batch
        x1 = self._box(self._samples(self.m, self.s, 1)[:, 0, :])
        r1, r2, r3 = self.rng.random((3, G, self.dim))
        x2 = self.clip(aoa_move(self.elite, self.lower, self.upper, moa(t, T, p["moa_min"], p["moa_max"]),
                                mop(t, T, p["alpha"]), r1, r2, r3, mu=p["mu"], phase_rule=self.phase_rule))
        f = yield np.concatenate([x1, x2])
        f1, f2 = f[:G], f[G:]
        first = (f1 <= f2)[:, None]
        win, lose = np.where(first, x1, x2), np.where(first, x2, x1)
        f_win = np.minimum(f1, f2)
        if p["variant"] == "elitist":  # SPEC §5.5: the PV learns from (better of the two, elite)
            win, lose, f_win = elitist_pair(win, lose, f_win, self.elite, self.elite_f)
        self.m, self.s = update_pv(self.m, self.s, self._unit(win), self._unit(lose), p["n_p"])  # Eq. (12)-(13)
        improved = f_win < self.elite_f
        self.elite[improved] = win[improved]
        self.elite_f[improved] = f_win[improved]
        # 2. global best
        self._update_global()
        # 3. communication strategy
        if t % p["t_c"] == 0:
            yield from self._communicate()
            # 4. reinforced strategy
            if t % (2 * p["t_c"]) == 0:
                yield from self._reinforce(t)
            # 5. the worst module receives the global best
            self._update_global()
            worst = int(np.argmax(self.elite_f))
            if self.elite_f[worst] > self.best_f:
                self.elite[worst], self.elite_f[worst] = self.best_x.copy(), self.best_f

    def _pool(self, modules: NDArray[np.intp]) -> Step:
        """Evaluate ``K`` fresh samples of each listed module; return (U, f) pools."""
        S = self._samples(self.m[modules], self.s[modules], self.K)  # (len, K, d)
        fs = yield self._box(S).reshape(-1, self.dim)
        fs = np.asarray(fs).reshape(len(modules), self.K)
        U = np.concatenate([self._unit(self.elite[modules])[:, None, :], S], axis=1)
        F = np.concatenate([self.elite_f[modules][:, None], fs], axis=1)
        return U, F  # type: ignore[return-value]

    def _communicate(self) -> Step:
        G = self.p["modules"]
        U, F = yield from self._pool(np.arange(G))
        new = []
        for a in range(G):
            b = int(self.rng.integers(G - 1))
            b += b >= a  # a random module other than a
            pu = np.concatenate([U[a], U[b]])
            pf = np.concatenate([F[a], F[b]])
            m, s, i = merge_modules(pu, pf, self.p["s_min"], self.p["rebuild"])
            new.append((m, s, pu[i], pf[i]))
        for a, (m, s, u, fu) in enumerate(new):
            self.m[a], self.s[a] = m, s
            self.elite[a], self.elite_f[a] = self._box(u), fu

    def _reinforce(self, t: int) -> Step:
        pair = self.rng.choice(self.p["modules"], size=2, replace=False)
        U, F = yield from self._pool(pair)
        m, s, i = merge_modules(U.reshape(-1, self.dim), F.reshape(-1), self.p["s_min"], self.p["rebuild"])
        pert = 0.1 * (1.0 - t / self.max_iter)
        m = np.clip(m + self.rng.normal(0.0, 1.0, self.dim) * pert, -1.0, 1.0)
        s = np.maximum(s, pert)
        worse = int(pair[np.argmax(self.elite_f[pair])])
        self.m[worse], self.s[worse] = m, s
        self.elite[worse] = self._box(U.reshape(-1, self.dim)[i])
        self.elite_f[worse] = F.reshape(-1)[i]
