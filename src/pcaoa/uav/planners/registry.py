"""One registry of the planners that are not optimizers (``aca``, ``reference``, the OMPL ones, ...).

Every optimizer of :func:`pcaoa.list_optimizers` is a planner through
:func:`pcaoa.uav.planner.plan`; the others register a function here with
:func:`register_planner`, which refuses a second planner under a taken name (like
:func:`pcaoa.registry.register`). Their parameters are declared with the optimizers'
:class:`~pcaoa.optimizers.params.Param` specs and checked before the planner runs.

The built-in planner modules are an explicit list (:data:`PLANNER_MODULES`), imported on first
use; ``corridor`` (package :mod:`pcaoa.uav.corridor`) is imported when that package exists.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.util
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import ParameterError, RegistryError, UnknownAlgorithmError
from ...optimizers.params import Param

__all__ = ["PlannerOutput", "PlannerSpec", "register_planner", "get_planner", "planner_spec", "planner_names",
           "describe_planners", "check_planner_params", "PLANNER_MODULES", "OPTIONAL_PLANNER_PACKAGES"]


@dataclass
class PlannerOutput:
    """What a planner function returns.

    Attributes
    ----------
    control_points
        ``(n, 3)`` interior control points, or ``None`` if the planner returns a polyline.
    path
        Dense polyline ``(m, 3)`` from start to goal, if the planner has one.
    nfev
        Evaluations (or collision checks) the planner spent.
    history
        :class:`pcaoa.History` or ``None``.
    params
        Parameters and diagnostics to record in the plan.
    """

    control_points: NDArray[np.float64] | None
    path: NDArray[np.float64] | None = None
    nfev: int = 0
    history: Any = None
    params: dict[str, Any] = field(default_factory=dict)


PlannerFn = Callable[..., PlannerOutput]


@dataclass(frozen=True)
class PlannerSpec:
    """A registered planner: its function, one-line description, reference and parameters.

    ``params`` maps each parameter the planner accepts (beyond ``n_control``, ``rng``, ``max_iter``,
    ``time_limit``) to its :class:`~pcaoa.optimizers.params.Param`; ``None`` means the planner
    checks its own parameters.
    """

    name: str
    fn: PlannerFn
    description: str
    reference: str
    params: Mapping[str, Param] | None = None


#: the built-in planner modules of :mod:`pcaoa.uav.planners`, imported on first use
PLANNER_MODULES = ("aca", "reference", "ompl", "terrain_follow")
#: planner packages of :mod:`pcaoa.uav` imported when they exist (they register themselves)
OPTIONAL_PLANNER_PACKAGES = ("corridor",)

_PLANNERS: dict[str, PlannerSpec] = {}
_loaded = False


def register_planner(name: str, fn: PlannerFn, description: str, reference: str,
                     params: Mapping[str, Param] | None = None) -> None:
    """Register a planner function.

    ``fn(scenario, *, n_control, rng, max_iter, time_limit, **params) -> PlannerOutput``.

    Raises
    ------
    RegistryError
        If the name is empty or already taken.
    """
    if not isinstance(name, str) or not name:
        raise RegistryError("a planner needs a non-empty name")
    if name in _PLANNERS:
        raise RegistryError(f"a planner named {name!r} is already registered")
    _PLANNERS[name] = PlannerSpec(name, fn, str(description), str(reference),
                                  None if params is None else dict(params))


def _ensure_loaded() -> None:
    global _loaded
    if _loaded:
        return
    _loaded = True
    from . import aca, ompl, reference, terrain_follow  # noqa: F401  (PLANNER_MODULES: each registers its planners)

    root = __package__.rsplit(".", 1)[0]  # pcaoa.uav
    for pkg in OPTIONAL_PLANNER_PACKAGES:
        if importlib.util.find_spec(f"{root}.{pkg}") is not None:
            importlib.import_module(f"{root}.{pkg}")


def planner_spec(name: str) -> PlannerSpec:
    """The :class:`PlannerSpec` registered under ``name`` (not the optimizers)."""
    _ensure_loaded()
    if name not in _PLANNERS:
        close = difflib.get_close_matches(str(name), list(_PLANNERS), n=3)
        hint = f" Did you mean {', '.join(map(repr, close))}?" if close else ""
        raise UnknownAlgorithmError(f"no planner named {name!r}.{hint} Planners: {', '.join(sorted(_PLANNERS))}")
    return _PLANNERS[name]


def get_planner(name: str) -> PlannerFn:
    """The planner function registered under ``name`` (not the optimizers)."""
    return planner_spec(name).fn


def planner_names() -> list[str]:
    """Names of the registered (non-optimizer) planners, sorted."""
    _ensure_loaded()
    return sorted(_PLANNERS)


def describe_planners() -> list[dict[str, Any]]:
    """Name, description, reference and parameters (name: default, doc) of each non-optimizer planner."""
    _ensure_loaded()
    return [{"name": s.name, "description": s.description, "reference": s.reference,
             "params": {k: {"default": p.default, "doc": p.doc} for k, p in (s.params or {}).items()}}
            for _, s in sorted(_PLANNERS.items())]


def check_planner_params(name: str, params: Mapping[str, Any]) -> dict[str, Any]:
    """Check ``params`` against the planner's declared specs; returns them normalised.

    Raises
    ------
    ParameterError
        An unknown name (the message lists the accepted ones) or a value a spec refuses.
    """
    spec = planner_spec(name)
    if spec.params is None:
        return dict(params)
    unknown = sorted(set(params) - set(spec.params))
    if unknown:
        raise ParameterError(f"unknown parameter(s) {', '.join(unknown)} for planner {name!r}; "
                             f"it accepts: {', '.join(sorted(spec.params)) or 'none'}")
    return {k: spec.params[k].check(k, v) for k, v in params.items()}
