"""Compiled values of packed quintic Bezier curves (the Millard2012 curves), started from a guess table.

A curve's value at x needs the Bezier parameter u with x(u) = x (OpenSim's
``SegmentedQuinticBezierToolkit::calcU``): Newton on the quintic x(u), stopped at
``|x(u) - x| <= 100 eps``. OpenSim starts it from a spline fit of u(x); from a
linear guess it takes four to six steps, and the curves are most of the muscle
callbacks' cost (tens of evaluations per muscle per step). A packed curve may
carry a table (:func:`guess_table`, built with the same search): per segment, u and du/dx at
:data:`GUESS_NODES` nodes evenly spaced in x, whose cubic Hermite interpolant
starts Newton within 1e-8 to 1e-5 of the root (x(u) is nearly flat inside some
segments of the force-velocity curve), so one or two steps end it.
Either way the iteration stops at the same tolerance, so the values agree to
about 1e-14.
"""

from __future__ import annotations

import numba
import numpy as np

from upexdyn_mj.runtime.registry import CACHE  # numba caches the compiled code, stamped by every runtime source

__all__ = ["HEADER", "GUESS_NODES", "guess_table", "curve_value_derivative"]

HEADER = 8
"""length of a packed curve's header: ``[n_segments, x0, x1, y0, y1, dydx0, dydx1, guess nodes]``"""
GUESS_NODES = 64
"""nodes per segment of the guess table"""
_UTOL = float(np.finfo(float).eps) * 100.0  # OpenSim's UTOL (tolerance on x(u) - x)
_MAXITER = 200  # bisection-safeguarded, so convergence is guaranteed well before this


def guess_table(packed: np.ndarray, nodes: int = GUESS_NODES) -> np.ndarray:
    """The guess table of a packed curve without one (header and control points): per segment, u at
    ``nodes`` x evenly spaced from the segment's first to its last control point, then du/dx there;
    shape (n_segments * 2 * nodes,)."""
    table = np.zeros(int(packed[0]) * 2 * nodes)
    _fill_table(np.ascontiguousarray(packed, dtype=np.float64), table, nodes)
    return table


@numba.njit(cache=CACHE)
def _bezier5(u: float, p: np.ndarray, o: int) -> tuple[float, float]:
    """x(u) and dx/du of the quintic Bezier whose 6 control points are p[o:o+6]."""
    v = 1.0 - u
    u2, v2 = u * u, v * v
    val = (
        v2 * v2 * v * p[o]
        + 5.0 * u * v2 * v2 * p[o + 1]
        + 10.0 * u2 * v2 * v * p[o + 2]
        + 10.0 * u2 * u * v2 * p[o + 3]
        + 5.0 * u2 * u2 * v * p[o + 4]
        + u2 * u2 * u * p[o + 5]
    )
    der = 5.0 * (
        v2 * v2 * (p[o + 1] - p[o])
        + 4.0 * u * v2 * v * (p[o + 2] - p[o + 1])
        + 6.0 * u2 * v2 * (p[o + 3] - p[o + 2])
        + 4.0 * u2 * u * v * (p[o + 4] - p[o + 3])
        + u2 * u2 * (p[o + 5] - p[o + 4])
    )
    return val, der


@numba.njit(cache=CACHE)
def _fill_table(ctrl: np.ndarray, table: np.ndarray, nodes: int) -> None:
    for k in range(int(ctrl[0])):
        ox = HEADER + 12 * k
        xs, xe = ctrl[ox], ctrl[ox + 5]
        for j in range(nodes):
            x = xs + (xe - xs) * j / (nodes - 1)
            u, dxu = _solve_u(ctrl, ox, x, j / (nodes - 1))
            table[2 * nodes * k + j] = u
            table[2 * nodes * k + nodes + j] = 1.0 / dxu if dxu > 0.0 else 0.0  # a vertical end: no slope


@numba.njit(cache=CACHE)
def _guess(ctrl: np.ndarray, n: int, k: int, x: float) -> float:
    """The starting u for x in segment k: the table's cubic Hermite interpolant, else linear."""
    ox = HEADER + 12 * k
    xs, xe = ctrl[ox], ctrl[ox + 5]
    nodes = int(ctrl[7])
    if nodes < 2:
        return (x - xs) / (xe - xs)
    t = (x - xs) / (xe - xs) * (nodes - 1)
    j = min(max(int(t), 0), nodes - 2)
    s = t - j
    base = HEADER + 12 * n + 2 * nodes * k + j
    h = (xe - xs) / (nodes - 1)
    s2 = s * s
    s3 = s2 * s
    return (
        (2.0 * s3 - 3.0 * s2 + 1.0) * ctrl[base]
        + (s3 - 2.0 * s2 + s) * h * ctrl[base + nodes]
        + (3.0 * s2 - 2.0 * s3) * ctrl[base + 1]
        + (s3 - s2) * h * ctrl[base + nodes + 1]
    )


@numba.njit(cache=CACHE)
def _solve_u(ctrl: np.ndarray, ox: int, x: float, u: float) -> tuple[float, float]:
    """(u, dx/du at u) with ``|x(u) - x| <= 100 eps`` on the segment at ``ox``, from ``u``: OpenSim's calcU,
    Newton safeguarded by bisection."""
    u = min(max(u, 0.0), 1.0)
    lo, hi = 0.0, 1.0
    for _ in range(_MAXITER):
        xu, dxu = _bezier5(u, ctrl, ox)
        f = xu - x
        if abs(f) <= _UTOL:
            return u, dxu
        if f < 0.0:
            lo = u
        else:
            hi = u
        un = u - f / dxu if dxu != 0.0 else -1.0
        if not (lo < un < hi):
            un = 0.5 * (lo + hi)
        u = un
    return u, _bezier5(u, ctrl, ox)[1]


@numba.njit(cache=CACHE)
def curve_value_derivative(ctrl: np.ndarray, x: float) -> tuple[float, float]:
    """(value, dvalue/dx) of a packed curve (:meth:`~upexdyn_mj.runtime.millard_curves.QuinticCurve.packed`)
    at x.

    Pure numba: no Python objects, no allocation. Outside [x0, x1] the curve is
    the line through the end point with the end slope, as in OpenSim.
    """
    x0, x1 = ctrl[1], ctrl[2]
    if x < x0:
        return ctrl[3] + ctrl[5] * (x - x0), ctrl[5]
    if x > x1:
        return ctrl[4] + ctrl[6] * (x - x1), ctrl[6]
    n = int(ctrl[0])
    k = n - 1
    for i in range(n):  # calcIndex: first segment with x_start <= x < x_end
        if x < ctrl[HEADER + 12 * i + 5]:
            k = i
            break
    ox = HEADER + 12 * k
    oy = ox + 6
    u = _guess(ctrl, n, k, x)
    if u != u:  # NaN: a degenerate table entry
        u = (x - ctrl[ox]) / (ctrl[ox + 5] - ctrl[ox])
    u, dxu = _solve_u(ctrl, ox, x, u)
    yu, dyu = _bezier5(u, ctrl, oy)
    return yu, dyu / dxu
