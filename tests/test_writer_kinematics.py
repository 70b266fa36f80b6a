"""converters.mjcf.write_mjcf: body frames and mass properties equal OpenSim 4.6's."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import DEMO_OSIM, DEMO_OSIM_30000, MS41

from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.runtime.model_info import describe

# The writer's frames are exact rigid transforms of OpenSim's: what is left is double round-off through
# a chain of up to ~12 joint transforms on ~1 m lengths, measured at 7e-16 m and 3e-15 rad (the largest of
# the three models); the bounds leave a hundredfold margin for other BLAS and CPU builds.
POSITION_ATOL_M = 1e-13
ORIENTATION_ATOL_RAD = 1e-12
MASS_ATOL_KG = 1e-9
INERTIA_ATOL = 1e-9  # kg m^2
N_POSES = 50

MODELS = {
    "demo_40000": DEMO_OSIM,
    "demo_30000": DEMO_OSIM_30000,
    "ms41_module1": MS41 / "MOBL_ARMS_module1_nomuscles.osim",
}


def _need(path: Path) -> Path:
    if not path.is_file():
        pytest.skip(f"{path} not found")
    return path


@pytest.fixture(scope="module", params=list(MODELS))
def converted(request):
    path = _need(MODELS[request.param])
    conversion = write_mjcf(read_osim(path))
    model = compile_spec(conversion.spec)
    return path, conversion, model


def _random_poses(info, n: int, seed: int = 0) -> list[dict[str, float]]:
    rng = np.random.default_rng(seed)
    return [{name: float(rng.uniform(*info.coordinates[name].range)) for name in info.independent} for _ in range(n)]


def test_body_frames_equal_opensim_to_round_off_over_50_random_poses(osim, converted):
    from upexdyn_mj.opensim_engine import sample_body_frames

    path, conversion, model = converted
    info = describe(conversion.spec)
    poses = _random_poses(info, N_POSES)
    reference = sample_body_frames(path, poses)
    bodies = reference["bodies"][1:]  # ground first: it is the MuJoCo world
    data = mujoco.MjData(model)
    worst_pos = {b: 0.0 for b in bodies}
    worst_rot = {b: 0.0 for b in bodies}
    for k, pose in enumerate(poses):
        data.qpos[:] = model.qpos0
        for joint, value in info.joint_values(pose).items():
            data.qpos[model.joint(joint).qposadr[0]] = value
        mujoco.mj_kinematics(model, data)
        for j, body in enumerate(bodies, start=1):
            site = data.site(body)
            worst_pos[body] = max(worst_pos[body], float(np.max(np.abs(site.xpos - reference["position_m"][k, j]))))
            relative = site.xmat.reshape(3, 3).T @ reference["rotation"][k, j]
            # |R - I|_F = 2 sqrt(2) |sin(angle / 2)|: the angle without arccos's 1e-8 rad floor near 0
            angle = np.linalg.norm(relative - np.eye(3)) / np.sqrt(2.0)
            worst_rot[body] = max(worst_rot[body], float(angle))
    bad_pos = {b: e for b, e in worst_pos.items() if e >= POSITION_ATOL_M}
    bad_rot = {b: e for b, e in worst_rot.items() if e >= ORIENTATION_ATOL_RAD}
    assert not bad_pos, f"position error >= {POSITION_ATOL_M} m: {bad_pos}"
    assert not bad_rot, f"orientation error >= {ORIENTATION_ATOL_RAD} rad: {bad_rot}"


def test_total_mass_equals_opensim_within_1e_9_kg(osim, converted):
    from upexdyn_mj.opensim_engine import mass_properties

    path, _, model = converted
    expected = sum(p["mass_kg"] for p in mass_properties(path).values())
    assert float(np.sum(model.body_mass)) == pytest.approx(expected, rel=0, abs=MASS_ATOL_KG)


def test_mass_centre_and_inertia_about_com_equal_opensim_in_body_frame_within_1e_9(osim, converted):
    from upexdyn_mj.opensim_engine import mass_properties

    path, _, model = converted
    reference = mass_properties(path)
    for name, props in reference.items():
        b = model.body(name).id
        site = model.site(name).id
        r_site = np.empty(9)
        mujoco.mju_quat2Mat(r_site, model.site_quat[site])
        r_site = r_site.reshape(3, 3)  # OpenSim body axes in the MuJoCo body frame
        r_inertia = np.empty(9)
        mujoco.mju_quat2Mat(r_inertia, model.body_iquat[b])
        r_inertia = r_inertia.reshape(3, 3)
        tensor_mj = r_inertia @ np.diag(model.body_inertia[b]) @ r_inertia.T
        tensor_osim = r_site.T @ tensor_mj @ r_site
        np.testing.assert_allclose(
            tensor_osim, props["inertia_about_com"], rtol=0, atol=INERTIA_ATOL, err_msg=f"inertia of {name}"
        )
        com_osim = r_site.T @ (model.body_ipos[b] - model.site_pos[site])
        np.testing.assert_allclose(
            com_osim, props["mass_center_m"], rtol=0, atol=1e-12, err_msg=f"mass centre of {name}"
        )
        assert model.body_mass[b] == pytest.approx(props["mass_kg"], rel=0, abs=MASS_ATOL_KG)


def test_ms41_triangle_violating_inertias_are_restored_by_compile_spec_and_reported(ms41_dir):
    conversion = write_mjcf(read_osim(ms41_dir / "MOBL_ARMS_module1_nomuscles.osim"))
    inertia_notes = [a for a in conversion.approximations if a.what.startswith("inertia of")]
    assert inertia_notes, "MoBL-ARMS clavicle/scapula violate the triangle inequality"
    plain = conversion.spec.compile()
    exact = compile_spec(conversion.spec)
    changed = [
        exact.body(i).name
        for i in range(exact.nbody)
        if not np.allclose(plain.body_inertia[i], exact.body_inertia[i], rtol=0, atol=0)
    ]
    assert changed, "compile_spec rewrites at least one body inertia"
    for body in changed:
        moments = exact.body_inertia[exact.body(body).id]
        assert np.max(moments) > np.sum(moments) - np.max(moments), f"{body} keeps OpenSim's invalid tensor"


def test_mujoco_elements_quote_their_opensim_source_path(demo_osim):
    conversion = write_mjcf(read_osim(demo_osim))
    spec = conversion.spec
    moving = spec.bodies[1]  # bodies[0] is the world
    assert moving.info.startswith("/OpenSimDocument"), moving.info
    assert all(j.info.startswith("/OpenSimDocument") for j in spec.joints)
    assert all(s.info.startswith("/OpenSimDocument") for s in spec.sites)


def test_mujoco_compile_error_quotes_the_opensim_source_of_the_bad_body(demo_osim):
    spec = write_mjcf(read_osim(demo_osim)).spec
    body = spec.bodies[1]
    source = body.info
    body.fullinertia = [1.0, 1.0, 5.0, 0.0, 0.0, 0.0]  # A + B < C: MuJoCo refuses it
    with pytest.raises(ValueError, match="inertia must satisfy") as info:
        compile_spec(spec)
    assert source.startswith("/OpenSimDocument")
    assert source in str(info.value)


def test_mujoco_compile_error_in_a_joint_quotes_the_transform_axis_it_came_from(demo_osim):
    spec = write_mjcf(read_osim(demo_osim)).spec
    joint = spec.joints[0]
    source = joint.info
    joint.axis = [0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="axis too small") as info:
        compile_spec(spec)
    assert "TransformAxis" in source
    assert source in str(info.value)
