"""The MuJoCo engine of the harness: a converted model locked to an experiment, run forward with the runtime."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

import mujoco
import numpy as np
from mujoco import rollout

from converters.mjcf import compile_spec
from upexdyn_mj.errors import InputError
from upexdyn_mj.runtime.install import equilibrate, installed, load_callbacks
from upexdyn_mj.runtime.locking import lock_coordinates
from upexdyn_mj.runtime.model_info import ModelInfo

__all__ = ["MujocoRun", "ExperimentModel", "prepare", "without_actuators", "simulate", "simulate_all"]


@dataclass(frozen=True)
class MujocoRun:
    time_s: np.ndarray
    """(n,)"""
    coordinates: dict[str, np.ndarray]
    """free coordinate values, each (n,) [rad or m]"""
    wall_s: float
    timestep_s: float
    integrator: str


@dataclass
class ExperimentModel:
    """A compiled per-experiment model and how to read coordinates out of it."""

    model: mujoco.MjModel
    info: ModelInfo
    free: tuple[str, ...]
    initial_qpos: np.ndarray
    idle_muscles: tuple[str, ...] = ()
    """muscles left out because their paths span no free coordinate (no force on the motion)"""
    spec: mujoco.MjSpec | None = None
    """the locked spec ``model`` was compiled from"""

    def coordinate_values(self, qpos: np.ndarray) -> dict[str, np.ndarray]:
        """Free coordinate values from qpos of shape (..., nq)."""
        out = {}
        for name in self.free:
            c = self.info.coordinates[name]
            out[name] = c.from_qpos(qpos[..., self.model.joint(c.joint).qposadr[0]])
        return out


def prepare(
    spec: mujoco.MjSpec, *, free: Iterable[str], values: Mapping[str, float],
    timestep_s: float | None = None, integrator: str | None = None, drop_idle_muscles: bool = True,
) -> ExperimentModel:
    """Lock, compile and set the initial pose; ``values`` in rad or m.

    ``drop_idle_muscles``: leave out the muscles (actuator and tendon) that span no free coordinate.
    """
    edited, info, joint_qpos = lock_coordinates(spec, free=free, values=values)
    if timestep_s is not None:
        edited.option.timestep = timestep_s
    if integrator is not None:
        edited.option.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator.upper()}")
    model = compile_spec(edited)
    qpos = model.qpos0.copy()
    for name, value in joint_qpos.items():
        qpos[model.joint(name).qposadr[0]] = value
    idle = _idle_muscles(model, qpos) if drop_idle_muscles else ()
    if idle:
        for name in idle:
            edited.delete(edited.actuator(name))
            edited.delete(edited.tendon(name))
        model = compile_spec(edited)
    return ExperimentModel(model, info, tuple(free), qpos, idle, edited)


def without_actuators(experiment: ExperimentModel, names: Iterable[str]) -> ExperimentModel:
    """The same experiment with the actuators ``names`` left out (their tendons stay and pull nothing).

    Equal to preparing the spec without them: locking and the idle-muscle choice do
    not depend on other actuators, so this only skips doing them again.
    """
    if experiment.spec is None:
        raise ValueError("the experiment model keeps no spec: make it with prepare()")
    edited = experiment.spec.copy()
    for name in names:
        actuator = edited.actuator(name)
        if actuator is None and name not in experiment.idle_muscles:
            raise InputError(f"[opensim_reference] leaves out {name!r}, which is no actuator of the model")
        if actuator is not None:
            edited.delete(actuator)
    return replace(experiment, model=compile_spec(edited), spec=edited)


def _idle_muscles(model: mujoco.MjModel, qpos: np.ndarray, poses: int = 3, seed: int = 0) -> tuple[str, ...]:
    """Muscle actuators whose tendon Jacobian is zero at the initial and at random poses.

    With the locked coordinates folded away, such a tendon spans no joint that is left,
    so its muscle applies no generalized force and leaving it out changes nothing else
    (a quarter to a half of the 50 muscles in a one-joint experiment, and as large a
    share of the tendon and muscle cost).
    """
    data = mujoco.MjData(model)
    rng = np.random.default_rng(seed)
    moving = np.zeros(model.ntendon, dtype=bool)
    for k in range(poses + 1):
        data.qpos[:] = qpos if k == 0 else qpos + rng.uniform(-0.3, 0.3, model.nq)
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        for t in range(model.ntendon):  # ten_J is sparse (ten_J_rowadr, ten_J_rownnz)
            start = model.ten_J_rowadr[t]
            moving[t] |= np.abs(data.ten_J[start:start + model.ten_J_rownnz[t]]).max(initial=0.0) > 1e-12
    return tuple(model.actuator(i).name for i in range(model.nu)
                 if model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_TENDON
                 and not moving[model.actuator_trnid[i, 0]])


def simulate(experiment: ExperimentModel, *, duration_s: float, muscles: str = "none",
             activation: float | None = 0.0) -> MujocoRun:
    """Integrate from rest at the initial pose; records every step.

    ``muscles``: ``"none"`` leaves actuators without callbacks (no force);
    ``"passive"`` runs every muscle actuator with excitation 0 from
    ``activation`` (None: each muscle's default_activation) and its isometric fibre length
    (OpenSim's equilibrateMuscles).
    """
    if muscles not in ("none", "passive"):
        raise ValueError(f"muscles must be 'none' or 'passive', got {muscles!r}")
    model = experiment.model
    data = mujoco.MjData(model)
    data.qpos[:] = experiment.initial_qpos
    mujoco.mj_forward(model, data)
    nstep = int(round(duration_s / model.opt.timestep))
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    with installed(model, data, muscles=muscles == "passive"):
        if muscles == "passive":
            data.ctrl[:] = 0.0  # excitation 0
            equilibrate(model, data, activation)
        mujoco.mj_getState(model, data, state0, spec)
        start = time.perf_counter()
        states, _ = rollout.rollout(model, data, state0, nstep=nstep)
        wall = time.perf_counter() - start
    states = states[0]
    time_s = np.concatenate([[0.0], states[:, 0]])
    qpos = np.vstack([experiment.initial_qpos, states[:, 1 : 1 + model.nq]])
    integrator = mujoco.mjtIntegrator(model.opt.integrator).name.removeprefix("mjINT_")
    return MujocoRun(time_s, experiment.coordinate_values(qpos), wall, model.opt.timestep, integrator)


def simulate_all(runs: list[ExperimentModel], duration_s: float, muscles: str, activation: float | None,
                 after_start: Callable[[], None] | None = None) -> list[MujocoRun]:
    """Each experiment model run from rest, in threads of their own (``mujoco.rollout`` lets go of the GIL,
    and the runtime serves several MjData at once), so the like-for-like run costs little wall time;
    ``after_start`` runs in this thread meanwhile."""
    load_callbacks(muscles != "none")  # before the threads: both would wait on the one import
    if len(runs) == 1 and after_start is None:
        return [simulate(runs[0], duration_s=duration_s, muscles=muscles, activation=activation)]
    with ThreadPoolExecutor(max_workers=len(runs)) as pool:
        futures = [pool.submit(simulate, r, duration_s=duration_s, muscles=muscles, activation=activation)
                   for r in runs]
        if after_start is not None:
            after_start()
        return [f.result() for f in futures]
