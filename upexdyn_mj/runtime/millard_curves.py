"""The four Millard2012EquilibriumMuscle curves as C2-continuous quintic Bezier splines.

A reimplementation (not a copy) of OpenSim 4.x:

* ``SmoothSegmentedFunctionFactory::createFiberActiveForceLengthCurve``,
  ``createFiberForceVelocityCurve``, ``createFiberForceLengthCurve``,
  ``createTendonForceLengthCurve`` (control-point construction);
* ``SegmentedQuinticBezierToolkit::calcQuinticBezierCornerControlPoints``
  (one "corner" segment between two points with given slopes), ``calcIndex``,
  ``calcU`` (Newton on the Bezier parameter u), ``calcQuinticBezierCurveDerivDYDX``;
* ``SmoothSegmentedFunction::calcValue/calcDerivative`` (linear extrapolation
  with the end slopes outside ``[x0, x1]``);
* the property defaults of ``ActiveForceLengthCurve``, ``ForceVelocityCurve``,
  ``FiberForceLengthCurve`` and ``TendonForceLengthCurve`` including how the
  latter two compute their optional properties (``ensureCurveUpToDate``).

Units: every curve is dimensionless. Active and passive force-length curves take
the normalised fiber length (fiber length / optimal fiber length); the force-velocity
curve takes the normalised fiber velocity (velocity / max contraction velocity, in
[-1, 1] on the curve, negative = shortening); the tendon curve takes the normalised
tendon length (tendon length / tendon slack length). Values are normalised forces
(force / max isometric force); derivatives are per unit of the normalised argument.

The u-solve differs from OpenSim only in its initial guess (OpenSim uses a cubic
spline fit of u(x); here a bisection-safeguarded Newton iteration from a linear
guess, or in the compiled evaluator from a table, :mod:`upexdyn_mj.runtime.quintic`);
all stop at ``|x(u) - x| <= 100 * eps``, so results agree to ~1e-13.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from upexdyn_mj.errors import ModelError
from upexdyn_mj.runtime.quintic import HEADER, curve_value_derivative, guess_table

__all__ = [
    "QuinticCurve",
    "HEADER",
    "curve_value_derivative",
    "corner_control_points",
    "active_force_length",
    "force_velocity",
    "fiber_force_length",
    "tendon_force_length",
]

_UTOL = float(np.finfo(float).eps) * 100.0  # OpenSim's UTOL (tolerance on x(u) - x)
_MAXITER = 200  # bisection-safeguarded, so convergence is guaranteed well before this
_ROOT_EPS = float(np.sqrt(np.finfo(float).eps))


def _scale_curviness(curviness: float) -> float:
    """``SmoothSegmentedFunctionFactory::scaleCurviness``: map [0, 1] to [0.1, 0.9]."""
    return 0.1 + 0.8 * curviness


def corner_control_points(
    x0: float, y0: float, dydx0: float, x1: float, y1: float, dydx1: float, curviness: float
) -> np.ndarray:
    """Six (x, y) control points of a C-shaped corner from (x0, y0) to (x1, y1), shape (6, 2).

    As ``SegmentedQuinticBezierToolkit::calcQuinticBezierCornerControlPoints``: the two
    tangent lines meet at (xC, yC); the inner control points sit a fraction
    ``curviness`` (already scaled, in [0, 1]) of the way from each end to that corner.
    """
    if not 0.0 <= curviness <= 1.0:
        raise ModelError("curviness must be in [0, 1]")
    if abs(dydx0 - dydx1) > _ROOT_EPS:
        xc = (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
    else:
        xc = 0.5 * (x1 + x0)
    yc = (xc - x1) * dydx1 + y1
    a = (xc - x0) ** 2 + (yc - y0) ** 2
    b = (xc - x1) ** 2 + (yc - y1) ** 2
    c = (x1 - x0) ** 2 + (y1 - y0) ** 2
    if not (c > a and c > b):
        raise ModelError("the two tangent lines do not form a C-shaped corner")
    xm0, ym0 = x0 + curviness * (xc - x0), y0 + curviness * (yc - y0)
    xm1, ym1 = x1 + curviness * (xc - x1), y1 + curviness * (yc - y1)
    return np.array([[x0, y0], [xm0, ym0], [xm0, ym0], [xm1, ym1], [xm1, ym1], [x1, y1]], dtype=float)


@dataclass(frozen=True, eq=False)
class QuinticCurve:
    """A SmoothSegmentedFunction: quintic Bezier segments on [x0, x1], linear outside.

    Attributes:
        points: control points, shape (n_segments, 6, 2); ``[..., 0]`` is x, ``[..., 1]`` is y.
        x0, x1: domain of the Bezier part (units of the curve argument).
        y0, y1: values at x0 and x1 used by the linear extrapolation.
        dydx0, dydx1: slopes used left of x0 and right of x1.
        integral_left_to_right: OpenSim's ``intx0x1`` flag (direction of the integral;
            kept for a later integral, unused by the evaluators).
        name: a label.
    """

    points: np.ndarray
    x0: float
    x1: float
    y0: float
    y1: float
    dydx0: float
    dydx1: float
    integral_left_to_right: bool = True
    name: str = ""

    def __post_init__(self) -> None:
        pts = np.array(self.points, dtype=float)
        if pts.ndim != 3 or pts.shape[1:] != (6, 2):
            raise ModelError(f"points must have shape (n, 6, 2), got {pts.shape}")
        pts.setflags(write=False)
        object.__setattr__(self, "points", pts)

    @property
    def n_segments(self) -> int:
        """Number of quintic Bezier segments."""
        return int(self.points.shape[0])

    def packed(self, guess_nodes: int = 0) -> np.ndarray:
        """Flat float64 array for :func:`curve_value_derivative`, shape (8 + 12 * n_segments,),
        plus ``2 * guess_nodes`` per segment with a guess table (:func:`~upexdyn_mj.runtime.quintic.guess_table`).

        Layout: ``[n_segments, x0, x1, y0, y1, dydx0, dydx1, guess_nodes]`` then, for each
        segment k, its 6 x control points followed by its 6 y control points, i.e.
        ``packed[8 + 12k : 8 + 12k + 6]`` = x, ``packed[8 + 12k + 6 : 8 + 12k + 12]`` = y; then the table.
        """
        head = [self.n_segments, self.x0, self.x1, self.y0, self.y1, self.dydx0, self.dydx1, float(guess_nodes)]
        body = np.transpose(self.points, (0, 2, 1)).reshape(-1)  # (n, 2, 6): x-row then y-row
        packed = np.concatenate([np.asarray(head, dtype=np.float64), body]).astype(np.float64)
        return np.concatenate([packed, guess_table(packed, guess_nodes)]) if guess_nodes else packed

    def _solve(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and Bezier parameter u for points inside [x0, x1] (``calcIndex``, ``calcU``)."""
        px = self.points[:, :, 0]
        # First segment with px[k,0] <= x < px[k,5]; x == the last end point -> last segment.
        idx = np.clip(np.searchsorted(px[:, 5], x, side="right"), 0, self.n_segments - 1)
        cx = px[idx]  # (m, 6)
        lo, hi = np.zeros_like(x), np.ones_like(x)
        u = np.clip((x - cx[:, 0]) / (cx[:, 5] - cx[:, 0]), 0.0, 1.0)
        for _ in range(_MAXITER):
            f = _bezier_np(u, cx, 0) - x
            active = np.abs(f) > _UTOL
            if not active.any():
                break
            lo = np.where(active & (f < 0), u, lo)
            hi = np.where(active & (f > 0), u, hi)
            df = _bezier_np(u, cx, 1)
            with np.errstate(divide="ignore", invalid="ignore"):
                un = u - f / df
            bad = ~np.isfinite(un) | (un <= lo) | (un >= hi)
            un = np.where(bad, 0.5 * (lo + hi), un)
            u = np.where(active, un, u)
        return idx, u

    def derivative(self, x: np.ndarray | float, order: int = 1) -> np.ndarray | float:
        """d^order y / dx^order at x (order 0, 1 or 2), vectorised over x."""
        if order not in (0, 1, 2):
            raise ModelError("order must be 0, 1 or 2")
        xa = np.asarray(x, dtype=float)
        flat = xa.reshape(-1)
        out = np.empty_like(flat)
        left, right = flat < self.x0, flat > self.x1
        inside = ~(left | right)
        if order == 0:
            out[left] = self.y0 + self.dydx0 * (flat[left] - self.x0)
            out[right] = self.y1 + self.dydx1 * (flat[right] - self.x1)
        else:
            out[left] = self.dydx0 if order == 1 else 0.0
            out[right] = self.dydx1 if order == 1 else 0.0
        if inside.any():
            idx, u = self._solve(flat[inside])
            cx, cy = self.points[idx, :, 0], self.points[idx, :, 1]
            if order == 0:
                out[inside] = _bezier_np(u, cy, 0)
            else:
                dx, dy = _bezier_np(u, cx, 1), _bezier_np(u, cy, 1)
                if order == 1:
                    out[inside] = dy / dx
                else:
                    ddx, ddy = _bezier_np(u, cx, 2), _bezier_np(u, cy, 2)
                    out[inside] = (ddy * dx - dy * ddx) / dx**3
        res = out.reshape(xa.shape)
        return float(res) if res.ndim == 0 else res

    def value(self, x: np.ndarray | float) -> np.ndarray | float:
        """Curve value at x, vectorised over x."""
        return self.derivative(x, 0)


def _bezier_np(u: np.ndarray, p: np.ndarray, order: int) -> np.ndarray:
    """d^order/du^order of quintic Bezier curves with control points p (m, 6) at u (m,)."""
    if order == 0:
        coef = p
    elif order == 1:
        coef = 5.0 * np.diff(p, axis=1)
    else:
        coef = 20.0 * np.diff(p, n=2, axis=1)
    n = coef.shape[1] - 1
    v = 1.0 - u
    out = np.zeros_like(u)
    binom = {5: [1.0, 5.0, 10.0, 10.0, 5.0, 1.0], 4: [1.0, 4.0, 6.0, 4.0, 1.0], 3: [1.0, 3.0, 3.0, 1.0]}[n]
    for i in range(n + 1):
        out = out + binom[i] * u**i * v ** (n - i) * coef[:, i]
    return out


def _curve(
    segments: list[np.ndarray], x0: float, x1: float, y0: float, y1: float, dydx0: float, dydx1: float, name: str
) -> QuinticCurve:
    return QuinticCurve(
        np.stack(segments), float(x0), float(x1), float(y0), float(y1), float(dydx0), float(dydx1), True, name
    )


def active_force_length(
    min_norm_active_fiber_length: float = 0.47 - 0.0259,
    transition_norm_fiber_length: float = 0.73,
    max_norm_active_fiber_length: float = 1.8123,
    shallow_ascending_slope: float = 0.8616,
    minimum_value: float = 0.1,
) -> QuinticCurve:
    """ActiveForceLengthCurve: normalised active force vs normalised fiber length.

    ``createFiberActiveForceLengthCurve(x0=min, x1=transition, x2=1, x3=max,
    ylow=minimum_value, dydx=shallow_ascending_slope, curviness=1)``; 5 segments.
    """
    x0, x1, x2, x3 = min_norm_active_fiber_length, transition_norm_fiber_length, 1.0, max_norm_active_fiber_length
    ylow, dydx = minimum_value, shallow_ascending_slope
    if not (x0 >= 0 and x1 > x0 + _ROOT_EPS and x2 > x1 + _ROOT_EPS and x3 > x2 + _ROOT_EPS):
        raise ModelError("need 0 <= min < transition < 1 < max")
    if ylow < 0 or not 0 <= dydx < (1 - ylow) / (x2 - x1):
        raise ModelError("minimum_value or shallow_ascending_slope out of range")
    c = _scale_curviness(1.0)
    x_delta = 0.05 * x2
    xs = x2 - x_delta
    y1 = 1 - dydx * (xs - x1)
    dydx01 = 1.25 * y1 / (x1 - x0)
    x01, y01 = x0 + 0.5 * (x1 - x0), 0.5 * y1
    x1s, y1s = x1 + 0.5 * (xs - x1), y1 + 0.5 * (1 - y1)
    x23 = (x2 + x_delta) + 0.5 * (x3 - (x2 + x_delta))
    y23 = 0.5
    dydx23 = -1.0 / ((x3 - x_delta) - (x2 + x_delta))
    segs = [
        corner_control_points(x0, ylow, 0.0, x01, y01, dydx01, c),
        corner_control_points(x01, y01, dydx01, x1s, y1s, dydx, c),
        corner_control_points(x1s, y1s, dydx, x2, 1.0, 0.0, c),
        corner_control_points(x2, 1.0, 0.0, x23, y23, dydx23, c),
        corner_control_points(x23, y23, dydx23, x3, ylow, 0.0, c),
    ]
    return _curve(segs, x0, x3, ylow, ylow, 0.0, 0.0, "active_force_length")


def force_velocity(
    concentric_slope_at_vmax: float = 0.0,
    concentric_slope_near_vmax: float = 0.25,
    isometric_slope: float = 5.0,
    eccentric_slope_at_vmax: float = 0.0,
    eccentric_slope_near_vmax: float = 0.15,
    max_eccentric_velocity_force_multiplier: float = 1.4,
    concentric_curviness: float = 0.6,
    eccentric_curviness: float = 0.9,
) -> QuinticCurve:
    """ForceVelocityCurve: force multiplier vs normalised fiber velocity (domain [-1, 1]); 4 segments."""
    fmax_e, dc, dnc, diso = (
        max_eccentric_velocity_force_multiplier,
        concentric_slope_at_vmax,
        concentric_slope_near_vmax,
        isometric_slope,
    )
    de, dne = eccentric_slope_at_vmax, eccentric_slope_near_vmax
    if not (
        fmax_e > 1
        and 0 <= dc < 1
        and dc < dnc <= 1
        and diso > 1
        and 0 <= de < fmax_e - 1
        and de <= dne < fmax_e - 1
        and 0 <= concentric_curviness <= 1
        and 0 <= eccentric_curviness <= 1
    ):
        raise ModelError("force-velocity parameters out of range")
    cc, ce = _scale_curviness(concentric_curviness), _scale_curviness(eccentric_curviness)
    x_near_c = -0.9
    y_near_c = 0.5 * dnc * (x_near_c + 1.0) + 0.5 * dc * (x_near_c + 1.0)
    x_near_e = 0.9
    y_near_e = fmax_e + 0.5 * dne * (x_near_e - 1.0) + 0.5 * de * (x_near_e - 1.0)
    segs = [
        corner_control_points(-1.0, 0.0, dc, x_near_c, y_near_c, dnc, cc),
        corner_control_points(x_near_c, y_near_c, dnc, 0.0, 1.0, diso, cc),
        corner_control_points(0.0, 1.0, diso, x_near_e, y_near_e, dne, ce),
        corner_control_points(x_near_e, y_near_e, dne, 1.0, fmax_e, de, ce),
    ]
    return _curve(segs, -1.0, 1.0, 0.0, fmax_e, dc, de, "force_velocity")


def fiber_force_length(
    strain_at_zero_force: float = 0.0,
    strain_at_one_norm_force: float = 0.7,
    stiffness_at_low_force: float | None = None,
    stiffness_at_one_norm_force: float | None = None,
    curviness: float | None = None,
) -> QuinticCurve:
    """FiberForceLengthCurve: normalised passive fiber force vs normalised fiber length; 2 segments.

    The three optional parameters must be all given or all None; if None they are, as in
    ``FiberForceLengthCurve::ensureCurveUpToDate``: kIso = 2 / (e1 - e0), kLow = 0.2,
    curviness = 0.75.
    """
    e0, e1 = strain_at_zero_force, strain_at_one_norm_force
    opt = (stiffness_at_low_force, stiffness_at_one_norm_force, curviness)
    if all(v is None for v in opt):
        k_low, k_iso, curv = 0.2, 2.0 / (e1 - e0), 0.75
    elif any(v is None for v in opt):
        raise ModelError("stiffness_at_low_force, stiffness_at_one_norm_force, curviness: all or none")
    else:
        k_low, k_iso, curv = (float(v) for v in opt)  # type: ignore[arg-type]
    if not (e1 > e0 and k_iso > 1 / (e1 - e0) and 0 < k_low < 1 / (e1 - e0) and 0 <= curv <= 1):
        raise ModelError("fiber force-length parameters out of range")
    c = _scale_curviness(curv)
    x_zero, x_iso = 1 + e0, 1 + e1
    delta = min(0.1 * (1.0 / k_iso), 0.1 * (x_iso - x_zero))
    x_low = x_zero + delta
    x_foot = x_zero + 0.5 * (x_low - x_zero)
    y_low = k_low * (x_low - x_foot)
    segs = [
        corner_control_points(x_zero, 0.0, 0.0, x_low, y_low, k_low, c),
        corner_control_points(x_low, y_low, k_low, x_iso, 1.0, k_iso, c),
    ]
    return _curve(segs, x_zero, x_iso, 0.0, 1.0, 0.0, k_iso, "fiber_force_length")


def tendon_force_length(
    strain_at_one_norm_force: float = 0.049,
    stiffness_at_one_norm_force: float | None = None,
    norm_force_at_toe_end: float | None = None,
    curviness: float | None = None,
) -> QuinticCurve:
    """TendonForceLengthCurve: normalised tendon force vs normalised tendon length; 2 segments.

    The Bezier part ends at the toe end (x_toe, f_toe); beyond it the curve is linear with
    slope kIso (it passes through (1 + e_iso, 1)). Optional parameters all given or all None;
    if None, as ``TendonForceLengthCurve::ensureCurveUpToDate``: kIso = 1.375 / e_iso,
    f_toe = 2/3, curviness = 0.5.
    """
    e_iso = strain_at_one_norm_force
    opt = (stiffness_at_one_norm_force, norm_force_at_toe_end, curviness)
    if all(v is None for v in opt):
        k_iso, f_toe, curv = 1.375 / e_iso, 2.0 / 3.0, 0.5
    elif any(v is None for v in opt):
        raise ModelError("stiffness_at_one_norm_force, norm_force_at_toe_end, curviness: all or none")
    else:
        k_iso, f_toe, curv = (float(v) for v in opt)  # type: ignore[arg-type]
    if not (e_iso > 0 and 0 < f_toe < 1 and k_iso > 1 / e_iso and 0 <= curv <= 1):
        raise ModelError("tendon force-length parameters out of range")
    c = _scale_curviness(curv)
    x_iso = 1.0 + e_iso
    x_toe = (f_toe - 1) / k_iso + x_iso
    x_foot = 1.0 + (x_toe - 1.0) / 10.0
    y_toe_mid = 0.5 * f_toe
    x_toe_mid = (y_toe_mid - 1.0) / k_iso + x_iso
    dydx_toe_mid = y_toe_mid / (x_toe_mid - x_foot)
    x_toe_ctrl = x_foot + 0.5 * (x_toe_mid - x_foot)
    y_toe_ctrl = dydx_toe_mid * (x_toe_ctrl - x_foot)
    segs = [
        corner_control_points(1.0, 0.0, 0.0, x_toe_ctrl, y_toe_ctrl, dydx_toe_mid, c),
        corner_control_points(x_toe_ctrl, y_toe_ctrl, dydx_toe_mid, x_toe, f_toe, k_iso, c),
    ]
    return _curve(segs, 1.0, x_toe, 0.0, f_toe, 0.0, k_iso, "tendon_force_length")
