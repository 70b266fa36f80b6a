"""Why MuJoCo reset a run, measured from the run itself: which state went bad, when, and the likely cause.

MuJoCo resets a run (``mj_resetData``) where a qpos, qvel or qacc is NaN, infinite or beyond
``mjMAXVAL`` (1e10), and counts it in ``mjData.warning``. From the states recorded up to the reset
:func:`diagnose` finds the first state quantity to go non-finite or huge, and where the motion left its
normal range: the speeds beyond :data:`WILD` times their median over the run so far. Then it tells the
three causes apart by what they do:

- ``input``: the start state or a control is already non-finite or huge;
- ``timestep``: run again over the last stretch with a step :data:`FINER` times smaller, the run holds
  (an explicit integrator beyond its stability: the state grows by a like factor step after step);
- ``model``: at the finer step it fails again at about the same time: a force of the model that jumps or
  turns non-finite within one step whatever the step (a muscle's fibre-velocity solve that fails, a path
  that does), which a smaller ``--timestep`` does not cure.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np
from mujoco import rollout

from upexdyn_mj.runtime.mujoco_warnings import warning_counts

__all__ = ["Instability", "diagnose", "state_names", "HUGE", "WILD", "FINER", "RESETS"]

HUGE = 1e10
"""MuJoCo's ``mjMAXVAL``: beyond it ``mj_checkPos``/``Vel``/``Acc`` treat a value as bad"""
WILD = 10.0
"""speeds beyond this many times their median over the run so far count as the blow-up"""
FINER = 10
"""the finer step of the rerun is the run's step over this"""
_LEAD_STEPS = 20
"""the rerun starts this many steps before the blow-up (from the start in a shorter run)"""
_RERUN_STEPS = 2000
"""the rerun covers at most this many of the run's steps (times :data:`FINER` steps of its own)"""
_SAME_TIME_STEPS = 5
"""a rerun failing within this many of the run's steps of the first failure fails "at the same time\""""
RESETS = ("mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC", "mjWARN_BADCTRL")
"""the warnings that end a run: MuJoCo resets it (bad state or acceleration) or zeroes every control"""


@dataclass(frozen=True)
class Instability:
    """A run MuJoCo reset, as measured; times [s]."""

    flagged: str
    """what MuJoCo flagged, e.g. ``mjWARN_BADQACC at DOF 0 (deviation)``"""
    first_bad: str
    """the state quantities first non-finite or huge, or the flagged DOF's acceleration"""
    last_finite_s: float | None
    """the last recorded time every state quantity was finite and below :data:`HUGE` (None: not even the start)"""
    first_bad_s: float
    growth: str
    """how the motion left its normal range, e.g. ``flexion speed 4.03 -> 6.21e+07 rad/s in 7 steps from
    t = 1.4970 s, first ECRB/fiber_length 0.0557 -> 0.101 m in the first step``"""
    cause: str
    """``input``, ``timestep`` or ``model``"""
    evidence: str
    """what shows the cause (the bad input, or the rerun at the finer step)"""
    timestep_s: float

    def summary(self) -> str:
        """The diagnosis in a line: when, what, and the likely cause."""
        cause = {
            "input": "bad input",
            "timestep": f"the time step ({self.timestep_s:g} s)",
            "model": "a singularity of the model, not the time step",
        }[self.cause]
        return f"unstable at t = {self.first_bad_s:.4f} s ({self.first_bad}): {cause} ({self.evidence})"

    def message(self) -> str:
        advice = {
            "input": "likely cause: the run's input; check the states and controls given",
            "timestep": f"likely cause: the time step ({self.timestep_s:g} s); try a smaller --timestep",
            "model": "likely cause: a singularity of the model (a force that jumps or turns non-finite within a "
            "step: a muscle's fibre-velocity solve or a path failing), not the time step",
        }[self.cause]
        finite = (
            "from the start" if self.last_finite_s is None else f"every state finite at t = {self.last_finite_s:.4f} s"
        )
        return "; ".join(
            part
            for part in (
                f"MuJoCo found the simulation unstable and reset it ({self.flagged}): {self.first_bad} went non-finite "
                f"or huge at t = {self.first_bad_s:.4f} s ({finite})",
                self.growth,
                self.evidence,
                advice,
            )
            if part
        )


def state_names(model: mujoco.MjModel) -> list[str]:
    """Names of the ``mjSTATE_FULLPHYSICS`` columns that :func:`diagnose` reads: time, then each joint's
    qpos (``<joint>``; ``<joint>[k]`` for a joint of several), qvel (``<joint> speed``) and act
    (``<actuator>/activation``, ``<actuator>/fiber_length``, OpenSim's state names)."""
    names = ["time"]
    qpos_names, dof_names = [""] * model.nq, [""] * model.nv
    for j in range(model.njnt):
        joint = model.joint(j)
        nq = _width(model.nq, model.jnt_qposadr, j)
        nv = _width(model.nv, model.jnt_dofadr, j)
        for k in range(nq):
            qpos_names[model.jnt_qposadr[j] + k] = joint.name if nq == 1 else f"{joint.name}[{k}]"
        for k in range(nv):
            dof_names[model.jnt_dofadr[j] + k] = f"{joint.name} speed" if nv == 1 else f"{joint.name}[{k}] speed"
    act_names = [""] * model.na
    for i in range(model.nu):
        adr, n = model.actuator_actadr[i], model.actuator_actnum[i]
        for k in range(n):
            state = ("activation", "fiber_length")[k] if n <= 2 else f"act[{k}]"
            act_names[adr + k] = f"{model.actuator(i).name}/{state}"
    return names + qpos_names + dof_names + act_names


def _width(total: int, addresses: np.ndarray, j: int) -> int:
    later = [a for a in addresses if a > addresses[j]]
    return int((min(later) if later else total) - addresses[j])


def _bad(values: np.ndarray) -> np.ndarray:
    return ~np.isfinite(values) | (np.abs(values) > HUGE)


def diagnose(
    model: mujoco.MjModel, data: mujoco.MjData, states: np.ndarray, controls: np.ndarray | None, reset_row: int
) -> Instability:
    """The run's states ``(n, nstate)`` in ``mjSTATE_FULLPHYSICS`` (row 0 the start) and its controls
    ``(n - 1, nu)`` or None; ``reset_row``: the first row after MuJoCo's reset. ``data`` holds the warning
    counters of the rollout that reset, and the callbacks of the run are installed on it (the rerun at
    the finer step uses it, and leaves it at an unspecified state).
    """
    names = state_names(model)
    run = states[:reset_row]
    h = float(model.opt.timestep)
    counts = warning_counts(data)
    flagged = _flagged(model, counts)
    bad_rows = np.flatnonzero(_bad(run[:, 1 : len(names)]).any(axis=1))
    bad_steps = np.flatnonzero(_bad(controls).any(axis=1)) if controls is not None else np.array([], int)
    if len(bad_rows) and bad_rows[0] == 0:
        first_bad = _listed([names[1 + c] for c in np.flatnonzero(_bad(run[0, 1 : len(names)]))])
        return Instability(
            flagged, first_bad, None, float(run[0, 0]), "", "input", "the start state is already non-finite or huge", h
        )
    last = int(bad_rows[0]) - 1 if len(bad_rows) else len(run) - 1
    if controls is not None and len(bad_steps) and bad_steps[0] <= last:
        step = int(bad_steps[0])
        actuator = model.actuator(int(np.flatnonzero(_bad(controls[step]))[0])).name
        return Instability(
            flagged,
            f"the control of {actuator}",
            float(run[step, 0]),
            float(run[step, 0]),
            "",
            "input",
            "the controls given are non-finite or huge there",
            h,
        )
    if len(bad_rows):
        first_bad = _listed([names[1 + c] for c in np.flatnonzero(_bad(run[last + 1, 1 : len(names)]))])
        first_bad_s = float(run[last + 1, 0])
    else:  # finite states with a bad acceleration (mj_checkAcc): the flagged DOF's
        dof = counts.get("mjWARN_BADQACC", (0, -1))[1]
        first_bad = f"the acceleration of {model.joint(model.dof_jntid[dof]).name}" if dof >= 0 else "no state"
        first_bad_s = float(run[last, 0])
    last_finite_s = float(run[last, 0])
    onset, growth = _growth(model, run[: last + 1], names)
    evidence, cause = _rerun(
        model, data, states, controls, max(0, onset - _LEAD_STEPS, last - _RERUN_STEPS), first_bad_s
    )
    return Instability(flagged, first_bad, last_finite_s, first_bad_s, growth, cause, evidence, h)


def _flagged(model: mujoco.MjModel, counts: dict[str, tuple[int, int]]) -> str:
    out = []
    for name, (_, index) in counts.items():
        if name in ("mjWARN_BADQVEL", "mjWARN_BADQACC"):
            out.append(f"{name} at DOF {index} ({model.joint(model.dof_jntid[index]).name})")
        elif name == "mjWARN_BADQPOS":
            joint = int(np.flatnonzero(model.jnt_qposadr <= index)[-1]) if model.njnt else 0
            out.append(f"{name} at qpos {index} ({model.joint(joint).name})")
        elif name == "mjWARN_BADCTRL":
            out.append(f"{name} at actuator {index} ({model.actuator(index).name})")
        else:
            out.append(f"{name} ({index})")
    return "; ".join(out) or "no MuJoCo warning"


def _listed(names: list[str], most: int = 3) -> str:
    return ", ".join(names[:most]) + (f" and {len(names) - most} more" if len(names) > most else "")


def _growth(model: mujoco.MjModel, run: np.ndarray, names: list[str]) -> tuple[int, str]:
    """The row where the speeds left their normal range (beyond :data:`WILD` times their median over the
    rows before), and a line saying how they grew from there, and which muscle state jumped most (by its
    own value) in the first of those steps."""
    qvel = slice(1 + model.nq, 1 + model.nq + model.nv)
    speeds = np.abs(run[:, qvel]).max(axis=1) if model.nv else np.zeros(len(run))
    normal = float(np.median(speeds[: max(1, len(run) - _LEAD_STEPS)]))
    wild = speeds > WILD * max(normal, 1e-9)
    onset = len(run) - 1  # without wild speeds: the last row, the failure came within a step
    while wild[-1] and onset > 0 and wild[onset - 1]:
        onset -= 1
    before, end = max(onset - 1, 0), len(run) - 1
    dof = int(np.argmax(np.abs(run[end, qvel]))) if model.nv else 0
    column = qvel.start + dof
    steps = end - before
    unit = "m/s" if model.jnt_type[model.dof_jntid[dof]] == mujoco.mjtJoint.mjJNT_SLIDE else "rad/s"
    if not wild[-1]:
        return onset, (
            f"no growth before it: every speed within {WILD:g} times its median, {names[column]} "
            f"{abs(run[end, column]):.3g} {unit} at t = {run[end, 0]:.4f} s"
        )
    text = (
        f"{names[column]} {abs(run[before, column]):.3g} -> {abs(run[end, column]):.3g} {unit} "
        f"in {steps} step{'s' * (steps != 1)} from t = {run[before, 0]:.4f} s"
    )
    acts = run[before : end + 1, 1 + model.nq + model.nv :]
    if acts.shape[1] and len(acts) > 1:
        jump = np.abs(np.diff(acts[:2], axis=0)[0]) / np.maximum(np.abs(acts[0]), 1e-12)
        k = int(np.argmax(jump))
        if jump[k] > 0.1:  # a tenth of itself in one step: more than any muscle state moves smoothly
            column = 1 + model.nq + model.nv + k
            unit = " m" if names[column].endswith("/fiber_length") else ""
            text += f", first {names[column]} {acts[0, k]:.3g} -> {acts[1, k]:.3g}{unit} in the first step"
    return onset, text


def _rerun(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    states: np.ndarray,
    controls: np.ndarray | None,
    row: int,
    failed_s: float,
) -> tuple[str, str]:
    """Roll out again from ``row`` at the step over :data:`FINER` to :data:`_SAME_TIME_STEPS` steps past
    the failure: (what happened, ``timestep`` if it held, else ``model``)."""
    h = float(model.opt.timestep)
    coarse = int(round((failed_s - states[row, 0]) / h)) + _SAME_TIME_STEPS
    fine_controls = None
    if controls is not None:
        span = controls[row : row + coarse]
        span = np.vstack([span, np.repeat(span[-1:], coarse - len(span), axis=0)])
        fine_controls = np.repeat(span, FINER, axis=0)[None]  # each step's control held over its part
    finer = copy.copy(model)  # not the run's own: another thread may be running it
    finer.opt.timestep = h / FINER
    start = f"run again from t = {states[row, 0]:.4f} s at {h / FINER:g} s"
    try:
        fine, _ = rollout.rollout(finer, data, states[row], fine_controls, nstep=coarse * FINER)
    except Exception as error:  # the diagnosis must not hide the failure it explains
        return f"{start}, it could not run ({error}); the step is not ruled out", "timestep"
    times = np.concatenate([[states[row, 0]], fine[0, :, 0]])
    held = bool(np.all(np.diff(times) > 0)) and not _bad(fine[0, :, 1:]).any()
    if held:
        return f"{start}, it holds to t = {times[-1]:.4f} s", "timestep"
    at = float(times[int(np.argmax((np.diff(times) <= 0) | _bad(fine[0, :, 1:]).any(axis=1)))])
    if at < failed_s - _SAME_TIME_STEPS * h:
        return f"{start}, it fails earlier, at t = {at:.4f} s", "model"
    return f"{start}, it fails at t = {at:.4f} s too", "model"
