"""The built-in constraint kinds: terrain + clearance, the box, the threat cylinders, the altitude band.

Each kind implements :class:`~pcaoa.uav.safety.constraint.ConstraintKind` with the margins of
:mod:`pcaoa.uav.safety.validity`'s docstring and the cost terms of :mod:`pcaoa.uav.safety.constraints`'s:

========  ==========  ==========================  ==============  ========
cost      proof       margin                      Lipschitz       lift
========  ==========  ==========================  ==============  ========
terrain   terrain     ``z - T - clearance``       ``sqrt(1+L²)``  yes
box       box         distance to the nearest     1               no
                      face (negative outside)
threat    threat      ``min_t max(d_t - r_t,      1               yes
                      z - top_t)``, capped
band      agl, alt    ``agl_max - (z - T)``,      ``sqrt(1+L²)``, no
                      ``alt_max - z``             1
========  ==========  ==========================  ==============  ========
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .constraint import Constraint, Ground, register_kind
from .threats import threat_index_of

__all__ = ["TERRAIN", "BOX", "THREAT", "BAND", "terrain_floor", "band_excess"]

FloatArray = NDArray[np.float64]


def terrain_floor(terrain: Any, clearance: float, x: ArrayLike, y: ArrayLike) -> FloatArray:
    """Terrain + clearance at ``(x, y)``: the lowest altitude the terrain constraint allows.

    The terrain's upper envelope when it has one (a DEM with a source-raster bound, SPEC §9.10),
    else its height. :meth:`pcaoa.uav.safety.validity.Validity.floor` raises it by the other constraints;
    the validity model passes its own clearance (which includes the terrain's vertical error).
    """
    envelope = getattr(terrain, "envelope", None)
    ground = terrain.height(x, y) if envelope is None else envelope(x, y)[1]
    return np.asarray(ground, dtype=float) + clearance


def band_excess(above: NDArray[np.float64], z: NDArray[np.float64], scenario: Any) -> NDArray[np.float64]:
    """How far samples are above the band: ``max(0, (z - T) - agl_max) + max(0, z - alt_max)``."""
    out = np.zeros_like(above)
    agl_max, alt_max = getattr(scenario, "agl_max", None), getattr(scenario, "alt_max", None)
    if agl_max is not None:
        out += np.maximum(above - agl_max, 0.0)
    if alt_max is not None:
        out += np.maximum(z - alt_max, 0.0)
    return out


class _NoFloor:
    """Constraints that raise no floor beyond the terrain + clearance (which is the floor itself)."""

    def raised_floor(self, x: FloatArray, y: FloatArray, pad: float) -> FloatArray | None:
        return None

    def piece_floor(self, e0: FloatArray, e1: FloatArray, low: FloatArray) -> FloatArray | None:
        return None


@dataclass
class _Terrain(_NoFloor):
    validity: Any
    name: str = "terrain"
    slope: bool = True
    liftable: bool = True
    offset: bool = True

    def margin(self, P: FloatArray, ground: Ground | None) -> FloatArray:
        assert ground is not None
        return P[:, 2] - ground.high - self.validity.clearance  # type: ignore[no-any-return]


@dataclass
class _Box(_NoFloor):
    lo: FloatArray
    hi: FloatArray
    name: str = "box"
    slope: bool = False
    liftable: bool = False
    offset: bool = False

    def margin(self, P: FloatArray, ground: Ground | None) -> FloatArray:
        return np.minimum(P - self.lo, self.hi - P).min(axis=1)  # type: ignore[no-any-return]


@dataclass
class _Threats:
    index: Any
    cap: float
    name: str = "threat"
    slope: bool = False
    liftable: bool = True
    offset: bool = True

    def margin(self, P: FloatArray, ground: Ground | None) -> FloatArray:
        return self.index.margin(P[:, 0], P[:, 1], P[:, 2], self.cap)  # type: ignore[no-any-return]

    def raised_floor(self, x: FloatArray, y: FloatArray, pad: float) -> FloatArray | None:
        return self.index.raised_floor(x, y, pad)  # type: ignore[no-any-return]

    def piece_floor(self, e0: FloatArray, e1: FloatArray, low: FloatArray) -> FloatArray | None:
        return self.index.covering_top(e0, e1)  # type: ignore[no-any-return]  # a cylinder reaches the ground


@dataclass
class _Agl(_NoFloor):
    agl_max: float
    name: str = "agl"
    slope: bool = True
    liftable: bool = False
    offset: bool = False

    def margin(self, P: FloatArray, ground: Ground | None) -> FloatArray:
        assert ground is not None  # SPEC §9.8: z - T <= agl_max (the terrain margin with the sign reversed)
        return self.agl_max - (P[:, 2] - ground.low)


@dataclass
class _Alt(_NoFloor):
    alt_max: float
    name: str = "alt"
    slope: bool = False
    liftable: bool = False
    offset: bool = False

    def margin(self, P: FloatArray, ground: Ground | None) -> FloatArray:
        return self.alt_max - P[:, 2]  # type: ignore[no-any-return]


class _TerrainKind:
    term, rank, liftable, proof_terms = "terrain", 0.0, True, ("terrain",)

    def active(self, scenario: Any) -> bool:
        return True

    def violation(self, x: FloatArray, y: FloatArray, z: FloatArray, above: FloatArray, scenario: Any,
                  margin: float) -> FloatArray:
        g = np.subtract(scenario.clearance + margin, above)
        np.maximum(g, 0.0, out=g)  # Eq. (4): at least `clearance` above the terrain
        return g

    def constraints(self, validity: Any) -> list[Constraint]:
        return [_Terrain(validity)]


class _BoxKind:
    term, rank, liftable, proof_terms = "box", 1.0, False, ("box",)

    def active(self, scenario: Any) -> bool:
        return True

    def violation(self, x: FloatArray, y: FloatArray, z: FloatArray, above: FloatArray, scenario: Any,
                  margin: float) -> FloatArray:
        b = np.asarray(scenario.bounds, dtype=float)
        out2 = np.zeros_like(x)
        for c, (lo, hi) in zip((x, y, z), b, strict=True):  # Eq. (4): inside the box (3 axes)
            o = np.maximum(lo - c, 0.0) + np.maximum(c - hi, 0.0)
            out2 += o * o
        return np.sqrt(out2)  # type: ignore[no-any-return]

    def constraints(self, validity: Any) -> list[Constraint]:
        return [_Box(validity.lo, validity.hi)]


class _ThreatKind:
    term, rank, liftable, proof_terms = "threat", 2.0, True, ("threat",)

    def active(self, scenario: Any) -> bool:
        return bool(getattr(scenario, "threats", ()))

    def violation(self, x: FloatArray, y: FloatArray, z: FloatArray, above: FloatArray, scenario: Any,
                  margin: float) -> FloatArray:
        index = threat_index_of(scenario)  # spatially indexed: cost grows with the threats near the samples
        return index.penetration(x, y, z) if len(index) else np.zeros_like(x)  # type: ignore[no-any-return]

    def constraints(self, validity: Any) -> list[Constraint]:
        return [_Threats(validity.threats, validity.threat_cap)] if len(validity.threats) else []


class _BandKind:
    term, rank, liftable, proof_terms = "band", 5.0, False, ("agl", "alt")

    def active(self, scenario: Any) -> bool:
        return getattr(scenario, "agl_max", None) is not None or getattr(scenario, "alt_max", None) is not None

    def violation(self, x: FloatArray, y: FloatArray, z: FloatArray, above: FloatArray, scenario: Any,
                  margin: float) -> FloatArray:
        return band_excess(above, z, scenario)

    def constraints(self, validity: Any) -> list[Constraint]:
        out: list[Constraint] = []
        if validity.agl_max is not None:
            out.append(_Agl(validity.agl_max))
        if validity.alt_max is not None:
            out.append(_Alt(validity.alt_max))
        return out


TERRAIN = register_kind(_TerrainKind())
BOX = register_kind(_BoxKind())
THREAT = register_kind(_ThreatKind())
BAND = register_kind(_BandKind())
