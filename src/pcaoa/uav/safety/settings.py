"""The proof's and the cost's default spacings, said once (the constraint issue).

The defaults are in units of the 100 × 100 presets and scale with the scenario
(:func:`scale_of`): the proof starts from samples ``0.05 × scale`` apart (SPEC §9.7's
certification spacing), the cost and the output polyline sample every ``0.5 × scale``.
Every planner that "checks as :func:`pcaoa.uav.planner.plan` will" takes a
:class:`ProofSettings` instead of copying the factors, so a ``spacing=`` given to ``plan()``
reaches it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["ProofSettings", "proof_settings", "scale_of", "SPACING_FACTOR", "DS_FACTOR"]

#: the proof's initial sample spacing, times :func:`scale_of`
SPACING_FACTOR = 0.05
#: the cost's (and the output polyline's) sample spacing, times :func:`scale_of`
DS_FACTOR = 0.5


def scale_of(scenario: Any) -> float:
    """Length scale of a scenario relative to the 100 × 100 presets (1 for them; below 1 for a smaller box).

    The default spacings (``ds = 0.5``, certification ``0.05``) are in preset units;
    for a larger box (a DEM in metres) or a smaller one they are multiplied by this scale.
    """
    b = np.asarray(scenario.bounds, dtype=float)
    diag = float(np.hypot(b[0, 1] - b[0, 0], b[1, 1] - b[1, 0]))
    return diag / (100.0 * math.sqrt(2.0))


@dataclass(frozen=True)
class ProofSettings:
    """Spacings of the proof and of the cost for one scenario.

    Attributes
    ----------
    scale
        :func:`scale_of` the scenario.
    spacing
        Initial sample spacing of the proof (default ``0.05 × scale``).
    ds
        Sample spacing of the cost and of the output polyline (default ``0.5 × scale``).
    """

    scale: float
    spacing: float
    ds: float

    def to_dict(self) -> dict[str, float]:
        return {"scale": self.scale, "spacing": self.spacing, "ds": self.ds}


def proof_settings(scenario: Any, *, spacing: float | None = None, ds: float | None = None) -> ProofSettings:
    """The :class:`ProofSettings` of a scenario (``None``: the defaults scaled by :func:`scale_of`).

    Examples
    --------
    >>> from pcaoa.uav import get_preset
    >>> proof_settings(get_preset("paper"))
    ProofSettings(scale=1.0, spacing=0.05, ds=0.5)
    """
    scale = scale_of(scenario)
    return ProofSettings(scale=scale, spacing=SPACING_FACTOR * scale if spacing is None else float(spacing),
                         ds=DS_FACTOR * scale if ds is None else float(ds))
