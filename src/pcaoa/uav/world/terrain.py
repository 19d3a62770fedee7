"""Analytic mountain terrain: a trigonometric base plus Gaussian peaks (Eq. 1-2).

The terrain height ``T(x, y)`` is the base model ``M1`` of Eq. (1) combined with the
peak model ``M2`` of Eq. (2) of the seed paper (SPEC §9.1):

``M1(x, y) = a sin x + sin(b + y) + c sin(d r) + e cos(f r) + g cos y``,  ``r = sqrt(x² + y²)``

``M2(x, y) = Σ_m H_m exp(-((x - x_m)/sx_m)² - ((y - y_m)/sy_m)²)``

``combine="sum"`` (default) gives ``T = M1 + M2``; ``combine="max"`` gives
``T = max(M1, H_1 g_1, ..., H_n g_n)`` (the envelope of the base and of every single
peak, as many public path-planning codes build their maps).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import ParameterError

__all__ = ["Terrain", "Peak", "AnalyticTerrain", "BASE_KEYS"]

#: names of the base-model constants (the paper's α, β, γ, μ, φ, ω, ϑ)
BASE_KEYS = ("a", "b", "c", "d", "e", "f", "g")

Combine = Literal["sum", "max"]


@runtime_checkable
class Terrain(Protocol):
    """What planners need from a terrain: heights, a slope bound and a JSON form."""

    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Height at ``(x, y)``; broadcasts, any shape."""
        ...

    @property
    def slope_bound(self) -> float:
        """``L`` with ``|T(p) - T(q)| <= L |p - q|`` (horizontal distance) over the box."""
        ...

    def to_dict(self) -> dict[str, Any]:
        """The scenario-file ``"terrain"`` object."""
        ...


@dataclass(frozen=True)
class Peak:
    """One Gaussian peak of Eq. (2).

    Attributes
    ----------
    x, y
        Centre.
    height
        ``H_m``; may be negative (a valley).
    sx, sy
        Attenuation (``x_m_Att``, ``y_m_Att``): larger means wider, gentler slopes.
    """

    x: float
    y: float
    height: float
    sx: float
    sy: float

    def __post_init__(self) -> None:
        for name in ("x", "y", "height", "sx", "sy"):
            v = getattr(self, name)
            if not math.isfinite(float(v)):
                raise ParameterError(f"peak {name} must be finite, got {v!r}")
        if self.sx <= 0 or self.sy <= 0:
            raise ParameterError(f"peak attenuations sx, sy must be > 0, got sx={self.sx}, sy={self.sy}")

    @property
    def lipschitz(self) -> float:
        """Largest horizontal slope of this peak (see :attr:`AnalyticTerrain.slope_bound`)."""
        return abs(self.height) * math.sqrt(2.0) * math.exp(-0.5) / min(self.sx, self.sy)

    def to_dict(self) -> dict[str, float]:
        return {"x": self.x, "y": self.y, "height": self.height, "sx": self.sx, "sy": self.sy}


class AnalyticTerrain:
    """Terrain of Eq. (1)-(2): trigonometric base plus Gaussian peaks.

    Parameters
    ----------
    base
        The seven constants ``a..g`` of Eq. (1).
    peaks
        Peaks of Eq. (2) (:class:`Peak` objects or dicts with ``x, y, height, sx, sy``).
    combine
        ``"sum"``: ``T = M1 + M2``. ``"max"``: ``T = max(M1, each peak)``.

    Examples
    --------
    >>> t = AnalyticTerrain({"a": 0, "b": 0, "c": 0, "d": 1, "e": 0, "f": 1, "g": 0},
    ...                     [Peak(0.0, 0.0, 10.0, 1.0, 1.0)])
    >>> float(t.height(0.0, 0.0))
    10.0
    """

    def __init__(self, base: Mapping[str, float], peaks: Sequence[Peak | Mapping[str, float]] = (),
                 combine: Combine = "sum") -> None:
        missing = [k for k in BASE_KEYS if k not in base]
        if missing:
            raise ParameterError(f"base terrain constants {missing} are missing (need {', '.join(BASE_KEYS)})")
        self.base = {k: float(base[k]) for k in BASE_KEYS}
        self.peaks: tuple[Peak, ...] = tuple(
            p if isinstance(p, Peak) else Peak(**{k: float(v) for k, v in p.items()}) for p in peaks
        )
        if combine not in ("sum", "max"):
            raise ParameterError(f"combine must be 'sum' or 'max', got {combine!r}")
        self.combine: Combine = combine
        P = len(self.peaks)
        self._px = np.array([p.x for p in self.peaks], dtype=float).reshape(P)
        self._py = np.array([p.y for p in self.peaks], dtype=float).reshape(P)
        self._ix = 1.0 / np.array([p.sx for p in self.peaks], dtype=float).reshape(P)
        self._iy = 1.0 / np.array([p.sy for p in self.peaks], dtype=float).reshape(P)
        self._h = np.array([p.height for p in self.peaks], dtype=float).reshape(P)
        ix2, iy2 = self._ix ** 2, self._iy ** 2  # exponent = A @ (x², x, y², y, 1), see height_fast
        self._expo = np.stack([-ix2, 2 * self._px * ix2, -iy2, 2 * self._py * iy2,
                               -(self._px ** 2) * ix2 - (self._py ** 2) * iy2], axis=1)

    # -------------------------------------------------------------- heights
    def base_height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """The base model ``M1`` (Eq. 1)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        a, b, c, d, e, f, g = (self.base[k] for k in BASE_KEYS)
        r = np.hypot(x, y)
        return a * np.sin(x) + np.sin(b + y) + c * np.sin(d * r) + e * np.cos(f * r) + g * np.cos(y)  # Eq. (1)

    def _peak_values(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        """Each peak's contribution, shape ``x.shape + (n_peaks,)``."""
        u = (x[..., None] - self._px) * self._ix
        v = (y[..., None] - self._py) * self._iy
        return self._h * np.exp(-(u * u) - (v * v))  # Eq. (2), one term per peak

    def peak_height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """The peak model ``M2`` (Eq. 2)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        if not self.peaks:
            return np.zeros(x.shape)
        return self._peak_values(x, y).sum(axis=-1)  # Eq. (2)

    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Terrain height ``T(x, y)``; ``x`` and ``y`` broadcast to any common shape.

        Parameters
        ----------
        x, y
            Horizontal coordinates (arrays of any broadcastable shapes).

        Returns
        -------
        ndarray
            Heights, shape ``np.broadcast(x, y).shape``.
        """
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        base = self.base_height(x, y)
        if not self.peaks:
            return base
        if x.size * len(self.peaks) > 4_000_000:  # keep the temporary (size x n_peaks) bounded
            flat_x, flat_y = x.ravel(), y.ravel()
            out = np.empty(flat_x.size)
            step = max(1, 4_000_000 // len(self.peaks))
            for i in range(0, flat_x.size, step):
                out[i:i + step] = self.height(flat_x[i:i + step], flat_y[i:i + step])
            return out.reshape(x.shape)
        pv = self._peak_values(x, y)
        if self.combine == "sum":
            return base + pv.sum(axis=-1)  # T = M1 + M2
        return np.maximum(base, pv.max(axis=-1))  # T = max(M1, H_m g_m)

    __call__ = height

    def height_and_gradient(self, x: ArrayLike, y: ArrayLike
                            ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``T``, ``∂T/∂x`` and ``∂T/∂y`` at ``(x, y)`` in one pass (1-D inputs of equal length).

        The base model's derivatives are those of Eq. (1) (``∂r/∂x = x / r``, taken as 0 at
        ``r = 0``); a peak ``H exp(-(u² + v²))`` has ``∂/∂x = -2 u / sx`` times its value.
        With ``combine="max"`` the gradient is that of the largest term.
        """
        x = np.asarray(x, dtype=float).ravel()
        y = np.asarray(y, dtype=float).ravel()
        a, b, c, d, e, f, g = (self.base[k] for k in BASE_KEYS)
        r = np.hypot(x, y)
        radial = c * d * np.cos(d * r) - e * f * np.sin(f * r)
        with np.errstate(invalid="ignore", divide="ignore"):
            rx = np.where(r > 0, x / r, 0.0)
            ry = np.where(r > 0, y / r, 0.0)
        base = a * np.sin(x) + np.sin(b + y) + c * np.sin(d * r) + e * np.cos(f * r) + g * np.cos(y)  # Eq. (1)
        bx = a * np.cos(x) + radial * rx
        by = np.cos(b + y) - g * np.sin(y) + radial * ry
        if not self.peaks:
            return base, bx, by
        u = (x[:, None] - self._px) * self._ix
        v = (y[:, None] - self._py) * self._iy
        pv = self._h * np.exp(-(u * u) - (v * v))  # Eq. (2), one term per peak
        px = -2.0 * u * self._ix * pv
        py = -2.0 * v * self._iy * pv
        if self.combine == "sum":
            return base + pv.sum(axis=1), bx + px.sum(axis=1), by + py.sum(axis=1)
        k = np.argmax(pv, axis=1)
        top = pv[np.arange(x.size), k]
        use_base = base >= top
        rows = np.arange(x.size)
        return (np.where(use_base, base, top), np.where(use_base, bx, px[rows, k]),
                np.where(use_base, by, py[rows, k]))

    def height_fast(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """:meth:`height` computed faster, to about 1e-4 absolute.

        The base model is evaluated in single precision (SIMD sine/cosine), and every
        peak's exponent ``-((x - x_m)/sx)² - ((y - y_m)/sy)²`` as one matrix product of
        the features ``(x², x, y², y, 1)`` with a ``(n_peaks, 5)`` coefficient matrix
        (double precision, so the expansion loses nothing that matters). Used by the
        optimisation cost, where the safety margin of
        :class:`~pcaoa.uav.problem.UAVProblem` dwarfs the error; the certification
        always uses the exact :meth:`height`.
        """
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        shape = x.shape
        xd, yd = x.ravel(), y.ravel()
        f32 = np.float32
        xf, yf = xd.astype(f32), yd.astype(f32)
        a, b, c, d, e, f, g = (f32(self.base[k]) for k in BASE_KEYS)
        r = np.sqrt(xf * xf + yf * yf)
        base = a * np.sin(xf) + np.sin(yf + b) + c * np.sin(d * r) + e * np.cos(f * r) + g * np.cos(yf)  # Eq. (1)
        if not self.peaks:
            return base.astype(float).reshape(shape)
        out = np.empty(xd.size)
        A, h = self._expo, self._h
        step = 4096  # keeps (n_peaks, step) in cache and the product single-threaded in BLAS
        F = np.empty((5, min(step, xd.size)))
        F[4] = 1.0
        for i in range(0, xd.size, step):
            xs, ys = xd[i:i + step], yd[i:i + step]
            Fk = F[:, :xs.size]
            np.multiply(xs, xs, out=Fk[0])
            Fk[1] = xs
            np.multiply(ys, ys, out=Fk[2])
            Fk[3] = ys
            E = A @ Fk  # exponents of Eq. (2), one row per peak
            np.exp(E, out=E)
            if self.combine == "sum":
                out[i:i + step] = base[i:i + step] + h @ E
            else:
                E *= h[:, None]
                out[i:i + step] = np.maximum(base[i:i + step], E.max(axis=0))
        return out.reshape(shape)

    # --------------------------------------------------------------- bounds
    @property
    def slope_bound(self) -> float:
        """A Lipschitz constant of ``T`` w.r.t. horizontal Euclidean distance.

        Derivation (valid on the whole plane, hence on any box):

        * ``a sin x + sin(b + y) + g cos y`` has gradient
          ``(a cos x, cos(b + y) - g sin y)`` whose norm is at most
          ``sqrt(a² + (1 + |g|)²)``.
        * ``c sin(d r)`` has gradient ``c d cos(d r) ∇r`` with ``|∇r| = 1`` (``r`` is
          1-Lipschitz), so its constant is ``|c d|``; likewise ``|e f|`` for ``e cos(f r)``.
        * A peak ``H exp(-(u² + v²))`` with ``u = (x - x_m)/sx``, ``v = (y - y_m)/sy`` has
          gradient norm ``2|H| e^{-ρ²} sqrt(u²/sx² + v²/sy²) <= 2|H| ρ e^{-ρ²} / min(sx, sy)``
          (``ρ² = u² + v²``), and ``ρ e^{-ρ²}`` peaks at ``ρ = 1/√2``, giving
          ``√2 e^{-1/2} |H| / min(sx, sy)``.

        The Lipschitz constant of a sum is at most the sum of the constants
        (``combine="sum"``); that of a pointwise maximum is at most the largest of
        them (``combine="max"``).
        """
        a, c, d, e, f, g = (self.base[k] for k in ("a", "c", "d", "e", "f", "g"))
        base_l = math.hypot(a, 1.0 + abs(g)) + abs(c * d) + abs(e * f)
        peak_l = [p.lipschitz for p in self.peaks]
        if self.combine == "sum":
            return float(base_l + sum(peak_l))
        return float(max([base_l, *peak_l]))

    def max_height(self) -> float:
        """An upper bound of ``T`` over the plane."""
        a, c, e, g = (abs(self.base[k]) for k in ("a", "c", "e", "g"))
        base_max = a + 1.0 + c + e + g
        pos = [max(p.height, 0.0) for p in self.peaks]
        if self.combine == "sum":
            return float(base_max + sum(pos))
        return float(max([base_max, *pos]))

    # ------------------------------------------------------------------ io
    def to_dict(self) -> dict[str, Any]:
        """The scenario-file ``"terrain"`` object (SPEC §9.2)."""
        return {
            "kind": "analytic",
            "combine": self.combine,
            "base": dict(self.base),
            "peaks": [p.to_dict() for p in self.peaks],
        }

    def __repr__(self) -> str:
        return f"AnalyticTerrain(peaks={len(self.peaks)}, combine={self.combine!r})"
