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
from .minimize import minimize
from .problem import Problem
from .registry import describe_optimizers, get_optimizer, list_optimizers
from .result import History, Result

__version__ = "0.1.0"


__all__ = [
    "minimize", "Problem", "Result", "History", "get_optimizer", "list_optimizers",
    "describe_optimizers", "PcaoaError", "BoundsError", "BudgetError", "ShapeError",
    "ObjectiveError", "ParameterError", "UnknownAlgorithmError", "UnknownFunctionError",
    "MissingDependencyError", "__version__",
]
