"""Typed exceptions raised for errors a user can cause.

Every exception derives from :class:`PcaoaError`, and each also derives from the
closest built-in exception (``ValueError``, ``KeyError`` ...) so that generic
handlers keep working. Messages name the problem and, where there is one, the fix.
"""

from __future__ import annotations


class PcaoaError(Exception):
    """Base class of every error raised on purpose by pcaoa."""


class BoundsError(PcaoaError, ValueError):
    """Bounds are not finite, have the wrong shape, or ``lower >= upper``."""


class ShapeError(PcaoaError, ValueError):
    """An array passed in (or returned by an objective) has the wrong shape."""


class ObjectiveError(PcaoaError, ValueError):
    """The objective returned NaN / inf values or failed in a way we can name."""


class UnknownAlgorithmError(PcaoaError, KeyError):
    """No optimizer is registered under the requested name."""

    def __str__(self) -> str:  # KeyError quotes its message; keep it readable
        return str(self.args[0]) if self.args else ""


class UnknownFunctionError(PcaoaError, KeyError):
    """No benchmark function is known under the requested name."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class ParameterError(PcaoaError, ValueError):
    """An algorithm parameter is unknown, of the wrong type or out of range."""


class BudgetError(PcaoaError, ValueError):
    """``max_iter`` / ``max_evals`` are invalid (negative, zero, not integers)."""


class MissingDependencyError(PcaoaError, ImportError):
    """An optional extra is needed; the message names the install command."""


class RegistryError(PcaoaError, ValueError):
    """A name is registered twice."""


class ScenarioError(PcaoaError, ValueError):
    """A scenario document or file is invalid; the message names the field and the fix.

    Raised by every scenario reader (analytic, DEM, geographic) and by DEM loading
    (:class:`pcaoa.uav.world.dem.DEMError` derives from it).
    """
