"""Every staged real SIMM model: read, convert, compile, simulate 1 s without excitation, report what is left out.

The models are read in place from ``$UPEXDYN_SIMM`` (default ``../shared/upstream/simm``), never copied into
the repository. Expected counts are those of the files after preprocessing (their ``#if`` defaults).
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

import upexdyn_mj
from converters.mjcf import compile_spec, write_mjcf
from converters.mjcf.save import save_mjcf
from converters.simm import default_muscle_file, read_simm
from converters.simm.jointfile import read_joint_file
from converters.simm.kinematics import path_lengths_m, segment_poses
from converters.simm.musclefile import read_muscle_file
from converters.simm.preprocess import preprocess
from upexdyn_mj.checks.conversion import mujoco_body_frames, sample_poses
from upexdyn_mj.cli import main
from upexdyn_mj.fitting.engine_paths import sample_engine
from upexdyn_mj.runtime.model_info import describe

# model id -> (joint file, muscle file or None for the .msl beside it, converted muscles, muscles by SIMM model).
# Muscle-model counts: the muscle_model line of each file's defaultmuscle (none: Schutte1993, as [EX] maps it).
MODELS = {
    "dynamic": ("opensim-core_simmToOpenSim_test/dynamic.jnt", None, 88, {4: 88}),
    "mocap": ("opensim-core_simmToOpenSim_test/mocap.jnt", None, 88, {None: 88}),
    "s26": ("opensim-core_DemoFiles_s26/s26.jnt", None, 0, {9: 92}),
    "std_CrouchGaitSP": ("opensim-core_Scale_test_CrouchGait/std_CrouchGaitSP.jnt", None, 88, {None: 88}),
    "BothLegs": ("opensim-core_Tutorials_BothLegs/BothLegs.jnt", None, 93, {None: 93}),
    "gait2d": ("cblair_UofI_gait2d/joints.jnt", "cblair_UofI_gait2d/muscles_c.in", 50, {4: 50}),
}
# Kinematic-only models: every segment has mass 0, so no forward dynamics exist (SIMM's Pipeline needs masses too).
MASSLESS = {"mocap", "BothLegs"}
# The writer follows spline DOFs (knee translations, patella) through quartic fits; the largest fit errors
# it reports are 0.024 rad (s26 tib_pat rotation) and 0.3 mm; these bounds leave a margin over them.
MAX_POSITION_ERROR_MM = 1.0
MAX_ORIENTATION_ERROR_DEG = 1.5


def _files(simm_dir: Path, key: str) -> tuple[Path, Path | None]:
    jnt, msl, *_ = MODELS[key]
    return simm_dir / jnt, (simm_dir / msl if msl else None)


@pytest.fixture(scope="module", params=sorted(MODELS))
def converted(request, simm_dir):  # type: ignore[no-untyped-def]
    jnt, msl = _files(simm_dir, request.param)
    model = read_simm(jnt, msl)
    return request.param, jnt, msl, model, write_mjcf(model)


def test_every_real_model_reads_converts_and_compiles(converted):
    key, _, _, model, conversion = converted
    compiled = compile_spec(conversion.spec)
    muscles, by_model = MODELS[key][2], MODELS[key][3]
    assert len(model.muscles) == muscles
    assert compiled.nu == muscles and compiled.ntendon == len(model.paths) == sum(by_model.values())
    assert compiled.nbody == len(model.bodies) + 1
    assert {c.name for c in model.coordinates} <= set(conversion.coordinates)


def test_conversion_lists_every_feature_not_converted(converted):
    key, _, _, model, conversion = converted
    omitted = " | ".join(kind for kind, _, _ in conversion.omitted)
    expected = {
        "dynamic": ("SIMM marker", "SIMM force_matte", "SIMM gait_scale"),
        "mocap": ("SIMM marker", "SIMM gencoord (no DOF is an affine function"),
        "s26": ("SIMM marker", "SIMM muscle_model 9 (Thelen2003Muscle"),
        "std_CrouchGaitSP": ("SIMM marker",),
        "BothLegs": (),
        "gait2d": (),
    }[key]
    for kind in expected:
        assert kind in omitted, f"{key}: {kind!r} missing from the conversion's omissions"
    assert len(conversion.omitted) == len(model.unconverted)
    assert "restraint" not in omitted
    # every restraint pair is a CoordinateLimitForce, listed with its measured error
    restraints = {"dynamic": 34, "std_CrouchGaitSP": 34, "gait2d": 11}.get(key, 0)
    fitted = [a for a in conversion.approximations if a.what.startswith("SIMM restraint functions")]
    assert len(model.limit_forces) == len(fitted) == restraints
    # measured: 3.72 N m (dynamic, std_CrouchGaitSP) and 557 N m (gait2d's bent f43, which a CoordinateLimitForce
    # cannot follow); 1 % over them: the fit is exactly rounded, the same bits on any CPU
    worst_nm = {"dynamic": 3.76, "std_CrouchGaitSP": 3.76, "gait2d": 562.0}.get(key, 0.0)
    assert all(0.0 < a.max_error <= worst_nm and a.unit == "N m" for a in fitted)


def test_kinematics_match_simms_own_joint_transform(converted, simm_dir):
    """MuJoCo body frames against converters.simm.kinematics at 40 random poses (seed 0)."""
    key, jnt, _, model, conversion = converted
    compiled = compile_spec(conversion.spec)
    poses = sample_poses(model, 40, 0)
    bodies = [b.name for b in model.bodies if not b.name.endswith("_rotations")]
    positions, rotations = mujoco_body_frames(compiled, conversion.spec, bodies, poses)
    records = read_joint_file(preprocess(jnt), str(jnt))
    worst_mm, worst_deg = 0.0, 0.0
    for i, pose in enumerate(poses):
        frames = segment_poses(records, pose)
        for j, body in enumerate(bodies):
            worst_mm = max(worst_mm, 1e3 * float(np.linalg.norm(frames[body][:3, 3] - positions[i, j])))
            relative = frames[body][:3, :3].T @ rotations[i, j]
            cos = np.clip((np.trace(relative) - 1.0) / 2.0, -1.0, 1.0)
            worst_deg = max(worst_deg, float(np.degrees(np.arccos(cos))))
    assert worst_mm <= MAX_POSITION_ERROR_MM, f"{key}: {worst_mm:.3f} mm"
    assert worst_deg <= MAX_ORIENTATION_ERROR_DEG, f"{key}: {worst_deg:.3f} deg"


def test_a_zero_excitation_second_stays_finite(converted, tmp_path, capsys):
    key, jnt, msl, model, conversion = converted
    if key in MASSLESS:
        # every segment has mass 0 (a kinematic model): a run is refused with the reason, before MuJoCo
        # would find its mass matrix singular
        assert model.total_mass_kg == 0.0
        controls = tmp_path / "controls.sto"
        controls.write_text(
            f"controls\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\n"
            f"time\t{model.muscles[0].name}\n0\t0\n1\t0\n"
        )
        args = ["forward", "--model", str(jnt), "--controls", str(controls), "--out", str(tmp_path)]
        assert main(args + (["--msl", str(msl)] if msl else [])) == 2
        assert "every body has mass 0" in capsys.readouterr().err
        return
    compiled = upexdyn_mj.load(save_mjcf(conversion.spec, tmp_path / f"{key}.xml"))
    data, _ = _zero_excitation_second(compiled)
    assert data.time == pytest.approx(1.0)
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all() and np.isfinite(data.act).all()


def test_a_zero_excitation_second_is_not_moved_by_a_roundoff_sized_change(converted, tmp_path):
    """The same second from a pose 1e-12 rad away ends within 1e-8 of the first, joints below 10 rad/s.

    A body falling with idle muscles moves its joints at a few rad/s (peaks measured: dynamic 1.0,
    gait2d 2.3) and carries the 1e-12 over 1 s to 9e-11 and 6e-11. From fibres of length 0 (MuJoCo's
    keyframe act, no equilibrate) all 88 tendons of dynamic held 1 to 23 times their maximum isometric force: toes
    spun at 500-1100 rad/s, the same 1e-12 moved the end by 2-7 rad or moved the blow-up from 0.167 s to
    0.712 s, and the test passed or failed by the BLAS kernel's rounding in the conversion (issue 19).
    """
    key, _, _, model, conversion = converted
    if key in MASSLESS:
        pytest.skip("a kinematic model (every mass 0) has no forward dynamics: see the test above")
    compiled = upexdyn_mj.load(save_mjcf(conversion.spec, tmp_path / f"{key}.xml"))
    first, peak = _zero_excitation_second(compiled)
    second, _ = _zero_excitation_second(compiled, perturbation_rad=1e-12)
    assert second.time == pytest.approx(1.0) and peak < 10.0, f"{key}: joints reached {peak:.3g} rad/s"
    np.testing.assert_allclose(second.qpos, first.qpos, rtol=0.0, atol=1e-8)


def _zero_excitation_second(compiled: mujoco.MjModel, perturbation_rad: float = 0.0) -> tuple[mujoco.MjData, float]:
    """1 s without excitation from the default pose (every hinge and slide but the root body's moved by
    ``perturbation_rad``), fibres at equilibrium as every run starts; the data and the largest speed
    of those joints [rad/s or m/s]."""
    data = mujoco.MjData(compiled)
    mujoco.mj_resetDataKeyframe(compiled, data, compiled.key("default").id)
    joints = [
        j
        for j in range(compiled.njnt)
        if compiled.jnt_bodyid[j] != 1  # body 1: the root, world's child
        and mujoco.mjtJoint(compiled.jnt_type[j]) in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)
    ]
    data.qpos[compiled.jnt_qposadr[joints]] += perturbation_rad
    dofs = compiled.jnt_dofadr[joints]
    peak = 0.0
    with upexdyn_mj.installed(compiled, data):
        data.ctrl[:] = 0.0
        upexdyn_mj.equilibrate(compiled, data)  # the keyframe's act is 0: every fibre of length 0
        for _ in range(round(1.0 / compiled.opt.timestep)):
            mujoco.mj_step(compiled, data)
            peak = max(peak, float(np.abs(data.qvel[dofs]).max()))
    return data, peak


def test_convert_command_takes_a_joint_file_and_its_muscle_file(simm_dir, tmp_path, capsys):
    jnt, msl = _files(simm_dir, "gait2d")
    out, report_path = tmp_path / "gait2d.xml", tmp_path / "gait2d.json"
    assert (
        main(["convert", str(jnt), "--msl", str(msl), "-o", str(out), "--report", str(report_path), "--poses", "20"])
        == 0
    )
    report = json.loads(report_path.read_text())
    assert "no OpenSim comparison" in report["reference"]
    assert report["kinematics"]["max_position_error_mm"] <= MAX_POSITION_ERROR_MM
    assert "not fitted" in report["path_fit"]["note"]
    assert report["paths"]["path_engine"]["max_length_error_mm"] <= 1.0  # against SIMM's own paths
    assert sum(a["what"].startswith("SIMM restraint functions") for a in report["approximations"]) == 11
    assert mujoco.MjModel.from_xml_path(str(out)).nu == 50


def test_forward_command_runs_a_joint_file_and_says_there_is_no_opensim_reference(simm_dir, tmp_path, capsys):
    jnt, _ = _files(simm_dir, "dynamic")
    muscle = read_simm(jnt).muscles[0].name
    controls = tmp_path / "controls.sto"
    controls.write_text(
        f"controls\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\ntime\t{muscle}\n0\t0.1\n1\t0.1\n"
    )
    assert (
        main(
            [
                "forward",
                "--model",
                str(jnt),
                "--controls",
                str(controls),
                "--duration",
                "0.05",
                "--out",
                str(tmp_path / "out"),
                "--compare",
            ]
        )
        == 0
    )
    assert "a SIMM model has no OpenSim counterpart" in capsys.readouterr().out
    assert (tmp_path / "out" / "forward_dynamic" / "trajectory.csv").is_file()


def test_the_muscle_file_defaults_to_the_one_the_joint_file_names(simm_dir):
    """joints.jnt has no joints.msl beside it; its ``muscle_file muscles_c.in`` line names its muscles."""
    jnt, msl = _files(simm_dir, "gait2d")
    assert read_simm(jnt).muscles == read_simm(jnt, msl).muscles


@pytest.mark.parametrize("key", ["dynamic", "gait2d"])
def test_path_engine_lengths_match_simms_own_paths(simm_dir, key):
    """The runtime's path engine (the paths a SIMM conversion runs by default) against SIMM's straight-line
    paths through the active points (converters.simm.kinematics.path_lengths_m), at 30 random poses (seed 1).

    The residual comes from the writer's quartic fits of the knee's spline DOFs (about 0.2 and 0.6 mm measured);
    MuJoCo's unfitted tendons are off by up to about 0.1 m at conditional points, hence paths:default opensim.
    """
    jnt, msl = _files(simm_dir, key)
    model = read_simm(jnt, msl)
    conversion = write_mjcf(model)
    assert {t.name: t.data for t in conversion.spec.texts}["paths:default"] == "opensim"
    compiled = compile_spec(conversion.spec)
    poses = sample_poses(model, 30, 1)
    names = [m.name for m in model.muscles]
    engine = sample_engine(
        compiled, describe(conversion.spec), poses, names, list(model.independent_coordinates)
    ).length_m
    records = read_joint_file(preprocess(jnt), str(jnt))
    muscle_file = msl or default_muscle_file(jnt)
    assert muscle_file is not None
    muscles = read_muscle_file(preprocess(muscle_file), str(muscle_file)).muscles
    for i, pose in enumerate(poses):
        simm = path_lengths_m(records, muscles, pose)
        np.testing.assert_allclose(engine[i], [simm[n] for n in names], atol=1e-3)


def test_every_run_command_takes_the_muscle_file_of_a_joint_file(simm_dir, tmp_path, capsys):
    """--msl names a muscle file of any name; it must go with a .jnt, and must exist."""
    import shutil

    jnt, _ = _files(simm_dir, "dynamic")
    renamed = tmp_path / "dynamic_muscles_v2.msl"
    shutil.copy(jnt.with_suffix(".msl"), renamed)
    lone = tmp_path / "dynamic.jnt"  # no .msl beside it and no muscle_file line it could find here
    lone.write_text(jnt.read_text())
    muscle = read_simm(jnt).muscles[0].name
    controls = tmp_path / "controls.sto"
    controls.write_text(
        f"controls\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\ntime\t{muscle}\n0\t0.1\n1\t0.1\n"
    )
    out = tmp_path / "out"
    assert (
        main(
            [
                "forward",
                "--model",
                str(lone),
                "--msl",
                str(renamed),
                "--controls",
                str(controls),
                "--duration",
                "0.02",
                "--pictures",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    metrics = json.loads((out / "forward_dynamic" / "metrics.json").read_text())
    assert metrics["stock"] is False and (out / "forward_dynamic" / "start.png").is_file()
    capsys.readouterr()
    assert main(["gravity", "--joint", "elbow", "--msl", str(renamed), "--out", str(out)]) == 2
    assert "goes with a SIMM joint file" in capsys.readouterr().err
    assert (
        main(
            [
                "forward",
                "--model",
                str(lone),
                "--msl",
                str(tmp_path / "none.msl"),
                "--controls",
                str(controls),
                "--out",
                str(out),
            ]
        )
        == 2
    )
    assert "--msl" in capsys.readouterr().err
