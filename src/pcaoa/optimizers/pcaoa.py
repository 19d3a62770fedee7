"""PCAOA: parallel compact AOA (paper Algorithm 2, SPEC §5)."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..registry import register
from .aoa import AOA_PARAMS, check_moa, resolve_phase_rule
from .base import Step
from .caoa import COMPACT_VARIANT, elitist_pair
from .compact import (
    COMPACT_PARAMS,
    PARALLEL_PARAMS,
    ParallelCompact,
    compiled_kernels,
    merge_pools,
    sample_pv,
    update_pv,
)
from .operators import aoa_move, moa, mop
from .params import Choice, Float, Param

__all__ = ["PCAOA"]

# the reinforced strategy merges pool 0 with pool 1 (of its two modules)
_FIRST, _SECOND = np.zeros(1, dtype=np.intp), np.ones(1, dtype=np.intp)


@register
class PCAOA(ParallelCompact):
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

    With numba installed (the ``fast`` extra) the step and the merges run as compiled
    kernels (:mod:`pcaoa.optimizers.kernels`): the same draws in the same order and
    the same floating-point operations, so a seed gives the same result bit for bit
    on both paths. ``PCAOA_NUMBA=0`` selects the NumPy path; pools of more than 128
    individuals (``n_p // modules > 64``) always take it.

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
        **PARALLEL_PARAMS,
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
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        G, K = p["modules"], p["n_p"] // p["modules"] - 1
        return 2 * G + G * K / p["t_c"] + 2 * K / (2 * p["t_c"])

    @property
    def phase_rule(self) -> str:
        return resolve_phase_rule(self.p)

    # ---------------------------------------------------------------- state
    def _setup(self) -> None:
        super()._setup()
        p = self.p
        self.K = p["n_p"] // self.G - 1
        # kept for the loop: the operators' step (ub - lb) * mu + lb at the modules' shape, n_p as a 0-d array
        self._step = np.tile((self.upper - self.lower) * p["mu"] + self.lower, (self.G, 1))
        self._n_p = np.array(float(p["n_p"]))
        self._rule, self._elitist = resolve_phase_rule(p), p["variant"] == "elitist"
        # the numba kernels (the ``fast`` extra) or None: the same values either way, bit for bit
        self._kernels = self._select_kernels()
        # per-run constants of the loop: MOP's denominator, the kernels' scalar arguments
        self._T_root = np.power(self.max_iter, 1.0 / p["alpha"])
        self._paper_rule, self._n_p_float = self._rule == "paper", float(p["n_p"])

    def _select_kernels(self) -> Any:
        """The numba kernels if they apply (see the class notes), else None."""
        if self.p["variant"] == "authors":  # the authors' port has its own loop
            return None
        kern = compiled_kernels()
        return kern if kern is not None and 2 * (self.K + 1) <= kern.MAX_POOL else None

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_kernels"] = None  # a module does not pickle; chosen again on unpickling
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._kernels = self._select_kernels()

    # ------------------------------------------------------------ iteration
    def _iterate(self, t: int) -> Step:
        p, G = self.p, self.G
        # 1. one CAOA step per module, all modules in one batch: the PV samples' draws, then r1, r2, r3
        R = self.rng.random((4, G, self.dim))
        moa_t = moa(t, self.max_iter, p["moa_min"], p["moa_max"])
        mop_t = mop(t, self.max_iter, p["alpha"], T_root=self._T_root)
        kern = self._kernels
        if kern is not None:  # the same step in two compiled calls
            X = kern.pcaoa_ask(self.m, self.s, R, self.elite, self._half_g, self._mid_g, self._lower_g,
                               self._upper_g, self._step, float(moa_t), float(mop_t), self._paper_rule)
            f = yield X
            g = kern.pcaoa_tell(X, f, self.m, self.s, self.elite, self.elite_f, self._half_g, self._mid_g,
                                self._n_p_float, self._elitist)  # Eq. (12)-(13), in place
            if self.elite_f[g] < self.best_f:  # _update_global with the index at hand
                self.best_x, self.best_f = self.elite[g].copy(), float(self.elite_f[g])
        else:
            x1 = self._box(sample_pv(self.m, self.s, R[0]))  # Eq. (14)-(15)
            x2 = self.clip(aoa_move(self.elite, self.lower, self.upper, moa_t, mop_t, R[1], R[2], R[3],
                                    phase_rule=self._rule, step=self._step))  # Eq. (5)-(8)
            f = yield np.concatenate([x1, x2])
            f1, f2 = f[:G], f[G:]
            first = (f1 <= f2)[:, None]
            win, lose = np.where(first, x1, x2), np.where(first, x2, x1)
            f_win = np.minimum(f1, f2)
            if self._elitist:  # SPEC §5.5: the PV learns from (better of the two, elite)
                win, lose, f_win = elitist_pair(win, lose, f_win, self.elite, self.elite_f)
            self.m, self.s = update_pv(self.m, self.s, self._unit(win), self._unit(lose), self._n_p)  # Eq. (12)-(13)
            improved = f_win < self.elite_f
            self.elite = np.where(improved[:, None], win, self.elite)
            self.elite_f = np.where(improved, f_win, self.elite_f)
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
                self.elite[worst], self.elite_f[worst] = self.best_x, self.best_f

    def _pool(self, modules: NDArray[np.intp]) -> Step:
        """Evaluate ``K`` fresh samples of each listed module.

        Returns ``S, fs``: the samples in ``[-1, 1]`` space, shape ``(len, K, d)``,
        and their values, shape ``(len, K)``.
        """
        n, kern = len(modules), self._kernels
        if kern is not None:
            r = self.rng.random((n, self.K, self.dim))  # the draws of _samples
            S, X = kern.pool_sample(self.m, self.s, modules, r, self._half, self._mid)  # Eq. (14)-(15)
        else:
            S = self._samples(self.m[modules], self.s[modules], self.K)  # (len, K, d)
            X = self._box(S).reshape(-1, self.dim)
        fs = yield X
        return S, np.asarray(fs).reshape(n, self.K)  # type: ignore[return-value]

    def _merge(self, modules: NDArray[np.intp], S: NDArray[np.float64], fs: NDArray[np.float64],
               first: NDArray[np.intp], second: NDArray[np.intp]) -> tuple[NDArray[np.float64], ...]:
        """:func:`merge_pools` of the pools ``(first[p], second[p])`` side by side.

        A module's pool is its elite (in ``[-1, 1]`` space) followed by its samples
        ``S`` (values: its elite's, then ``fs``). ``first`` is either every module in
        order (a communication) or :data:`_FIRST` with ``second`` :data:`_SECOND` (the
        reinforced strategy). Returns ``m, s`` of the rebuilt modules, their elites in
        the box and the elites' values, one row per pair.
        """
        kern = self._kernels
        if kern is not None:
            return kern.pool_merge(S, fs, self.elite, self.elite_f, modules, first, second, self._half,  # type: ignore[no-any-return]
                                   self._mid, float(self.p["s_min"]), self.p["rebuild"] == "best")
        U = np.concatenate([self._unit(self.elite[modules])[:, None, :], S], axis=1)
        F = np.concatenate([self.elite_f[modules][:, None], fs], axis=1)
        if first is _FIRST:  # the reinforced strategy: its two pools as one
            U, F = U.reshape(1, -1, self.dim), F.reshape(1, -1)
        else:  # a communication: pools (a, b_a) side by side, a = first
            U, F = np.concatenate([U, U[second]], axis=1), np.concatenate([F, F[second]], axis=1)
        m, s, u, fu = merge_pools(U, F, self.p["s_min"], self.p["rebuild"])
        return m, s, self._box(u), fu.copy()

    def _communicate(self) -> Step:
        G = self.G
        modules = np.arange(G)
        S, fs = yield from self._pool(modules)
        b = self.rng.integers(G - 1, size=G)  # the same draws as G scalar integers(G - 1) calls
        b += b >= modules  # for each module a, a random module other than a
        # every module is rebuilt from the event's snapshot: pools (a, b_a) side by side
        self.m, self.s, self.elite, self.elite_f = self._merge(modules, S, fs, modules, b)

    def _reinforce(self, t: int) -> Step:
        pair = self.rng.choice(self.G, size=2, replace=False)
        S, fs = yield from self._pool(pair)
        m, s, e, fu = self._merge(pair, S, fs, _FIRST, _SECOND)  # the two pools as one
        pert = 0.1 * (1.0 - t / self.max_iter)
        m = np.clip(m[0] + self.rng.normal(0.0, 1.0, self.dim) * pert, -1.0, 1.0)
        s = np.maximum(s[0], pert)
        worse = int(pair[np.argmax(self.elite_f[pair])])
        self.m[worse], self.s[worse] = m, s
        self.elite[worse] = e[0]
        self.elite_f[worse] = fu[0]
