"""The compiled restraint callback (``mjcb_passive``): OpenSim's CoordinateLimitForce in numba.

Each MjData it serves is registered (:mod:`upexdyn_mj.runtime.registry`) with its
``qpos``, ``qvel``, ``qfrc_passive`` and a table of restraints
(:data:`RESTRAINT_COLUMNS` per row, :func:`restraint_table`, both from
:mod:`upexdyn_mj.runtime.restraint_rows`), read from the model's own ``restraint:``
and ``coordinate:`` numerics (:mod:`converters.mjcf.schema`).

Everything here, the callback included, is cached by numba (:data:`~upexdyn_mj.runtime.registry.CACHE`):
the callback reads the registry's address from a process symbol, not from a Python global.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import carray, cfunc, njit, types

from upexdyn_mj.runtime.registry import CACHE, Registration, Registry, address_of, find, pointer, row
from upexdyn_mj.runtime.restraint_rows import RESTRAINT_COLUMNS, restraint_table

__all__ = ["register", "passive_callback", "limit_force", "restraint_table", "RESTRAINT_COLUMNS"]

# Columns of a registry row after the mjData address.
_QPOS, _QVEL, _QFRC_PASSIVE, _RESTRAINTS, _NRESTRAINT, _NQ, _NV = range(1, 8)
_REGISTRY = Registry(8, "restraints")
_TABLE_ADDRESS, _COLUMNS = _REGISTRY.compiled_address, _REGISTRY.columns  # compiled code calls _TABLE_ADDRESS()


@njit(cache=CACHE, fastmath=False)
def _step(x: float, x0: float, x1: float, y0: float, y1: float) -> float:
    """Simbody's Function::Step: quintic smooth step from (x0, y0) to (x1, y1)."""
    t = (x - x0) / (x1 - x0)
    if t <= 0.0:
        return y0
    if t >= 1.0:
        return y1
    return y0 + (y1 - y0) * t * t * t * (10.0 + t * (6.0 * t - 15.0))


@njit(cache=CACHE, fastmath=False)
def limit_force(
    q: float, qdot: float, q_up: float, q_low: float, k_up: float, k_low: float, damping: float, transition: float
) -> float:
    """CoordinateLimitForce::calcLimitForce of OpenSim 4.6, all in SI units [N m or N]."""
    stiff_up = _step(q, q_up, q_up + transition, 0.0, k_up)
    stiff_low = _step(q, q_low - transition, q_low, k_low, 0.0)
    f_up = -stiff_up * (q - q_up)
    f_low = stiff_low * (q_low - q)
    f_damp = -damping * (stiff_up / k_up + stiff_low / k_low) * qdot
    return f_up + f_low + f_damp


@njit(cache=CACHE)
def _apply_restraints(qpos, qvel, qfrc, params, n):  # type: ignore[no-untyped-def]
    for i in range(n):
        qposadr = int(params[i, 0])
        dofadr = int(params[i, 1])
        slope = params[i, 2]
        q = (qpos[qposadr] - params[i, 3]) / slope
        qdot = qvel[dofadr] / slope
        force = limit_force(q, qdot, params[i, 4], params[i, 5], params[i, 6], params[i, 7], params[i, 8], params[i, 9])
        # A generalized force on the coordinate is force/slope on the joint (equal virtual power).
        qfrc[dofadr] += force / slope


@cfunc(types.void(types.voidptr, types.voidptr), cache=CACHE)
def _passive(m, d):  # type: ignore[no-untyped-def]
    table = _TABLE_ADDRESS()
    slot = find(table, _COLUMNS, address_of(d))
    if slot < 0:
        return
    r = row(table, _COLUMNS, slot)
    nq, nv, n = r[_NQ], r[_NV], r[_NRESTRAINT]
    if n == 0:
        return
    qpos = carray(pointer(r[_QPOS]), (nq,), np.float64)
    qvel = carray(pointer(r[_QVEL]), (nv,), np.float64)
    qfrc = carray(pointer(r[_QFRC_PASSIVE]), (nv,), np.float64)
    params = carray(pointer(r[_RESTRAINTS]), (n, RESTRAINT_COLUMNS), np.float64)
    _apply_restraints(qpos, qvel, qfrc, params, n)


def passive_callback():  # type: ignore[no-untyped-def]
    """The compiled passive-force callback as a ctypes function, for ``mujoco.set_mjcb_passive``."""
    return _passive.ctypes


def register(model: mujoco.MjModel, data: mujoco.MjData, restraints: np.ndarray) -> Registration:
    """Let the passive callback act on ``data`` with ``restraints`` (n, RESTRAINT_COLUMNS)."""
    restraints = np.ascontiguousarray(restraints, dtype=np.float64).reshape(-1, RESTRAINT_COLUMNS)
    values = (
        data.qpos.ctypes.data,
        data.qvel.ctypes.data,
        data.qfrc_passive.ctypes.data,
        restraints.ctypes.data,
        len(restraints),
        model.nq,
        model.nv,
    )
    return _REGISTRY.register(data, values, keep=restraints)
