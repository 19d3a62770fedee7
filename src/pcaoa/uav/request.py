"""The planning request: what every planner is given (the constraint issue; OMPL's termination condition).

A :class:`PlanRequest` carries the scenario, the :class:`Termination` (iterations, evaluations,
seconds: the condition, not a float, is passed down), the randomness as a
:class:`numpy.random.SeedSequence` (STYLE: streams are derived, never ``seed + k``) and the
:class:`~pcaoa.uav.safety.settings.ProofSettings` the plan will be proven with, so a planner that
checks "as :func:`~pcaoa.uav.planner.plan` will" uses the same spacings as the final proof.
:func:`pcaoa.uav.planner.plan` builds one and uses it itself; a planner function that declares a
``request`` keyword receives it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..errors import ParameterError
from .safety.settings import ProofSettings, proof_settings

__all__ = ["PlanRequest", "Termination", "make_request"]


@dataclass(frozen=True)
class Termination:
    """When a planner stops: iterations, evaluations, wall seconds (``None``: not limited).

    Attributes
    ----------
    max_iter, max_evals, time_limit
        The limits (``time_limit`` in seconds from :attr:`started`).
    started
        ``time.perf_counter()`` when the request was made.
    """

    max_iter: int | None = None
    max_evals: int | None = None
    time_limit: float | None = None
    started: float = field(default_factory=time.perf_counter)

    def __post_init__(self) -> None:
        if self.time_limit is not None and not (isinstance(self.time_limit, int | float)
                                                and not isinstance(self.time_limit, bool) and self.time_limit > 0
                                                and math.isfinite(self.time_limit)):
            raise ParameterError(f"time_limit must be > 0 seconds, got {self.time_limit!r}")

    @property
    def deadline(self) -> float:
        """``perf_counter`` time at which the time limit is reached (``inf`` without one)."""
        return math.inf if self.time_limit is None else self.started + float(self.time_limit)

    def expired(self) -> bool:
        """Whether the time limit has passed."""
        return time.perf_counter() >= self.deadline

    def callback(self) -> Callable[[dict[str, Any]], bool] | None:
        """A :func:`pcaoa.minimize` callback that stops the run at the time limit (``None`` without one)."""
        if self.time_limit is None:
            return None
        return lambda info: self.expired()


@dataclass(frozen=True)
class PlanRequest:
    """Everything a planner is given besides its own parameters.

    Attributes
    ----------
    scenario
        The scenario.
    termination
        :class:`Termination`.
    seed_sequence
        The root of the run's random streams.
    seed
        The seed recorded in the plan (``None``: fresh entropy, recorded when it is an integer).
    proof
        The proof's and the cost's spacings (:class:`ProofSettings`).
    n_control
        Interior control points asked for (an integer, ``"auto"`` or ``None``).
    """

    scenario: Any
    termination: Termination
    seed_sequence: np.random.SeedSequence
    seed: int | None
    proof: ProofSettings
    n_control: int | str | None = None

    @property
    def rng(self) -> np.random.Generator:
        """A generator on :attr:`seed_sequence` (a fresh one each time: the same stream)."""
        return np.random.default_rng(self.seed_sequence)

    def spawn(self, k: int) -> list[PlanRequest]:
        """``k`` independent requests (one per vehicle of a fleet): child seed sequences, the rest shared."""
        return [replace(self, seed_sequence=ss) for ss in self.seed_sequence.spawn(int(k))]


def make_request(scenario: Any, *, seed: int | None = None, max_iter: int | None = None,
                 max_evals: int | None = None, time_limit: float | None = None, spacing: float | None = None,
                 ds: float | None = None, n_control: int | str | None = None) -> PlanRequest:
    """The :class:`PlanRequest` of :func:`pcaoa.uav.planner.plan`'s arguments.

    Examples
    --------
    >>> from pcaoa.uav import get_preset
    >>> r = make_request(get_preset("paper"), seed=3)
    >>> r.seed, r.proof.spacing, len(r.spawn(2))
    (3, 0.05, 2)
    """
    ss = np.random.SeedSequence(seed)
    recorded = int(ss.entropy) if isinstance(ss.entropy, int) else None
    return PlanRequest(scenario=scenario, termination=Termination(max_iter, max_evals, time_limit),
                       seed_sequence=ss, seed=recorded, proof=proof_settings(scenario, spacing=spacing, ds=ds),
                       n_control=n_control)
