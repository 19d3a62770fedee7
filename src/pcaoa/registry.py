"""The optimizers' registry: ``@register`` refuses a taken name (one name space with planners and formats).

The entries live in the generic :class:`pcaoa.registries.Registry` of kind ``"optimizer"`` (a
planner or an export format cannot take an optimizer's name, nor the reverse).

User optimizers join it by being imported: :func:`import_plugins` (the CLI's ``--import MODULE``)
imports modules or ``.py`` files and records them in the environment variable
:data:`IMPORT_ENV`, which worker processes inherit and import too; and every module named by an
entry point of the group :data:`ENTRY_POINT_GROUP` (``pcaoa.optimizers``) is imported the first
time the registry is used, in every process.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.util
import os
import sys
import warnings
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from .errors import RegistryError, UnknownAlgorithmError
from .registries import Registry, load_builtins

if TYPE_CHECKING:
    from .optimizers.base import Optimizer

__all__ = ["register", "register_lazy", "get_optimizer", "list_optimizers", "describe_optimizers", "import_plugins",
           "ENTRY_POINT_GROUP", "IMPORT_ENV"]

#: entry-point group of installed packages that register optimizers (value: the module to import)
ENTRY_POINT_GROUP = "pcaoa.optimizers"
#: environment variable listing the modules / files given to ``--import`` (``os.pathsep``-separated)
IMPORT_ENV = "PCAOA_IMPORT"
_PLUGINS_DONE = False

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


def _ensure_loaded() -> None:
    """The built-in optimizers (imported once, :data:`pcaoa.registries.BUILTIN`) and the user plugins."""
    load_builtins("optimizer")
    load_plugins()


def load_plugins() -> None:
    """Import the ``pcaoa.optimizers`` entry points and the modules of :data:`IMPORT_ENV`, once."""
    global _PLUGINS_DONE
    if not _PLUGINS_DONE:
        _PLUGINS_DONE = True
        _load_entry_points()
        env = os.environ.get(IMPORT_ENV, "")
        for item in filter(None, env.split(os.pathsep)):
            _import_one(item)


def _load_entry_points() -> None:
    from importlib.metadata import entry_points

    for ep in entry_points(group=ENTRY_POINT_GROUP):
        try:
            ep.load()
        except Exception as exc:  # a broken third-party plugin must not break pcaoa; say which one
            warnings.warn(f"pcaoa: the {ENTRY_POINT_GROUP} entry point {ep.name!r} ({ep.value}) failed to load: "
                          f"{type(exc).__name__}: {exc}", RuntimeWarning, stacklevel=3)


def _import_one(item: str) -> None:
    """Import a module name or a ``.py`` file (registering the optimizers it defines)."""
    try:
        if item.endswith(".py") or os.sep in item:
            path = Path(item)
            name = f"pcaoa_user_{path.stem}"
            if name in sys.modules:
                return
            if not path.is_file():
                raise RegistryError(f"--import {item}: no such file; give a module name or a .py file")
            spec = importlib.util.spec_from_file_location(name, path)
            assert spec is not None and spec.loader is not None
            module = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            try:
                spec.loader.exec_module(module)
            except BaseException:
                sys.modules.pop(name, None)
                raise
        else:
            importlib.import_module(item)
    except RegistryError:
        raise
    except Exception as exc:
        raise RegistryError(f"--import {item}: the module failed to import ({type(exc).__name__}: {exc}); "
                            "check that it is on PYTHONPATH (or give the .py file) and runs") from None


def import_plugins(items: Iterable[str]) -> None:
    """Import user modules (names or ``.py`` files) that register optimizers, here and in worker processes.

    Each item is imported now and appended to :data:`IMPORT_ENV`, so that processes started later (the
    ``bench`` worker pool) import it too.

    Raises
    ------
    RegistryError
        If a module cannot be imported (the message names it).
    """
    items = [os.path.abspath(i) if i.endswith(".py") or os.sep in i else i for i in items]
    if not items:
        return
    _ensure_loaded()
    for item in items:
        _import_one(item)
    known = [i for i in os.environ.get(IMPORT_ENV, "").split(os.pathsep) if i]
    os.environ[IMPORT_ENV] = os.pathsep.join(known + [i for i in items if i not in known])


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
    entry = _OPTIMIZERS.registered().get(name) if isinstance(name, str) else None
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
    _ensure_loaded()
    return sorted(_OPTIMIZERS.registered())


def describe_optimizers() -> list[dict[str, Any]]:
    """Name, one-line description and reference of each optimizer."""
    _ensure_loaded()
    rows = []
    entries = _OPTIMIZERS.registered()
    for name in list_optimizers():
        e = entries[name]
        rows.append({"name": name, "description": e.description, "reference": e.reference,
                     "optional": isinstance(e, _Lazy)})
    return rows
