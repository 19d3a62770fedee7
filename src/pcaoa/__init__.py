"""pcaoa: terrain-aware UAV path planning with compact metaheuristics.

Public API: :func:`minimize`, :class:`Problem`, :class:`Result`,
:func:`get_optimizer`, :func:`list_optimizers`.
"""

from .errors import (
    BoundsError,
    BudgetError,
    MissingDependencyError,
    ObjectiveError,
    ParameterError,
    PcaoaError,
    ShapeError,
    UnknownAlgorithmError,
    UnknownFunctionError,
)
from .problem import Problem
from .registry import describe_optimizers, get_optimizer, list_optimizers
from .result import History, Result

__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    """:func:`minimize` is imported on first use: it loads every optimizer (and ``scipy.special``), which a
    command such as ``pcaoa plan`` with a planner never needs (PEP 562)."""
    if name == "minimize":
        from .minimize import minimize

        globals()["minimize"] = minimize
        return minimize
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "minimize", "Problem", "Result", "History", "get_optimizer", "list_optimizers",
    "describe_optimizers", "PcaoaError", "BoundsError", "BudgetError", "ShapeError",
    "ObjectiveError", "ParameterError", "UnknownAlgorithmError", "UnknownFunctionError",
    "MissingDependencyError", "__version__",
]
