"""One entry for every wrap object kind: the ``wrap_line`` the path engine calls (compiled)."""

from __future__ import annotations

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE
from upexdyn_mj.runtime.wraps.common import NO_WRAP
from upexdyn_mj.runtime.wraps.ellipsoid import wrap_ellipsoid
from upexdyn_mj.runtime.wraps.sphere_cylinder import wrap_cylinder, wrap_sphere
from upexdyn_mj.runtime.wraps.torus import wrap_torus

__all__ = ["wrap_line"]


@njit(cache=CACHE, error_model="numpy")
def wrap_line(
    kind: int,
    p1: np.ndarray,
    p2: np.ndarray,
    dims: np.ndarray,
    wrap_axis: int,
    wrap_sign: int,
    method: int,
    single_wrap: bool,
    previous: np.ndarray,
    result: np.ndarray,
) -> int:
    """``WrapObject::wrapLine`` of an object of ``kind`` (the rows of ``tables.WRAP_KINDS``)."""
    if kind == 0:
        return wrap_sphere(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result)
    if kind == 1:
        return wrap_cylinder(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result)
    if kind == 2:
        return wrap_ellipsoid(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result)
    if kind == 3:
        return wrap_torus(p1, p2, dims, wrap_axis, wrap_sign, method, single_wrap, previous, result)
    result[14] = 0.0
    return NO_WRAP
