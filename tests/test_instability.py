"""An unstable run's diagnosis (:mod:`upexdyn_mj.harness.instability`) on small inline models whose cause is
known by construction: a force that turns NaN at a position (the model), a spring too stiff for the step
(the time step), a NaN control and a NaN start (the input)."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
import pytest

from upexdyn_mj.errors import SimulationFailed
from upexdyn_mj.harness.chunks import rollout_in_chunks
from upexdyn_mj.harness.instability import state_names
from upexdyn_mj.runtime.mujoco_warnings import quiet

SLIDER = """
<mujoco>
  <option timestep="{h}" gravity="0 0 0" integrator="RK4"/>
  <worldbody>
    <body><joint name="slider" type="slide" axis="1 0 0" stiffness="{k}"/><geom size="0.1" mass="1"/></body>
  </worldbody>
  <actuator><motor name="push" joint="slider"/></actuator>
</mujoco>
"""


def _run(
    h: float,
    k: float,
    *,
    qpos: float = 0.0,
    qvel: float = 0.0,
    controls: np.ndarray | None = None,
    seconds: float = 1.0,
    passive: Callable[[mujoco.MjModel, mujoco.MjData], None] | None = None,
) -> str:
    """The message of the run's SimulationFailed (the test fails if the run holds); ``passive``: the
    ``mjcb_passive`` while it runs (set after compiling: MuJoCo's compiler runs the callback too)."""
    model = mujoco.MjModel.from_xml_string(SLIDER.format(h=h, k=k))
    data = mujoco.MjData(model)
    data.qpos[0], data.qvel[0] = qpos, qvel
    state0 = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.set_mjcb_passive(passive)
    try:
        with quiet(), pytest.raises(SimulationFailed) as failure:
            rollout_in_chunks(model, data, state0, controls, int(round(seconds / h)))
    finally:
        mujoco.set_mjcb_passive(None)
    return str(failure.value)


def test_a_force_turning_nan_past_a_position_is_the_model_whatever_the_step():
    """At 1 m/s the slider passes 0.5 m at t = 0.5 s, where the passive force turns NaN: the rerun at a
    tenth of the step fails there too."""

    def nan_past_half_a_metre(m, d):
        if d.qpos[0] > 0.5:
            d.qfrc_passive[0] = np.nan

    message = _run(1e-3, 0.0, qvel=1.0, passive=nan_past_half_a_metre)
    # RK4's stages past 0.5 m in the step to t = 0.5 s make its speed NaN: mj_checkVel flags the next step
    assert "mjWARN_BADQVEL at DOF 0 (slider)" in message
    assert "slider speed went non-finite or huge at t = 0.5000 s (every state finite at t = 0.4990 s)" in message
    assert "no growth before it" in message
    assert "at 0.0001 s, it fails at t = 0.5000 s too" in message
    assert "likely cause: a singularity of the model" in message and "--timestep" not in message


def test_a_spring_too_stiff_for_rk4_at_the_step_is_the_time_step():
    """omega = sqrt(k / m) = 1000 rad/s: omega h = 10 at 10 ms, beyond classical RK4's 2.83 (the state grows
    |R(10 i)| = |1 - 10^2/2 + 10^4/24 + i (10 - 10^3/6)| = 400 times a step), and 1 at the rerun's 1 ms."""
    message = _run(1e-2, 1e6, qpos=0.01)
    assert "slider speed 0 -> 5.97e+08 m/s in 3 steps from t = 0.0000 s" in message  # 10 m/s x 400^3
    assert "at 0.001 s, it holds" in message
    assert "likely cause: the time step (0.01 s); try a smaller --timestep" in message


def test_a_nan_control_is_the_input():
    controls = np.zeros((1000, 1))
    controls[300:] = np.nan
    message = _run(1e-3, 0.0, controls=controls)
    assert "mjWARN_BADCTRL at actuator 0 (push)" in message
    assert "the control of push went non-finite or huge at t = 0.3000 s" in message
    assert "likely cause: the run's input" in message


def test_a_nan_start_is_the_input():
    message = _run(1e-3, 0.0, qpos=np.nan)
    assert "mjWARN_BADQPOS at qpos 0 (slider)" in message
    assert "slider went non-finite or huge at t = 0.0000 s (from the start)" in message
    assert "the start state is already non-finite or huge" in message and "likely cause: the run's input" in message


def test_state_names_follow_the_full_physics_state():
    model = mujoco.MjModel.from_xml_string(SLIDER.format(h=1e-3, k=0.0))
    assert state_names(model) == ["time", "slider", "slider speed"]  # the motor has no act
    assert len(state_names(model)) == mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
