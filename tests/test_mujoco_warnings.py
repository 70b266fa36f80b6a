"""MuJoCo's own warnings (:mod:`upexdyn_mj.runtime.mujoco_warnings`): an unstable run prints none and
leaves no MUJOCO_LOG.TXT, its error says what went wrong instead, and MuJoCo's handler comes back after."""

from __future__ import annotations

from collections import deque

import mujoco
import numpy as np
import pytest

from converters.osim import read_osim
from upexdyn_mj.errors import SimulationFailed
from upexdyn_mj.harness.experiments import load_experiment, load_family
from upexdyn_mj.harness.models import writer_spec
from upexdyn_mj.harness.mujoco_engine import prepare, simulate_all
from upexdyn_mj.runtime import mujoco_warnings
from upexdyn_mj.runtime.mujoco_warnings import quiet, recent_warnings, use_mujoco_default

HUGE_STEP_S = 0.2
"""module 1's elbow, RK4 on its restraint and gravity: stable at 0.05 s, reset at t = 1 s at 0.2 s (measured)"""


@pytest.fixture(scope="module")
def unstable_elbow(ms41_dir):
    family = load_family("ms41")
    experiment = load_experiment("module1_elbow").for_family(family)
    spec = writer_spec(read_osim(family.model_path(experiment.model, release=None, tutorial33=None)))
    # the harness API, not upexdyn-run: its input checks refuse such a step before any work
    return prepare(spec, free=experiment.free, values={"elbow_flexion": np.deg2rad(40.0)}, timestep_s=HUGE_STEP_S)


def test_an_unstable_run_prints_no_mujoco_warning_and_leaves_no_log(unstable_elbow, tmp_path, monkeypatch, capfd):
    """Two runs at once, in the threads ``simulate_all`` gives them (``mujoco.rollout`` warns from there)."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SimulationFailed) as failure:
        simulate_all([unstable_elbow, unstable_elbow], 5.0, "none", 0.0, after_start=lambda: None)
    out, err = capfd.readouterr()  # MuJoCo writes from C: captured at the file descriptors
    assert "WARNING" not in out + err and "Nan, Inf or huge value" not in out + err
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    assert mujoco.get_mju_user_warning() is None, "MuJoCo's own handler is back after the run"
    message = str(failure.value)
    assert "mjWARN_BADQVEL at DOF 0 (elbow_flexion)" in message
    assert "elbow_flexion speed went non-finite or huge at t = 1.0000 s" in message
    assert "likely cause: the time step (0.2 s); try a smaller --timestep" in message
    assert any("QVEL at DOF 0" in text for text in recent_warnings())


def test_mujoco_default_on_request_prints_and_logs_as_mujoco_does(unstable_elbow, tmp_path, monkeypatch, capfd):
    """The other side of the test above: where the handler is not installed, MuJoCo does print and log."""
    monkeypatch.chdir(tmp_path)
    use_mujoco_default()
    try:
        with pytest.raises(SimulationFailed):
            simulate_all([unstable_elbow], 5.0, "none", 0.0)
    finally:
        use_mujoco_default(False)
    assert "WARNING: Nan, Inf or huge value in QVEL at DOF 0" in capfd.readouterr().err
    assert "QVEL at DOF 0" in (tmp_path / "MUJOCO_LOG.TXT").read_text()


def test_a_handler_of_the_users_own_is_kept_and_hears_the_warnings(unstable_elbow):
    heard: list[str] = []
    mujoco.set_mju_user_warning(heard.append)
    try:
        with pytest.raises(SimulationFailed):
            simulate_all([unstable_elbow], 5.0, "none", 0.0)
        assert mujoco.get_mju_user_warning() == heard.append
    finally:
        mujoco.set_mju_user_warning(None)
    assert heard and "QVEL at DOF 0" in heard[0]


def test_quiet_blocks_nest_and_the_last_to_leave_puts_back_mujocos_handler():
    with quiet():
        assert mujoco.get_mju_user_warning() is mujoco_warnings._record
        with quiet():
            pass
        assert mujoco.get_mju_user_warning() is mujoco_warnings._record
    assert mujoco.get_mju_user_warning() is None


def _module4_wrist():
    family = load_family("ms41")
    return family, load_experiment("module4_wrist").for_family(family)


def test_the_report_row_of_a_run_opensim_fails_too_says_what_is_recorded_of_it():
    """The row's text is the run's own SimulationFailed (summary), with the committed note of OpenSim 4.6
    failing on the same experiment (reference_results/opensim46/ms41/module4_wrist.failed.txt)."""
    from upexdyn_mj.harness.reference_runs import with_recorded_failure
    from upexdyn_mj.report.suite import Entry
    from upexdyn_mj.report.tables import fidelity_table

    family, experiment = _module4_wrist()
    failure = SimulationFailed("the diagnosis with its measurements", "unstable at t = 1.5040 s: a singularity")
    known = with_recorded_failure(failure, family.name, experiment.name)
    entry = Entry("ms41", experiment, None, None, str(known), 0.0, known.summary)
    cell = fidelity_table([entry], "ms41").rows[0][2]
    assert cell.startswith(
        "failed: unstable at t = 1.5040 s: a singularity. OpenSim 4.6 has no run of it either, "
        "as recorded in reference_results/opensim46/ms41/module4_wrist.failed.txt: "
    )
    assert "stops at t = 1.50099 s" in cell and "PL Fiber velocity Newton method did not converge" in cell
    assert str(known).startswith("the diagnosis with its measurements. OpenSim 4.6 has no run of it either")
    unrecorded = with_recorded_failure(failure, family.name, "module4_elbow")
    assert unrecorded is failure, "OpenSim 4.6 ran the module 4 elbow: there is nothing recorded to cite"


@pytest.mark.slow
def test_the_module4_wrist_meets_a_singularity_not_the_time_step(ms41_dir, tmp_path, monkeypatch, capfd):
    """The whole run (1-3 min): MuJoCo resets it near 1.50 s, where OpenSim 4.6 stops too; at a tenth of the
    step the rerun fails again, so the cause is the model, and nothing of MuJoCo's reaches the console."""
    from upexdyn_mj.harness.run import Request, run

    monkeypatch.chdir(tmp_path)
    family, experiment = _module4_wrist()
    with pytest.raises(SimulationFailed) as failure:
        run(Request(experiment=experiment, family=family))
    message, summary = str(failure.value), failure.value.summary
    assert "a singularity of the model" in message and "--timestep" not in message
    assert summary.startswith("unstable at t = 1.50")  # measured 1.5040 s (RK4, 1 ms)
    assert "PL Fiber velocity Newton method did not converge" in summary
    out, err = capfd.readouterr()
    assert "WARNING" not in out + err and not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_warnings_from_rollouts_own_threads_are_recorded_not_printed(tmp_path, monkeypatch, capfd):
    """``mujoco.rollout`` with several MjData steps in threads of its own (no Python thread state): the
    handler still hears each warning there. A spring too stiff for RK4 at 10 ms (tests/test_instability.py)."""
    from mujoco import rollout

    monkeypatch.chdir(tmp_path)
    model = mujoco.MjModel.from_xml_string("""
      <mujoco><option timestep="0.01" gravity="0 0 0" integrator="RK4"/>
        <worldbody><body><joint type="slide" stiffness="1e6"/><geom size="0.1" mass="1"/></body></worldbody>
      </mujoco>""")
    data = mujoco.MjData(model)
    data.qpos[0] = 0.01
    state0 = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    monkeypatch.setattr(mujoco_warnings, "_RECENT", deque(maxlen=mujoco_warnings.KEPT))  # this test's alone
    with quiet():
        rollout.rollout(model, [mujoco.MjData(model) for _ in range(2)], np.tile(state0, (6, 1)), nstep=50)
    out, err = capfd.readouterr()
    assert "WARNING" not in out + err and not (tmp_path / "MUJOCO_LOG.TXT").exists()
    assert len(recent_warnings()) == 6, "one reset per rollout"
    assert all("The simulation is unstable" in text for text in recent_warnings())
