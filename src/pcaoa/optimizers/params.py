"""Declarations of algorithm parameters: a default, a doc line and what a value may be.

Optimizers list them in their ``params`` class dict; :meth:`Optimizer.validate_params
<pcaoa.optimizers.base.Optimizer.validate_params>` calls :meth:`Param.check` on every
value a user passes, which returns the normalised value or raises
:class:`~pcaoa.errors.ParameterError` naming the parameter and what it accepts. The
UAV planners declare theirs with the same classes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ParameterError

__all__ = ["Param", "Int", "Float", "Choice", "Bool", "FloatOrPair", "OptionalInt"]


@dataclass(frozen=True)
class Param:
    """Declaration of one algorithm parameter: its default and what it accepts."""

    default: Any
    doc: str = ""

    def check(self, name: str, value: Any) -> Any:
        return value


@dataclass(frozen=True)
class Int(Param):
    low: int | None = None
    high: int | None = None

    def check(self, name: str, value: Any) -> Any:
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise ParameterError(f"parameter {name!r} must be an integer, got {value!r}")
        value = int(value)
        if self.low is not None and value < self.low:
            raise ParameterError(f"parameter {name!r} must be >= {self.low}, got {value}")
        if self.high is not None and value > self.high:
            raise ParameterError(f"parameter {name!r} must be <= {self.high}, got {value}")
        return value


@dataclass(frozen=True)
class Float(Param):
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False

    def check(self, name: str, value: Any) -> Any:
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise ParameterError(f"parameter {name!r} must be a number, got {value!r}")
        value = float(value)
        if not np.isfinite(value):
            raise ParameterError(f"parameter {name!r} must be finite, got {value}")
        if self.low is not None and (value < self.low or (self.low_open and value == self.low)):
            op = ">" if self.low_open else ">="
            raise ParameterError(f"parameter {name!r} must be {op} {self.low}, got {value}")
        if self.high is not None and (value > self.high or (self.high_open and value == self.high)):
            op = "<" if self.high_open else "<="
            raise ParameterError(f"parameter {name!r} must be {op} {self.high}, got {value}")
        return value


@dataclass(frozen=True)
class Choice(Param):
    choices: tuple[Any, ...] = ()

    def check(self, name: str, value: Any) -> Any:
        if value not in self.choices:
            raise ParameterError(
                f"parameter {name!r} must be one of {', '.join(map(repr, self.choices))}; "
                f"got {value!r}"
            )
        return value


@dataclass(frozen=True)
class Bool(Param):
    def check(self, name: str, value: Any) -> Any:
        if not isinstance(value, (bool, np.bool_)):
            raise ParameterError(f"parameter {name!r} must be True or False, got {value!r}")
        return bool(value)


@dataclass(frozen=True)
class FloatOrPair(Param):
    """A number, or a ``(start, end)`` pair of numbers, each in ``[low, high)``/``[low, high]``.

    A pair is returned as a tuple of two floats.
    """

    low: float | None = None
    high: float | None = None
    high_open: bool = False

    def _one(self, name: str, v: Any) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ParameterError(f"parameter {name!r} must be a number or a pair of numbers, got {v!r}")
        v = float(v)
        if not np.isfinite(v):
            raise ParameterError(f"parameter {name!r} must be finite, got {v}")
        if self.low is not None and v < self.low:
            raise ParameterError(f"parameter {name!r} must be >= {self.low}, got {v}")
        if self.high is not None and (v > self.high or (self.high_open and v == self.high)):
            op = "<" if self.high_open else "<="
            raise ParameterError(f"parameter {name!r} must be {op} {self.high}, got {v}")
        return v

    def check(self, name: str, value: Any) -> Any:
        if isinstance(value, (tuple, list, np.ndarray)):
            if len(value) != 2:
                raise ParameterError(
                    f"parameter {name!r} must be a number or a (start, end) pair, got {len(value)} values"
                )
            return (self._one(name, value[0]), self._one(name, value[1]))
        return self._one(name, value)


@dataclass(frozen=True)
class OptionalInt(Param):
    """An integer in ``[low, high]``, or None (meaning: the algorithm's own default)."""

    low: int | None = None
    high: int | None = None

    def check(self, name: str, value: Any) -> Any:
        if value is None:
            return None
        return Int(self.default, self.doc, low=self.low, high=self.high).check(name, value)
