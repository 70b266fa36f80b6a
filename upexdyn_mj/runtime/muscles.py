"""Compiled muscle actuators: ``mjcb_act_dyn``, ``mjcb_act_gain`` and ``mjcb_act_bias`` in numba.

The MJCF describes each muscle (:mod:`converters.mjcf.actuators`); this module
registers an ``MjData`` with the table of those ``<custom>`` numerics (:mod:`upexdyn_mj.runtime.muscle_rows`)
(:mod:`upexdyn_mj.runtime.registry`: a cfunc cannot read struct fields, so the
arrays it needs are found by the ``mjData*`` it gets),
and computes, per muscle actuator (Schutte1993: :mod:`upexdyn_mj.runtime.schutte1993`;
Millard2012: :mod:`upexdyn_mj.runtime.millard2012`, curves built from the MJCF's
parameters at registration, as OpenSim builds them):

- ``act_dot`` = (d activation/dt, d fibre length/dt), written directly (actdim 2);
- gain 0 and bias = minus the tendon force [N], so the actuator pulls its
  tendon with OpenSim's tendon force.

Activation and fibre length live in ``act`` (``act[actadr]``, ``act[actadr+1]``).
Every compiled function, the callbacks included, is cached by numba
(:data:`~upexdyn_mj.runtime.registry.CACHE`): the registry's address comes from a
process symbol (:attr:`~upexdyn_mj.runtime.registry.Registry.compiled_address`).
"""

from __future__ import annotations

import math
import threading

import mujoco
import numpy as np
from numba import carray, cfunc, njit, types

from converters.mjcf import schema
from upexdyn_mj.runtime import millard2012
from upexdyn_mj.runtime.muscle_rows import COLUMNS, MuscleTable, muscle_table
from upexdyn_mj.runtime.opensim_paths import forces as opensim_forces
from upexdyn_mj.runtime.registry import CACHE, Registration, Registry, address_of, find, pointer
from upexdyn_mj.runtime.registry import row as registry_row
from upexdyn_mj.runtime.schutte1993 import derivatives, isometric

__all__ = ["MuscleTable", "muscle_table", "register", "actuation_callbacks", "equilibrate", "COLUMNS"]

_RELAX = 8  # the row's relaxation step (:data:`COLUMNS`)
RELAXED_RATE = 2.0
"""largest -h d(rate)/d(fibre) left to the integrator: classical RK4 is stable to 2.78 (Euler to 2)"""
# Columns of a registry row after the mjData address.
_ACT, _ACT_DOT, _CTRL, _LENGTH, _VELOCITY, _TABLE, _NU, _BUFFER, _NBUFFER, _NA, _SCRATCH = range(1, 12)
_REGISTRY = Registry(12, "muscles")
_REGISTRY_ADDRESS, _REGISTRY_COLUMNS = _REGISTRY.compiled_address, _REGISTRY.columns  # compiled: call it
_SCHUTTE = schema.SCHUTTE
_MILLARD = schema.MILLARD
_STIFFEST: dict[bytes, float] = {}
"""per muscle (kind and packed arrays), its largest fibre stiffness (``_stiffness``) [1/s]"""
_STIFFEST_LOCK = threading.Lock()  # two runs register at once, in threads: the second finds the first's


@njit(cache=CACHE)
def _array(buffer: np.ndarray, offset: float) -> np.ndarray:
    start = int(offset)
    return buffer[start + 1 : start + 1 + int(buffer[start])]


@njit(cache=CACHE, error_model="numpy")
def _fiber_rate(
    row: np.ndarray, buffer: np.ndarray, length: float, speed: float, excitation: float, activation: float, fiber: float
) -> tuple[float, float, float]:
    """(d activation/dt, d fibre length/dt, tendon force) of the elastic-tendon muscle in ``row``."""
    p = _array(buffer, row[2])
    if int(row[0]) == _SCHUTTE:
        a_dot, l_dot, force, _ = derivatives(
            p,
            _array(buffer, row[3]),
            _array(buffer, row[4]),
            _array(buffer, row[5]),
            length,
            speed,
            excitation,
            activation,
            fiber,
        )
        return a_dot, l_dot, force
    l_dot, force, _, _, _ = millard2012.fiber_velocity_and_force(
        p,
        _array(buffer, row[3]),
        _array(buffer, row[4]),
        _array(buffer, row[5]),
        _array(buffer, row[6]),
        _array(buffer, row[7]),
        length,
        speed,
        activation,
        fiber,
    )
    return millard2012.activation_derivative(p, excitation, activation), l_dot, force


@njit(cache=CACHE, error_model="numpy")
def _geometry(row: np.ndarray, buffer: np.ndarray) -> tuple[float, float, float]:
    """(optimal fibre length [m], tendon slack length [m], pennation at optimal [rad])."""
    p = _array(buffer, row[2])
    if int(row[0]) == _SCHUTTE:
        return p[1], p[2], p[3]
    return p[millard2012.LOPT], p[millard2012.LSLACK], p[millard2012.ALPHA0]


@njit(cache=CACHE, error_model="numpy")
def _jacobian(
    row: np.ndarray, buffer: np.ndarray, length: float, activation: float, fiber: float, rate: float
) -> float:
    """d(fibre rate)/d(fibre length) [1/s] by a forward difference."""
    delta = 1e-7 * max(fiber, 1e-3)
    return (_fiber_rate(row, buffer, length, 0.0, activation, activation, fiber + delta)[1] - rate) / delta


@njit(cache=CACHE, error_model="numpy", nogil=True)  # two runs register at once, in threads
def _stiffness(row: np.ndarray, buffer: np.ndarray) -> float:
    """The largest -d(fibre rate)/d(fibre length) [1/s] over fibres of 0.4 to 1.8 optimal lengths,
    tendon strains 0 to 10 % and activations 0.01 to 1."""
    l_opt, l_slack, alpha = _geometry(row, buffer)
    width = l_opt * math.sin(alpha)
    largest = 0.0
    for i in range(29):
        fiber = l_opt * (0.4 + 0.05 * i)
        along = math.sqrt(max(fiber * fiber - width * width, 0.0))
        for j in range(21):
            length = l_slack * (1.0 + 0.005 * j) + along
            for activation in (0.01, 0.1, 0.5, 1.0):
                rate = _fiber_rate(row, buffer, length, 0.0, activation, activation, fiber)[1]
                if math.isfinite(rate):
                    largest = max(largest, -_jacobian(row, buffer, length, activation, fiber, rate))
    return largest


def relaxation_steps(table: MuscleTable, timestep: float, target: float = RELAXED_RATE) -> np.ndarray:
    """Per actuator the backward-Euler step ``g h`` [s] of ``_relaxed_fiber``, 0 for fibres that an
    explicit integrator at ``timestep`` follows (largest stiffness * timestep <= ``target``)."""
    steps = np.zeros(len(table.rows))
    for i, row in enumerate(table.rows):
        if int(row[0]) == 0 or (int(row[0]) == _MILLARD and _array(table.buffer, row[2])[millard2012.RIGID] > 0.5):
            continue
        z = _stiffest(row, table.buffer) * timestep
        if z > target:
            steps[i] = timestep * (1.0 / target - 1.0 / z)
    return steps


def _stiffest(row: np.ndarray, buffer: np.ndarray) -> float:
    """``_stiffness`` of the muscle in ``row``, computed once per process and muscle (2,436 states, 10-20 ms)."""
    count = 6 if int(row[0]) == _MILLARD else 4
    key = b"".join(
        [row[:1].tobytes(), *(np.ascontiguousarray(_array(buffer, row[2 + k])).tobytes() for k in range(count))]
    )
    with _STIFFEST_LOCK:
        if key not in _STIFFEST:
            _STIFFEST[key] = float(_stiffness(row, buffer))
        return _STIFFEST[key]


@njit(cache=CACHE, error_model="numpy")
def _relaxed_fiber(
    row: np.ndarray,
    buffer: np.ndarray,
    length: float,
    speed: float,
    excitation: float,
    activation: float,
    fiber: float,
    guess: float,
) -> tuple[float, float, float, float]:
    """(d activation/dt, fibre rate, tendon force, ratio), rate and force such that an explicit
    integrator at the registered timestep h can follow them.

    A short stiff tendon in series with a damped fibre relaxes in microseconds (PECM1, TMAJ, PQ:
    up to ``z = -h d(rate)/d(fibre) ~ 1e3`` at h = 0.5 ms), far beyond RK4's stability. For such a
    muscle (largest z over its states > 2, :func:`relaxation_steps`) rate and force are taken at
    the backward-Euler point ``l = fiber + g h rate(l)``, ``g = 1/2 - 1/z``: the state then relaxes
    at most at 2/h (:data:`RELAXED_RATE`), while ``l`` stays on the muscle's slow manifold (when the state follows it,
    ``rate(l)`` is the state's own rate, so ``l`` is where OpenSim's fibre is), and force and fibre
    velocity keep OpenSim's values. Other muscles get the plain rate.

    ``ratio`` is ``(l - fiber) / (g h rate(fiber))``; the last call's (``guess``) starts the search,
    as it changes little from one evaluation to the next.
    """
    a_dot, rate, force = _fiber_rate(row, buffer, length, speed, excitation, activation, fiber)
    gh = row[_RELAX]
    if gh <= 0.0 or not math.isfinite(rate) or rate == 0.0:
        return a_dot, rate, force, guess
    # rate decreases with the fibre length, so r(l) = l - fiber - gh rate(l) has its root between
    # fiber (r < 0 when shortening) and fiber + gh rate(fiber); the Illinois method keeps the bracket
    # (where the rate grows with the fibre, as on the descending limb at high activation, the root
    # lies beyond that end: the bracket is widened)
    a, r_a = fiber, -gh * rate
    first = guess if 0.0 < guess <= 8.0 else 1.0
    b = fiber + first * gh * rate
    _, rate_b, force_b = _fiber_rate(row, buffer, length, speed, excitation, activation, b)
    r_b = b - fiber - gh * rate_b
    if abs(r_b) <= 1e-14:  # the last ratio holds (often, at the state's fibre side of the root: no bracket)
        return a_dot, rate_b, force_b, first
    if math.isfinite(r_b) and r_a * r_b > 0.0:
        a, r_a = b, r_b
        for widen in (1.0, 2.0, 4.0, 8.0):
            if widen <= first:
                continue
            b = fiber + widen * gh * rate
            _, rate_b, force_b = _fiber_rate(row, buffer, length, speed, excitation, activation, b)
            r_b = b - fiber - gh * rate_b
            if not math.isfinite(r_b) or r_a * r_b <= 0.0:
                break
    if not math.isfinite(r_b) or r_a * r_b > 0.0:
        return a_dot, rate, force, guess
    c = b
    rate_c, force_c = rate_b, force_b
    side = 0
    for _ in range(60):
        if abs(r_b) <= 1e-14 or abs(b - a) <= 1e-14:
            break
        c = (a * r_b - b * r_a) / (r_b - r_a)
        _, rate_c, force_c = _fiber_rate(row, buffer, length, speed, excitation, activation, c)
        r_c = c - fiber - gh * rate_c
        if not math.isfinite(r_c):
            return a_dot, rate, force, guess
        if r_c * r_b > 0.0:
            b, r_b = c, r_c
            if side == -1:
                r_a *= 0.5
            side = -1
        else:
            a, r_a = b, r_b
            b, r_b = c, r_c
            side = 1
        if abs(r_c) <= 1e-14:
            break
    return a_dot, rate_c, force_c, (c - fiber) / (gh * rate)


@njit(cache=CACHE, error_model="numpy")
def _muscle(
    row: np.ndarray,
    buffer: np.ndarray,
    length: float,
    speed: float,
    excitation: float,
    activation: float,
    fiber: float,
    guess: float,
) -> tuple[float, float, float, float]:
    """(d activation/dt, d fibre length/dt, tendon force, relaxation ratio) of the muscle in ``row``."""
    p = _array(buffer, row[2])
    if int(row[0]) == _MILLARD and p[millard2012.RIGID] > 0.5:
        force, _, _, _ = millard2012.rigid_tendon_force(
            p, _array(buffer, row[3]), _array(buffer, row[4]), _array(buffer, row[6]), length, speed, activation
        )
        return millard2012.activation_derivative(p, excitation, activation), 0.0, force, guess
    return _relaxed_fiber(row, buffer, length, speed, excitation, activation, fiber, guess)


@njit(cache=CACHE)
def _evaluate(d_address: int, i: int, write_derivatives: bool) -> float:
    """The tendon force of actuator ``i`` of the registered data; optionally writes its act_dot."""
    table = _REGISTRY_ADDRESS()
    slot = find(table, _REGISTRY_COLUMNS, d_address)
    if slot < 0:
        return 0.0
    r = registry_row(table, _REGISTRY_COLUMNS, slot)
    nu, na = r[_NU], r[_NA]
    row = carray(pointer(r[_TABLE]), (nu, COLUMNS), np.float64)[i]
    if int(row[0]) == 0:
        return 0.0
    buffer = carray(pointer(r[_BUFFER]), (r[_NBUFFER],), np.float64)
    act = carray(pointer(r[_ACT]), (na,), np.float64)
    adr = int(row[1])
    path = opensim_forces.path_of(d_address, i)
    if path >= 0:  # OpenSim's own path, from the path engine; its force goes in through qfrc_passive
        length, speed = opensim_forces.length_speed(d_address, i)
    else:
        length = carray(pointer(r[_LENGTH]), (nu,), np.float64)[i]
        speed = carray(pointer(r[_VELOCITY]), (nu,), np.float64)[i]
    excitation = carray(pointer(r[_CTRL]), (nu,), np.float64)[i]
    scratch = carray(pointer(r[_SCRATCH]), (2 * nu,), np.float64)  # forces, then relaxation ratios
    a_dot, l_dot, force, ratio = _muscle(
        row, buffer, length, speed, excitation, act[adr], act[adr + 1], scratch[nu + i]
    )
    if write_derivatives:
        act_dot = carray(pointer(r[_ACT_DOT]), (na,), np.float64)
        act_dot[adr] = a_dot
        act_dot[adr + 1] = l_dot
        scratch[nu + i] = ratio
        if path >= 0:  # MuJoCo applies it along its tendon, the engine adds the difference to OpenSim's path
            opensim_forces.apply(d_address, i, force)
        scratch[i] = force
    return force


@njit(cache=CACHE)
def _cached_force(d_address: int, i: int) -> float:
    """The tendon force ``_act_dyn`` computed for actuator ``i`` in this evaluation.

    MuJoCo's mj_fwdActuation calls the dynamics callback of every actuator
    before any gain or bias, on the same state, so the bias need not compute
    the muscle a second time.
    """
    table = _REGISTRY_ADDRESS()
    slot = find(table, _REGISTRY_COLUMNS, d_address)
    if slot < 0:
        return 0.0
    r = registry_row(table, _REGISTRY_COLUMNS, slot)
    return carray(pointer(r[_SCRATCH]), (r[_NU],), np.float64)[i]


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32), cache=CACHE)
def _act_dyn(m, d, i):  # type: ignore[no-untyped-def]
    _evaluate(address_of(d), i, True)
    return 0.0


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32), cache=CACHE)
def _act_gain(m, d, i):  # type: ignore[no-untyped-def]
    return 0.0


@cfunc(types.float64(types.voidptr, types.voidptr, types.int32), cache=CACHE)
def _act_bias(m, d, i):  # type: ignore[no-untyped-def]
    return -_cached_force(address_of(d), i)


def register(
    model: mujoco.MjModel, data: mujoco.MjData, table: MuscleTable | None = None, *, relax: bool = True
) -> Registration:
    """Let the muscle callbacks act on ``data``; keep the returned Registration until done.

    Stiff fibres are relaxed for ``model.opt.timestep`` as it is now (``_relaxed_fiber``);
    ``relax=False`` integrates every fibre's own rate (unstable for them at practical steps).
    """
    table = table or muscle_table(model)
    scratch = np.zeros(2 * max(model.nu, 1))  # tendon forces, then relaxation ratios, by actuator
    rows = table.rows.copy()
    rows[:, _RELAX] = relaxation_steps(table, model.opt.timestep) if relax else 0.0
    values = (
        data.act.ctypes.data,
        data.act_dot.ctypes.data,
        data.ctrl.ctypes.data,
        data.actuator_length.ctypes.data,
        data.actuator_velocity.ctypes.data,
        rows.ctypes.data,
        model.nu,
        table.buffer.ctypes.data,
        len(table.buffer),
        model.na,
        scratch.ctypes.data,
    )
    return _REGISTRY.register(data, values, keep=(table, rows, scratch))


def actuation_callbacks() -> tuple:  # type: ignore[type-arg]
    """The compiled (``mjcb_act_dyn``, ``mjcb_act_gain``, ``mjcb_act_bias``) as ctypes functions."""
    return _act_dyn.ctypes, _act_gain.ctypes, _act_bias.ctypes


def equilibrate(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    activation: float | np.ndarray | None = None,
    table: MuscleTable | None = None,
) -> None:
    """Set each muscle's activation and its equilibrium fibre length at the current pose, as OpenSim's
    equilibrateMuscles does (Schutte1993: computeIsometricForce; Millard2012: the static equilibrium).

    ``activation`` None takes each Millard muscle's default_activation (0 for Schutte, OpenSim's
    default); ``actuator_length`` must be computed.
    """
    table = table or muscle_table(model)
    lengths = opensim_forces.engine_lengths(model, data)  # the path engine's where it serves the data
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
        length = float(lengths[i])
        if kind == _SCHUTTE:
            fiber, _ = isometric(arrays[0], arrays[1], arrays[2], arrays[3], length, a)
        else:
            p, afl, fv, _, fpe, tfl = arrays
            a = max(a, float(p[millard2012.AMIN]))
            fiber, _, _, _ = millard2012.equilibrium_fiber_length(p, afl, fv, fpe, tfl, a, length)
        data.act[adr] = a
        data.act[adr + 1] = fiber
