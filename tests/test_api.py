"""The public API: a converted MJCF stepped with plain mujoco.mj_step and mujoco.rollout."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import REPO
from mujoco import rollout

import upexdyn_mj
from converters.mjcf import write_mjcf
from converters.mjcf.save import save_mjcf
from converters.osim import read_osim

DEMO_MJCF = REPO / "assets" / "mjcf" / "demo_arm.xml"


def test_load_restores_the_exact_inertias_the_compiler_refuses(ms41_dir, tmp_path):
    source = read_osim(ms41_dir / "MOBL_ARMS_module1_nomuscles.osim")
    path = save_mjcf(write_mjcf(source).spec, tmp_path / "ms41.xml")
    plain, exact = mujoco.MjModel.from_xml_path(str(path)), upexdyn_mj.load(path)
    scapula = exact.body("scapula").id
    assert not np.allclose(plain.body_inertia[scapula], exact.body_inertia[scapula], rtol=1e-6)
    tensor = source.body("scapula").inertia_matrix
    # the triangle inequality fails: no valid MJCF <inertial> holds this tensor, only the restored model
    moments = np.sort(np.linalg.eigvalsh(tensor))
    assert moments[2] > moments[0] + moments[1]
    np.testing.assert_allclose(np.sort(exact.body_inertia[scapula]), moments, rtol=1e-12)


def test_installed_applies_the_restraints_only_inside_the_block():
    model = upexdyn_mj.load(DEMO_MJCF)
    info = upexdyn_mj.describe(upexdyn_mj.load_spec(DEMO_MJCF))
    restraint = info.restraints[0]
    coordinate = info.coordinates[restraint.coordinate]
    data = mujoco.MjData(model)
    upper = restraint.parameters[0]
    data.qpos[model.joint(coordinate.joint).qposadr[0]] = coordinate.to_qpos(upper + 0.2)  # past the upper limit
    mujoco.mj_forward(model, data)
    assert not data.qfrc_passive.any()
    with upexdyn_mj.installed(model, data):
        mujoco.mj_forward(model, data)
        inside = data.qfrc_passive[model.joint(coordinate.joint).dofadr[0]]
    mujoco.mj_forward(model, data)
    assert inside * coordinate.slope < 0  # pushes back below the limit
    assert not data.qfrc_passive.any(), "the previous (no) callback is back after the block"


def test_mj_step_and_rollout_run_the_muscles_alike(tutorial33_dir, tmp_path):
    """A whole 50-muscle model in plain MuJoCo: mj_step in a loop and mujoco.rollout give the same states."""
    source = read_osim(tutorial33_dir / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim")
    path = save_mjcf(write_mjcf(source).spec, tmp_path / "schutte2014.xml")
    model = upexdyn_mj.load(path)
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.timestep = 5e-4
    assert model.nu == 50
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("default").id)
    steps = 200
    with upexdyn_mj.installed(model, data):
        upexdyn_mj.equilibrate(model, data, activation=0.2)
        data.ctrl[:] = 0.5
        mujoco.mj_forward(model, data)
        assert np.all(data.actuator_force <= 0) and np.abs(data.actuator_force).max() > 1.0  # muscles pull, never push
        what = mujoco.mjtState.mjSTATE_FULLPHYSICS
        start = np.empty(mujoco.mj_stateSize(model, what))
        mujoco.mj_getState(model, data, start, what)
        controls = np.tile(data.ctrl, (steps, 1))
        rolled, _ = rollout.rollout(model, data, start, controls[None], nstep=steps)  # data is its scratch
        mujoco.mj_setState(model, data, start, what)
        for _ in range(steps):
            mujoco.mj_step(model, data)
        stepped = np.empty_like(start)
        mujoco.mj_getState(model, data, stepped, what)
    # not bit for bit: a relaxed fibre's root search starts from the last evaluation's root (per-data
    # scratch), which mj_setState does not reset; roots are found to 1e-14, so states agree to ~1e-12
    np.testing.assert_allclose(rolled[0, -1], stepped, rtol=1e-10, atol=1e-11)
    assert np.abs(stepped[1 : 1 + model.nq] - start[1 : 1 + model.nq]).max() > 1e-4, "the arm moved"
    assert np.abs(stepped[-model.na :] - start[-model.na :]).max() > 1e-3, "activations rose toward 0.5"


def test_two_data_installed_at_once_do_not_share_state():
    model = upexdyn_mj.load(DEMO_MJCF)
    first, second = mujoco.MjData(model), mujoco.MjData(model)
    second.qvel[:] = 0.5
    with upexdyn_mj.installed(model, first), upexdyn_mj.installed(model, second):
        for _ in range(50):
            mujoco.mj_step(model, first)
            mujoco.mj_step(model, second)
    alone = mujoco.MjData(model)
    with upexdyn_mj.installed(model, alone):
        for _ in range(50):
            mujoco.mj_step(model, alone)
    np.testing.assert_array_equal(first.qpos, alone.qpos)
    assert not np.array_equal(second.qpos, alone.qpos)


def test_unknown_attribute_and_missing_file_are_clear():
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        upexdyn_mj.nothing  # noqa: B018
    with pytest.raises(upexdyn_mj.UpexdynError, match="no such MJCF file"):
        upexdyn_mj.load("no/such/file.xml")


def test_convert_writes_the_mjcf_in_one_pass_without_opensim(tmp_path):
    """``upexdyn_mj.convert`` reads, writes and saves without OpenSim by default: in a fresh process it never
    imports ``opensim`` (the fit, which needs it, is opt-in), and what it saves is what it returns."""
    import subprocess
    import sys

    from conftest import DEMO_OSIM

    out = tmp_path / "demo.xml"
    script = (
        "import sys, upexdyn_mj; c = upexdyn_mj.convert(sys.argv[1], sys.argv[2]); "
        "print(c.source is not None, c.path_fit is None, 'opensim' in sys.modules)"
    )
    done = subprocess.run(
        [sys.executable, "-c", script, str(DEMO_OSIM), str(out)], capture_output=True, text=True, check=True
    )
    assert done.stdout.split() == ["True", "True", "False"]
    model = upexdyn_mj.load(out)
    conversion = upexdyn_mj.convert(DEMO_OSIM)
    compiled = conversion.spec.compile()
    assert (model.nq, model.nu, model.ntendon) == (compiled.nq, compiled.nu, compiled.ntendon)
    assert compiled.ntendon == len(conversion.source.paths) > 0
    assert [t.data for t in conversion.spec.texts if t.name == "paths:default"] == ["opensim"]


def test_convert_refuses_an_existing_output_and_bad_inputs_and_writes_nothing(tmp_path):
    from conftest import DEMO_OSIM

    out = tmp_path / "demo.xml"
    out.write_text("mine")
    with pytest.raises(upexdyn_mj.UpexdynError, match="exists"):
        upexdyn_mj.convert(DEMO_OSIM, out)
    assert out.read_text() == "mine"
    with pytest.raises(upexdyn_mj.UpexdynError, match="no such model file"):
        upexdyn_mj.convert(tmp_path / "missing.osim")
    with pytest.raises(upexdyn_mj.UpexdynError, match="unknown model file type"):
        upexdyn_mj.convert(out)
    with pytest.raises(upexdyn_mj.UpexdynError, match="paths='exact'.*must be one of"):
        upexdyn_mj.convert(DEMO_OSIM, tmp_path / "other.xml", paths="exact")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demo.xml"]
