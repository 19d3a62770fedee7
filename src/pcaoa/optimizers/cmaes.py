"""CMA-ES through the ``cma`` package (pycma): a strong baseline not in the seed paper (SPEC §6).

It needs the optional extra ``pcaoa[baselines]``; it is registered lazily, so
``pcaoa list`` shows it even when ``cma`` is missing, and asking for it then raises
:class:`~pcaoa.errors.MissingDependencyError`.

References
----------
.. [1] N. Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772 (2016);
   the ``cma`` package (pycma), https://github.com/CMA-ES/pycma.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..errors import MissingDependencyError
from ..registry import register_lazy
from .base import Optimizer, Step
from .params import Choice, Float, OptionalInt, Param

__all__ = ["CMAES", "INSTALL_HINT", "cma_default_popsize"]

INSTALL_HINT = "pip install pcaoa[baselines]"


def cma_default_popsize(dim: int) -> int:
    """pycma's default population size ``4 + floor(3 ln d)``."""
    return 4 + int(3 * np.log(dim))


def _import_cma() -> Any:
    try:
        import cma
    except ImportError as exc:
        raise MissingDependencyError(
            f"the 'cmaes' optimizer needs the 'cma' package: {INSTALL_HINT}"
        ) from exc
    return cma


class CMAES(Optimizer):
    """CMA-ES through pycma's ask/tell interface, inside the pcaoa loop.

    pycma searches the unit cube ``[0, 1]^d`` (each coordinate scaled by its box
    width) with its own ``BoundTransform`` bound handling; the asked points are
    mapped to the box (and clipped against rounding).

    Parameters
    ----------
    popsize : int or None, default None
        Offspring per iteration; None is pycma's own default ``4 + floor(3 ln d)``
        (10 for ``d = 10``), not the paper's 40, because that is the setting CMA-ES
        is designed and tuned for.
    sigma0 : float, default 0.3
        Initial step size in unit-cube coordinates (0.3 of every box width).
    x0 : {"random", "center"}, default "random"
        Initial mean: uniform in the box (drawn from the run's generator) or the
        box centre. A point given as ``minimize(..., x0=array)`` is the initial
        mean instead.

    Notes
    -----
    - pycma's own termination criteria are switched off (``tolfun``, ``tolx`` …
      at 0 or infinity, ``maxiter``/``maxfevals`` infinite) and ``stop()`` is never
      consulted, so the run ends exactly at pcaoa's ``max_evals`` / ``max_iter``.
    - Randomness: pycma draws its normal samples through its ``randn`` option, which
      is given the run's generator; ``seed`` is set to NaN so that pycma never
      touches numpy's global random state.
    - Non-finite values (only possible with ``nan_policy="inf"``) are passed to
      pycma as the worst finite value of the batch.

    References
    ----------
    .. [1] N. Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772.
    """

    name: ClassVar[str] = "cmaes"
    description: ClassVar[str] = "CMA-ES via the cma package (optional extra: pip install pcaoa[baselines])"
    reference: ClassVar[str] = "Hansen, arXiv:1604.00772 (2016); pycma"
    x0_use: ClassVar[str] = ("a point x0 is the initial mean of the search distribution (not evaluated by "
                             "itself); the x0 parameter's 'random'/'center' apply when no point is given")
    params: ClassVar[dict[str, Param]] = {
        "popsize": OptionalInt(None, "offspring per iteration; None = 4 + floor(3 ln d)", low=2),
        "sigma0": Float(0.3, "initial step size as a fraction of the box width", low=0.0, low_open=True),
        "x0": Choice("random", "initial mean: 'random' (uniform in the box) or 'center'",
                     choices=("random", "center")),
    }

    @classmethod
    def _popsize(cls, dim: int, p: dict[str, Any]) -> int:
        return int(p["popsize"]) if p["popsize"] is not None else cma_default_popsize(dim)

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        return float(cls._popsize(dim, p))

    def _setup(self) -> None:
        cma = _import_cma()
        self.popsize = self._popsize(self.dim, self.p)
        if self.x0 is not None:  # minimize(x0=...): the initial mean, in the unit cube
            x0 = (self.x0 - self.lower) / (self.upper - self.lower)
        else:
            x0 = self.rng.random(self.dim) if self.p["x0"] == "random" else np.full(self.dim, 0.5)
        rng = self.rng
        inf = float("inf")
        opts = {
            "bounds": [0.0, 1.0],
            "popsize": self.popsize,
            "seed": float("nan"),
            "randn": lambda *shape: rng.standard_normal(shape),
            "verbose": -9, "verb_disp": 0, "verb_log": 0, "verb_time": False,
            # termination is pcaoa's business: switch every pycma stopping rule off
            "maxiter": inf, "maxfevals": inf, "timeout": inf,
            "tolfun": 0.0, "tolfunhist": 0.0, "tolfunrel": 0.0, "tolx": 0.0,
            "tolstagnation": inf, "tolflatfitness": inf, "tolfacupx": inf,
            "tolupsigma": inf, "tolconditioncov": inf, "tolxstagnation": False,
        }
        self.es = cma.CMAEvolutionStrategy(x0, self.p["sigma0"], opts)

    def _iterate(self, t: int) -> Step:
        U = self.es.ask()
        X = self.clip(self.lower + np.asarray(U) * (self.upper - self.lower))
        f = np.asarray((yield X), dtype=float)
        finite = np.isfinite(f)
        if not finite.all():
            f = np.where(finite, f, f[finite].max() if finite.any() else 1.0)
        self.es.tell(U, f.tolist())

    def stop(self) -> dict[str, Any]:
        """:meth:`Optimizer.stop` and pycma's own reasons (its tolerances are off: see Notes)."""
        return {**dict(self.es.stop()), **super().stop()}


def _load_cmaes() -> type[Optimizer]:
    _import_cma()
    return CMAES


register_lazy("cmaes", _load_cmaes, CMAES.description, CMAES.reference)
