"""Compiled muscle actuators: ``mjcb_act_dyn``, ``mjcb_act_gain`` and ``mjcb_act_bias`` in numba.

The MJCF describes each muscle (:mod:`converters.mjcf.actuators`); this module
turns those ``<custom>`` numerics into a table, registers an ``MjData`` with it
(the registry pattern of :mod:`upexdyn_mj.callbacks`: a cfunc cannot read
struct fields, so the arrays it needs are found by the ``mjData*`` it gets),
and computes, per actuator of kind Schutte1993:

- ``act_dot`` = (d activation/dt, d fibre length/dt) of
  :func:`upexdyn_mj.schutte1993.derivatives`, written directly (actdim 2);
- gain 0 and bias = minus the tendon force [N], so the actuator pulls its
  tendon with OpenSim's tendon force.

Activation and fibre length live in ``act`` (``act[actadr]``, ``act[actadr+1]``).
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

import mujoco
import numpy as np
from numba import carray, cfunc, njit, types

from converters.mjcf.actuators import KINDS, SCHUTTE_CURVES
from upexdyn_mj.callbacks import _address_of, _pointer
from upexdyn_mj.schutte1993 import derivatives, isometric

__all__ = ["MuscleTable", "muscle_table", "register", "installed", "equilibrate", "COLUMNS"]

SLOTS = 256
COLUMNS = 13  # kind, actadr, 8 parameters, offsets of the tendon, active and passive curves
_D, _ACT, _ACT_DOT, _CTRL, _LENGTH, _VELOCITY, _TABLE, _NU, _CURVES, _NCURVES, _NA = range(11)
_REGISTRY = np.zeros((SLOTS, 11), dtype=np.int64)
_REGISTRY_ADDRESS = _REGISTRY.ctypes.data
_LOCK = threading.Lock()
_SCHUTTE = KINDS["Schutte1993Muscle_Deprecated"]


class MuscleTable:
    """Per actuator id: a row of :data:`COLUMNS` (kind 0 = not a muscle), and the packed curves."""

    def __init__(self, rows: np.ndarray, curves: np.ndarray) -> None:
        self.rows = np.ascontiguousarray(rows, dtype=np.float64)
        self.curves = np.ascontiguousarray(curves, dtype=np.float64)


def muscle_table(model: mujoco.MjModel) -> MuscleTable:
    """Read the muscles of a converted model from its ``muscle:<name>`` numerics."""
    numerics = {model.numeric(i).name: model.numeric(i).data for i in range(model.nnumeric)}
    rows = np.zeros((model.nu, COLUMNS))
    curves: list[float] = [0.0]  # offset 0 is an empty curve
    for i in range(model.nu):
        name = model.actuator(i).name
        parameters = numerics.get(f"muscle:{name}")
        if parameters is None:
            continue
        rows[i, 0] = parameters[0]
        rows[i, 1] = model.actuator_actadr[i]
        rows[i, 2:10] = parameters[1:9]
        for k, curve in enumerate(SCHUTTE_CURVES):
            rows[i, 10 + k] = len(curves)
            curves.extend(numerics[f"muscle:{name}:{curve}"])
    return MuscleTable(rows, np.array(curves))


@njit(cache=False)
def _curve(curves: np.ndarray, offset: float) -> np.ndarray:
    start = int(offset)
    n = int(curves[start])
    return curves[start:start + 1 + 5 * n] if n > 0 else curves[start:start + 1]


@njit(cache=False)
def _schutte(row: np.ndarray, curves: np.ndarray, length: float, speed: float, excitation: float,
             activation: float, fiber: float) -> tuple[float, float, float, float]:
    return derivatives(row[2:10], _curve(curves, row[10]), _curve(curves, row[11]), _curve(curves, row[12]),
                       length, speed, excitation, activation, fiber)


@njit(cache=False)
def _find(d_address: int) -> int:
    registry = carray(_pointer(_REGISTRY_ADDRESS), (SLOTS, 11), np.int64)
    for slot in range(SLOTS):
        if registry[slot, _D] == d_address:
            return slot
    return -1


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32))
def _act_dyn(m, d, i):  # type: ignore[no-untyped-def]
    slot = _find(_address_of(d))
    if slot < 0:
        return 0.0
    registry = carray(_pointer(_REGISTRY_ADDRESS), (SLOTS, 11), np.int64)
    row_ = registry[slot]
    nu, na = row_[_NU], row_[_NA]
    table = carray(_pointer(row_[_TABLE]), (nu, COLUMNS), np.float64)
    curves = carray(_pointer(row_[_CURVES]), (row_[_NCURVES],), np.float64)
    act = carray(_pointer(row_[_ACT]), (na,), np.float64)
    act_dot = carray(_pointer(row_[_ACT_DOT]), (na,), np.float64)
    row = table[i]
    if int(row[0]) != _SCHUTTE:
        return 0.0
    adr = int(row[1])
    length = carray(_pointer(row_[_LENGTH]), (nu,), np.float64)[i]
    speed = carray(_pointer(row_[_VELOCITY]), (nu,), np.float64)[i]
    excitation = carray(_pointer(row_[_CTRL]), (nu,), np.float64)[i]
    activation_dot, fiber_dot, _, _ = _schutte(row, curves, length, speed, excitation, act[adr], act[adr + 1])
    act_dot[adr] = activation_dot
    act_dot[adr + 1] = fiber_dot
    return 0.0


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32))
def _act_gain(m, d, i):  # type: ignore[no-untyped-def]
    return 0.0


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32))
def _act_bias(m, d, i):  # type: ignore[no-untyped-def]
    slot = _find(_address_of(d))
    if slot < 0:
        return 0.0
    registry = carray(_pointer(_REGISTRY_ADDRESS), (SLOTS, 11), np.int64)
    row_ = registry[slot]
    nu, na = row_[_NU], row_[_NA]
    table = carray(_pointer(row_[_TABLE]), (nu, COLUMNS), np.float64)
    row = table[i]
    if int(row[0]) != _SCHUTTE:
        return 0.0
    curves = carray(_pointer(row_[_CURVES]), (row_[_NCURVES],), np.float64)
    act = carray(_pointer(row_[_ACT]), (na,), np.float64)
    adr = int(row[1])
    length = carray(_pointer(row_[_LENGTH]), (nu,), np.float64)[i]
    speed = carray(_pointer(row_[_VELOCITY]), (nu,), np.float64)[i]
    excitation = carray(_pointer(row_[_CTRL]), (nu,), np.float64)[i]
    _, _, tendon_force, _ = _schutte(row, curves, length, speed, excitation, act[adr], act[adr + 1])
    return -tendon_force


class Registration:
    def __init__(self, slot: int, data: mujoco.MjData, table: MuscleTable) -> None:
        self.slot, self.data, self.table = slot, data, table

    def close(self) -> None:
        with _LOCK:
            _REGISTRY[self.slot] = 0


def register(model: mujoco.MjModel, data: mujoco.MjData, table: MuscleTable | None = None) -> Registration:
    """Let the muscle callbacks act on ``data``; keep the returned Registration until done."""
    table = table or muscle_table(model)
    with _LOCK:
        free = np.nonzero(_REGISTRY[:, _D] == 0)[0]
        if len(free) == 0:
            raise RuntimeError(f"more than {SLOTS} MjData registered for muscles at once")
        slot = int(free[0])
        _REGISTRY[slot] = (data._address, data.act.ctypes.data, data.act_dot.ctypes.data, data.ctrl.ctypes.data,
                           data.actuator_length.ctypes.data, data.actuator_velocity.ctypes.data,
                           table.rows.ctypes.data, model.nu, table.curves.ctypes.data, len(table.curves),
                           model.na)
    return Registration(slot, data, table)


@contextmanager
def installed() -> Iterator[None]:
    """Install the three actuator callbacks for the duration of the block (MuJoCo's are global)."""
    previous = (mujoco.get_mjcb_act_dyn(), mujoco.get_mjcb_act_gain(), mujoco.get_mjcb_act_bias())
    mujoco.set_mjcb_act_dyn(_act_dyn.ctypes)
    mujoco.set_mjcb_act_gain(_act_gain.ctypes)
    mujoco.set_mjcb_act_bias(_act_bias.ctypes)
    try:
        yield
    finally:
        mujoco.set_mjcb_act_dyn(previous[0])
        mujoco.set_mjcb_act_gain(previous[1])
        mujoco.set_mjcb_act_bias(previous[2])


def equilibrate(model: mujoco.MjModel, data: mujoco.MjData, activation: float | np.ndarray,
                table: MuscleTable | None = None) -> None:
    """Set every muscle's activation and its isometric fibre length at the current pose (OpenSim's
    equilibrateMuscles for Schutte1993: computeIsometricForce); needs ``actuator_length`` computed."""
    table = table or muscle_table(model)
    activations = np.broadcast_to(np.asarray(activation, dtype=float), (model.nu,))
    for i in range(model.nu):
        row = table.rows[i]
        if int(row[0]) != _SCHUTTE:
            continue
        adr = int(row[1])
        curves = [_curve(table.curves, row[10 + k]) for k in range(3)]
        fiber, _ = isometric(row[2:10], *curves, float(data.actuator_length[i]), float(activations[i]))
        data.act[adr] = activations[i]
        data.act[adr + 1] = fiber
