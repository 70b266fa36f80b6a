"""Scalar functions of one coordinate, evaluated exactly as OpenSim 4.6 does.

OpenSim uses these for transform axes (a rotation angle as a function of a
coordinate) and for coordinate couplers (a dependent coordinate as a function
of an independent one). Each class evaluates values and first derivatives on
numpy arrays; units are those of the model (rad or m in, rad or m out).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "Function",
    "Constant",
    "Linear",
    "CubicSpline",
    "PiecewiseLinear",
    "Multiplier",
    "Polynomial",
    "Step",
    "QuinticSpline",
    "linear_coefficients",
]

_TINY = 1e-7  # OpenSim's TINY_NUMBER (SimmMacros.h) guarding against coincident knots


class Function(Protocol):
    """What every function offers."""

    def value(self, x: ArrayLike) -> NDArray[np.float64]: ...

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]: ...


@dataclass(frozen=True)
class Constant:
    """``f(x) = c``."""

    c: float

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        return np.full(np.shape(x), self.c, dtype=float)

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        return np.zeros(np.shape(x))


@dataclass(frozen=True)
class Linear:
    """``f(x) = slope * x + intercept`` (OpenSim LinearFunction)."""

    slope: float
    intercept: float = 0.0

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        return self.slope * np.asarray(x, dtype=float) + self.intercept

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        return np.full(np.shape(x), self.slope, dtype=float)


@dataclass(frozen=True)
class Polynomial:
    """OpenSim PolynomialFunction: coefficients from the highest degree down."""

    coefficients: tuple[float, ...]

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        return np.polyval(self.coefficients, np.asarray(x, dtype=float))

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        return np.polyval(np.polyder(self.coefficients), np.asarray(x, dtype=float))


@dataclass(frozen=True)
class Multiplier:
    """OpenSim MultiplierFunction: ``scale * inner(x)``."""

    inner: Function
    scale: float

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        return self.scale * self.inner.value(x)

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        return self.scale * self.inner.derivative(x)


@dataclass(frozen=True)
class PiecewiseLinear:
    """OpenSim PiecewiseLinearFunction; beyond the knots it continues the end slopes."""

    x: tuple[float, ...]
    y: tuple[float, ...]

    def _slopes(self) -> NDArray[np.float64]:
        xs, ys = np.asarray(self.x), np.asarray(self.y)
        return np.diff(ys) / np.maximum(np.diff(xs), _TINY)

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        xs, ys = np.asarray(self.x), np.asarray(self.y)
        xq = np.asarray(x, dtype=float)
        k = np.clip(np.searchsorted(xs, xq, side="right") - 1, 0, len(xs) - 2)
        return ys[k] + (xq - xs[k]) * self._slopes()[k]

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        xs = np.asarray(self.x)
        xq = np.asarray(x, dtype=float)
        k = np.clip(np.searchsorted(xs, xq, side="right") - 1, 0, len(xs) - 2)
        return self._slopes()[k]


@dataclass(frozen=True)
class CubicSpline:
    """OpenSim SimmSpline and NaturalCubicSpline (the same SIMM algorithm).

    Despite its name, OpenSim's NaturalCubicSpline uses SIMM's end conditions:
    third derivatives at the ends from divided differences (zero curvature
    only for three points). Outside the knots the spline continues linearly
    with its end slopes. Two knots give a straight line.
    """

    x: tuple[float, ...]
    y: tuple[float, ...]
    kind: str = "SimmSpline"
    _coefficients: tuple[NDArray[np.float64], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.x) != len(self.y) or len(self.x) < 2:
            raise ValueError(
                f"{self.kind} needs at least 2 knots and as many x as y, got {len(self.x)} x and {len(self.y)} y"
            )
        object.__setattr__(self, "_coefficients", _simm_coefficients(self.x, self.y))

    def _piece(self, xq: NDArray[np.float64]) -> NDArray[np.intp]:
        xs = np.asarray(self.x)
        return np.clip(np.searchsorted(xs, xq, side="left") - 1, 0, len(xs) - 2)

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        xs, ys = np.asarray(self.x), np.asarray(self.y)
        b, c, d = self._coefficients
        xq = np.asarray(x, dtype=float)
        k = self._piece(xq)
        dx = xq - xs[k]
        inside = ys[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))
        below = ys[0] + (xq - xs[0]) * b[0]
        above = ys[-1] + (xq - xs[-1]) * b[-1]
        return np.where(xq < xs[0], below, np.where(xq > xs[-1], above, inside))

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        xs = np.asarray(self.x)
        b, c, d = self._coefficients
        xq = np.asarray(x, dtype=float)
        k = self._piece(xq)
        dx = xq - xs[k]
        inside = b[k] + dx * (2.0 * c[k] + 3.0 * dx * d[k])
        return np.where(xq < xs[0], b[0], np.where(xq > xs[-1], b[-1], inside))


@dataclass(frozen=True)
class Step:
    """SIMM's step function: the ``y`` of the last knot at or below ``x``; ``y[0]`` below the first knot.

    Its derivative is zero everywhere (the jumps are not differentiated).
    """

    x: tuple[float, ...]
    y: tuple[float, ...]

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        xs, ys = np.asarray(self.x, dtype=float), np.asarray(self.y, dtype=float)
        k = np.clip(np.searchsorted(xs, np.asarray(x, dtype=float), side="right") - 1, 0, len(xs) - 1)
        return ys[k]

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        return np.zeros(np.shape(x))


@dataclass(frozen=True)
class QuinticSpline:
    """A natural quintic interpolating spline: SIMM's GCV spline (half-order 3) with no smoothing.

    Inside the knots it is the degree-5 interpolant whose 3rd and 4th
    derivatives vanish at both ends (the natural end conditions of half-order
    3); outside, it continues as the quadratic of its end value, slope and
    curvature, as a natural spline of half-order 3 does. SIMM files give a
    cutoff of 0 (interpolation), the only case this class covers.
    """

    x: tuple[float, ...]
    y: tuple[float, ...]
    _spline: object = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from scipy.interpolate import make_interp_spline

        if len(self.x) != len(self.y) or len(self.x) < 6:
            raise ValueError(
                f"a quintic GCV spline needs at least 6 knots and as many x as y, got {len(self.x)} x "
                f"and {len(self.y)} y"
            )
        if any(b <= a for a, b in zip(self.x, self.x[1:], strict=False)):
            raise ValueError("the knots of a quintic GCV spline must increase strictly")
        natural = [(3, 0.0), (4, 0.0)]
        object.__setattr__(self, "_spline", make_interp_spline(self.x, self.y, k=5, bc_type=(natural, natural)))

    def _taylor(self, xq: NDArray[np.float64], order: int) -> NDArray[np.float64]:
        spline = self._spline
        inside = spline(np.clip(xq, self.x[0], self.x[-1]), order)  # type: ignore[operator]
        out: NDArray[np.float64] = np.array(inside, dtype=np.float64)
        for end, outside in ((self.x[0], xq < self.x[0]), (self.x[-1], xq > self.x[-1])):
            if not np.any(outside):
                continue
            d = xq[outside] - end
            v, s, c = (float(spline(end, k)) for k in range(3))  # type: ignore[operator]
            out[outside] = (v + s * d + 0.5 * c * d * d, s + c * d, np.full_like(d, c))[order]
        return out

    def value(self, x: ArrayLike) -> NDArray[np.float64]:
        return self._taylor(np.asarray(x, dtype=float), 0)

    def derivative(self, x: ArrayLike) -> NDArray[np.float64]:
        return self._taylor(np.asarray(x, dtype=float), 1)


def _simm_coefficients(x_knots: tuple[float, ...], y_knots: tuple[float, ...]) -> tuple[NDArray[np.float64], ...]:
    """Per-knot cubic coefficients ``b, c, d`` of SIMM's spline (OpenSim SimmSpline)."""
    x = np.asarray(x_knots, dtype=float)
    y = np.asarray(y_knots, dtype=float)
    n = len(x)
    b, c, d = np.zeros(n), np.zeros(n), np.zeros(n)
    if n == 2:
        slope = (y[1] - y[0]) / max(_TINY, x[1] - x[0])
        return np.full(2, slope), c, d
    # Tridiagonal system: b holds the diagonal, d the off-diagonal, c the right-hand side.
    d[0] = max(_TINY, x[1] - x[0])
    c[1] = (y[1] - y[0]) / d[0]
    for i in range(1, n - 1):
        d[i] = max(_TINY, x[i + 1] - x[i])
        b[i] = 2.0 * (d[i - 1] + d[i])
        c[i + 1] = (y[i + 1] - y[i]) / d[i]
        c[i] = c[i + 1] - c[i]
    b[0], b[-1] = -d[0], -d[n - 2]
    c[0] = c[-1] = 0.0
    if n > 3:
        d31 = max(_TINY, x[3] - x[1])
        d20 = max(_TINY, x[2] - x[0])
        d1 = max(_TINY, x[-1] - x[-3])
        d2 = max(_TINY, x[-2] - x[-4])
        d30 = max(_TINY, x[3] - x[0])
        d3 = max(_TINY, x[-1] - x[-4])
        c0 = c[2] / d31 - c[1] / d20
        cn = c[-2] / d1 - c[-3] / d2
        c[0] = c0 * d[0] * d[0] / d30
        c[-1] = -cn * d[n - 2] * d[n - 2] / d3
    for i in range(1, n):
        t = d[i - 1] / b[i - 1]
        b[i] -= t * d[i - 1]
        c[i] -= t * c[i - 1]
    c[-1] /= b[-1]
    for i in range(n - 2, -1, -1):
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i]
    b[-1] = (y[-1] - y[-2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[-1])
    for i in range(n - 1):
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i])
        d[i] = (c[i + 1] - c[i]) / d[i]
        c[i] *= 3.0
    c[-1] *= 3.0
    d[-1] = d[n - 2]
    return b, c, d


def linear_coefficients(function: Function, lo: float, hi: float, *, rtol: float = 1e-12) -> tuple[float, float] | None:
    """``(slope, intercept)`` if ``function`` is affine on ``[lo, hi]``, else None.

    Decided numerically, so a spline through collinear knots counts as affine.
    """
    if isinstance(function, Linear):
        return function.slope, function.intercept
    if isinstance(function, Constant):
        return 0.0, function.c
    xs = np.linspace(lo, hi, 201)
    ys = function.value(xs)
    slope, intercept = np.polyfit(xs, ys, 1)
    scale = max(1.0, float(np.max(np.abs(ys))))
    if np.max(np.abs(slope * xs + intercept - ys)) <= rtol * scale * 10:
        return float(slope), float(intercept)
    return None
