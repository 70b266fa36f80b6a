"""The MJCF writer on the release's muscle paths, without any fitting.

Every muscle the writer reproduces without an approximation (no note in
``Conversion.path_notes``: plain and moving points, native spheres and
cylinders on one segment each) must have OpenSim's length; every model of the
release converts and compiles; and experiments still lock coordinates exactly
when moving-point slides follow them.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import MS41, osim_id, release_osim_files

from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj import opensim_engine
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.fitting.poses import random_poses
from upexdyn_mj.harness.mujoco_engine import prepare
from upexdyn_mj.runtime.model_info import describe

CMC = MS41 / "MOBL_ARMS_module6_7_CMC.osim"
# The fitted tendons' muscles over 1 mm of length RMS in the path report (measured 2026-12-22, 500 random poses)
OVER_1MM_LENGTH_RMS = {
    "BIClong",
    "DELT1",
    "DELT2",
    "DELT3",
    "EDCM",
    "FDSR",
    "INFSP",
    "LAT1",
    "LAT2",
    "LAT3",
    "PECM1",
    "PECM2",
    "PECM3",
    "PT",
    "SUP",
    "TMAJ",
    "TMIN",
    "TRIlong",
}


@pytest.mark.parametrize("path", release_osim_files(), ids=osim_id)
def test_every_release_model_converts_with_one_tendon_per_path_and_compiles(path):
    model = read_osim(path)
    conversion = write_mjcf(model)
    compiled = compile_spec(conversion.spec)
    assert [compiled.tendon(i).name for i in range(compiled.ntendon)] == [p.name for p in model.paths]
    moving = sum(1 for p in model.paths for pt in p.points if pt.moving is not None)
    slides = {axis.joint.rsplit("/", 1)[0] for axis in conversion.moving_axes}
    assert len(slides) <= moving  # constant moving points become plain sites


@pytest.fixture(scope="module")
def cmc(release_dir):
    model = read_osim(CMC)
    conversion = write_mjcf(model)
    return model, conversion, compile_spec(conversion.spec), describe(conversion.spec)


# Muscles the writer reproduces exactly: plain points, moving points and native cylinder wraps (TRIlat,
# TRImed wrap the elbow cylinder TRI; EPL, EPB, APL have moving points and thumb cylinders).
EXACT = ("TRIlat", "TRImed", "EPL", "EPB", "APL")


def test_muscles_without_approximations_have_opensims_length_and_moment_arms(cmc, osim):
    model, conversion, compiled, info = cmc
    assert not {n.path for n in conversion.path_notes} & set(EXACT)
    poses = random_poses(CMC, 25, seed=11)
    reference = opensim_engine.path_samples(CMC, poses, muscles=list(EXACT))
    derivative = opensim_engine.path_samples(CMC, poses, muscles=list(EXACT), method="finite_difference")
    mine = mujoco_paths.sample_tendons(compiled, info, poses, list(EXACT), reference.coordinates)
    # OpenSim refines cylinder tangents iteratively (to 0.1 deg): the thumb wraps differ by up to 2 um
    assert np.abs(mine.length_m - reference.length_m).max() < 1e-5
    # MuJoCo's moment arm is -dL/dq; OpenSim's computeMomentArm agrees except where it drops a moving
    # point's term (APL: its moving point's neighbour is on the same body)
    crossed = np.isfinite(derivative.moment_arm_m)
    np.testing.assert_allclose(mine.moment_arm_m[crossed], derivative.moment_arm_m[crossed], atol=5e-5)
    from upexdyn_mj.checks.paths import moving_point_caveats

    sound = [k for k, m in enumerate(EXACT) if m not in moving_point_caveats(model)]
    crossed = np.isfinite(reference.moment_arm_m[:, sound])
    np.testing.assert_allclose(
        mine.moment_arm_m[:, sound][crossed], reference.moment_arm_m[:, sound][crossed], atol=5e-5
    )


def test_moving_point_slides_fold_with_their_locked_coordinate(cmc):
    _, conversion, _, _ = cmc
    experiment = prepare(
        conversion.spec, free=["elbow_flexion"], values={"elbow_flexion": np.deg2rad(40.0)}, drop_idle_muscles=False
    )
    assert experiment.model.nv == 1
    assert experiment.model.ntendon == 50
    data = mujoco.MjData(experiment.model)
    data.qpos[:] = experiment.initial_qpos
    mujoco.mj_forward(experiment.model, data)
    full = cmc[2]
    full_data = mujoco.MjData(full)
    for joint, value in cmc[3].joint_values({"elbow_flexion": np.deg2rad(40.0)}).items():
        full_data.qpos[full.joint(joint).qposadr[0]] = value
    mujoco.mj_forward(full, full_data)
    np.testing.assert_allclose(data.ten_length, full_data.ten_length, atol=1e-12)


@pytest.mark.slow
def test_ms41_path_figures_do_not_regress(release_dir, tmp_path, osim):
    """The path report's figures of the fitted tendons (make test-all; 11-20 min on 2 loaded cores).

    Medians must stay within the goals (0.5 mm); the counts of muscles and pairs over 1 mm must not
    grow beyond those measured over the report's own poses, named here so that a change to
    experiments/paths.toml cannot move them unseen.
    """
    from upexdyn_mj.checks.paths import path_report
    from upexdyn_mj.fitting.fit import fit_paths

    conversion, _ = fit_paths(CMC, cache_dir=tmp_path)
    report, _ = path_report(CMC, read_osim(CMC), conversion, cache_dir=tmp_path, sweep_points=30, random_poses=500)
    summary = report["summary"]
    assert summary["length_rms_median_mm"] <= 0.5  # 0.19 measured
    assert summary["moment_arm_rms_median_mm"] <= 0.5  # 0.38 measured
    # Issue 3 closed at 16 muscles and 61 pairs over 200 random poses. 26c3d90 (issue 11) raised the
    # report to 500; the tendons are the same (every muscle's RMS at 200 poses within 8e-5 mm of 5a17048's),
    # but the wider sampling finds PECM3 at 1.61 mm (0.97 at 200 poses) and BIClong at 1.09 (0.74): 18 and 66.
    over = {name for name, muscle in report["muscles"].items() if muscle["length_rms_mm"] > 1.0}
    assert over <= OVER_1MM_LENGTH_RMS, f"over 1 mm now: {sorted(over - OVER_1MM_LENGTH_RMS)}"
    assert summary["muscles_length_rms_over_1mm"] <= 18
    assert summary["pairs_moment_arm_rms_over_1mm"] <= 66
