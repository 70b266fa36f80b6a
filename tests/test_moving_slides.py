"""Models without the moving path points' slides: the degrees of freedom and equalities go, the path
engine's lengths and forces stay what they were, and nothing runs MuJoCo's tendons on them."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import MS41, REPO

import upexdyn_mj
from converters.mjcf import write_mjcf
from converters.mjcf.save import save_mjcf
from converters.osim import read_osim
from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.mujoco_engine import prepare
from upexdyn_mj.runtime.model_info import describe
from upexdyn_mj.runtime.moving_slides import moving_point_bodies, slides_dropped

DEMO_MJCF = REPO / "assets" / "mjcf" / "demo_arm.xml"
MODULE2_4 = MS41.parent / "3.3 Model with Millard-Schutte Matched Curves" / "MOBL_ARMS_module2_4_allmuscles.osim"


@pytest.fixture(scope="module")
def demo():
    """The committed demo arm conversion, loaded both ways: a moving point and a conditional point made to
    slide onto its neighbour, three slides each."""
    return DEMO_MJCF, upexdyn_mj.load(DEMO_MJCF), upexdyn_mj.load(DEMO_MJCF, moving_slides=False)


@pytest.fixture(scope="module")
def module2_4(release_dir, tmp_path_factory):
    """The ms41 modules 2-4 file (50 muscles on the path engine) converted, loaded both ways."""
    path = save_mjcf(write_mjcf(read_osim(MODULE2_4)).spec, tmp_path_factory.mktemp("m24") / "module2_4.xml")
    return path, upexdyn_mj.load(path), upexdyn_mj.load(path, moving_slides=False)


def _coordinate_dofs(model: mujoco.MjModel, info) -> list[int]:
    return [model.joint(c.joint).dofadr[0] for c in info.coordinates.values()]


def test_load_without_slides_keeps_every_joint_but_the_moving_points(demo):
    path, whole, slim = demo
    spec = upexdyn_mj.load_spec(path)
    bodies = moving_point_bodies(spec)
    assert sorted(bodies) == ["DEM_BIC/DEM_BIC-P4", "DEM_BRA/DEM_BRA-P2"]
    slides = [
        j
        for j in range(whole.njnt)
        if mujoco.mj_id2name(whole, mujoco.mjtObj.mjOBJ_BODY, whole.jnt_bodyid[j]) in bodies
    ]
    assert len(slides) == 6
    assert slim.nv == whole.nv - 6 and slim.neq == whole.neq - 6
    kept = {slim.joint(j).name for j in range(slim.njnt)}
    assert kept == {whole.joint(j).name for j in range(whole.njnt) if j not in slides}
    assert slides_dropped(slim) and not slides_dropped(whole)
    assert slim.nbody == whole.nbody - 2 and slim.nsite == whole.nsite


def test_the_points_sites_stay_where_the_slides_held_them_at_qpos0(demo):
    """Each moving point's site, now on its parent body, is where the whole model's body put it with every
    coordinate at qpos0 (its slides where their equalities hold them): the drawn tendons are the same."""
    _, whole, slim = demo
    data = {m: mujoco.MjData(m) for m in (whole, slim)}
    for model, d in data.items():
        for eq in range(model.neq):  # each coupled joint (slides among them) where its root's qpos0 puts it
            if model.eq_type[eq] == mujoco.mjtEq.mjEQ_JOINT:
                d.qpos[model.jnt_qposadr[model.eq_obj1id[eq]]] = model.eq_data[eq, 0]
        mujoco.mj_kinematics(model, d)
        mujoco.mj_tendon(model, d)
    for i in range(slim.nsite):
        name = slim.site(i).name
        # the site's pose composed on the parent, as the compiler composes the body's: equal to round-off
        np.testing.assert_allclose(data[slim].site_xpos[i], data[whole].site(name).xpos, rtol=0, atol=1e-15)
    np.testing.assert_allclose(data[slim].ten_length, data[whole].ten_length, rtol=0, atol=1e-15)


def test_the_path_engine_gives_the_same_forces_without_the_slides(module2_4):
    """At random poses every coordinate's muscle force (MuJoCo's share along the tendon and the engine's in
    qfrc_passive) and every muscle's force agree: the slides carried none of it."""
    path, whole, slim = module2_4
    assert slim.nu == whole.nu == 50
    info = describe(upexdyn_mj.load_spec(path))
    rng = np.random.default_rng(3)
    for _ in range(5):
        values = {n: rng.uniform(*c.range) for n, c in info.coordinates.items() if not c.dependent}
        joint_values = info.joint_values(values)
        results = []
        for model in (whole, slim):
            data = mujoco.MjData(model)
            for j in range(model.njnt):
                data.qpos[model.jnt_qposadr[j]] = joint_values[model.joint(j).name]
            data.qvel[_coordinate_dofs(model, info)] = 0.3  # lengthening speeds too
            with upexdyn_mj.installed(model, data, paths="opensim"):
                upexdyn_mj.equilibrate(model, data, activation=0.4)
                mujoco.mj_forward(model, data)
                dofs = _coordinate_dofs(model, info)
                results.append((data.qfrc_actuator[dofs] + data.qfrc_passive[dofs], data.actuator_force.copy()))
        (q_whole, f_whole), (q_slim, f_slim) = results
        # the same arithmetic on the same coordinate values; the slides' qvel differs (0 here against the
        # coupling's speed there), which the engine's speed does not read: equal to round-off
        np.testing.assert_allclose(f_slim, f_whole, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(q_slim, q_whole, rtol=1e-12, atol=1e-9)


def test_a_model_without_slides_refuses_mujocos_tendons(module2_4):
    _, _, slim = module2_4
    data = mujoco.MjData(slim)
    with pytest.raises(ValueError, match="moving-point slides"), upexdyn_mj.installed(slim, data, paths="mujoco"):
        pass
    with upexdyn_mj.installed(slim, data):  # its default: OpenSim's paths
        mujoco.mj_forward(slim, data)


def test_load_without_slides_needs_opensim_paths(module2_4, tmp_path):
    path, _, _ = module2_4
    spec = upexdyn_mj.load_spec(path)
    for text in list(spec.texts):
        if text.name.startswith("opensim_path:"):
            spec.delete(text)
    old = save_mjcf(spec, tmp_path / "before_opensim_paths.xml")
    with pytest.raises(InputError, match="needs OpenSim's paths"):
        upexdyn_mj.load(old, moving_slides=False)


def test_the_module6_7_model_keeps_its_21_coordinates_and_13_couplings(release_dir, tmp_path):
    """Issue 20's figures: 88 degrees of freedom become 21, 80 equalities 13."""
    path = save_mjcf(write_mjcf(read_osim(MS41 / "MOBL_ARMS_module6_7_CMC.osim")).spec, tmp_path / "m67.xml")
    whole, slim = upexdyn_mj.load(path), upexdyn_mj.load(path, moving_slides=False)
    assert (whole.nv, whole.neq) == (88, 80)
    assert (slim.nv, slim.neq) == (21, 13)
    # each moving point's body goes, its site on the parent body
    assert whole.nbody - slim.nbody == len(moving_point_bodies(upexdyn_mj.load_spec(path)))
    assert slim.nsite == whole.nsite


@pytest.mark.parametrize("free", [["elbow_flexion"], ["shoulder_elv"]])
def test_an_experiment_without_slides_leaves_out_the_same_muscles(release_dir, free):
    """A muscle that moves with the free coordinate through a moving point alone is no idle muscle
    without its slide either; the joints left are the experiment's own less the moving points'."""
    spec = write_mjcf(read_osim(MODULE2_4)).spec
    values = {"elbow_flexion": np.deg2rad(40.0), "shoulder_elv": np.deg2rad(30.0)}
    whole = prepare(spec, free=free, values=values)
    slim = prepare(spec, free=free, values=values, moving_slides=False)
    assert slim.idle_muscles == whole.idle_muscles and slim.model.nu == whole.model.nu
    moving = set(moving_point_bodies(spec))
    joints = {
        whole.model.joint(j).name: whole.model.body(whole.model.jnt_bodyid[j]).name for j in range(whole.model.njnt)
    }
    assert {slim.model.joint(j).name for j in range(slim.model.njnt)} == {
        name for name, body in joints.items() if body not in moving
    }
    if free == ["shoulder_elv"]:  # the moving points of the shoulder's muscles follow it (merged slides)
        assert slim.model.nv < whole.model.nv and slim.model.neq < whole.model.neq
