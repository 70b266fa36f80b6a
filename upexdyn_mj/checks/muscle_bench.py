"""MuJoCo's answers to the muscle check, whose inputs are :mod:`upexdyn_mj.bench_inputs`.

MuJoCo's side is the converted actuator itself (:mod:`converters.mjcf.actuators`
on a fixed tendon of one slide joint, the compiled callbacks of
:mod:`upexdyn_mj.runtime.muscles`), integrated with classical RK4 at
:attr:`~upexdyn_mj.bench_inputs.Bench.timestep_s`, length, velocity and excitation
evaluated at each stage's time. Forces are tendon forces [N]. OpenSim's side is
:mod:`upexdyn_mj.opensim_engine.muscle_bench`.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from converters.mjcf.actuators import add_muscles
from converters.mjcf.schema import MUSCLE_KINDS
from converters.model import Model
from converters.muscles import Muscle
from upexdyn_mj.bench_inputs import BENCH, Bench, excitation, mtu_length, oscillation
from upexdyn_mj.runtime import muscles as muscle_runtime
from upexdyn_mj.runtime.install import callbacks_installed

__all__ = ["checked_muscles", "mujoco_bench", "mujoco_equilibrium", "mujoco_trajectory"]


def checked_muscles(model: Model) -> list[Muscle]:
    """The muscles the converter writes as actuators (a supported kind that applies force)."""
    return [m for m in model.muscles if m.kind in MUSCLE_KINDS and m.applies_force]


def mujoco_bench(model: Model) -> mujoco.MjModel:
    """One slide joint per checked muscle (``qpos`` = muscle-tendon length), a fixed tendon on it and the
    muscle's actuator as the converter writes it; no gravity, no contact."""
    spec = mujoco.MjSpec()
    spec.option.gravity = [0, 0, 0]
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    for muscle in checked_muscles(model):
        body = spec.worldbody.add_body(name=f"bench:{muscle.name}", mass=1.0, inertia=[1e-3] * 3)
        body.add_joint(name=f"bench:{muscle.name}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
        spec.add_tendon(name=muscle.name).wrap_joint(f"bench:{muscle.name}", 1.0)
    omitted = add_muscles(model, spec)
    if omitted:  # checked_muscles and add_muscles disagree: a bug here, not in the input
        raise AssertionError(f"bench left out {omitted}")
    return spec.compile()


def mujoco_equilibrium(mj_model: mujoco.MjModel, muscles: list[Muscle], bench: Bench = BENCH) -> np.ndarray:
    """Tendon force [N], shape (len(norm_fiber_lengths), len(activations), muscles), at equilibrium."""
    data = mujoco.MjData(mj_model)
    table = muscle_runtime.muscle_table(mj_model)
    forces = np.zeros((len(bench.norm_fiber_lengths), len(bench.activations), len(muscles)))
    registration = muscle_runtime.register(mj_model, data, table)
    try:
        with callbacks_installed():
            for i, norm_length in enumerate(bench.norm_fiber_lengths):
                data.qpos[:] = [mtu_length(m, norm_length) for m in muscles]
                data.qvel[:] = 0.0
                for j, activation in enumerate(bench.activations):
                    data.ctrl[:] = activation
                    mujoco.mj_forward(mj_model, data)
                    muscle_runtime.equilibrate(mj_model, data, activation, table)
                    mujoco.mj_forward(mj_model, data)
                    forces[i, j] = -data.actuator_force
    finally:
        registration.close()
    return forces


def mujoco_trajectory(
    mj_model: mujoco.MjModel, muscles: list[Muscle], bench: Bench = BENCH, *, relax: bool = True
) -> np.ndarray:
    """Tendon force [N] at ``bench.times_s``, shape (times, muscles), along the prescribed trajectory
    (``relax``: :func:`upexdyn_mj.runtime.muscles.register`)."""
    mj_model.opt.timestep = bench.timestep_s
    data = mujoco.MjData(mj_model)
    table = muscle_runtime.muscle_table(mj_model)

    center, amplitude = np.array([oscillation(m, bench) for m in muscles]).T
    omega = bench.omega_rad_s

    def act_dot(t_s: float, act: np.ndarray) -> np.ndarray:
        data.time = t_s
        data.act[:] = act
        data.qpos[:] = center + amplitude * math.cos(omega * t_s)
        data.qvel[:] = -amplitude * omega * math.sin(omega * t_s)
        data.ctrl[:] = excitation(t_s, bench)
        mujoco.mj_forward(mj_model, data)
        return data.act_dot.copy()

    times = bench.times_s
    steps_per_report = round(bench.report_interval_s / bench.timestep_s)
    h = bench.timestep_s
    forces = np.zeros((len(times), len(muscles)))
    registration = muscle_runtime.register(mj_model, data, table, relax=relax)
    try:
        with callbacks_installed():
            act_dot(0.0, data.act)
            muscle_runtime.equilibrate(mj_model, data, float(excitation(0.0, bench)), table)
            act = data.act.copy()
            for n, t_s in enumerate(times):
                act_dot(t_s, act)  # the state's own force, not a stage's
                forces[n] = -data.actuator_force
                if n == len(times) - 1:
                    break
                for s in range(steps_per_report):
                    t = t_s + s * h
                    k1 = act_dot(t, act)
                    k2 = act_dot(t + h / 2, act + h / 2 * k1)
                    k3 = act_dot(t + h / 2, act + h / 2 * k2)
                    k4 = act_dot(t + h, act + h * k3)
                    act = act + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    finally:
        registration.close()
    return forces
