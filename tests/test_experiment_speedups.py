"""What makes the experiments' models cheaper to run changes nothing about them: merged moving-point
slides, muscles left out with their path objects, the curves' guess table."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.harness.mujoco_engine import _idle_muscles, prepare, simulate
from upexdyn_mj.runtime import millard_curves as mc
from upexdyn_mj.runtime.locking import lock_coordinates
from upexdyn_mj.runtime.millard2012 import force_velocity_inverse
from upexdyn_mj.runtime.model_info import describe
from upexdyn_mj.runtime.pruning import drop_muscles
from upexdyn_mj.runtime.quintic import GUESS_NODES, curve_value_derivative

MODULE2 = "Benchmarking Simulations/3.3 Model with Millard-Schutte Matched Curves/MOBL_ARMS_module2_4_allmuscles.osim"
SHOULDER = {"shoulder_elv": np.deg2rad(30.0)}


@pytest.fixture(scope="module")
def spec(release_dir):
    return write_mjcf(read_osim(release_dir / MODULE2)).spec


def _site_positions(model: mujoco.MjModel, joint_values: dict[str, float]) -> dict[str, np.ndarray]:
    data = mujoco.MjData(model)
    for j in range(model.njnt):
        data.qpos[model.jnt_qposadr[j]] = joint_values[model.joint(j).name]
    mujoco.mj_kinematics(model, data)
    return {model.site(i).name: data.site_xpos[i].copy() for i in range(model.nsite)}


def test_merged_slides_move_every_point_as_the_full_model_does(spec):
    """In the locked shoulder each moving point on the humerus or the scapula slides along one axis, and
    every site is where the full model, coupled coordinates and all, puts it."""
    edited, info, qpos = lock_coordinates(spec, free=["shoulder_elv"], values=SHOULDER)
    locked = compile_spec(edited)
    merged = [locked.joint(j).name for j in range(locked.njnt) if locked.joint(j).name.endswith("/xyz")]
    assert {"PECM1/default/xyz", "LAT1/default_1/xyz", "LAT3/default_2/xyz"} <= set(merged)
    assert "PECM1/default_0/x" in qpos  # a point on the thorax keeps its slides (see merge_slides)
    full_model = compile_spec(spec)
    full_info = describe(spec)
    following = [
        full_model.joint(j).name
        for j in range(full_model.njnt)
        if full_info.root_coordinate(full_model.joint(j).name) == "shoulder_elv"
    ]
    replaced = [name for name in following if name.rsplit("/", 1)[0] + "/xyz" in merged]
    assert locked.nv == len(following) - len(replaced) + len(merged)
    for angle in (-0.3, 0.2, 0.5, 1.4):
        values = {**SHOULDER, "shoulder_elv": angle}
        full = _site_positions(full_model, full_info.joint_values(values))
        part = _site_positions(locked, info.joint_values(values))
        worst = max(float(np.abs(part[name] - full[name]).max()) for name in part)
        assert worst < 1e-12, f"shoulder_elv {angle}: a site is {worst:.2e} m from the full model's"


def test_dropping_idle_muscles_with_their_path_objects_keeps_the_motion_bit_for_bit(spec):
    ex = prepare(spec, free=["shoulder_elv"], values=SHOULDER, timestep_s=1e-3)
    plain, _, joint_qpos = lock_coordinates(spec, free=["shoulder_elv"], values=SHOULDER)
    plain.option.timestep = 1e-3
    for name in ex.idle_muscles:  # as prepare left muscles out before: actuator and tendon only
        plain.delete(plain.actuator(name))
        plain.delete(plain.tendon(name))
    reference = compile_spec(plain)
    assert ex.model.nsite < reference.nsite and ex.model.ngeom < reference.ngeom
    np.testing.assert_array_equal(ex.model.body_mass, reference.body_mass)
    np.testing.assert_array_equal(ex.model.body_inertia, reference.body_inertia)
    np.testing.assert_array_equal(ex.model.qpos0, reference.qpos0)
    ex_plain = prepare(spec, free=["shoulder_elv"], values=SHOULDER, timestep_s=1e-3, drop_idle_muscles=False)
    ex_plain.model = reference
    runs = [simulate(e, duration_s=0.3, muscles="passive", activation=0.05) for e in (ex, ex_plain)]
    np.testing.assert_array_equal(runs[0].coordinates["shoulder_elv"], runs[1].coordinates["shoulder_elv"])


def test_drop_muscles_keeps_what_a_kept_tendon_uses(spec):
    edited, _, joint_qpos = lock_coordinates(spec, free=["shoulder_elv"], values=SHOULDER)
    model = compile_spec(edited)
    qpos = model.qpos0.copy()
    for name, value in joint_qpos.items():
        qpos[model.joint(name).qposadr[0]] = value
    idle = _idle_muscles(model, qpos)
    drop_muscles(edited, model, idle)
    pruned = compile_spec(edited)  # compiles: no kept tendon lost a site or a wrap geom
    data, before = mujoco.MjData(pruned), mujoco.MjData(model)
    data.qpos[:], before.qpos[:] = qpos, qpos
    mujoco.mj_forward(pruned, data)
    mujoco.mj_forward(model, before)
    for t in range(pruned.ntendon):
        assert data.ten_length[t] == before.ten_length[model.tendon(pruned.tendon(t).name).id]


@pytest.mark.parametrize(
    "curve",
    [
        mc.active_force_length(),
        mc.force_velocity(),
        mc.fiber_force_length(),
        mc.tendon_force_length(),
        force_velocity_inverse(0.125, 0.25, 5.0, 0.075, 0.15, 1.4, 0.6, 0.9),
    ],
    ids=lambda c: c.name,
)
def test_the_guess_table_gives_the_same_curve(curve):
    """The table only starts the search for u, which stops at the same tolerance: values agree to rounding."""
    x = np.concatenate([np.linspace(curve.x0 - 0.1, curve.x1 + 0.1, 4001), curve.points[:, :, 0].ravel()])
    plain, table = curve.packed(), curve.packed(GUESS_NODES)
    assert len(table) == len(plain) + 2 * GUESS_NODES * curve.n_segments
    without = np.array([curve_value_derivative(plain, float(t)) for t in x])
    with_table = np.array([curve_value_derivative(table, float(t)) for t in x])
    np.testing.assert_allclose(with_table[:, 0], without[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(with_table[:, 1], without[:, 1], rtol=0, atol=1e-9)
