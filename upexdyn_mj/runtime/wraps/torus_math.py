"""The pieces of OpenSim 4.6's ``WrapTorus::wrapLine``, compiled: MINPACK for one unknown and the closest
point on the torus's centre circle (``WrapTorus::findClosestPoint``).

Every function repeats OpenSim's floating-point operations in the same order, so that the two agree to
rounding, not merely to a tolerance. Vectors are 3-tuples of float64 (metres where they are positions);
the vector arithmetic and ``WrapMath`` helpers are :mod:`upexdyn_mj.runtime.wraps.wrap_math`'s.
"""

from __future__ import annotations

import math

from numba import njit

from upexdyn_mj.runtime.registry import CACHE
from upexdyn_mj.runtime.wraps.wrap_math import dsign

__all__ = ["lmdif_circle", "find_closest_point"]

_MACHEP = 1.2e-16
"""``Lmdif.cpp``'s machine precision (not the true one: OpenSim's constant)"""
_DWARF = 1.0e-38
_RDWARF, _RGIANT = 3.834e-20, 1.304e19
"""``enorm``'s thresholds"""


@njit(cache=CACHE, error_model="numpy")
def _enorm1(x):
    """MINPACK ``enorm`` of one number, branch for branch (it is |x|, NaN for NaN)."""
    xabs = abs(x)
    if _RDWARF < xabs < _RGIANT:
        return math.sqrt(xabs * xabs)
    if xabs > _RDWARF:
        return xabs * math.sqrt(1.0 + (0.0 / xabs) / xabs)
    if xabs > 0.0:
        return xabs * math.sqrt(1.0)
    if xabs != 0.0:  # NaN: s3 = NaN/0
        return 0.0 * math.nan
    return 0.0


@njit(cache=CACHE, error_model="numpy")
def _circle_resid(a, b, radius_m, u):
    """``WrapTorus::calcCircleResids`` with cb->p1 = a, cb->p2 = b: d/du of the squared distance
    from a + u n (n = unit a->b) to the circle of ``radius_m`` in the z = 0 plane."""
    mag = math.sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]))
    nx = (b[0] - a[0]) / mag
    ny = (b[1] - a[1]) / mag
    nz = (b[2] - a[2]) / mag
    c2 = 2.0 * (a[0] * nx + a[1] * ny + a[2] * nz)
    c3 = a[0] * nx + a[1] * ny
    c4 = nx * nx + ny * ny
    c5 = a[0] * a[0] + a[1] * a[1]
    return c2 + 2.0 * u - 2.0 * radius_m * (2.0 * c4 * u + 2.0 * c3) / math.sqrt(u * u * c4 + 2.0 * c3 * u + c5)


@njit(cache=CACHE, error_model="numpy")
def _lmpar1(r, diag, qtb, delta, par):
    """MINPACK ``lmpar`` for n = 1 (OpenSim's Lmdif.cpp): (par, x, sdiag)."""
    # Gauss-Newton direction (a zero r is "rank deficient": direction 0)
    wa1 = qtb
    nsing = 1
    if r == 0.0:
        nsing = 0
        wa1 = 0.0
    if nsing >= 1:
        wa1 = wa1 / r
    x = wa1
    sdiag = math.nan  # lmpar leaves sdiag untouched when it accepts Gauss-Newton
    it = 0
    wa2 = diag * x
    dxnorm = _enorm1(wa2)
    fp = dxnorm - delta
    if fp <= 0.1 * delta:
        return 0.0, x, sdiag
    parl = 0.0
    if nsing >= 1:
        wa1 = diag * (wa2 / dxnorm)
        wa1 = (wa1 - 0.0) / r
        temp = _enorm1(wa1)
        parl = ((fp / delta) / temp) / temp
    sum_ = 0.0 + r * qtb
    wa1 = sum_ / diag
    gnorm = _enorm1(wa1)
    paru = gnorm / delta
    if paru == 0.0:
        paru = _DWARF / (delta if delta <= 0.1 else 0.1)
    par = par if par >= parl else parl
    par = par if par <= paru else paru
    if par == 0.0:
        par = gnorm / dxnorm
    while True:
        it += 1
        if par == 0.0:
            par = _DWARF if _DWARF >= 0.001 * paru else 0.001 * paru
        d1 = math.sqrt(par) * diag
        # qrsolv for n = 1: one Givens rotation eliminates sqrt(par)*diag
        wa = qtb
        r_kk = r
        if d1 != 0.0:
            sd = d1
            qtbpj = 0.0
            if abs(r_kk) < abs(sd):
                cotan = r_kk / sd
                sin_ = 0.5 / math.sqrt(0.25 + 0.25 * cotan * cotan)
                cos_ = sin_ * cotan
            else:
                tan_ = sd / r_kk
                cos_ = 0.5 / math.sqrt(0.25 + 0.25 * tan_ * tan_)
                sin_ = cos_ * tan_
            r_kk = cos_ * r_kk + sin_ * sd
            temp = cos_ * wa + sin_ * qtbpj
            wa = temp
        sdiag = r_kk
        if sdiag == 0.0:
            wa = 0.0
        else:
            wa = (wa - 0.0) / sdiag
        x = wa
        wa2 = diag * x
        dxnorm = _enorm1(wa2)
        temp = fp
        fp = dxnorm - delta
        if abs(fp) <= 0.1 * delta or (parl == 0.0 and fp <= temp and temp < 0.0) or it == 10:
            return par, x, sdiag
        wa1 = diag * (wa2 / dxnorm)
        wa1 = wa1 / sdiag
        temp = _enorm1(wa1)
        parc = ((fp / delta) / temp) / temp
        if fp > 0.0:
            parl = parl if parl >= par else par
        if fp < 0.0:
            paru = paru if paru <= par else par
        par = parl if parl >= par + parc else par + parc


@njit(cache=CACHE, error_model="numpy")
def lmdif_circle(a, b, radius_m):
    """``lmdif_C`` (OpenSim's MINPACK with its changes) on ``calcCircleResids``, one unknown u from 0.

    findClosestPoint's settings: ftol = xtol = 1e-4, gtol = 0, maxfev = 500, mode 1, factor 0.2;
    OpenSim's changes kept: the Jacobian is a forward difference with a fixed step 1e-5, its
    evaluations are not counted in nfev, and the first step bound is ``factor`` when
    |factor * |diag x|| <= 1e-4 (always, since u starts at 0). Returns u [m along a->b].
    """
    ftol, xtol, gtol, maxfev, factor = 1e-4, 1e-4, 0.0, 500, 0.2
    x = 0.0
    fvec = _circle_resid(a, b, radius_m, x)
    nfev = 1
    fnorm = _enorm1(fvec)
    par = 0.0
    it = 1
    diag = 1.0
    delta = 0.0
    xnorm = 0.0
    while True:  # outer loop: Jacobian, QR, scaling
        h = 1e-5
        jac = (_circle_resid(a, b, radius_m, x + h) - fvec) / h
        # qrfac for m = n = 1 with pivoting: R = -jac (rdiag), Householder column 2 (or 0 when jac is 0)
        acnorm = _enorm1(jac)
        ajnorm = _enorm1(jac)
        fjac = jac
        if ajnorm != 0.0:
            if fjac < 0.0:
                ajnorm = -ajnorm
            fjac = fjac / ajnorm
            fjac = fjac + 1.0
        rdiag = -ajnorm
        wa2 = acnorm
        if it == 1:
            diag = wa2
            if wa2 == 0.0:
                diag = 1.0
            xnorm = _enorm1(diag * x)
            delta = factor * xnorm
            if abs(delta) <= 1e-4:
                delta = factor
        # (q transpose) * fvec
        wa4 = fvec
        temp3 = fjac
        if temp3 != 0.0:
            sum_ = 0.0 + fjac * wa4
            temp = -sum_ / temp3
            wa4 = wa4 + fjac * temp
        fjac = rdiag
        qtf = wa4
        gnorm = 0.0
        if fnorm != 0.0:
            if wa2 != 0.0:
                sum_ = 0.0 + fjac * (qtf / fnorm)
                g = abs(sum_ / wa2)
                gnorm = gnorm if gnorm >= g else g
        if gnorm <= gtol:
            return x
        diag = diag if diag >= wa2 else wa2
        while True:  # inner loop: steps until one is accepted
            par, p, _sdiag = _lmpar1(fjac, diag, qtf, delta, par)
            p = -p
            x_new = x + p
            pnorm = _enorm1(diag * p)
            if it == 1:
                delta = delta if delta <= pnorm else pnorm
            fvec_new = _circle_resid(a, b, radius_m, x_new)
            nfev += 1
            fnorm1 = _enorm1(fvec_new)
            actred = -1.0
            if 0.1 * fnorm1 < fnorm:
                temp = fnorm1 / fnorm
                actred = 1.0 - temp * temp
            wa3 = 0.0 + fjac * p
            temp1 = _enorm1(wa3) / fnorm
            temp2 = (math.sqrt(par) * pnorm) / fnorm
            prered = temp1 * temp1 + (temp2 * temp2) / 0.5
            dirder = -(temp1 * temp1 + temp2 * temp2)
            ratio = 0.0
            if prered != 0.0:
                ratio = actred / prered
            if ratio <= 0.25:
                if actred >= 0.0:
                    temp = 0.5
                else:
                    temp = 0.5 * dirder / (dirder + 0.5 * actred)
                if 0.1 * fnorm1 >= fnorm or temp < 0.1:
                    temp = 0.1
                bound = pnorm / 0.1
                delta = temp * (delta if delta <= bound else bound)
                par = par / temp
            elif par == 0.0 or ratio >= 0.75:
                delta = pnorm / 0.5
                par = 0.5 * par
            if ratio >= 1e-4:
                x = x_new
                xnorm = _enorm1(diag * x)
                fvec = fvec_new
                fnorm = fnorm1
                it += 1
            small = abs(actred) <= ftol and prered <= ftol and 0.5 * ratio <= 1.0
            if small or delta <= xtol * xnorm:
                return x
            if nfev >= maxfev:
                return x
            if abs(actred) <= _MACHEP and prered <= _MACHEP and 0.5 * ratio <= 1.0:
                return x
            if delta <= _MACHEP * xnorm or gnorm <= _MACHEP:
                return x
            if not ratio < 1e-4:  # a NaN ratio leaves the inner loop too, as in C
                break


@njit(cache=CACHE, error_model="numpy")
def find_closest_point(radius_m, p1, p2, wrap_sign, wrap_axis):
    """``WrapTorus::findClosestPoint``: (found, closest point on the circle of ``radius_m`` in z = 0).

    Two MINPACK passes, from p1 towards p2 and from p2 towards p1; the nearer result wins, or with a
    quadrant the one on its side (none on it: not found). ``found`` False is OpenSim's return 0.
    """
    mag = math.sqrt(
        (p2[0] - p1[0]) * (p2[0] - p1[0]) + (p2[1] - p1[1]) * (p2[1] - p1[1]) + (p2[2] - p1[2]) * (p2[2] - p1[2])
    )
    u = lmdif_circle(p1, p2, radius_m)
    a1 = (p1[0] + u * ((p2[0] - p1[0]) / mag), p1[1] + u * ((p2[1] - p1[1]) / mag), p1[2] + u * ((p2[2] - p1[2]) / mag))
    distance1 = math.sqrt(
        a1[0] * a1[0]
        + a1[1] * a1[1]
        + a1[2] * a1[2]
        + radius_m * radius_m
        - 2.0 * radius_m * math.sqrt(a1[0] * a1[0] + a1[1] * a1[1])
    )
    u = lmdif_circle(p2, p1, radius_m)
    a2 = (p2[0] + u * ((p1[0] - p2[0]) / mag), p2[1] + u * ((p1[1] - p2[1]) / mag), p2[2] + u * ((p1[2] - p2[2]) / mag))
    distance2 = math.sqrt(
        a2[0] * a2[0]
        + a2[1] * a2[1]
        + a2[2] * a2[2]
        + radius_m * radius_m
        - 2.0 * radius_m * math.sqrt(a2[0] * a2[0] + a2[1] * a2[1])
    )
    if wrap_sign != 0:
        on1 = dsign(a1[wrap_axis]) == wrap_sign
        on2 = dsign(a2[wrap_axis]) == wrap_sign
        if on1 and on2:
            better = 0 if distance1 < distance2 else 1
        elif on1:
            better = 0
        elif on2:
            better = 1
        else:
            return False, (0.0, 0.0, 0.0)
    else:
        better = 0 if distance1 < distance2 else 1
    a = a1 if better == 0 else a2
    m = math.sqrt(a[0] * a[0] + a[1] * a[1])
    return True, (a[0] * radius_m / m, a[1] * radius_m / m, 0.0)
