"""A MuJoCo run rolled out a chunk of simulated time at a time, and a chunk MuJoCo resets run again.

A run MuJoCo resets is given up soon after its failure, not at its end. With the path engine once per step
(:mod:`upexdyn_mj.runtime.opensim_paths.between_steps`) a reset chunk is first run again at every stage:
the schutte2014 wrists as is cross ECRL's path jump (306 to 498 mm at flexion -41.05 deg, OpenSim's own
path), which once per step blew them up five or six times in 5 s, and each chunk run again held. A chunk
that fails at every stage too ends this rollout (:func:`upexdyn_mj.harness.mujoco_engine.simulate` then runs
the whole run at every stage, its last resort).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from functools import partial

import mujoco
import numpy as np
from mujoco import rollout

from upexdyn_mj import interrupts
from upexdyn_mj.errors import SimulationFailed
from upexdyn_mj.harness.instability import RESETS, diagnose
from upexdyn_mj.runtime.mujoco_warnings import warning_counts

__all__ = ["CHUNK_S", "rollout_in_chunks"]

CHUNK_S = 0.25
"""simulated time per rollout call: a failed run is found within this much of its failure"""


def rollout_in_chunks(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    state0: np.ndarray,
    controls: np.ndarray | None,
    nstep: int,
    progress: Callable[[float], None] | None = None,
) -> tuple[np.ndarray, tuple[str, ...]]:
    """``state0`` and the ``nstep`` states after it, rolled out :data:`CHUNK_S` of simulated time at a time,
    so that a run MuJoCo resets is given up soon after, not at its end, with what went wrong
    (:func:`upexdyn_mj.harness.instability.diagnose`) in its :class:`SimulationFailed`; and a note for each
    chunk run again.

    Each chunk starts from the last one's state and constraint warm start: the result is the one
    rollout's to the bit (tested). A chunk MuJoCo resets with the path engine once per step is run again
    from its start with the engine at every stage (then once per step again): only a run that fails so too
    is given up.
    """
    per_chunk = max(1, int(round(CHUNK_S / model.opt.timestep)))
    parts = [state0[None]]
    start, warmstart = state0, None
    notes: list[str] = []
    interrupts.reached(state0[0])  # where an interrupted run says it stopped
    for first in range(0, nstep, per_chunk):
        steps = min(per_chunk, nstep - first)
        chunk_controls = None if controls is None else controls[None, first : first + steps]
        states, reset_at = _chunk(model, data, start, chunk_controls, steps, warmstart)
        at_every_stage: Callable[[], AbstractContextManager[None]] = nullcontext
        if reset_at is not None and _engine_once_per_step(data):
            from upexdyn_mj.runtime.opensim_paths.forces import every_stage

            failed_s = float(states[max(reset_at - 1, 0), 0])
            _clear_warnings(data)
            at_every_stage = partial(every_stage, data)
            with at_every_stage():
                states, reset_at = _chunk(model, data, start, chunk_controls, steps, warmstart)
            if reset_at is None:
                notes.append(
                    f"with the path engine once per step MuJoCo reset the run after t = {failed_s:.4f} s; "
                    f"the {steps * model.opt.timestep:g} s from t = {start[0]:.4f} s were run again "
                    "computing every stage, then once per step again"
                )
        parts.append(states)
        if reset_at is not None:
            ran = np.vstack(parts)
            # the first row after the reset (past the end: a bad control in the chunk's last step)
            reset_row = len(ran) - steps + reset_at
            with at_every_stage():  # the failure diagnosed is the one of the chunk's last run
                instability = diagnose(model, data, ran, controls, reset_row)
            raise SimulationFailed(instability.message(), instability.summary())
        start, warmstart = states[-1].copy(), data.qacc_warmstart.copy()[None]
        if progress is not None:
            progress((first + steps) * model.opt.timestep)
        interrupts.reached(start[0])
    interrupts.reached(None)
    return np.vstack(parts), tuple(notes)


def _chunk(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    start: np.ndarray,
    controls: np.ndarray | None,
    steps: int,
    warmstart: np.ndarray | None,
) -> tuple[np.ndarray, int | None]:
    """The ``steps`` states after ``start``, and the index among them of the first after a reset (``steps``:
    a bad control in the last step), or None where MuJoCo reset nothing."""
    states, _ = rollout.rollout(model, data, start, controls, nstep=steps, initial_warmstart=warmstart)
    # MuJoCo resets the data (time back to 0) where it finds a NaN or huge state or acceleration,
    # and rollout stops at the first warning (repeating the state after it)
    stopped = np.diff(np.concatenate([[start[0]], states[0, :, 0]])) <= 0
    if stopped.any():
        return states[0], int(np.argmax(stopped))
    if set(warning_counts(data)) & set(RESETS):
        return states[0], steps
    return states[0], None


def _engine_once_per_step(data: mujoco.MjData) -> bool:
    """Whether the path engine serves ``data`` once per step (the engine is loaded only by runs it serves:
    a run without muscles should not wait for its compiled code)."""
    forces = sys.modules.get("upexdyn_mj.runtime.opensim_paths.forces")
    return forces is not None and forces.once_per_step(data)


def _clear_warnings(data: mujoco.MjData) -> None:
    """Zero ``data``'s warning counters, so that a chunk run again is judged by its own warnings."""
    for kind in range(int(mujoco.mjtWarning.mjNWARNING)):
        data.warning[kind].number = 0
        data.warning[kind].lastinfo = 0
