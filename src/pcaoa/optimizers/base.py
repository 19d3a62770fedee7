"""The optimizer contract: public ``ask``/``tell`` do the bookkeeping, subclasses
write one iteration as a generator.

An optimizer is its state plus two hooks:

``_initialize()``
    A generator that yields the batches needed before the first iteration (e.g. the
    initial population) and receives their objective values.
``_iterate(t)``
    A generator for iteration ``t = 1..T``: ``y = yield X`` asks for the values of
    the batch ``X`` (rows are candidates). Most algorithms yield once per
    iteration; multi-phase ones (a communication step that needs extra samples)
    yield several times, and every yielded batch is counted by the evaluator.

No optimizer calls the objective, counts evaluations or checks the budget: the
single loop in :func:`pcaoa.minimize` does (SPEC §1, STYLE principle 3).
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray

from ..errors import BoundsError, ObjectiveError, ParameterError, PcaoaError, ShapeError
from ..problem import Problem
from .params import Bool, Choice, Float, Int, Param

__all__ = ["Optimizer", "PopulationOptimizer", "Param", "Int", "Float", "Choice", "Bool", "Step", "as_generator",
           "AskTellError", "check_x0"]

Step = Generator[NDArray[np.float64], NDArray[np.float64], None]


class AskTellError(PcaoaError, RuntimeError):
    """``ask``/``tell`` used out of order: ``tell`` without a pending ``ask``, or an
    ``ask`` after the last of the ``max_iter`` iterations (see :meth:`Optimizer.stop`)."""


def check_x0(x0: Any, problem: Problem) -> NDArray[np.float64] | None:
    """``x0`` as a float vector of the problem's dimension inside its box (or None).

    Raises
    ------
    ShapeError, BoundsError
        If it has another shape, non-finite values, or a coordinate outside the box.
    """
    if x0 is None:
        return None
    try:
        x = np.array(x0, dtype=float)
    except (TypeError, ValueError):
        raise ShapeError(f"x0 must be a vector of {problem.dim} numbers, got {x0!r}") from None
    if x.shape != (problem.dim,):
        raise ShapeError(f"x0 must have shape ({problem.dim},) like the bounds, got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise BoundsError("x0 must be finite")
    out = np.flatnonzero((x < problem.lower) | (x > problem.upper))
    if out.size:
        j = int(out[0])
        raise BoundsError(f"x0[{j}] = {x[j]} lies outside the bounds [{problem.lower[j]}, {problem.upper[j]}]; "
                          "clip x0 to the box or widen the bounds")
    return x
Event = Literal["init", "iteration"] | None


def as_generator(rng: int | np.random.Generator | np.random.SeedSequence | None) -> np.random.Generator:
    """``numpy.random.default_rng`` with a clear error for unusable seeds."""
    if isinstance(rng, bool) or not (
        rng is None
        or isinstance(rng, (int, np.integer, np.random.Generator, np.random.SeedSequence))
    ):
        raise ParameterError(
            f"rng must be an int, a numpy.random.Generator or None, got {type(rng).__name__}"
        )
    if isinstance(rng, (int, np.integer)) and rng < 0:
        raise ParameterError(f"a seed must be a non-negative integer, got {rng}")
    return np.random.default_rng(rng)


def check_seed(seed: Any, name: str = "seed") -> int | None:
    """A seed as given to :func:`pcaoa.uav.plan` and the CLI: a non-negative integer or None.

    Raises
    ------
    ParameterError
        For anything else (a string, a float, a negative integer, a boolean), naming the fix.
    """
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise ParameterError(f"{name} must be a non-negative integer or None, got {seed!r} "
                             f"({type(seed).__name__}); e.g. {name}=1")
    if seed < 0:
        raise ParameterError(f"{name} must be a non-negative integer or None, got {seed}")
    return int(seed)


# ------------------------------------------------------------------------ optimizer
class Optimizer:
    """Base class of every optimizer.

    Parameters
    ----------
    problem
        The problem to minimise (only its dimension and bounds are read here).
    max_iter
        Number of iterations ``T`` that drives the schedules (SPEC §1).
    rng
        Seed or generator; the optimizer draws every random number from it.
    x0
        An optional starting point inside the box; how it is used is the class's
        :attr:`x0_use` (the first member of the initial population, the mean of a
        compact model, or a search distribution's centre). A string is taken as
        the ``x0`` parameter of optimizers that declare one (``cmaes``'s
        ``"random"``/``"center"``).
    **params
        Algorithm parameters, validated against :attr:`params`.

    Notes
    -----
    The public protocol is pycma's::

        while not done:
            X = opt.ask()
            opt.tell(X, f(X))

    :func:`pcaoa.minimize` runs that loop with one evaluator and the budget.
    """

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    reference: ClassVar[str] = ""
    params: ClassVar[dict[str, Param]] = {}
    default_max_iter: ClassVar[int] = 500
    #: variant name -> ``"module:Class"`` of a subclass implementing it (lazy import)
    variant_impls: ClassVar[dict[str, str]] = {}
    #: how a starting point ``x0`` is used (shown in the docs of each optimizer)
    x0_use: ClassVar[str] = "x0 is the first member of the initial population (evaluated first)"

    def __new__(cls, *args: Any, **kwargs: Any) -> Optimizer:
        # ``variant="authors"`` selects the faithful port of the authors' code, kept
        # apart in ``optimizers/authors``; the registry name stays the same.
        return super().__new__(cls.implementation(kwargs.get("variant")))

    @classmethod
    def implementation(cls, variant: Any = None) -> type[Optimizer]:
        """The class that implements ``variant`` (``cls`` itself by default)."""
        target = cls.variant_impls.get(variant) if isinstance(variant, str) else None
        if target is None:
            return cls
        import importlib

        module, _, attr = target.partition(":")
        impl = getattr(importlib.import_module(module), attr)
        if not (isinstance(impl, type) and issubclass(impl, cls)):
            raise TypeError(f"{target} must be a subclass of {cls.__name__}")
        return impl

    def __init__(
        self,
        problem: Problem,
        *,
        max_iter: int = 500,
        rng: int | np.random.Generator | None = None,
        x0: Any = None,
        **params: Any,
    ) -> None:
        if isinstance(x0, str):  # an optimizer's own "x0" parameter (cmaes: "random" / "center")
            params["x0"], x0 = x0, None
        self.problem = problem
        self.dim = problem.dim
        self.lower = np.asarray(problem.lower, dtype=float)
        self.upper = np.asarray(problem.upper, dtype=float)
        self.max_iter = int(max_iter)
        self.rng = as_generator(rng)
        self.p: dict[str, Any] = self.validate_params(params)
        self.x0 = check_x0(x0, problem)
        self.t = 0
        self._initialized = False
        self._gen: Step | None = None
        self._phase: Event = None
        self._pending: NDArray[np.float64] | None = None
        self._setup()

    # ----------------------------------------------------------- class helpers
    @classmethod
    def validate_params(cls, params: dict[str, Any]) -> dict[str, Any]:
        """Defaults merged with ``params``; unknown names or bad values raise."""
        unknown = sorted(set(params) - set(cls.params))
        if unknown:
            valid = ", ".join(sorted(cls.params)) or "(none)"
            raise ParameterError(
                f"{cls.name}: unknown parameter(s) {', '.join(map(repr, unknown))}; "
                f"valid parameters are: {valid}"
            )
        out = {}
        for key, spec in cls.params.items():
            out[key] = spec.check(key, params[key]) if key in params else spec.default
        cls._check_params(out)
        return out

    @classmethod
    def _check_params(cls, p: dict[str, Any]) -> None:
        """Cross-parameter checks (override); raise :class:`ParameterError`."""

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        """FEs spent by :meth:`_initialize` (used to derive ``T`` from a budget)."""
        return 0

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        """Average FEs of one iteration (used to derive ``T`` from a budget)."""
        raise NotImplementedError

    @classmethod
    def iterations_for_budget(cls, max_evals: int, dim: int, p: dict[str, Any]) -> int:
        """``T`` such that the schedules end when the FE budget does (SPEC §1).

        A variant's implementation class may override this (e.g. when its FEs per
        iteration depend on ``T`` itself).
        """
        impl = cls.implementation(p.get("variant"))
        if impl is not cls:
            return impl.iterations_for_budget(max_evals, dim, p)
        left = max_evals - cls.initial_evals(dim, p)
        return max(1, int(np.ceil(left / cls.evals_per_iteration(dim, p))))

    # ----------------------------------------------------------------- hooks
    def _setup(self) -> None:
        """Allocate state (called at the end of ``__init__``)."""

    def _initialize(self) -> Step:
        """Yield the batches evaluated before iteration 1 (default: none)."""
        return
        yield  # pragma: no cover

    def _iterate(self, t: int) -> Step:  # pragma: no cover - abstract
        raise NotImplementedError

    def state_nbytes(self) -> int:
        """Bytes held by the algorithm's numeric state (for memory comparisons)."""
        total = 0
        for v in vars(self).values():
            if isinstance(v, np.ndarray):
                total += v.nbytes
        return total

    # ------------------------------------------------------------ public API
    def stop(self) -> dict[str, Any]:
        """Why the optimizer has finished, as pycma's ``stop()``: an empty dict while it runs.

        ``{"max_iter": T}`` once the ``T`` iterations that drive its schedules are done
        (then :meth:`ask` raises :class:`AskTellError`). FE budgets, time limits and
        callbacks are the business of :func:`pcaoa.minimize` (see ``Result.status``).
        """
        return {"max_iter": self.max_iter} if self._initialized and self.t >= self.max_iter else {}

    def ask(self) -> NDArray[np.float64]:
        """The next batch to evaluate, shape ``(n, d)``.

        Raises
        ------
        AskTellError
            After the last iteration: the schedules (MOA, MOP, inertia ...) are
            defined for ``t = 1..max_iter`` only.
        """
        while self._pending is None:
            if self._gen is None:
                if not self._initialized:
                    self._gen, self._phase = self._initialize(), "init"
                elif self.t >= self.max_iter:
                    raise AskTellError(
                        f"{self.name}: all {self.max_iter} iterations are done (stop() = {self.stop()}); "
                        "create a new optimizer with a larger max_iter to continue")
                else:
                    self._gen, self._phase = self._iterate(self.t + 1), "iteration"
            try:
                self._pending = np.asarray(next(self._gen), dtype=float)
            except StopIteration:
                self._finish_phase()
        return self._pending

    def tell(self, X: NDArray[np.float64], y: Sequence[float] | NDArray[np.float64]) -> Event:
        """Give the values of the batch returned by the last :meth:`ask`.

        Returns
        -------
        ``"init"``, ``"iteration"`` or None
            Which phase this call completed, if any.

        Raises
        ------
        ObjectiveError
            If a value is NaN (give ``+inf`` for a point that cannot be evaluated).
        """
        if self._pending is None or self._gen is None:
            raise AskTellError("tell() called without a pending ask(): call ask() first and tell() its batch")
        if X is not self._pending and (np.shape(X) != self._pending.shape
                                       or not np.array_equal(X, self._pending)):
            raise ShapeError("tell() must receive the batch returned by the last ask()")
        y = np.asarray(y, dtype=float).reshape(-1)
        if y.shape != (self._pending.shape[0],):
            raise ShapeError(f"tell() got {y.size} values for {self._pending.shape[0]} candidates")
        if np.isnan(y).any():
            i = int(np.flatnonzero(np.isnan(y))[0])
            raise ObjectiveError(f"tell() got NaN for candidate {i} (of {y.size}); give +inf for a point that "
                                 "cannot be evaluated (minimize does so with nan_policy='inf')")
        self._pending = None
        try:
            self._pending = np.asarray(self._gen.send(y), dtype=float)
        except StopIteration:
            return self._finish_phase()
        return None

    def _finish_phase(self) -> Event:
        phase = self._phase
        self._gen, self._phase = None, None
        if phase == "init":
            self._initialized = True
        else:
            self.t += 1
        return phase

    # ----------------------------------------------------------- utilities
    def uniform(self, n: int) -> NDArray[np.float64]:
        """``n`` points drawn uniformly in the box."""
        return self.lower + self.rng.random((n, self.dim)) * (self.upper - self.lower)

    def initial_population(self, n: int) -> NDArray[np.float64]:
        """:meth:`uniform` with ``x0``, if given, as its first row (the same draws either way)."""
        X = self.uniform(n)
        if self.x0 is not None:
            X[0] = self.x0
        return X

    def clip(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """Clip candidates to the box (``minimum(maximum())``: a third cheaper than ``np.clip``)."""
        return np.minimum(np.maximum(X, self.lower), self.upper)


class PopulationOptimizer(Optimizer):
    """An optimizer that evaluates its ``pop_size`` candidates at start and once per iteration.

    Subclasses declare a ``pop_size`` parameter; the FE counts that derive ``T`` from a
    budget follow from it.
    """

    @classmethod
    def initial_evals(cls, dim: int, p: dict[str, Any]) -> int:
        return int(p["pop_size"])

    @classmethod
    def evals_per_iteration(cls, dim: int, p: dict[str, Any]) -> float:
        return float(p["pop_size"])
