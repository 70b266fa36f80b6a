"""Compiled MuJoCo callbacks without a C build: numba ``cfunc`` plus a registry.

MuJoCo's callbacks are global C function pointers that receive ``(mjModel*,
mjData*)``. A numba ``cfunc`` cannot read struct fields by name, so each
``MjData`` that runs with our forces is *registered*: a row of a global table
holds its address and the addresses of the arrays the callback needs. The
arrays of an MjData never move during its lifetime, so the row stays valid
until :func:`unregister`. The callback finds its row by the ``mjData*`` it is
given, which keeps several MjData (and models) usable at once.
"""

from __future__ import annotations

import threading

import mujoco
import numpy as np
from numba import carray, cfunc, njit, types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["Registration", "register", "unregister", "passive_callback", "SLOTS"]

SLOTS = 256
# Columns of a registry row.
_D, _QPOS, _QVEL, _QFRC_PASSIVE, _RESTRAINTS, _NRESTRAINT, _NQ, _NV = range(8)
_REGISTRY = np.zeros((SLOTS, 8), dtype=np.int64)
_REGISTRY_ADDRESS = _REGISTRY.ctypes.data
_LOCK = threading.Lock()
RESTRAINT_COLUMNS = 10  # qposadr, dofadr, slope, offset, q_up, q_low, k_up, k_low, damping, transition


@intrinsic
def _pointer(typingctx, address):  # type: ignore[no-untyped-def]
    """Reinterpret an int64 address as ``void*`` inside compiled code."""
    sig = types.voidptr(types.int64)

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return sig, codegen


@njit(cache=True, fastmath=False)
def _step(x: float, x0: float, x1: float, y0: float, y1: float) -> float:
    """Simbody's Function::Step: quintic smooth step from (x0, y0) to (x1, y1)."""
    t = (x - x0) / (x1 - x0)
    if t <= 0.0:
        return y0
    if t >= 1.0:
        return y1
    return y0 + (y1 - y0) * t * t * t * (10.0 + t * (6.0 * t - 15.0))


@njit(cache=True, fastmath=False)
def limit_force(q: float, qdot: float, q_up: float, q_low: float, k_up: float, k_low: float,
                damping: float, transition: float) -> float:
    """CoordinateLimitForce::calcLimitForce of OpenSim 4.6, all in SI units [N m or N]."""
    stiff_up = _step(q, q_up, q_up + transition, 0.0, k_up)
    stiff_low = _step(q, q_low - transition, q_low, k_low, 0.0)
    f_up = -stiff_up * (q - q_up)
    f_low = stiff_low * (q_low - q)
    f_damp = -damping * (stiff_up / k_up + stiff_low / k_low) * qdot
    return f_up + f_low + f_damp


@njit(cache=True)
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


@intrinsic
def _address_of(typingctx, pointer):  # type: ignore[no-untyped-def]
    sig = types.int64(types.voidptr)

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        return builder.ptrtoint(args[0], cgutils.intp_t)

    return sig, codegen


@cfunc(types.void(types.voidptr, types.voidptr))
def _passive(m, d):  # type: ignore[no-untyped-def]
    registry = carray(_pointer(_REGISTRY_ADDRESS), (SLOTS, 8), np.int64)
    address = _address_of(d)
    for slot in range(SLOTS):
        row = registry[slot]
        if row[_D] != address or row[_NRESTRAINT] == 0:
            continue
        nq, nv, n = row[_NQ], row[_NV], row[_NRESTRAINT]
        qpos = carray(_pointer(row[_QPOS]), (nq,), np.float64)
        qvel = carray(_pointer(row[_QVEL]), (nv,), np.float64)
        qfrc = carray(_pointer(row[_QFRC_PASSIVE]), (nv,), np.float64)
        params = carray(_pointer(row[_RESTRAINTS]), (n, RESTRAINT_COLUMNS), np.float64)
        _apply_restraints(qpos, qvel, qfrc, params, n)
        return


def passive_callback():  # type: ignore[no-untyped-def]
    """The compiled passive-force callback as a ctypes function, for ``mujoco.set_mjcb_passive``."""
    return _passive.ctypes


class Registration:
    """Keeps the arrays of one registered MjData alive; call :meth:`close` when done."""

    def __init__(self, slot: int, data: mujoco.MjData, restraints: np.ndarray) -> None:
        self.slot = slot
        self.data = data
        self.restraints = restraints

    def close(self) -> None:
        unregister(self)

    def __enter__(self) -> Registration:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def register(model: mujoco.MjModel, data: mujoco.MjData, restraints: np.ndarray) -> Registration:
    """Let the passive callback act on ``data`` with ``restraints`` (n, RESTRAINT_COLUMNS)."""
    restraints = np.ascontiguousarray(restraints, dtype=np.float64).reshape(-1, RESTRAINT_COLUMNS)
    with _LOCK:
        free = np.nonzero(_REGISTRY[:, _D] == 0)[0]
        if len(free) == 0:
            raise RuntimeError(f"more than {SLOTS} MjData registered at once; close some Registrations")
        slot = int(free[0])
        _REGISTRY[slot] = (
            data._address, data.qpos.ctypes.data, data.qvel.ctypes.data, data.qfrc_passive.ctypes.data,
            restraints.ctypes.data, len(restraints), model.nq, model.nv,
        )
    return Registration(slot, data, restraints)


def unregister(registration: Registration) -> None:
    with _LOCK:
        _REGISTRY[registration.slot] = 0
