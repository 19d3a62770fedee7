"""An explicit registry of optimizers: ``@register`` refuses duplicate names."""

from __future__ import annotations

import difflib
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from .errors import RegistryError, UnknownAlgorithmError

if TYPE_CHECKING:
    from .optimizers.base import Optimizer

__all__ = ["register", "register_lazy", "get_optimizer", "list_optimizers", "describe_optimizers"]

_REGISTRY: dict[str, type[Optimizer]] = {}
_LAZY: dict[str, tuple[Callable[[], type[Optimizer]], str, str]] = {}

T = TypeVar("T", bound="type[Optimizer]")


def register(cls: T) -> T:
    """Class decorator: register an optimizer under ``cls.name``."""
    name = getattr(cls, "name", None)
    if not isinstance(name, str) or not name:
        raise RegistryError(f"{cls.__name__} needs a non-empty class attribute 'name'")
    if name in _REGISTRY or name in _LAZY:
        raise RegistryError(f"an optimizer named {name!r} is already registered")
    _REGISTRY[name] = cls
    return cls


def register_lazy(name: str, loader: Callable[[], type[Optimizer]], description: str,
                  reference: str) -> None:
    """Register an optimizer whose module needs an optional dependency.

    ``loader`` is called on first use; it raises
    :class:`~pcaoa.errors.MissingDependencyError` naming the install command when the
    extra is missing.
    """
    if name in _REGISTRY or name in _LAZY:
        raise RegistryError(f"an optimizer named {name!r} is already registered")
    _LAZY[name] = (loader, description, reference)


def _ensure_loaded() -> None:
    from . import optimizers  # noqa: F401  (registers the built-in optimizers)


def get_optimizer(name: str) -> type[Optimizer]:
    """The optimizer class registered under ``name``.

    Parameters
    ----------
    name
        A name of :func:`list_optimizers` (``"pcaoa"``, ``"pso"``, ``"cmaes"``, ...).

    Raises
    ------
    UnknownAlgorithmError
        If no optimizer has that name (the message suggests the closest ones).
    MissingDependencyError
        If the optimizer needs an optional extra that is not installed.
    """
    _ensure_loaded()
    if name in _REGISTRY:
        return _REGISTRY[name]
    if name in _LAZY:
        cls = _LAZY[name][0]()
        return cls
    close = difflib.get_close_matches(str(name), list_optimizers(), n=3)
    hint = f" Did you mean {', '.join(map(repr, close))}?" if close else ""
    raise UnknownAlgorithmError(
        f"unknown algorithm {name!r}.{hint} Available: {', '.join(list_optimizers())}"
    )


def list_optimizers() -> list[str]:
    """Names of every registered optimizer, sorted."""
    _ensure_loaded()
    return sorted([*_REGISTRY, *_LAZY])


def describe_optimizers() -> list[dict[str, Any]]:
    """Name, one-line description and reference of each optimizer."""
    _ensure_loaded()
    rows = []
    for name in list_optimizers():
        if name in _REGISTRY:
            cls = _REGISTRY[name]
            rows.append({"name": name, "description": cls.description,
                         "reference": cls.reference, "optional": False})
        else:
            _, desc, ref = _LAZY[name]
            rows.append({"name": name, "description": desc, "reference": ref, "optional": True})
    return rows
