"""One registry of the planners that are not optimizers (``aca``, ``reference``, the OMPL ones, ...).

Every optimizer of :func:`pcaoa.list_optimizers` is a planner through
:func:`pcaoa.uav.planner.plan`; the others register a function here with
:func:`register_planner`, which refuses a second planner under a taken name (like
:func:`pcaoa.registry.register`). Their parameters are declared with the optimizers'
:class:`~pcaoa.optimizers.params.Param` specs and checked before the planner runs.

The entries live in the generic :class:`pcaoa.registries.Registry` of kind ``"planner"`` (one name
space with the optimizers and the export formats: a planner cannot take an optimizer's name). The
built-in planner modules are the explicit list :data:`pcaoa.registries.BUILTIN` (``aca``,
``reference``, ``ompl``, ``terrain_follow`` and the ``corridor`` package), imported on first use.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import ParameterError, RegistryError, UnknownAlgorithmError
from ...optimizers.params import Param
from ...registries import Registry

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


#: the built-in planner modules of :mod:`pcaoa.uav.planners` (:data:`pcaoa.registries.BUILTIN` imports them)
PLANNER_MODULES = ("aca", "reference", "ompl", "terrain_follow")
#: planner packages of :mod:`pcaoa.uav` imported when they exist (they register themselves)
OPTIONAL_PLANNER_PACKAGES = ("corridor",)

_PLANNERS = Registry.of("planner")


def register_planner(name: str, fn: PlannerFn, description: str, reference: str,
                     params: Mapping[str, Param] | None = None) -> None:
    """Register a planner function.

    Parameters
    ----------
    name
        The name :func:`~pcaoa.uav.planner.plan` and ``pcaoa plan -a`` accept.
    fn
        ``fn(scenario, *, n_control, rng, max_iter, time_limit, **params) -> PlannerOutput``.
    description
        One line for ``pcaoa list``.
    reference
        Where the method comes from (paper, library).
    params
        The planner's parameters as ``Param`` specs (checked before the planner runs); ``None``
        accepts none.

    Raises
    ------
    RegistryError
        If the name is empty or already taken.
    """
    if not isinstance(name, str) or not name:
        raise RegistryError("a planner needs a non-empty name")
    _PLANNERS.add(name, PlannerSpec(name, fn, str(description), str(reference),
                                    None if params is None else dict(params)))


def planner_spec(name: str) -> PlannerSpec:
    """The :class:`PlannerSpec` registered under ``name`` (not the optimizers)."""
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
    return sorted(_PLANNERS)


def describe_planners() -> list[dict[str, Any]]:
    """Name, description, reference and parameters (name: default, doc) of each non-optimizer planner."""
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
