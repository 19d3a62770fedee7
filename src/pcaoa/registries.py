"""One generic registry: optimizers, planners and export formats share one name space.

A :class:`Registry` is a read-only mapping ``name -> object`` of one *kind* (``"optimizer"``,
``"planner"``, ``"format"``) with :meth:`Registry.add`, which refuses a name already taken by any
kind (nevergrad's registry refuses a collision the same way), so ``pcaoa plan -a NAME`` can never
mean two things. The built-ins are an explicit list, :data:`BUILTIN`, of the modules that register
them; a registry imports its kind's modules (by name, :func:`load_builtins`) the first time it is
read. This module imports nothing of pcaoa but the errors: every other module may import it, and
no import cycle runs through it.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator, Mapping
from typing import Any, ClassVar

from .errors import RegistryError

__all__ = ["Registry", "BUILTIN", "KINDS", "load_builtins", "kind_of", "all_names"]

#: the kinds of registered things
KINDS = ("optimizer", "planner", "format")

#: the modules that register the built-ins of each kind, imported on first use (in this order);
#: ``"module:function"`` imports the module and calls the function (the optimizers' last item loads the
#: user plugins of ``--import`` and the ``pcaoa.optimizers`` entry points)
BUILTIN: dict[str, tuple[str, ...]] = {
    "optimizer": tuple(f"pcaoa.optimizers.{m}" for m in (
        "aoa", "apaoa", "caoa", "cmaes", "de", "mvo", "pcaoa", "pcsca", "pso", "sca", "ssa")) + (
        "pcaoa.registry:load_plugins",),
    "planner": ("pcaoa.uav.planners.aca", "pcaoa.uav.planners.reference.planner", "pcaoa.uav.planners.ompl",
                "pcaoa.uav.planners.terrain_follow", "pcaoa.uav.planners.corridor"),
    "format": ("pcaoa.uav.export.formats",),
}

_loaded: set[str] = set()


def load_builtins(kind: str | None = None) -> None:
    """Import the built-in modules of ``kind`` (every kind when ``None``); each registers its names."""
    for k in (KINDS if kind is None else (kind,)):
        if k in _loaded:
            continue
        _loaded.add(k)
        try:
            for item in BUILTIN[k]:
                mod, _, fn = item.partition(":")
                module = importlib.import_module(mod)
                if fn:
                    getattr(module, fn)()
        except BaseException:
            _loaded.discard(k)
            raise


class Registry(Mapping[str, Any]):
    """The registry of one kind (use :meth:`of`); names are unique across every kind.

    Reading it (``[]``, ``in``, iteration, ``len``) first imports the kind's built-ins.
    """

    _by_kind: ClassVar[dict[str, Registry]] = {}

    def __init__(self, kind: str) -> None:
        if kind not in KINDS:
            raise RegistryError(f"unknown registry kind {kind!r}; kinds are {', '.join(KINDS)}")
        self.kind = kind
        self._items: dict[str, Any] = {}

    @classmethod
    def of(cls, kind: str) -> Registry:
        """The shared registry of ``kind``."""
        if kind not in cls._by_kind:
            cls._by_kind[kind] = cls(kind)
        return cls._by_kind[kind]

    def add(self, name: str, obj: Any) -> None:
        """Register ``obj`` under ``name``.

        Raises
        ------
        RegistryError
            If the name is empty or taken (by this kind or another one).
        """
        if not isinstance(name, str) or not name:
            raise RegistryError(f"a {self.kind} needs a non-empty name")
        for other in self._by_kind.values():
            if name in other._items:
                what = "an" if other.kind[0] in "aeiou" else "a"
                raise RegistryError(f"{what} {other.kind} named {name!r} is already registered; names are shared "
                                    "by optimizers, planners and export formats")
        self._items[name] = obj

    def registered(self) -> dict[str, Any]:
        """What is registered so far, without importing the built-ins (for use while they register)."""
        return dict(self._items)

    def __getitem__(self, name: str) -> Any:
        load_builtins(self.kind)
        return self._items[name]

    def __iter__(self) -> Iterator[str]:
        load_builtins(self.kind)
        return iter(list(self._items))

    def __len__(self) -> int:
        load_builtins(self.kind)
        return len(self._items)

    def __contains__(self, name: object) -> bool:
        load_builtins(self.kind)
        return name in self._items

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {sorted(self._items)})"


#: the order in which :func:`kind_of` loads the kinds' built-ins until it finds a name: the planners and
#: formats are cheap to import; the optimizers (and with them scipy.special and the user plugins) come last
_LOOKUP_ORDER = ("planner", "format", "optimizer")


def kind_of(name: str) -> str | None:
    """The kind registered under ``name`` (``None``: none).

    The kinds' built-ins are loaded one kind at a time (:data:`_LOOKUP_ORDER`) until the name is
    found, so ``pcaoa plan -a corridor`` never imports the optimizers. The answer is the same as with
    every built-in loaded: a name is registered once across all kinds (:meth:`Registry.add` refuses a
    second), and after each load every kind is searched (a plugin may register any kind).
    """
    for step in _LOOKUP_ORDER:
        load_builtins(step)
        for kind in KINDS:
            if name in Registry.of(kind)._items:
                return kind
    return None


def all_names() -> dict[str, str]:
    """Every registered name and its kind (the built-ins loaded)."""
    load_builtins()
    return {n: k for k in KINDS for n in Registry.of(k)._items}
