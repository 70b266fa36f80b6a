"""The path engine against OpenSim 4.6: every muscle's length and moment arms, as OpenSim computes them."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import RELEASE

from converters.mjcf import write_mjcf
from converters.osim import read_osim
from upexdyn_mj.runtime.model_info import describe
from upexdyn_mj.runtime.opensim_paths.engine import ENTRY_COLUMNS, MAX_ENTRIES, compute_path, generalized_force
from upexdyn_mj.runtime.opensim_paths.tables import path_tables
from upexdyn_mj.runtime.wraps.common import RESULT_SIZE, fresh_previous

MODULE2_4 = (
    RELEASE
    / "Benchmarking Simulations"
    / "3.3 Model with Millard-Schutte Matched Curves"
    / "MOBL_ARMS_module2_4_allmuscles.osim"
)
DISTAL = ("elbow_flexion", "pro_sup", "deviation", "flexion")
ARMS = ("elbow_flexion", "pro_sup", "flexion", "deviation")


class Engine:
    """One model's paths in the engine, evaluated one pose at a time as the runtime does."""

    def __init__(self, spec: mujoco.MjSpec) -> None:
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.tables = path_tables(self.model)
        n = max(len(self.tables.wraps), 1)
        self.previous = np.zeros((n, RESULT_SIZE))
        for row in self.previous:
            fresh_previous(row)
        self.wrap_length, self.cache = np.zeros(n), np.zeros((n, 2, 4))
        self.entries, self.q = np.zeros((MAX_ENTRIES, ENTRY_COLUMNS)), np.zeros(self.model.nv)

    def path(self, name: str) -> tuple[float, np.ndarray]:
        """(length [m], generalized force of a unit tension, nv) of path ``name`` at the data's pose."""
        t, m, d = self.tables, self.model, self.data
        n, length = compute_path(
            t.paths[t.index(name)],
            t.points,
            t.functions,
            t.coordinates,
            t.wraps,
            t.objects,
            d.qpos,
            d.xpos,
            d.xmat,
            self.previous,
            self.wrap_length,
            self.entries,
            self.cache,
        )
        generalized_force(
            self.entries,
            n,
            t.points,
            t.functions,
            t.coordinates,
            d.qpos,
            d.xpos,
            d.xmat,
            m.body_parentid,
            m.body_jntadr,
            m.body_jntnum,
            m.jnt_type,
            m.jnt_dofadr,
            d.xanchor,
            d.xaxis,
            self.cache,
            self.q,
        )
        return length, self.q.copy()


def _joint_velocities(model: mujoco.MjModel, info, values: dict, name: str, step: float = 1e-6) -> np.ndarray:
    """qvel for a unit speed of coordinate ``name``: its joint and the joints coupled to it (the wrist's
    coupled coordinates move two joints each), by a central difference of the couplings."""
    plus = info.joint_values({**values, name: values[name] + step})
    minus = info.joint_values({**values, name: values[name] - step})
    qvel = np.zeros(model.nv)
    for joint in plus:
        qvel[model.joint(joint).dofadr[0]] = (plus[joint] - minus[joint]) / (2 * step)
    return qvel


@pytest.fixture(scope="module")
def module2_4(release_dir, osim):
    from upexdyn_mj.opensim_engine.model import enforced_couplers, load_model

    model = read_osim(MODULE2_4)
    spec = write_mjcf(model).spec
    osim_module, opensim_model = load_model(MODULE2_4)
    state = opensim_model.initSystem()
    return spec, describe(spec), (osim_module, opensim_model, state, enforced_couplers(osim_module, opensim_model))


def test_every_path_and_moment_arm_is_opensims(module2_4):
    """Random poses of the distal coordinates over their ranges (the shoulder at 25 deg, where MuJoCo's
    couplings and OpenSim's agree exactly): all 50 muscles, fixed, conditional and moving points and every
    wrap kind of the file (sphere, cylinder, ellipsoid, torus, several per segment). OpenSim's tangent
    points of an earlier pass stay in its lengths (the stale ground-location cache of PathWrapPoint), so
    the engine keeps them too; without that, TMIN was 1.16 mm off at every pose and ECRL up to 8.9 mm."""
    from upexdyn_mj.opensim_engine.model import apply_pose, full_pose

    spec, info, (osim, model, state, couplers) = module2_4
    engine = Engine(spec)
    coordinates = model.getCoordinateSet()
    muscles = model.getMuscles()
    rng = np.random.default_rng(7)
    worst_length = worst_arm = 0.0
    for _ in range(25):
        values = {"shoulder_elv": np.radians(25.0)}
        for name in DISTAL:
            lo, hi = info.coordinates[name].range
            values[name] = rng.uniform(lo, hi)
        for joint, value in info.joint_values(values).items():
            engine.data.qpos[engine.model.joint(joint).qposadr[0]] = value
        mujoco.mj_kinematics(engine.model, engine.data)
        velocities = {name: _joint_velocities(engine.model, info, values, name) for name in ARMS}
        apply_pose(model, state, full_pose(osim, model, couplers, values))
        model.realizePosition(state)
        for i in range(muscles.getSize()):
            muscle = muscles.get(i)
            length, q = engine.path(muscle.getName())
            worst_length = max(worst_length, abs(length - muscle.getLength(state)))
            for name in ARMS:  # moment arm about the coordinate: Q through every joint the coordinate moves
                ours = float(q @ velocities[name])
                worst_arm = max(worst_arm, abs(ours - muscle.computeMomentArm(state, coordinates.get(name))))
    # both evaluate the same double-precision algorithms; the ellipsoid's 4x4 inverse sums in another
    # order than OpenBLAS (last bits), which its iterations carry to about 1e-12 m
    assert worst_length < 1e-9
    assert worst_arm < 1e-8  # the couplings' central difference: (1e-6 rad)^2 times their curvature


def test_wraps_kept_between_computations_change_no_length(module2_4):
    """The runtime keeps each wrap's result between computations (``near``) and reuses it where a segment
    comes back at its ends (a segment between bodies locked to each other): over an elbow sweep of the
    locked model every length stays within round-off of the computation without it."""
    from upexdyn_mj.harness.mujoco_engine import prepare
    from upexdyn_mj.runtime.opensim_paths.engine import NEAR_COLUMNS, NEAR_SLOTS

    spec, _, _ = module2_4
    experiment = prepare(spec, free=["elbow_flexion"], values={"shoulder_elv": 0.44, "elbow_flexion": 0.26})
    engines = [Engine(experiment.spec), Engine(experiment.spec)]
    near = np.zeros((max(len(engines[1].tables.wraps), 1) + 1, NEAR_SLOTS, NEAR_COLUMNS))
    adr = engines[0].model.joint("elbow_flexion").qposadr[0]
    worst = 0.0
    for step in range(120):
        lengths = []
        for k, engine in enumerate(engines):
            engine.data.qpos[:] = experiment.initial_qpos
            engine.data.qpos[adr] = 0.26 + 0.01 * step
            mujoco.mj_kinematics(engine.model, engine.data)
            t, d = engine.tables, engine.data
            lengths.append(
                [
                    compute_path(
                        t.paths[i],
                        t.points,
                        t.functions,
                        t.coordinates,
                        t.wraps,
                        t.objects,
                        d.qpos,
                        d.xpos,
                        d.xmat,
                        engine.previous,
                        engine.wrap_length,
                        engine.entries,
                        engine.cache,
                        *((near,) if k else ()),
                    )[1]
                    for i in range(len(t.paths))
                ]
            )
        worst = max(worst, float(np.max(np.abs(np.subtract(*lengths)))))
    assert worst < 1e-12  # NEAR_M = 1e-13 m of reuse moves a length by about as much


def test_the_report_samples_the_engine_as_opensim_computes(module2_4):
    """sample_engine, the path report's column for --paths opensim: lengths and moment arms at poses taken in
    order, as OpenSim gives them."""
    from upexdyn_mj.fitting.engine_paths import sample_engine
    from upexdyn_mj.opensim_engine.model import apply_pose, full_pose

    spec, info, (osim, model, state, couplers) = module2_4
    rng = np.random.default_rng(11)
    poses = [
        {"shoulder_elv": np.radians(25.0), **{n: rng.uniform(*info.coordinates[n].range) for n in DISTAL}}
        for _ in range(5)
    ]
    samples = sample_engine(spec.compile(), info, poses, ["EDCM", "ECRL", "BRA"], list(ARMS))
    for i, pose in enumerate(poses):
        apply_pose(model, state, full_pose(osim, model, couplers, pose))
        model.realizePosition(state)
        for k, name in enumerate(samples.muscles):
            muscle = model.getMuscles().get(name)
            assert samples.length_m[i, k] == pytest.approx(muscle.getLength(state), abs=1e-9)
            for j, coordinate in enumerate(ARMS):
                expected = muscle.computeMomentArm(state, model.getCoordinateSet().get(coordinate))
                assert samples.moment_arm_m[i, k, j] == pytest.approx(expected, abs=1e-8)
