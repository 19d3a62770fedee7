"""Built-in optimizers.

Importing this package is cheap: each built-in optimizer registers itself when its module is
imported, which the registry does on first use (the modules are listed in
:data:`pcaoa.registries.BUILTIN`). Importing one module (``pcaoa.optimizers.pso``) registers that one.
"""

from .base import Optimizer

__all__ = ["Optimizer"]
