"""Optimisation problems: a batch objective plus a box.

A :class:`Problem` owns a *batch* objective ``f(X) -> y`` where ``X`` has shape
``(n, d)`` (one candidate per row) and ``y`` has shape ``(n,)``. Problems do not
count evaluations; :class:`pcaoa.evaluator.Evaluator` does (SPEC §1).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import BoundsError, ObjectiveError, ShapeError

__all__ = ["Problem", "as_bounds", "BatchObjective"]

BatchObjective = Callable[..., ArrayLike]


#: largest magnitude of a bound and of a box width (steps such as ``x + 2 (p - x)`` stay finite)
MAX_BOUND = 1e300


def as_bounds(bounds: Any, dim: int | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Normalise user bounds to two float arrays ``(lower, upper)``.

    Parameters
    ----------
    bounds
        Either a sequence of ``(low, high)`` pairs, one per coordinate, or a pair
        ``(lower, upper)`` of arrays (or scalars, broadcast to ``dim``).
    dim
        Dimension, required when ``lower`` and ``upper`` are scalars.

    Returns
    -------
    lower, upper : ndarray
        Finite float arrays of shape ``(d,)`` with ``lower < upper``.

    Raises
    ------
    BoundsError
        On any malformed, non-finite or empty box.
    """
    if bounds is None:
        raise BoundsError("bounds are required: pass a sequence of (low, high) pairs")
    explicit_pair = (
        isinstance(bounds, tuple) and len(bounds) == 2
        and all(isinstance(b, np.ndarray) for b in bounds)
    )
    try:
        if explicit_pair:
            lower = np.asarray(bounds[0], dtype=float)
            upper = np.asarray(bounds[1], dtype=float)
        else:
            arr = np.asarray(bounds, dtype=float)
            if arr.ndim == 2 and arr.shape[1] == 2:  # (low, high) pairs
                lower, upper = arr[:, 0], arr[:, 1]
            elif arr.ndim == 2 and arr.shape[0] == 2:  # (lower, upper) arrays
                lower, upper = arr[0], arr[1]
            elif arr.ndim == 1 and arr.shape[0] == 2:  # one pair, maybe broadcast
                lower, upper = arr[:1], arr[1:]
            else:
                raise BoundsError(
                    f"bounds of shape {arr.shape} are not understood: give (low, high) "
                    "pairs (shape (d, 2)) or a (lower, upper) pair of arrays (shape (2, d))"
                )
    except (TypeError, ValueError) as exc:
        if isinstance(exc, BoundsError):
            raise
        raise BoundsError(f"bounds could not be read as numbers: {exc}") from None
    lower = np.array(lower, dtype=float).ravel()
    upper = np.array(upper, dtype=float).ravel()
    if dim is not None and lower.size == 1 and upper.size == 1:
        lower = np.full(dim, lower[0])
        upper = np.full(dim, upper[0])
    if lower.shape != upper.shape:
        raise BoundsError(f"lower has {lower.size} entries but upper has {upper.size}")
    if lower.size == 0:
        raise BoundsError("bounds are empty: the problem needs at least one coordinate")
    if dim is not None and lower.size != dim:
        raise BoundsError(f"bounds have {lower.size} coordinates but dim={dim}")
    bad = ~(np.isfinite(lower) & np.isfinite(upper))
    if bad.any():
        raise BoundsError(
            f"bounds must be finite; coordinate(s) {np.flatnonzero(bad).tolist()} are NaN or infinite"
        )
    with np.errstate(over="ignore"):
        wide = (np.abs(lower) > MAX_BOUND) | (np.abs(upper) > MAX_BOUND) | ~(upper - lower <= MAX_BOUND)
    if wide.any():
        i = int(np.flatnonzero(wide)[0])
        raise BoundsError(
            f"coordinate {i} spans [{lower[i]:g}, {upper[i]:g}]: bounds and widths must stay within "
            f"{MAX_BOUND:g} so that the algorithms' steps (differences and multiples of points) cannot "
            "overflow; rescale the problem"
        )
    bad = lower >= upper
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise BoundsError(
            f"lower must be < upper in every coordinate; coordinate {i} has "
            f"lower={lower[i]!r} >= upper={upper[i]!r}"
        )
    lower.setflags(write=False)
    upper.setflags(write=False)
    return lower, upper


class Problem:
    """A box-bounded minimisation problem with a batch objective.

    Parameters
    ----------
    fun
        Objective. With ``vectorized=True`` (default) it maps an ``(n, d)`` array to
        ``(n,)`` values; with ``vectorized=False`` it maps one ``(d,)`` vector to a
        float and is called row by row.
    bounds
        Box, as accepted by :func:`as_bounds`.
    name
        A short name used in reports.
    f_star, x_star
        Known optimum value and location, if any.
    vectorized
        Whether ``fun`` is a batch function.
    needs_rng
        If true, ``fun`` is called as ``fun(X, rng)`` with the run's generator
        (used by the noisy F7).
    dim
        Dimension, needed only when ``bounds`` is one ``(low, high)`` pair for every
        coordinate (see :func:`as_bounds`).
    meta
        Free-form, JSON-friendly metadata (e.g. the shift vector of a transform).

    Examples
    --------
    >>> import numpy as np
    >>> p = Problem(lambda X: np.sum(X**2, axis=1), [(-5, 5)] * 3, name="sphere")
    >>> p(np.zeros((2, 3)))
    array([0., 0.])
    >>> p.dim
    3
    """

    def __init__(
        self,
        fun: BatchObjective,
        bounds: Any,
        *,
        name: str = "problem",
        f_star: float | None = None,
        x_star: ArrayLike | None = None,
        vectorized: bool = True,
        needs_rng: bool = False,
        dim: int | None = None,
        meta: dict[str, Any] | None = None,
    ) -> None:
        if not callable(fun):
            raise TypeError(f"the objective must be callable, got {type(fun).__name__}")
        self.lower, self.upper = as_bounds(bounds, dim)
        self.dim: int = int(self.lower.size)
        self._fun = fun
        self.name = str(name)
        self.vectorized = bool(vectorized)
        self.needs_rng = bool(needs_rng)
        self.f_star = None if f_star is None else float(f_star)
        if x_star is not None:
            xs = np.asarray(x_star, dtype=float)
            if xs.shape != (self.dim,):
                raise ShapeError(f"x_star must have shape ({self.dim},), got {xs.shape}")
            xs.setflags(write=False)
            self.x_star: NDArray[np.float64] | None = xs
        else:
            self.x_star = None
        self.meta: dict[str, Any] = dict(meta or {})

    # ------------------------------------------------------------------ helpers
    @property
    def bounds(self) -> NDArray[np.float64]:
        """Bounds as an array of shape ``(d, 2)``."""
        return np.column_stack([self.lower, self.upper])

    def _as_batch(self, X: ArrayLike) -> tuple[NDArray[np.float64], bool]:
        arr = np.asarray(X, dtype=float)
        single = arr.ndim == 1
        if single:
            arr = arr[None, :]
        if arr.ndim != 2 or arr.shape[1] != self.dim:
            raise ShapeError(
                f"{self.name}: expected candidates of shape (n, {self.dim}) or ({self.dim},), "
                f"got {np.shape(X)}"
            )
        return arr, single

    def evaluate(self, X: ArrayLike, rng: np.random.Generator | None = None) -> NDArray[np.float64]:
        """Evaluate a batch and check what the objective returned.

        The result always has shape ``(n,)``; NaN and infinities are passed through
        (the :class:`~pcaoa.evaluator.Evaluator` decides what to do with them).

        Raises
        ------
        ShapeError
            If ``X`` or the objective's output has the wrong shape.
        ObjectiveError
            If the output cannot be read as real numbers.
        """
        arr, _ = self._as_batch(X)
        args: tuple[Any, ...] = ()
        if self.needs_rng:
            args = (rng if rng is not None else np.random.default_rng(),)
        if self.vectorized:
            out = self._fun(arr, *args)
        else:
            out = [self._fun(row, *args) for row in arr]
        if np.iscomplexobj(out) or (not self.vectorized and any(np.iscomplexobj(v) for v in out)):
            raise ObjectiveError(f"{self.name}: the objective returned complex values; return real numbers "
                                 "(np.real(...) if the imaginary part is meant to be zero)")
        try:
            y = np.asarray(out, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ObjectiveError(f"{self.name}: the objective returned non-numeric values ({exc})") from None
        if y.ndim == 2 and y.shape[1] == 1:
            y = y[:, 0]
        if y.shape != (arr.shape[0],):
            hint = (
                " (is it a scalar function? pass vectorized=False)"
                if self.vectorized and y.ndim == 0
                else ""
            )
            raise ShapeError(
                f"{self.name}: the objective returned shape {y.shape} for {arr.shape[0]} "
                f"candidates; expected ({arr.shape[0]},){hint}"
            )
        return y

    def __call__(self, X: ArrayLike, rng: np.random.Generator | None = None) -> Any:
        """Evaluate ``X``: a batch gives an array, a single vector gives a float."""
        arr, single = self._as_batch(X)
        y = self.evaluate(arr, rng)
        return float(y[0]) if single else y

    def clip(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """Clip candidates to the box."""
        return np.clip(X, self.lower, self.upper)

    def with_objective(self, fun: BatchObjective, **changes: Any) -> Problem:
        """A copy with another objective (and optionally other attributes)."""
        kw: dict[str, Any] = dict(
            name=self.name, f_star=self.f_star, x_star=self.x_star, vectorized=True,
            needs_rng=self.needs_rng, meta=dict(self.meta),
        )
        bounds = changes.pop("bounds", (self.lower, self.upper))
        kw.update(changes)
        return Problem(fun, bounds, **kw)

    def __repr__(self) -> str:
        return f"Problem(name={self.name!r}, dim={self.dim})"


def wrap_scalar(fun: Callable[[NDArray[np.float64]], float]) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
    """Turn ``f(x) -> float`` into a batch function evaluated row by row."""

    def batch(X: NDArray[np.float64]) -> NDArray[np.float64]:
        out = np.empty(len(X))
        for i, row in enumerate(X):
            value = np.asarray(fun(row))
            if value.size != 1:
                raise ShapeError(
                    f"with vectorized=False the objective must return one number per (d,) vector; it returned "
                    f"shape {value.shape} (is it a batch function? then drop vectorized=False)"
                )
            if np.iscomplexobj(value):
                raise ObjectiveError("the objective returned a complex value; return a real number")
            try:
                out[i] = float(value.reshape(()))
            except (TypeError, ValueError):
                raise ObjectiveError(f"the objective returned {value.reshape(())!r}, not a number") from None
        return out

    return batch
