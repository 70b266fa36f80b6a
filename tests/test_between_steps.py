"""The path engine once per RK4 step: a path carried over between its exact computations.

The carry-over (:mod:`upexdyn_mj.runtime.opensim_paths.between_steps`) is checked on a length with a
known form, then in a run against the same run computed at every evaluation.
"""

from __future__ import annotations

import numpy as np
import pytest

from upexdyn_mj.runtime.opensim_paths.between_steps import (
    MAX_STEP,
    STATE_COLUMNS,
    carried,
    due,
    record_exact,
)

H = 1e-3  # s: the step

# L(q) = a + b q + c q^2 in one coordinate, Q = -dL/dq: a moment arm changing 2c = 40 mm per rad
_A, _B, _C = 0.25, 0.02, 0.02


def _length(q: float) -> float:
    return _A + _B * q + _C * q * q


def _force(q: float) -> np.ndarray:
    return np.array([-(_B + 2 * _C * q)])


class _Path:
    """One actuator's carry-over arrays, as the registration keeps them."""

    def __init__(self) -> None:
        self.state = np.zeros(STATE_COLUMNS)
        self.qe, self.qp, self.Qe, self.Qp = (np.zeros(1) for _ in range(4))
        self.dof_qpos = np.zeros(1, dtype=np.int64)

        self.time_s = 0.0

    def exact(self, q: float, after_s: float = H) -> None:
        self.time_s += after_s
        record_exact(
            self.state,
            self.time_s,
            _length(q),
            _force(q),
            self.qe,
            self.qp,
            self.Qe,
            self.Qp,
            np.array([q]),
            self.dof_qpos,
            H,
        )

    def carry(self, q: float) -> tuple[bool, float, float]:
        out = np.zeros(1)
        done, length = carried(
            self.state, self.time_s + H / 2, H, out, self.qe, self.qp, self.Qe, self.Qp, np.array([q]), self.dof_qpos
        )
        return done, length, float(out[0])


def test_carried_force_is_exact_and_length_second_order_for_a_quadratic_length():
    path = _Path()
    h = 2e-3  # rad: one 1 ms step at 2 rad/s
    path.exact(0.3 - h)
    path.exact(0.3)
    for dq in (0.5 * h, h, -0.5 * h):
        done, length, force = path.carry(0.3 + dq)
        assert done
        # the secant of a linear Q is Q itself: only round-off
        assert force == pytest.approx(_force(0.3 + dq)[0], abs=1e-15)
        # the length's secant through q_p, q_e misses c dq (dq + h), 2e-7 m at dq = h
        assert abs(length - _length(0.3 + dq)) == pytest.approx(abs(_C * dq * (dq + h)), rel=1e-6)


def test_without_a_previous_exact_pose_the_force_is_held():
    path = _Path()
    path.exact(0.3)
    done, length, force = path.carry(0.301)
    assert done
    assert force == _force(0.3)[0]
    assert length == pytest.approx(_length(0.3) - _force(0.3)[0] * 0.001, abs=1e-15)


def test_too_far_from_the_exact_pose_is_computed_again():
    path = _Path()
    path.exact(0.3 - 1e-3)
    path.exact(0.3)
    assert not path.carry(0.3 + 1.01 * MAX_STEP)[0]
    assert path.carry(0.3 + 0.99 * MAX_STEP)[0]


def test_a_jump_between_the_exact_poses_gives_no_secant():
    path = _Path()
    path.exact(0.0)
    path.exact(0.3)  # a restart elsewhere, not the last step
    _, _, force = path.carry(0.301)
    assert force == _force(0.3)[0]


def test_exact_poses_not_one_step_apart_give_no_secant():
    path = _Path()
    path.exact(0.2999)
    path.exact(0.3, after_s=0.0)  # computed again at the same time (a reset to the same pose)
    assert path.carry(0.301)[2] == _force(0.3)[0]
    path.exact(0.3001, after_s=3 * H)  # after a gap
    assert path.carry(0.301)[2] == _force(0.3001)[0]


def test_rk4s_last_stage_is_due_and_a_step_back_in_time_too():
    state = np.zeros(STATE_COLUMNS)
    assert due(state, 0.0, H)  # nothing computed yet
    state[0], state[1] = 0.0, 1.0  # q_e computed at t = 0
    stages = [0.0, H / 2, H / 2, H]  # the evaluations of RK4's first step
    assert [due(state, t, H) for t in stages] == [False, False, False, True]
    assert due(state, -H, H)  # mj_resetData, mj_setState to an earlier time
    assert due(state, 0.0, 0.0)  # no step: every evaluation exact


@pytest.fixture(scope="module")
def elbow_experiment(release_dir):
    from converters.mjcf import write_mjcf
    from converters.osim import read_osim
    from upexdyn_mj.harness.mujoco_engine import prepare

    path = (
        release_dir
        / "Benchmarking Simulations"
        / "3.3 Model with Millard-Schutte Matched Curves"
        / "MOBL_ARMS_module2_4_allmuscles.osim"
    )
    experiment = prepare(
        write_mjcf(read_osim(path)).spec,
        free=["elbow_flexion"],
        values={"shoulder_elv": np.radians(25.0), "elbow_flexion": np.radians(15.0)},
    )
    experiment.paths = "opensim"
    return experiment


def test_a_run_with_paths_once_per_step_follows_the_run_computing_them_every_stage(elbow_experiment):
    """Module 2's elbow falling for 1 s: the carry-over moves it by 1.0e-4 deg (measured; the bound
    allows 10x), against 0.002 deg RMSE between MuJoCo and OpenSim 4.6 over the 5 s run; and it is not
    the same run, so the carry-over is in use."""
    from upexdyn_mj.harness.mujoco_engine import simulate

    runs = {}
    for evaluation in ("stage", "step"):
        elbow_experiment.path_evaluation = evaluation
        runs[evaluation] = simulate(elbow_experiment, duration_s=1.0, muscles="passive", activation=0.0)
    gap_deg = np.degrees(np.abs(runs["step"].coordinates["elbow_flexion"] - runs["stage"].coordinates["elbow_flexion"]))
    assert 0.0 < gap_deg.max() < 1e-3


def _resetting_first_chunk(monkeypatch, *, every_time: bool = False) -> list[bool]:
    """Make MuJoCo appear to reset the first chunk run with the engine once per step (every chunk, with
    ``every_time``); returns, per chunk rolled out, whether the engine ran once per step."""
    from upexdyn_mj.harness import chunks
    from upexdyn_mj.runtime.opensim_paths.forces import once_per_step

    calls: list[bool] = []
    chunk = chunks._chunk

    def resetting(model, data, start, controls, steps, warmstart):
        calls.append(once_per_step(data))
        states, reset_at = chunk(model, data, start, controls, steps, warmstart)
        if every_time or (calls[-1] and calls.count(True) == 1):
            return states, 5
        return states, reset_at

    monkeypatch.setattr(chunks, "_chunk", resetting)
    return calls


def test_a_chunk_reset_once_per_step_is_run_again_at_every_stage_alone_and_the_run_says_so(
    elbow_experiment, monkeypatch
):
    """Only the chunk MuJoCo reset is simulated again, at every stage; then the run goes on once per step
    (it is not the run at every stage), and its note says when and what was run again."""
    from upexdyn_mj.harness.chunks import CHUNK_S
    from upexdyn_mj.harness.mujoco_engine import simulate

    elbow_experiment.path_evaluation = "stage"
    stage = simulate(elbow_experiment, duration_s=2 * CHUNK_S, muscles="passive", activation=0.0)
    calls = _resetting_first_chunk(monkeypatch)
    elbow_experiment.path_evaluation = "step"
    run = simulate(elbow_experiment, duration_s=2 * CHUNK_S, muscles="passive", activation=0.0)
    assert calls == [True, False, True]  # the first chunk, again at every stage, the second once per step
    assert run.path_evaluation == "step" and "run again computing every stage" in run.notes[0]
    first = len(run.time_s) // 2 + 1  # the state0 row and the first chunk's
    gap_deg = np.degrees(np.abs(run.coordinates["elbow_flexion"] - stage.coordinates["elbow_flexion"]))
    # the first chunk is the run at every stage (the failed attempt left its wraps' previous results and the
    # fibre solves' guesses, which move only round-off); the second carries over again
    assert gap_deg[:first].max() < 1e-9
    assert 0.0 < gap_deg[first:].max() < 1e-3


def test_a_chunk_reset_at_every_stage_too_is_the_whole_run_at_every_stage_and_no_more(elbow_experiment, monkeypatch):
    from upexdyn_mj.errors import SimulationFailed
    from upexdyn_mj.harness import chunks
    from upexdyn_mj.harness.mujoco_engine import simulate

    calls = _resetting_first_chunk(monkeypatch, every_time=True)
    diagnosed = []

    class _Diagnosis:
        def message(self) -> str:
            return "MuJoCo found the simulation unstable at t = 0.0050 s"

        def summary(self) -> str:
            return "unstable at t = 0.0050 s"

    monkeypatch.setattr(chunks, "diagnose", lambda *a: diagnosed.append(a[4]) or _Diagnosis())
    elbow_experiment.path_evaluation = "step"
    with pytest.raises(SimulationFailed, match="0.0050 s"):
        simulate(elbow_experiment, duration_s=0.5, muscles="passive", activation=0.0)
    # once per step, then that chunk at every stage; then, the last resort, the whole run at every stage
    assert calls == [True, False, False]
    assert diagnosed == [1 + 5, 1 + 5]  # the reset row of the chunk run again, after the start state's row
    calls.clear()
    elbow_experiment.path_evaluation = "stage"
    with pytest.raises(SimulationFailed):  # at every stage already: nothing left to try
        simulate(elbow_experiment, duration_s=0.5, muscles="passive", activation=0.0)
    assert calls == [False]


def test_every_stage_computes_every_evaluation_then_carries_over_afresh(elbow_experiment):
    import mujoco

    from upexdyn_mj.runtime.install import installed
    from upexdyn_mj.runtime.opensim_paths.forces import _schedule, every_stage, once_per_step

    model = elbow_experiment.model
    data = mujoco.MjData(model)
    data.qpos[:] = elbow_experiment.initial_qpos
    with installed(model, data, paths="opensim", path_evaluation="step"):
        for _ in range(3):
            mujoco.mj_step(model, data)
        step, states = _schedule(data)
        assert once_per_step(data) and step[0] == model.opt.timestep and states[:, 1].any()
        with every_stage(data):
            assert not once_per_step(data)
        assert once_per_step(data) and step[0] == model.opt.timestep
        assert not states[:, 1].any()  # no q_e: each path's next evaluation is exact
    other = mujoco.MjData(model)
    with every_stage(other):  # not registered: nothing to change
        assert not once_per_step(other)


def test_extra_forward_calls_between_steps_change_nothing(elbow_experiment):
    """The schedule follows simulation time, not a count of evaluations: a viewer's or a sensor reader's
    ``mj_forward`` after each step leaves the run as it was (to round-off)."""
    import mujoco

    from upexdyn_mj.runtime.install import installed

    model = elbow_experiment.model
    finals = []
    for extra in (False, True):
        data = mujoco.MjData(model)
        data.qpos[:] = elbow_experiment.initial_qpos
        with installed(model, data, paths="opensim", path_evaluation="step"):
            mujoco.mj_forward(model, data)
            for _ in range(300):
                mujoco.mj_step(model, data)
                if extra:
                    mujoco.mj_forward(model, data)
        finals.append(data.qpos.copy())
    assert np.abs(finals[0] - finals[1]).max() < 1e-12


def test_a_model_running_its_recorded_paths_is_known_to_run_the_engine(elbow_experiment):
    """``paths`` None means the file's ``paths:default`` (opensim for a conversion by this version), and
    the run says how the engine ran, as for an explicit ``opensim``."""
    from dataclasses import replace

    from upexdyn_mj.harness.mujoco_engine import simulate

    run = simulate(
        replace(elbow_experiment, paths=None, path_evaluation="step"),
        duration_s=0.01,
        muscles="passive",
        activation=0.0,
    )
    assert run.path_evaluation == "step"
