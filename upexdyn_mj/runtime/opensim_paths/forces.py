"""Muscle paths from the path engine inside MuJoCo's step: length and speed in, tendon force out.

For an ``MjData`` registered here, the muscle callbacks (:mod:`upexdyn_mj.runtime.muscles`) take a
muscle's length and lengthening speed from :func:`length_speed` instead of MuJoCo's tendon. Its
tendon force stays the actuator's force, as for any MuJoCo muscle (``actuator_force`` is minus the
tension), which MuJoCo applies along its own tendon (``qfrc_actuator``); :func:`apply` adds the rest
of OpenSim's force to ``qfrc_passive``: ``force * (Q + moment)``, where ``Q`` is the generalized force
of a unit tension along OpenSim's path (:func:`~.engine.generalized_force`) and ``moment`` the
actuator's row of ``actuator_moment``. The two sum to ``force * Q``. ``mjcb_act_dyn`` runs in
``mj_fwdActuation``, after ``mj_fwdVelocity`` filled ``qfrc_passive`` and before
``mj_fwdAcceleration`` reads it, on the kinematics (and ``actuator_moment``) of the same evaluation.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import mujoco
import numpy as np
from numba import carray, njit

from upexdyn_mj.runtime.data_time import time_offset
from upexdyn_mj.runtime.opensim_paths.between_steps import STATE_COLUMNS, carried, due, forget, record_exact
from upexdyn_mj.runtime.opensim_paths.engine import (
    ENTRY_COLUMNS,
    MAX_ENTRIES,
    NEAR_COLUMNS,
    NEAR_SLOTS,
    compute_path,
    generalized_force,
)
from upexdyn_mj.runtime.opensim_paths.tables import (
    COORDINATE_COLUMNS,
    OBJECT_COLUMNS,
    PATH_COLUMNS,
    POINT_COLUMNS,
    WRAP_COLUMNS,
    PathTables,
    path_tables,
)
from upexdyn_mj.runtime.registry import CACHE, Registration, Registry, find, pointer
from upexdyn_mj.runtime.registry import row as registry_row
from upexdyn_mj.runtime.wraps.common import RESULT_SIZE, fresh_previous

__all__ = ["register", "length_speed", "apply", "path_of", "engine_lengths", "once_per_step", "every_stage"]

# columns of a registry row after the mjData address
(
    _QPOS,
    _QVEL,
    _XPOS,
    _XMAT,
    _XANCHOR,
    _XAXIS,
    _QFRC,
    _NQ,
    _NV,
    _NBODY,
    _NJNT,
    _PARENT,
    _JNTADR,
    _JNTNUM,
    _JNTTYPE,
    _DOFADR,
    _PATHS,
    _NPATHS,
    _POINTS,
    _NPOINTS,
    _FUNCTIONS,
    _NFUNCTIONS,
    _COORDS,
    _NCOORDS,
    _WRAPS,
    _NWRAPS,
    _OBJECTS,
    _NOBJECTS,
    _PREVIOUS,
    _WRAPLEN,
    _ENTRIES,
    _Q,
    _ACTPATH,
    _NU,
    _CACHE,
    _NEAR,
    _TIMEADR,
    _STEP,
    _STATE,
    _QE,
    _QP,
    _QFE,
    _QFP,
    _DOFQPOS,
    _MROWNNZ,
    _MROWADR,
    _MCOLIND,
    _MOMENT,
    _NJMOM,
) = range(1, 50)
_REGISTRY = Registry(50, "opensim_paths")
_REGISTRY_ADDRESS, _REGISTRY_COLUMNS = _REGISTRY.compiled_address, _REGISTRY.columns


@njit(cache=CACHE)
def _row(d_address: int) -> np.ndarray:
    table = _REGISTRY_ADDRESS()
    slot = find(table, _REGISTRY_COLUMNS, d_address)
    if slot < 0:
        return np.zeros(0, dtype=np.int64)
    return registry_row(table, _REGISTRY_COLUMNS, slot)


@njit(cache=CACHE)
def path_of(d_address: int, actuator: int) -> int:
    """The path row of ``actuator`` in the data's registration, -1 if it has none (or none is registered)."""
    r = _row(d_address)
    if r.shape[0] == 0:
        return -1
    return int(carray(pointer(r[_ACTPATH]), (r[_NU],), np.int64)[actuator])


@njit(cache=CACHE, error_model="numpy")
def length_speed(d_address: int, actuator: int) -> tuple[float, float]:
    """(length [m], lengthening speed [m/s]) of ``actuator``'s path now; keeps its ``Q`` for :func:`apply`."""
    r = _row(d_address)
    nq, nv, nbody, njnt, nu = r[_NQ], r[_NV], r[_NBODY], r[_NJNT], r[_NU]
    k = int(carray(pointer(r[_ACTPATH]), (nu,), np.int64)[actuator])
    paths = carray(pointer(r[_PATHS]), (r[_NPATHS], PATH_COLUMNS), np.int64)
    points = carray(pointer(r[_POINTS]), (r[_NPOINTS], POINT_COLUMNS), np.float64)
    functions = carray(pointer(r[_FUNCTIONS]), (r[_NFUNCTIONS],), np.float64)
    coordinates = carray(pointer(r[_COORDS]), (r[_NCOORDS], COORDINATE_COLUMNS), np.float64)
    wraps = carray(pointer(r[_WRAPS]), (r[_NWRAPS], WRAP_COLUMNS), np.float64)
    objects = carray(pointer(r[_OBJECTS]), (r[_NOBJECTS], OBJECT_COLUMNS), np.float64)
    previous = carray(pointer(r[_PREVIOUS]), (max(r[_NWRAPS], 1), RESULT_SIZE), np.float64)
    wrap_length = carray(pointer(r[_WRAPLEN]), (max(r[_NWRAPS], 1),), np.float64)
    entries = carray(pointer(r[_ENTRIES]), (MAX_ENTRIES, ENTRY_COLUMNS), np.float64)
    qpos = carray(pointer(r[_QPOS]), (nq,), np.float64)
    qvel = carray(pointer(r[_QVEL]), (nv,), np.float64)
    xpos = carray(pointer(r[_XPOS]), (nbody, 3), np.float64)
    xmat = carray(pointer(r[_XMAT]), (nbody, 9), np.float64)
    q = carray(pointer(r[_Q]), (nu, nv), np.float64)[actuator]
    cache = carray(pointer(r[_CACHE]), (max(r[_NWRAPS], 1), 2, 4), np.float64)
    near = carray(pointer(r[_NEAR]), (max(r[_NWRAPS], 1) + 1, NEAR_SLOTS, NEAR_COLUMNS), np.float64)
    step_s = carray(pointer(r[_STEP]), (1,), np.float64)[0]
    time_s = carray(pointer(r[_TIMEADR]), (1,), np.float64)[0]  # mjData.time
    state = carray(pointer(r[_STATE]), (nu, STATE_COLUMNS), np.float64)[actuator]
    qe = carray(pointer(r[_QE]), (nu, nv), np.float64)[actuator]
    qp = carray(pointer(r[_QP]), (nu, nv), np.float64)[actuator]
    Qe = carray(pointer(r[_QFE]), (nu, nv), np.float64)[actuator]
    Qp = carray(pointer(r[_QFP]), (nu, nv), np.float64)[actuator]
    dof_qpos = carray(pointer(r[_DOFQPOS]), (nv,), np.int64)
    done, length = False, 0.0
    if not due(state, time_s, step_s):
        done, length = carried(state, time_s, step_s, q, qe, qp, Qe, Qp, qpos, dof_qpos)
    if not done:
        n, length = compute_path(
            paths[k],
            points,
            functions,
            coordinates,
            wraps,
            objects,
            qpos,
            xpos,
            xmat,
            previous,
            wrap_length,
            entries,
            cache,
            near,
        )
        generalized_force(
            entries,
            n,
            points,
            functions,
            coordinates,
            qpos,
            xpos,
            xmat,
            carray(pointer(r[_PARENT]), (nbody,), np.int32),
            carray(pointer(r[_JNTADR]), (nbody,), np.int32),
            carray(pointer(r[_JNTNUM]), (nbody,), np.int32),
            carray(pointer(r[_JNTTYPE]), (njnt,), np.int32),
            carray(pointer(r[_DOFADR]), (njnt,), np.int32),
            carray(pointer(r[_XANCHOR]), (njnt, 3), np.float64),
            carray(pointer(r[_XAXIS]), (njnt, 3), np.float64),
            cache,
            q,
        )
        if step_s > 0.0:
            record_exact(state, time_s, length, q, qe, qp, Qe, Qp, qpos, dof_qpos, step_s)
    speed = 0.0
    for dof in range(nv):  # the power of a unit tension is -dL/dt
        speed -= q[dof] * qvel[dof]
    return length, speed


@njit(cache=CACHE, error_model="numpy")
def apply(d_address: int, actuator: int, force: float) -> None:
    """``qfrc_passive += force * (Q + moment)`` of ``actuator`` (Q of its last :func:`length_speed`): with
    MuJoCo's ``-force * moment`` in ``qfrc_actuator``, the force OpenSim applies."""
    r = _row(d_address)
    nv, nu = r[_NV], r[_NU]
    q = carray(pointer(r[_Q]), (nu, nv), np.float64)[actuator]
    qfrc = carray(pointer(r[_QFRC]), (nv,), np.float64)
    for dof in range(nv):
        qfrc[dof] += force * q[dof]
    start = carray(pointer(r[_MROWADR]), (nu,), np.int32)[actuator]
    count = carray(pointer(r[_MROWNNZ]), (nu,), np.int32)[actuator]
    columns = carray(pointer(r[_MCOLIND]), (r[_NJMOM],), np.int32)
    moment = carray(pointer(r[_MOMENT]), (r[_NJMOM],), np.float64)
    for j in range(start, start + count):
        qfrc[columns[j]] += force * moment[j]


def register(
    model: mujoco.MjModel, data: mujoco.MjData, tables: PathTables | None = None, *, once_per_step: bool = False
) -> Registration:
    """Let the muscle callbacks take the paths of ``data``'s muscles from the path engine.

    Every muscle actuator whose tendon has an ``opensim_path:`` of the same name is served.
    ``once_per_step``: each path is computed exactly once per ``model.opt.timestep`` of simulation time
    and carried over from its last two exact computations in between (:mod:`.between_steps`); else at
    every evaluation. Models with ball or free joints are always computed at every evaluation."""
    tables = tables or path_tables(model)
    if any(
        mujoco.mjtJoint(int(t)) not in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)
        for t in model.jnt_type
    ):
        once_per_step = False
    work = _Work.for_model(model, tables, once_per_step)
    return _REGISTRY.register(data, _addresses(model, data, tables, work), keep=(tables, model, work))


@dataclass(frozen=True)
class _Work:
    """The arrays one registration's compiled code reads and writes besides MuJoCo's."""

    step: np.ndarray
    """[s], one value: the step of the once-per-step schedule, 0 at every evaluation"""
    state: np.ndarray
    exact: list[np.ndarray]
    """q_e, q_p, Q_e, Q_p of :mod:`.between_steps`"""
    dof_qpos: np.ndarray
    actuator_path: np.ndarray
    previous: np.ndarray
    wrap_length: np.ndarray
    entries: np.ndarray
    cache: np.ndarray
    near: np.ndarray
    q: np.ndarray

    @classmethod
    def for_model(cls, model: mujoco.MjModel, tables: PathTables, once_per_step: bool) -> _Work:
        nu, nv, n_wraps = max(model.nu, 1), max(model.nv, 1), max(len(tables.wraps), 1)
        dof_qpos = [model.jnt_qposadr[model.dof_jntid[i]] for i in range(model.nv)] or [0]
        actuator_path = np.full(nu, -1, dtype=np.int64)
        for i in range(model.nu):
            name = model.actuator(i).name
            if name in tables.names:
                actuator_path[i] = tables.index(name)
        previous = np.zeros((n_wraps, RESULT_SIZE))
        for row in previous:
            fresh_previous(row)
        return cls(
            step=np.array([model.opt.timestep if once_per_step else 0.0]),
            state=np.zeros((nu, STATE_COLUMNS)),
            exact=[np.zeros((nu, nv)) for _ in range(4)],
            dof_qpos=np.array(dof_qpos, dtype=np.int64),
            actuator_path=actuator_path,
            previous=previous,
            wrap_length=np.zeros(n_wraps),
            entries=np.zeros((MAX_ENTRIES, ENTRY_COLUMNS)),
            cache=np.zeros((n_wraps, 2, 4)),
            near=np.zeros((n_wraps + 1, NEAR_SLOTS, NEAR_COLUMNS)),
            q=np.zeros((nu, nv)),
        )


def _addresses(model: mujoco.MjModel, data: mujoco.MjData, tables: PathTables, work: _Work) -> tuple[int, ...]:
    """A registry row after the mjData address, in the order of its columns (``_QPOS`` ... ``_NJMOM``)."""
    table_arrays = (tables.paths, tables.points, tables.functions, tables.coordinates, tables.wraps, tables.objects)
    return (
        data.qpos.ctypes.data,
        data.qvel.ctypes.data,
        data.xpos.ctypes.data,
        data.xmat.ctypes.data,
        data.xanchor.ctypes.data,
        data.xaxis.ctypes.data,
        data.qfrc_passive.ctypes.data,
        model.nq,
        model.nv,
        model.nbody,
        model.njnt,
        model.body_parentid.ctypes.data,
        model.body_jntadr.ctypes.data,
        model.body_jntnum.ctypes.data,
        model.jnt_type.ctypes.data,
        model.jnt_dofadr.ctypes.data,
        *(v for a in table_arrays for v in (a.ctypes.data, len(a))),
        work.previous.ctypes.data,
        work.wrap_length.ctypes.data,
        work.entries.ctypes.data,
        work.q.ctypes.data,
        work.actuator_path.ctypes.data,
        model.nu,
        work.cache.ctypes.data,
        work.near.ctypes.data,
        data._address + time_offset(data),
        work.step.ctypes.data,
        work.state.ctypes.data,
        *(a.ctypes.data for a in work.exact),
        work.dof_qpos.ctypes.data,
        data.moment_rownnz.ctypes.data,
        data.moment_rowadr.ctypes.data,
        data.moment_colind.ctypes.data,
        data.actuator_moment.ctypes.data,
        len(data.actuator_moment),
    )


def engine_lengths(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Each actuator's path length [m] now (``actuator_length`` for those without a path), for
    equilibration; ``data`` must be registered and its kinematics computed."""
    out = np.array(data.actuator_length, dtype=float)
    for i in range(model.nu):
        if path_of(data._address, i) >= 0:
            out[i] = length_speed(data._address, i)[0]
    return out


def _schedule(data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray] | None:
    """(the step [s], 0 at every evaluation; the carry-over states (nu, STATE_COLUMNS)) of ``data``'s
    registration, as views of the arrays its compiled code reads; None if ``data`` is not registered."""
    slots = np.flatnonzero(_REGISTRY.table[:, 0] == data._address)
    if len(slots) == 0:
        return None
    r = _REGISTRY.table[slots[0]]
    step = np.ctypeslib.as_array((ctypes.c_double * 1).from_address(int(r[_STEP])))
    nu = max(int(r[_NU]), 1)
    states = np.ctypeslib.as_array((ctypes.c_double * (nu * STATE_COLUMNS)).from_address(int(r[_STATE])))
    return step, states.reshape(nu, STATE_COLUMNS)


def once_per_step(data: mujoco.MjData) -> bool:
    """Whether the path engine computes ``data``'s paths once per step (:func:`register`'s ``once_per_step``)."""
    schedule = _schedule(data)
    return schedule is not None and schedule[0][0] > 0.0


@contextmanager
def every_stage(data: mujoco.MjData) -> Iterator[None]:
    """While the block runs, ``data``'s paths are computed at every evaluation; after it, once per step as
    registered, each path's carry-over starting afresh from its next exact computation (the block may have
    taken the run up again from an earlier state: nothing is carried over from the trajectory it left).
    Nothing changes for data the engine does not serve."""
    schedule = _schedule(data)
    if schedule is None:
        yield
        return
    step, states = schedule
    registered = float(step[0])
    step[0] = 0.0
    try:
        yield
    finally:
        step[0] = registered
        forget(states)
