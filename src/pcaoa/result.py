"""Run results: :class:`Result` and its convergence :class:`History`.

Both are plain data (NumPy arrays and builtins) and convert to JSON-friendly dicts.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["History", "Result", "STATUS_ITERATIONS", "STATUS_BUDGET", "STATUS_TIME_LIMIT", "STATUS_CALLBACK",
           "STATUS_MESSAGES"]

#: ``Result.status`` codes: why a run stopped
STATUS_ITERATIONS = 0  #: the ``max_iter`` iterations are done
STATUS_BUDGET = 1  #: the ``max_evals`` budget is used up
STATUS_TIME_LIMIT = 2  #: the ``time_limit`` passed
STATUS_CALLBACK = 3  #: the callback returned True or raised ``StopIteration``
#: the ``Result.message`` of each status
STATUS_MESSAGES: dict[int, str] = {
    STATUS_ITERATIONS: "max_iter reached",
    STATUS_BUDGET: "max_evals reached",
    STATUS_TIME_LIMIT: "time limit reached",
    STATUS_CALLBACK: "stopped by callback",
}


@dataclass
class History:
    """Best-so-far objective value at the end of every iteration.

    Attributes
    ----------
    nit
        Iteration index ``t`` (1-based) of each record.
    nfev
        Function evaluations used when the record was taken.
    best
        Best objective value found so far (over every evaluated candidate).
    """

    nit: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    nfev: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    best: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))

    def __len__(self) -> int:
        return int(self.nit.size)

    def to_dict(self) -> dict[str, list[Any]]:
        return {
            "nit": self.nit.tolist(),
            "nfev": self.nfev.tolist(),
            "best": [_json_float(v) for v in self.best],
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> History:
        return cls(
            np.asarray(d["nit"], dtype=np.int64),
            np.asarray(d["nfev"], dtype=np.int64),
            np.asarray([np.inf if v is None else v for v in d["best"]], dtype=float),
        )


def _json_float(v: float) -> float | str | None:
    v = float(v)
    if np.isnan(v):
        return None
    if np.isinf(v):
        return "inf" if v > 0 else "-inf"
    return v


@dataclass
class Result:
    """The outcome of one optimisation run.

    Attributes
    ----------
    x : ndarray
        Best candidate evaluated during the run.
    fun : float
        Its objective value.
    nfev : int
        Function evaluations used (never more than ``max_evals``).
    nit : int
        Completed iterations.
    time_s : float
        Wall time of the run in seconds.
    message : str
        Why the run stopped, in words (:data:`STATUS_MESSAGES`).
    algorithm : str
        Registered name of the optimizer.
    params : dict
        Every parameter the optimizer ran with, defaults included.
    seed : int or None
        The entropy of the run's ``SeedSequence`` when it can be recorded, so that
        ``minimize(..., rng=seed)`` repeats the run.
    history : History
        Best-so-far value per iteration with the FE count at each.
    problem : str
        Name of the problem.
    status : int
        Why the run stopped: ``0`` the ``max_iter`` iterations are done, ``1`` the
        ``max_evals`` budget is used up, ``2`` the ``time_limit`` passed, ``3`` the
        callback asked to stop (returned True or raised ``StopIteration``).
    """

    x: NDArray[np.float64]
    fun: float
    nfev: int
    nit: int
    time_s: float
    message: str
    algorithm: str
    params: dict[str, Any]
    seed: int | None
    history: History
    problem: str = ""
    status: int = STATUS_ITERATIONS

    @property
    def success(self) -> bool:
        """True when the run used its whole budget (status 0 or 1) and found a finite value.

        A run cut short by the time limit or the callback is not a success (as in
        scipy, where a callback's ``StopIteration`` gives ``success=False``); its
        ``x`` and ``fun`` are still the best point evaluated.
        """
        return self.status in (STATUS_ITERATIONS, STATUS_BUDGET) and bool(np.isfinite(self.fun))

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly dict of every field."""
        return {
            "algorithm": self.algorithm,
            "problem": self.problem,
            "x": np.asarray(self.x, dtype=float).tolist(),
            "fun": _json_float(self.fun),
            "nfev": int(self.nfev),
            "nit": int(self.nit),
            "time_s": float(self.time_s),
            "message": self.message,
            "status": int(self.status),
            "success": self.success,
            "params": _jsonable(self.params),
            "seed": self.seed,
            "history": self.history.to_dict(),
        }

    def to_json(self, **kw: Any) -> str:
        return json.dumps(self.to_dict(), **kw)

    def __repr__(self) -> str:
        return (
            f"Result(algorithm={self.algorithm!r}, fun={self.fun:.6g}, nfev={self.nfev}, "
            f"nit={self.nit}, time_s={self.time_s:.3g}, status={self.status}, message={self.message!r})"
        )


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float):
        return _json_float(obj)
    return obj
