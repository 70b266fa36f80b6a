"""The compiled muscle actuators of a converted Schutte model (the 2014 tutorial file).

With the callbacks installed and the data registered, MuJoCo's ``act_dot``
and ``actuator_force`` must be upexdyn_mj.runtime.schutte1993's derivatives and minus
its tendon force (which equals OpenSim's, tests/test_schutte1993.py), and the
force must reach the joints through the tendon Jacobian.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.runtime import muscles as muscle_callbacks
from upexdyn_mj.runtime import schutte1993
from upexdyn_mj.runtime.install import callbacks_installed


@pytest.fixture(scope="module")
def schutte(tutorial33_dir):
    model = read_osim(tutorial33_dir / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim")
    conversion = write_mjcf(model)
    return model, compile_spec(conversion.spec)


def _random_muscle_state(compiled, *, activation, excitation, spread, seed, relax=False):
    """At the default pose: muscles equilibrated at ``activation`` (None: their defaults), random
    excitations in ``excitation`` and fibre lengths off equilibrium by up to ``spread``, then
    mj_forward with the callbacks installed (stiff fibres relaxed if ``relax``). Returns the data and
    the muscle table."""
    data = mujoco.MjData(compiled)
    mujoco.mj_resetDataKeyframe(compiled, data, compiled.key("default").id)
    table = muscle_callbacks.muscle_table(compiled)
    rng = np.random.default_rng(seed)
    registration = muscle_callbacks.register(compiled, data, table, relax=relax)
    try:
        with callbacks_installed():
            mujoco.mj_forward(compiled, data)
            muscle_callbacks.equilibrate(compiled, data, activation, table)
            data.ctrl[:] = rng.uniform(*excitation, compiled.nu)
            data.act[1::2] *= rng.uniform(1.0 - spread, 1.0 + spread, compiled.nu)
            mujoco.mj_forward(compiled, data)
    finally:
        registration.close()
    return data, table


def test_every_schutte_muscle_is_an_actuator_with_two_states(schutte):
    model, compiled = schutte
    assert compiled.nu == len(model.muscles) == 50
    assert compiled.na == 100
    assert all(compiled.actuator_trnid[i, 0] == compiled.tendon(model.muscles[i].name).id for i in range(50))


def test_callbacks_give_the_reference_derivatives_and_force(schutte):
    model, compiled = schutte
    data, table = _random_muscle_state(compiled, activation=0.2, excitation=(0.0, 1.0), spread=0.1, seed=5)
    for i in range(len(model.muscles)):
        row = table.rows[i]
        arrays = [muscle_callbacks._array(table.buffer, row[2 + k]) for k in range(4)]
        adr = compiled.actuator_actadr[i]
        expected = schutte1993.derivatives(
            *arrays, data.actuator_length[i], data.actuator_velocity[i], data.ctrl[i], data.act[adr], data.act[adr + 1]
        )
        np.testing.assert_allclose(data.act_dot[adr : adr + 2], expected[:2], rtol=1e-12, atol=1e-12)
        assert data.actuator_force[i] == pytest.approx(-expected[2], rel=1e-12, abs=1e-9)
        assert data.actuator_force[i] <= 0.0  # muscles pull
    # the tendon forces reach the joints as -ten_J^T F, through MuJoCo's own transmission
    assert np.abs(data.qfrc_actuator).max() > 0.0


def test_relaxed_fibres_sit_at_their_backward_euler_point(schutte):
    """A relaxed muscle's rate r and force are the reference's at l = fibre + g h r (g h from
    relaxation_steps); the others are exactly the reference."""
    model, compiled = schutte
    compiled.opt.timestep = 5e-4
    data, table = _random_muscle_state(compiled, activation=0.2, excitation=(0.0, 1.0), spread=0.02, seed=7, relax=True)
    steps = muscle_callbacks.relaxation_steps(table, 5e-4)
    assert np.all(steps > 0)  # Schutte's damping of 0.017 makes every fibre stiff at 0.5 ms
    for i in range(len(model.muscles)):
        row = table.rows[i]
        arrays = [muscle_callbacks._array(table.buffer, row[2 + k]) for k in range(4)]
        adr = compiled.actuator_actadr[i]
        rate = data.act_dot[adr + 1]
        point = data.act[adr + 1] + steps[i] * rate
        expected = schutte1993.derivatives(
            *arrays, data.actuator_length[i], data.actuator_velocity[i], data.ctrl[i], data.act[adr], point
        )
        assert rate == pytest.approx(expected[1], rel=1e-7, abs=1e-9)  # the solve stops at 1e-13 m
        assert data.actuator_force[i] == pytest.approx(-expected[2], rel=1e-7, abs=1e-6)


def test_idle_muscles_are_left_out_without_changing_the_motion(schutte):
    """An elbow experiment keeps only the muscles whose paths span the elbow; the generalized
    muscle force on the free coordinate is the same with and without the others."""
    from upexdyn_mj.harness.mujoco_engine import prepare
    from upexdyn_mj.runtime.install import equilibrate, installed

    spec = write_mjcf(schutte[0]).spec
    forces = []
    for drop in (False, True):
        ex = prepare(
            spec, free=["elbow_flexion"], values={"elbow_flexion": 0.7, "pro_sup": 0.5}, drop_idle_muscles=drop
        )
        data = mujoco.MjData(ex.model)
        data.qpos[:] = ex.initial_qpos
        data.qvel[:] = 1.0
        with installed(ex.model, data):
            equilibrate(ex.model, data, 0.3)
            data.ctrl[:] = 0.0
            mujoco.mj_forward(ex.model, data)
            forces.append(data.qfrc_actuator.copy())
        if drop:
            assert {"BIClong", "TRIlong", "BRA"}.isdisjoint(ex.idle_muscles)
            assert {"DELT1", "SUPSP", "PQ"} <= set(ex.idle_muscles)
    np.testing.assert_allclose(forces[1], forces[0], rtol=1e-12, atol=1e-12)
    assert abs(forces[0][0]) > 0.01


def test_without_registration_the_muscles_are_inert(schutte):
    _, compiled = schutte
    data = mujoco.MjData(compiled)
    mujoco.mj_resetDataKeyframe(compiled, data, compiled.key("default").id)
    data.ctrl[:] = 1.0
    with callbacks_installed():
        mujoco.mj_forward(compiled, data)
    assert not data.actuator_force.any() and not data.act_dot.any()


def test_passive_elbow_drop_runs_and_halving_the_step_changes_little(schutte):
    """Module 2 elbow of the 2014 model in MuJoCo (1 s): muscles change the fall, dt/2 barely does.

    RK4 at 1 ms is 0.15 deg off at 1 s; at 0.5 ms it is within 0.003 deg of the converged result.
    """
    from converters.mjcf import write_mjcf as write
    from upexdyn_mj.harness.mujoco_engine import prepare, simulate

    model, _ = schutte
    spec = write(model).spec
    pose = {"elbow_flexion": np.deg2rad(40.0), "r_z": 0.0}
    finals = {}
    for muscles, dt in (("none", 5e-4), ("passive", 5e-4), ("passive", 2.5e-4)):
        run = simulate(
            prepare(spec, free=["elbow_flexion"], values=pose, timestep_s=dt), duration_s=1.0, muscles=muscles
        )
        finals[(muscles, dt)] = np.rad2deg(run.coordinates["elbow_flexion"][-1])
    assert np.isfinite(list(finals.values())).all()
    assert abs(finals[("passive", 5e-4)] - finals[("none", 5e-4)]) > 1.0
    assert abs(finals[("passive", 5e-4)] - finals[("passive", 2.5e-4)]) < 0.01


@pytest.fixture(scope="module")
def millard(release_dir):
    from conftest import MS41

    model = read_osim(MS41 / "MOBL_ARMS_module6_7_CMC.osim")
    return model, compile_spec(write_mjcf(model).spec)


def test_millard_muscles_from_the_mjcf_equal_the_reference_from_the_osim(millard):
    """The MJCF's parameters rebuild each muscle exactly: callbacks == millard2012 on the read muscle."""
    from upexdyn_mj.runtime import millard2012, millard_packing

    model, compiled = millard
    assert compiled.nu == 50 and compiled.na == 100
    data, table = _random_muscle_state(compiled, activation=None, excitation=(0.01, 1.0), spread=0.05, seed=8)
    for i, muscle in enumerate(model.muscles):
        p, afl, fv, fv_inv, fpe, tfl = millard_packing.pack_muscle(muscle)
        adr = compiled.actuator_actadr[i]
        if muscle.ignore_tendon_compliance:  # PECM1: rigid tendon, the fibre state is unused
            force, _, _, _ = millard2012.rigid_tendon_force(
                p, afl, fv, fpe, data.actuator_length[i], data.actuator_velocity[i], data.act[adr]
            )
            velocity = 0.0
        else:
            velocity, force, _, _, _ = millard2012.fiber_velocity_and_force(
                p,
                afl,
                fv,
                fv_inv,
                fpe,
                tfl,
                data.actuator_length[i],
                data.actuator_velocity[i],
                data.act[adr],
                data.act[adr + 1],
            )
        assert data.act_dot[adr] == pytest.approx(
            millard2012.activation_derivative(p, data.ctrl[i], data.act[adr]), rel=1e-12
        )
        assert data.act_dot[adr + 1] == pytest.approx(velocity, rel=1e-10, abs=1e-12)
        assert data.actuator_force[i] == pytest.approx(-force, rel=1e-10, abs=1e-9)
