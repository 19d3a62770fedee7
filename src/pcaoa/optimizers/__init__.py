"""Built-in optimizers; importing this package registers them."""

from . import aoa, apaoa, caoa, cmaes, de, mvo, pcaoa, pcsca, pso, sca, ssa  # noqa: F401
from .base import Optimizer

__all__ = ["Optimizer"]
