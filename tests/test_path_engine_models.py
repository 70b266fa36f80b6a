"""The path engine on models users bring: OpenSim 4.6's lengths and moment arms on MoBL-ARMS derivatives.

Each model is converted without fitting (the engine reads OpenSim's paths as the file has them) and
sampled at random poses across every coordinate's range, in the engine and in OpenSim 4.6, at the
samples that are not OpenSim failures (:mod:`upexdyn_mj.checks.path_failures`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from derived_models import bimanual, scaled

from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.checks.path_failures import classify, failed
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.fitting.engine_paths import sample_engine
from upexdyn_mj.fitting.poses import coordinate_ranges, random_poses
from upexdyn_mj.runtime.model_info import describe

CMC = "MOBL_ARMS_module6_7_CMC.osim"
POSES = 40


def _model(which: str, release: Path, tutorial33: Path, tmp: Path) -> Path:
    ms41 = release / "Benchmarking Simulations" / "4.1 Model with Millard-Schutte Matched Curves" / CMC
    if which == "bimanual":
        return bimanual(ms41, tmp / "bimanual.osim", offset=(0.0, 0.0, -0.4))
    if which == "scaled":
        return scaled(ms41, tmp / "scaled.osim")
    if which == "release_model_4.1":
        return release / "Model" / "4.1" / "MOBL_ARMS_41.osim"
    if which == "release_model_3.3":
        return release / "Model" / "3.3" / "MOBL_ARMS_fixed_33.osim"
    return tutorial33 / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim"  # the 2014 tutorial spells it so


@pytest.mark.parametrize("which", ["bimanual", "scaled", "release_model_4.1", "release_model_3.3", "schutte2014"])
def test_the_path_engine_gives_opensims_lengths_and_moment_arms(which, osim, release_dir, tutorial33_dir, tmp_path):
    from upexdyn_mj.opensim_engine.paths import path_samples

    path = _model(which, release_dir, tutorial33_dir, tmp_path)
    if not path.is_file():
        pytest.skip(f"{path} not found")
    model = read_osim(path)
    spec = write_mjcf(model).spec
    info, mj_model = describe(spec), compile_spec(spec)
    poses = random_poses(coordinate_ranges(model), POSES, 7)
    reference = path_samples(path, poses)
    engine = sample_engine(mj_model, info, poses, reference.muscles, reference.coordinates)
    tendons = mujoco_paths.sample_tendons(mj_model, info, poses, reference.muscles, reference.coordinates)
    sound = ~failed(classify(reference, tendons.straight_m))
    assert sound.mean() > 0.9
    # the same double-precision algorithms: the ellipsoid's 4x4 inverse sums in another order than
    # OpenBLAS (last bits), which its iterations carry to about 1e-12 m
    assert np.abs(engine.length_m - reference.length_m)[sound].max() < 1e-9
    arms = np.abs(engine.moment_arm_m - reference.moment_arm_m)[sound]
    assert np.nanmax(arms) < 1e-8  # computeMomentArm's couplings, by central difference (1e-6 rad)^2
