"""The largest stable RK4 step of an experiment model, from its stiffest elements, checked before a run.

Classical RK4 multiplies a mode ``x' = lambda x`` by ``R(h lambda)`` per step, ``R(z) = 1 + z + z^2/2 +
z^3/6 + z^4/24``; the step is stable while ``|R(h lambda)| <= 1`` (to ``h |lambda| = 2.785`` on the
negative real axis, ``2.828`` on the imaginary one). The modes bounded here, each from the model's own
numbers, are:

- a restraint (OpenSim's CoordinateLimitForce) on a free coordinate: ``I s^2 + c s + k = 0`` with ``k`` the
  restraints' stiffness ``-dF/dq`` at its largest within the coordinate's range (their quintic onset is
  steeper than the stiffness it ramps to, 16/9 of it at two thirds of the transition), ``c`` their damping
  there and ``I`` the coordinate's effective inertia at the start pose, the other free coordinates free
  too (``1 / (J^T M J)^-1_cc``, ``J`` the joint speeds of a unit coordinate speed, couplings included).
  Measured (``tests/test_step_limit.py``): the ms41 wrist started against its flexion ligament bounces off
  it alike at 1 ms and at 0.8 times its bound (5.0 ms), and gains energy at each contact at 1.2 times it;
- a muscle's activation at equilibrium (excitation held): Millard2012 at its fastest,
  ``1 / (tau_a (0.5 + 1.5 a_min))``; Schutte1993, ``(activation1 + activation2) / time_scale``. Activation
  is clamped to [a_min, 1], so past the bound the mode alternates from step to step rather than diverge:
  measured on module 4's ms41 elbow (2 s of EMG, bound 13.9 ms), the activations are 0.006 off the 1 ms
  run at 10 ms, 0.029 at 20 ms and 0.044 at 40 ms, where they alternate from step to step.

Fibre states are not bounded here: the runtime relaxes a stiff fibre for the run's own step so that RK4
sees at most ``2 / h`` (:data:`upexdyn_mj.runtime.muscles.RELAXED_RATE`). Neither are gravity's modes
(slow: ``sqrt(g / l)``, a few rad/s) nor a muscle's stiffness through its moment arms, which depends on
its state along the run. The bound is for the linearised dynamics: a run below it can still fail where
the motion itself is singular; one above it is unstable wherever the bounding mode is excited (a coordinate
against its restraint, an activation settling), and only a run that never excites it ends, inaccurately.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from converters.mjcf import schema
from upexdyn_mj.errors import InputError
from upexdyn_mj.runtime.restraint_rows import restraint_table

if TYPE_CHECKING:
    from upexdyn_mj.harness.mujoco_engine import ExperimentModel

__all__ = ["FreeCoordinate", "StepLimit", "largest_stable_step", "experiment_step_limit", "check_step", "rk4_limit_s"]

_RANGE_SAMPLES = 401
"""coordinate values at which a restraint's stiffness is taken, evenly over the coordinate's range; each
restraint's stiffest points (two thirds into its onset, and its end) are taken too"""
_MILLARD = schema.MUSCLE_KINDS["Millard2012EquilibriumMuscle"]
_SCHUTTE = schema.MUSCLE_KINDS["Schutte1993Muscle_Deprecated"]


@dataclass(frozen=True)
class FreeCoordinate:
    """A free coordinate of the run: its range [rad or m] and whether it turns (rad) or slides (m)."""

    name: str
    range: tuple[float, float]
    rotational: bool


@dataclass(frozen=True)
class StepLimit:
    """The largest stable RK4 step [s] and the mode it comes from, in words for a message."""

    step_s: float
    source: str


def _rk4_gain(z: complex) -> float:
    return abs(1 + z + z * z / 2 + z**3 / 6 + z**4 / 24)


def rk4_limit_s(eigenvalue: complex) -> float:
    """The largest step ``h`` [s] with ``|R(h lambda)| <= 1`` for every step up to it; inf for a mode that
    does not decay (the motion itself grows: no step makes it stable, none is refused for it)."""
    size = abs(eigenvalue)
    if size == 0.0 or eigenvalue.real >= 0.0:
        return math.inf
    direction = eigenvalue / size
    low, high = 0.0, 0.5  # |z| along the ray; RK4's region reaches |z| = 2.785 at most (real axis), 2.83 on iR
    while _rk4_gain(high * direction) <= 1.0 + 1e-12 and high < 4.0:
        low, high = high, high + 0.5
    if high >= 4.0:
        return math.inf
    for _ in range(60):
        middle = (low + high) / 2
        low, high = (middle, high) if _rk4_gain(middle * direction) <= 1.0 + 1e-12 else (low, middle)
    return low / size


def _effective_inertias(model: mujoco.MjModel, qpos: np.ndarray, joint_speeds: np.ndarray) -> np.ndarray:
    """Per free coordinate, its effective inertia [kg m^2 or kg] at ``qpos`` with the others free:
    ``joint_speeds`` (nv, n_free) are the joint speeds of a unit speed of each."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_crb(model, data)
    pushed = []  # M J, a column at a time
    for k in range(joint_speeds.shape[1]):
        column = np.zeros(model.nv)
        mujoco.mj_mulM(model, data, column, np.ascontiguousarray(joint_speeds[:, k]))
        pushed.append(column)
    reduced = joint_speeds.T @ np.column_stack(pushed)
    return 1.0 / np.diag(np.linalg.inv(reduced))


def _onset(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Simbody's Step ``S(t)`` and the slope factor ``d(t S)/dt`` at ``t = clip(x)`` (1 beyond the onset)."""
    t = np.clip(x, 0.0, 1.0)
    return t**3 * (10.0 - 15.0 * t + 6.0 * t * t), t**3 * (40.0 - 75.0 * t + 36.0 * t * t)


def _restraint_at(rows: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(stiffness -dF/dq, damping) of the restraint ``rows`` (restraint-table rows of one coordinate, SI
    units) at the coordinate values ``q``, summed: CoordinateLimitForce::calcLimitForce's slope."""
    stiffness, damping = np.zeros_like(q), np.zeros_like(q)
    for row in rows:
        q_up, q_low, k_up, k_low, c, width = row[4:10]
        s_up, slope_up = _onset((q - q_up) / width)
        s_low, slope_low = _onset((q_low - q) / width)
        stiffness += k_up * slope_up + k_low * slope_low
        damping += c * (s_up + s_low)
    return stiffness, damping


def _restraint_limits(model: mujoco.MjModel, free: Sequence[FreeCoordinate], inertias: np.ndarray) -> list[StepLimit]:
    acts_on = schema.texts(model, schema.RESTRAINT)
    names = list(schema.numerics(model, schema.RESTRAINT))  # the rows of restraint_table, in order
    table = restraint_table(model)
    limits = []
    for k, coordinate in enumerate(free):
        mine = [i for i, name in enumerate(names) if acts_on[name] == coordinate.name]
        if not mine:
            continue
        # restraints on one coordinate add up (MoBL-ARMS: a ligament and a damper); stiffest within the range
        lo, hi = coordinate.range
        stiffest = [row[4] + f * row[9] for row in table[mine] for f in (2 / 3, 1)]  # above the upper limit
        stiffest += [row[5] - f * row[9] for row in table[mine] for f in (2 / 3, 1)]  # below the lower one
        q = np.concatenate([np.linspace(lo, hi, _RANGE_SAMPLES), [x for x in stiffest if lo <= x <= hi]])
        stiffness, damping = _restraint_at(table[mine], q)
        worst = int(np.argmax(stiffness))
        roots = np.roots([inertias[k], damping[worst], stiffness[worst]])
        step = min(rk4_limit_s(complex(r)) for r in roots)
        k_unit, c_unit, i_unit, q_unit = (
            ("N m/rad", "N m s/rad", "kg m^2", "rad") if coordinate.rotational else ("N/m", "N s/m", "kg", "m")
        )
        limits.append(
            StepLimit(
                step,
                f"restraint {' and '.join(names[i] for i in mine)} on {coordinate.name} "
                f"(stiffness {stiffness[worst]:.4g} {k_unit} at {q[worst]:.4g} {q_unit}, "
                f"its stiffest within the range, damping {damping[worst]:.4g} {c_unit}, "
                f"effective inertia {inertias[k]:.4g} {i_unit} at the start pose)",
            )
        )
    return limits


def _activation_limits(model: mujoco.MjModel) -> list[StepLimit]:
    actuators = {model.actuator(i).name for i in range(model.nu)}
    limits = []
    for name, data in schema.numerics(model, schema.MUSCLE).items():
        if ":" in name or name not in actuators:
            continue  # a curve, or a muscle left out of this experiment
        kind, fields = int(data[0]), data[1:]  # the curves of a Millard muscle follow its fields
        if kind == _MILLARD:
            field = dict(zip(schema.MILLARD_FIELDS, fields[: len(schema.MILLARD_FIELDS)], strict=True))
            if field["ignore_activation_dynamics"]:
                continue
            tau = field["activation_time_constant"] * (0.5 + 1.5 * field["minimum_activation"])
            rate, what = 1.0 / tau, f"activation time constant {tau:.4g} s at its minimum activation"
        elif kind == _SCHUTTE:
            field = dict(zip(schema.SCHUTTE_PARAMETERS, fields[: len(schema.SCHUTTE_PARAMETERS)], strict=True))
            rate = (field["activation1"] + field["activation2"]) / field["time_scale"]
            what = f"activation rate {rate:.4g} 1/s at full excitation"
        else:
            continue
        limits.append(StepLimit(rk4_limit_s(complex(-rate)), f"activation dynamics of muscle {name} ({what})"))
    return limits


def largest_stable_step(
    model: mujoco.MjModel, free: Sequence[FreeCoordinate], qpos: np.ndarray, joint_speeds: np.ndarray, *, muscles: bool
) -> StepLimit | None:
    """The smallest of the bounds of the module docstring, None where the model has no such element.

    ``joint_speeds`` (nv, len(free)): the joint speeds of a unit speed of each free coordinate
    (:meth:`upexdyn_mj.harness.mujoco_engine.ExperimentModel.initial_qvel`), at the pose ``qpos`` (nq);
    ``muscles``: whether the run computes its muscles (with ``muscles = "none"`` their states stay put).
    """
    limits = []
    if free:
        inertias = _effective_inertias(model, qpos, joint_speeds)
        limits += _restraint_limits(model, free, inertias)
    if muscles:
        limits += _activation_limits(model)
    return min(limits, key=lambda limit: limit.step_s, default=None)


def experiment_step_limit(experiment: ExperimentModel, *, muscles: bool) -> StepLimit | None:
    """:func:`largest_stable_step` of a prepared experiment model, at its initial pose."""
    free = [
        FreeCoordinate(
            c, experiment.info.coordinates[c].range, experiment.info.coordinates[c].motion_type != "translational"
        )
        for c in experiment.free
    ]
    speeds = (
        np.column_stack([experiment.initial_qvel({c.name: 1.0}) for c in free])
        if free
        else np.zeros((experiment.model.nv, 0))
    )
    return largest_stable_step(experiment.model, free, experiment.initial_qpos, speeds, muscles=muscles)


def check_step(experiment: ExperimentModel, *, muscles: bool, given: str) -> None:
    """:class:`InputError` if the model's step is above :func:`experiment_step_limit`; ``given`` says where
    the step came from (``--timestep 1``, the experiment's file) for the message."""
    limit = experiment_step_limit(experiment, muscles=muscles)
    step = experiment.model.opt.timestep
    if limit is not None and step > limit.step_s:
        raise InputError(
            f"{given}: above the largest stable RK4 step of this model, {limit.step_s:.3g} s, set by "
            f"the {limit.source}: RK4 is stable while |R(h lambda)| <= 1 for the mode's eigenvalue "
            "lambda (upexdyn_mj/harness/step_limit.py); give a smaller step"
        )
