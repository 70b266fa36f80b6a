"""``WrapEllipsoid::calcTangentPoint`` of OpenSim 4.6, compiled: damped Gauss-Newton with its 4x4 inverse.

A transcription with OpenSim's order of floating-point operations (see
:mod:`upexdyn_mj.runtime.wraps.ellipsoid_math`). The one part that is not OpenSim's own code is the 4x4
inverse: SimTK's ``Mat44::invert`` calls LAPACK ``dgetrf``/``dgetri`` (OpenBLAS in the opensim wheel);
:func:`invert4` is the reference-LAPACK algorithm (right-looking LU with partial pivoting, reciprocal
scaling, ``dtrti2`` and the unblocked ``dgetri``), whose sums may differ from OpenBLAS' in the last bits.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE
from upexdyn_mj.runtime.wraps.ellipsoid_math import ELLIPSOID_TINY, normalize_or_zero

__all__ = ["invert4", "calc_tangent_point"]


@njit(cache=CACHE, error_model="numpy")
def invert4(m, out):
    """Inverse of the 4x4 matrix m (float64[4, 4], not modified) into out (float64[4, 4]).

    LAPACK's ``dgetrf`` (as ``dgetf2``) and ``dgetri`` (unblocked, as for n < 64). Returns False when a
    pivot is exactly zero: SimTK then throws ("Matrix is singular"), which aborts OpenSim's path
    computation; the caller fills NaN instead.
    """
    return _invert4(m, out, np.empty(4), np.empty(4))


@njit(cache=CACHE, error_model="numpy")
def _invert4(m, out, ipiv, work):
    """:func:`invert4` with its pivots and work row given (float64[4] each): calcTangentPoint inverts in its
    inner loop, where an allocation per inverse cost as much as the inverse."""
    lu = out
    for i in range(4):
        for j in range(4):
            lu[i, j] = m[i, j]
    ok = True
    for j in range(4):
        # idamax: the first row with the largest |a| (NaN never counts as larger)
        jp = j
        amax = abs(lu[j, j])
        for i in range(j + 1, 4):
            if abs(lu[i, j]) > amax:
                amax = abs(lu[i, j])
                jp = i
        ipiv[j] = jp
        if lu[jp, j] != 0.0:
            if jp != j:
                for k in range(4):
                    tmp = lu[j, k]
                    lu[j, k] = lu[jp, k]
                    lu[jp, k] = tmp
            if abs(lu[j, j]) >= 2.2250738585072014e-308:  # dlamch('S'): scale by the reciprocal
                rec = 1.0 / lu[j, j]
                for i in range(j + 1, 4):
                    lu[i, j] *= rec
            else:
                for i in range(j + 1, 4):
                    lu[i, j] /= lu[j, j]
        else:
            ok = False
        for k in range(j + 1, 4):  # dger: A22 -= x * y'
            temp = -lu[j, k]
            for i in range(j + 1, 4):
                lu[i, k] += lu[i, j] * temp
    if not ok:
        return False
    # dtrti2: inverse of the upper triangle U in place
    for j in range(4):
        lu[j, j] = 1.0 / lu[j, j]
        ajj = -lu[j, j]
        # dtrmv (upper, no transpose, non-unit) on x = A[0:j, j] with the inverted leading block
        for jj in range(j):
            if lu[jj, j] != 0.0:
                temp = lu[jj, j]
                for i in range(jj):
                    lu[i, j] += temp * lu[i, jj]
                lu[jj, j] *= lu[jj, jj]
        for i in range(j):
            lu[i, j] *= ajj
    # dgetri: solve inv(A) * L = inv(U), column by column from the right
    for j in range(3, -1, -1):
        for i in range(j + 1, 4):
            work[i] = lu[i, j]
            lu[i, j] = 0.0
        for jj in range(j + 1, 4):  # dgemv: A[:, j] -= A[:, j+1:] @ work[j+1:]
            temp = -work[jj]
            if temp != 0.0:
                for i in range(4):
                    lu[i, j] += temp * lu[i, jj]
    for j in range(2, -1, -1):  # undo the row interchanges as column swaps
        jp = int(ipiv[j])
        if jp != j:
            for i in range(4):
                tmp = lu[i, j]
                lu[i, j] = lu[i, jp]
                lu[i, jp] = tmp
    return True


@njit(cache=CACHE, error_model="numpy")
def _residuals(r1, d1, p1, m, a, vs, vs4, nr1, ee):
    """The four residuals of calcTangentPoint at (r1, d1) into ee; nr1 is the surface normal. Returns ssq."""
    for i in range(3):
        nr1[i] = 2.0 * (r1[i] - m[i]) / (a[i] * a[i])
    ee[0] = (vs[0] * r1[0] + vs[1] * r1[1] + vs[2] * r1[2]) + vs4
    ee[1] = -1.0
    for i in range(3):
        q = (r1[i] - m[i]) / a[i]
        ee[1] += q * q
    ee[2] = (nr1[0] * r1[0] + nr1[1] * r1[1] + nr1[2] * r1[2]) + d1
    ee[3] = (nr1[0] * p1[0] + nr1[1] * p1[1] + nr1[2] * p1[2]) + d1
    return ee[0] * ee[0] + ee[1] * ee[1] + ee[2] * ee[2] + ee[3] * ee[3]


@njit(cache=CACHE, error_model="numpy")
def calc_tangent_point(p1e, r1, p1, m, a, vs, vs4):
    """``calcTangentPoint``: move r1 (float64[3], in place) to the tangent point from p1 in the plane (vs, vs4).

    p1e: float, (p1/a)^2 summed minus 1 (p1 on the surface when |p1e| < 1e-4: r1 = p1); p1, m, a, vs:
    float64[3] (normalized). OpenSim's iteration limits (50 outer, 1000 inner), its damping (alpha 0.01,
    times 4 per rejected step, divided by 8 after), its step scale (1/16, and 1 - pcos^100 when p1 looks
    at the centre) and its doubling line search are kept, including that the inner loop adds each trial
    step on top of the last. Returns False when SimTK would have thrown on a singular matrix.
    """
    if abs(p1e) < 0.0001:
        for i in range(3):
            r1[i] = p1[i]
        return True
    work = np.empty((5, 4, 4))  # one allocation for every buffer (each costs as much as a residual)
    dedth, dedth2, ddinv2 = work[0], work[1], work[2]
    nr1, ee, v, vt = work[3, 0], work[3, 1], work[3, 2], work[3, 3]
    diag, ipiv, lapack_work = work[4, 0], work[4, 1], work[4, 2]
    for i in range(4):
        vt[i] = 0.0
    for i in range(3):
        nr1[i] = 2.0 * (r1[i] - m[i]) / (a[i] * a[i])
    d1 = -(nr1[0] * r1[0] + nr1[1] * r1[1] + nr1[2] * r1[2])
    ssqo = _residuals(r1, d1, p1, m, a, vs, vs4, nr1, ee)
    ssq = ssqo
    alpha = 0.01
    nit = 0
    while ssq > ELLIPSOID_TINY and nit < 50:
        nit += 1
        for i in range(3):
            a2 = a[i] * a[i]
            dedth[i, 0] = vs[i]
            dedth[i, 1] = 2.0 * (r1[i] - m[i]) / a2
            dedth[i, 2] = 2.0 * (2.0 * r1[i] - m[i]) / a2
            dedth[i, 3] = 2.0 * p1[i] / a2
        dedth[3, 0] = 0.0
        dedth[3, 1] = 0.0
        dedth[3, 2] = 1.0
        dedth[3, 3] = 1.0
        p1r1 = normalize_or_zero(p1[0] - r1[0], p1[1] - r1[1], p1[2] - r1[2])
        p1m = normalize_or_zero(p1[0] - m[0], p1[1] - m[1], p1[2] - m[2])
        pcos = p1r1[0] * p1m[0] + p1r1[1] * p1m[1] + p1r1[2] * p1m[2]
        # damp the step when p1 -> r1 points at the centre (C's pow, hence the float exponent)
        dd = 1.0 - pcos**100.0 if pcos > 0.1 else 1.0
        for i in range(4):
            v[i] = 0.0
            for j in range(4):
                v[i] -= dedth[i, j] * ee[j]
        for i in range(4):
            for j in range(4):
                s = 0.0
                for k in range(4):
                    s += dedth[i, k] * dedth[j, k]
                dedth2[i, j] = s
        for i in range(4):
            diag[i] = dedth2[i, i]

        nit2 = 0
        while ssq >= ssqo and nit2 < 1000:
            for i in range(4):
                dedth2[i, i] = diag[i] * (1.0 + alpha)
            if not _invert4(dedth2, ddinv2, ipiv, lapack_work):
                for i in range(3):
                    r1[i] = np.nan
                return False
            for i in range(4):
                s = 0.0
                for j in range(4):
                    s += dd * ddinv2[i, j] * v[j] / 16.0
                vt[i] = s
            for i in range(3):
                r1[i] += vt[i]
            d1 += vt[3]
            ssqo = ssq
            ssq = _residuals(r1, d1, p1, m, a, vs, vs4, nr1, ee)
            alpha *= 4.0
            nit2 += 1
        alpha /= 8.0

        fakt = 0.5
        nit2 = 0
        while ssq <= ssqo and nit2 < 1000:
            fakt *= 2.0
            for i in range(3):
                r1[i] += vt[i] * fakt
            d1 += vt[3] * fakt
            ssqo = ssq
            ssq = _residuals(r1, d1, p1, m, a, vs, vs4, nr1, ee)
            nit2 += 1
        for i in range(3):
            r1[i] -= vt[i] * fakt
        d1 -= vt[3] * fakt
        ssq = _residuals(r1, d1, p1, m, a, vs, vs4, nr1, ee)
        ssqo = ssq
    return True
