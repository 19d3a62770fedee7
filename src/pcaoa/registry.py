"""The optimizers' registry: ``@register`` refuses a taken name (one name space with planners and formats).

The entries live in the generic :class:`pcaoa.registries.Registry` of kind ``"optimizer"``; the
built-in optimizers are registered by importing :mod:`pcaoa.optimizers`, which the registry does on
first use (:data:`pcaoa.registries.BUILTIN`).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from .errors import RegistryError, UnknownAlgorithmError
from .registries import Registry

if TYPE_CHECKING:
    from .optimizers.base import Optimizer

__all__ = ["register", "register_lazy", "get_optimizer", "list_optimizers", "describe_optimizers"]

_OPTIMIZERS = Registry.of("optimizer")


class _Lazy:
    """An optimizer whose module needs an optional dependency: loaded on first use."""

    def __init__(self, loader: Callable[[], type[Optimizer]], description: str, reference: str) -> None:
        self.loader, self.description, self.reference = loader, description, reference

T = TypeVar("T", bound="type[Optimizer]")


def register(cls: T) -> T:
    """Class decorator: register an optimizer under ``cls.name``."""
    name = getattr(cls, "name", None)
    if not isinstance(name, str) or not name:
        raise RegistryError(f"{cls.__name__} needs a non-empty class attribute 'name'")
    _OPTIMIZERS.add(name, cls)
    return cls


def register_lazy(name: str, loader: Callable[[], type[Optimizer]], description: str,
                  reference: str) -> None:
    """Register an optimizer whose module needs an optional dependency.

    ``loader`` is called on first use; it raises
    :class:`~pcaoa.errors.MissingDependencyError` naming the install command when the
    extra is missing.
    """
    _OPTIMIZERS.add(name, _Lazy(loader, description, reference))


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
    entry = _OPTIMIZERS.get(name) if isinstance(name, str) else None
    if isinstance(entry, _Lazy):
        return entry.loader()
    if entry is not None:
        return entry  # type: ignore[no-any-return]
    close = difflib.get_close_matches(str(name), list_optimizers(), n=3)
    hint = f" Did you mean {', '.join(map(repr, close))}?" if close else ""
    raise UnknownAlgorithmError(
        f"unknown algorithm {name!r}.{hint} Available: {', '.join(list_optimizers())}"
    )


def list_optimizers() -> list[str]:
    """Names of every registered optimizer, sorted."""
    return sorted(_OPTIMIZERS)


def describe_optimizers() -> list[dict[str, Any]]:
    """Name, one-line description and reference of each optimizer."""
    rows = []
    for name in list_optimizers():
        e = _OPTIMIZERS[name]
        rows.append({"name": name, "description": e.description, "reference": e.reference,
                     "optional": isinstance(e, _Lazy)})
    return rows
