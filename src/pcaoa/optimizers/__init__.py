"""Built-in optimizers.

Importing this package is cheap: the built-in optimizers register themselves when their modules are
imported, which :func:`pcaoa.registry.get_optimizer` and its siblings do on first use
(:func:`load_builtins`). Importing one module (``pcaoa.optimizers.pso``) registers that one.
"""

import importlib

from .base import Optimizer

#: the modules that register the built-in optimizers, imported by :func:`load_builtins`
BUILTIN_MODULES: tuple[str, ...] = ('aoa', 'apaoa', 'caoa', 'cmaes', 'de', 'mvo', 'pcaoa', 'pcsca', 'pso', 'sca', 'ssa')


_LOADED = False


def load_builtins() -> None:
    """Import every built-in optimizer module (each registers its optimizers); a no-op once done."""
    global _LOADED
    if not _LOADED:
        for name in BUILTIN_MODULES:
            importlib.import_module(f"{__name__}.{name}")
        _LOADED = True


__all__ = ["Optimizer", "BUILTIN_MODULES", "load_builtins"]
