"""Compiled muscle actuators: ``mjcb_act_dyn``, ``mjcb_act_gain`` and ``mjcb_act_bias`` in numba.

The MJCF describes each muscle (:mod:`converters.mjcf.actuators`); this module
turns those ``<custom>`` numerics into a table, registers an ``MjData`` with it
(the registry pattern of :mod:`upexdyn_mj.callbacks`: a cfunc cannot read
struct fields, so the arrays it needs are found by the ``mjData*`` it gets),
and computes, per muscle actuator (Schutte1993: :mod:`upexdyn_mj.schutte1993`;
Millard2012: :mod:`upexdyn_mj.millard2012`, curves built from the MJCF's
parameters at registration, as OpenSim builds them):

- ``act_dot`` = (d activation/dt, d fibre length/dt), written directly (actdim 2);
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

from converters.mjcf.actuators import KINDS, MILLARD_CURVE_FIELDS, MILLARD_FIELDS, SCHUTTE_CURVES
from converters.muscles import (
    ActiveForceLengthCurve,
    FiberForceLengthCurve,
    ForceVelocityCurve,
    MillardCurves,
    Muscle,
    TendonForceLengthCurve,
)
from upexdyn_mj import millard2012
from upexdyn_mj.callbacks import _address_of, _pointer
from upexdyn_mj.schutte1993 import derivatives, isometric

__all__ = ["MuscleTable", "muscle_table", "register", "installed", "equilibrate", "COLUMNS"]

SLOTS = 256
COLUMNS = 8  # kind, actadr, offsets of the parameters and of up to five curves in the buffer
_D, _ACT, _ACT_DOT, _CTRL, _LENGTH, _VELOCITY, _TABLE, _NU, _BUFFER, _NBUFFER, _NA, _FORCE = range(12)
_COLUMNS_REGISTRY = 12
_REGISTRY = np.zeros((SLOTS, _COLUMNS_REGISTRY), dtype=np.int64)
_REGISTRY_ADDRESS = _REGISTRY.ctypes.data
_LOCK = threading.Lock()
_SCHUTTE = KINDS["Schutte1993Muscle_Deprecated"]
_MILLARD = KINDS["Millard2012EquilibriumMuscle"]


class MuscleTable:
    """Per actuator id a row of :data:`COLUMNS` (kind 0: not a muscle), and one buffer holding every
    array as ``[length, values...]``; ``muscles`` keeps the rebuilt Millard muscles by actuator id."""

    def __init__(self, rows: np.ndarray, buffer: np.ndarray, muscles: dict[int, Muscle]) -> None:
        self.rows = np.ascontiguousarray(rows, dtype=np.float64)
        self.buffer = np.ascontiguousarray(buffer, dtype=np.float64)
        self.muscles = muscles


def _millard_muscle(name: str, data: np.ndarray) -> Muscle:
    fields = dict(zip(MILLARD_FIELDS, data[1:1 + len(MILLARD_FIELDS)], strict=True))
    k = 1 + len(MILLARD_FIELDS)
    curves = {}
    for curve, names in MILLARD_CURVE_FIELDS.items():
        curves[curve] = dict(zip(names, data[k:k + len(names)], strict=True))
        k += len(names)
    flags = ("ignore_tendon_compliance", "ignore_activation_dynamics")
    return Muscle(name=name, kind="Millard2012EquilibriumMuscle", applies_force=True,
                  curves=MillardCurves(ActiveForceLengthCurve(**curves["active_force_length"]),
                                       ForceVelocityCurve(**curves["force_velocity"]),
                                       FiberForceLengthCurve(**curves["fiber_force_length"]),
                                       TendonForceLengthCurve(**curves["tendon_force_length"])),
                  **{f: (bool(v) if f in flags else float(v)) for f, v in fields.items()})


def muscle_table(model: mujoco.MjModel) -> MuscleTable:
    """Read the muscles of a converted model from its ``muscle:<name>`` numerics."""
    numerics = {model.numeric(i).name: np.array(model.numeric(i).data) for i in range(model.nnumeric)}
    rows = np.zeros((model.nu, COLUMNS))
    buffer: list[float] = [0.0]  # offset 0: an empty array
    muscles = {}

    def put(array: np.ndarray) -> int:
        buffer.append(float(len(array)))
        buffer.extend(np.asarray(array, dtype=float))
        return len(buffer) - len(array) - 1

    for i in range(model.nu):
        name = model.actuator(i).name
        data = numerics.get(f"muscle:{name}")
        if data is None:
            continue
        rows[i, 0], rows[i, 1] = data[0], model.actuator_actadr[i]
        if int(data[0]) == _SCHUTTE:
            arrays = [data[1:9]] + [numerics[f"muscle:{name}:{curve}"] for curve in SCHUTTE_CURVES]
        else:
            muscles[i] = _millard_muscle(name, data)
            arrays = list(millard2012.pack_muscle(muscles[i]))
        for k, array in enumerate(arrays):
            rows[i, 2 + k] = put(array)
    return MuscleTable(rows, np.array(buffer), muscles)


@njit(cache=False)
def _array(buffer: np.ndarray, offset: float) -> np.ndarray:
    start = int(offset)
    return buffer[start + 1:start + 1 + int(buffer[start])]


@njit(cache=False, error_model="numpy")
def _muscle(row: np.ndarray, buffer: np.ndarray, length: float, speed: float, excitation: float,
            activation: float, fiber: float) -> tuple[float, float, float]:
    """(d activation/dt, d fibre length/dt, tendon force) of the muscle in ``row``."""
    kind = int(row[0])
    p = _array(buffer, row[2])
    if kind == _SCHUTTE:
        a_dot, l_dot, force, _ = derivatives(p, _array(buffer, row[3]), _array(buffer, row[4]),
                                             _array(buffer, row[5]), length, speed, excitation, activation, fiber)
        return a_dot, l_dot, force
    afl, fv, fv_inv, fpe, tfl = (_array(buffer, row[3]), _array(buffer, row[4]), _array(buffer, row[5]),
                                 _array(buffer, row[6]), _array(buffer, row[7]))
    a_dot = millard2012.activation_derivative(p, excitation, activation)
    if p[millard2012.RIGID] > 0.5:
        force, _, _, _ = millard2012.rigid_tendon_force(p, afl, fv, fpe, length, speed, activation)
        return a_dot, 0.0, force
    l_dot, force, _, _, _ = millard2012.fiber_velocity_and_force(p, afl, fv, fv_inv, fpe, tfl, length, speed,
                                                                 activation, fiber)
    return a_dot, l_dot, force


@njit(cache=False)
def _find(d_address: int) -> int:
    registry = carray(_pointer(_REGISTRY_ADDRESS), (SLOTS, _COLUMNS_REGISTRY), np.int64)
    for slot in range(SLOTS):
        if registry[slot, _D] == d_address:
            return slot
    return -1


@njit(cache=False)
def _evaluate(d_address: int, i: int, write_derivatives: bool) -> float:
    """The tendon force of actuator ``i`` of the registered data; optionally writes its act_dot."""
    slot = _find(d_address)
    if slot < 0:
        return 0.0
    registry = carray(_pointer(_REGISTRY_ADDRESS), (SLOTS, _COLUMNS_REGISTRY), np.int64)
    r = registry[slot]
    nu, na = r[_NU], r[_NA]
    row = carray(_pointer(r[_TABLE]), (nu, COLUMNS), np.float64)[i]
    if int(row[0]) == 0:
        return 0.0
    buffer = carray(_pointer(r[_BUFFER]), (r[_NBUFFER],), np.float64)
    act = carray(_pointer(r[_ACT]), (na,), np.float64)
    adr = int(row[1])
    length = carray(_pointer(r[_LENGTH]), (nu,), np.float64)[i]
    speed = carray(_pointer(r[_VELOCITY]), (nu,), np.float64)[i]
    excitation = carray(_pointer(r[_CTRL]), (nu,), np.float64)[i]
    a_dot, l_dot, force = _muscle(row, buffer, length, speed, excitation, act[adr], act[adr + 1])
    if write_derivatives:
        act_dot = carray(_pointer(r[_ACT_DOT]), (na,), np.float64)
        act_dot[adr] = a_dot
        act_dot[adr + 1] = l_dot
        carray(_pointer(r[_FORCE]), (nu,), np.float64)[i] = force
    return force


@njit(cache=False)
def _cached_force(d_address: int, i: int) -> float:
    """The tendon force ``_act_dyn`` computed for actuator ``i`` in this evaluation.

    MuJoCo's mj_fwdActuation calls the dynamics callback of every actuator
    before any gain or bias, on the same state, so the bias need not compute
    the muscle a second time.
    """
    slot = _find(d_address)
    if slot < 0:
        return 0.0
    r = carray(_pointer(_REGISTRY_ADDRESS), (SLOTS, _COLUMNS_REGISTRY), np.int64)[slot]
    return carray(_pointer(r[_FORCE]), (r[_NU],), np.float64)[i]


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32))
def _act_dyn(m, d, i):  # type: ignore[no-untyped-def]
    _evaluate(_address_of(d), i, True)
    return 0.0


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32))
def _act_gain(m, d, i):  # type: ignore[no-untyped-def]
    return 0.0


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32))
def _act_bias(m, d, i):  # type: ignore[no-untyped-def]
    return -_cached_force(_address_of(d), i)


class Registration:
    """Keeps the arrays the callbacks read for one MjData alive; :meth:`close` when done."""

    def __init__(self, slot: int, data: mujoco.MjData, table: MuscleTable, forces: np.ndarray) -> None:
        self.slot, self.data, self.table, self.forces = slot, data, table, forces

    def close(self) -> None:
        with _LOCK:
            _REGISTRY[self.slot] = 0


def register(model: mujoco.MjModel, data: mujoco.MjData, table: MuscleTable | None = None) -> Registration:
    """Let the muscle callbacks act on ``data``; keep the returned Registration until done."""
    table = table or muscle_table(model)
    forces = np.zeros(max(model.nu, 1))
    with _LOCK:
        free = np.nonzero(_REGISTRY[:, _D] == 0)[0]
        if len(free) == 0:
            raise RuntimeError(f"more than {SLOTS} MjData registered for muscles at once")
        slot = int(free[0])
        _REGISTRY[slot] = (data._address, data.act.ctypes.data, data.act_dot.ctypes.data, data.ctrl.ctypes.data,
                           data.actuator_length.ctypes.data, data.actuator_velocity.ctypes.data,
                           table.rows.ctypes.data, model.nu, table.buffer.ctypes.data, len(table.buffer),
                           model.na, forces.ctypes.data)
    return Registration(slot, data, table, forces)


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


def equilibrate(model: mujoco.MjModel, data: mujoco.MjData, activation: float | np.ndarray | None = None,
                table: MuscleTable | None = None) -> None:
    """Set each muscle's activation and its equilibrium fibre length at the current pose, as OpenSim's
    equilibrateMuscles does (Schutte1993: computeIsometricForce; Millard2012: the static equilibrium).

    ``activation`` None takes each Millard muscle's default_activation (0 for Schutte, OpenSim's
    default); ``actuator_length`` must be computed.
    """
    table = table or muscle_table(model)
    for i in range(model.nu):
        row = table.rows[i]
        kind, adr = int(row[0]), int(row[1])
        if kind == 0:
            continue
        if activation is not None:
            a = float(np.broadcast_to(np.asarray(activation, dtype=float), (model.nu,))[i])
        else:
            a = float(table.muscles[i].default_activation) if kind == _MILLARD else 0.0
        arrays = [_array(table.buffer, row[2 + k]) for k in range(6 if kind == _MILLARD else 4)]
        length = float(data.actuator_length[i])
        if kind == _SCHUTTE:
            fiber, _ = isometric(arrays[0], arrays[1], arrays[2], arrays[3], length, a)
        else:
            p, afl, fv, _, fpe, tfl = arrays
            a = max(a, float(p[millard2012.AMIN]))
            fiber, _, _, _ = millard2012.equilibrium_fiber_length(p, afl, fv, fpe, tfl, a, length)
        data.act[adr] = a
        data.act[adr + 1] = fiber
