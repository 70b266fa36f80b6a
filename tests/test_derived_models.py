"""Models a user would bring (MoBL-ARMS derivatives, built at test time by :mod:`derived_models`), converted.

- ligaments beside the muscles: each Ligament is reported as omitted (its force is
  not applied) and its path is a passive tendon that OpenSim samples and the
  fitting fits like a muscle's;
- control bounds: the MJCF's ctrlrange is what OpenSim 4.6 holds after loading
  (a 3.x file's min_control 0 becomes the Millard default 0.01), and a 4.x file
  with min_control below minimum_activation is refused, as OpenSim refuses it;
- two arms (100 muscles): every name renamed, kinematics and path lengths as OpenSim's.

Fixtures are written under pytest's tmp_path; the release files are only read.
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest
from derived_models import CONTROLS_30000, CONTROLS_40000, LIGAMENTS, bimanual, with_control_bounds, with_ligaments

from converters.errors import ModelError
from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.cli import main

CMC = "MOBL_ARMS_module6_7_CMC.osim"
MS33 = Path("Benchmarking Simulations") / "3.3 Model with Millard-Schutte Matched Curves"
OFFSET = (0.0, 0.0, -0.4)  # where bimanual() hangs the copy, m in ground
POSITION_ATOL_M = 1e-4
ORIENTATION_ATOL_DEG = 0.05


@pytest.fixture(scope="module")
def ligament_osim(ms41_dir: Path, tmp_path_factory) -> Path:
    return with_ligaments(ms41_dir / CMC, tmp_path_factory.mktemp("ligaments") / "with_ligaments.osim")


@pytest.fixture(scope="module")
def controls_30000_osim(release_dir: Path, tmp_path_factory) -> Path:
    source = release_dir / MS33 / CMC
    if not source.is_file():
        pytest.skip(f"{source} not found")
    bounds = {name: written for name, (written, _) in CONTROLS_30000.items()}
    return with_control_bounds(source, tmp_path_factory.mktemp("controls") / "controls_30000.osim", bounds)


@pytest.fixture(scope="module")
def controls_40000_osim(ms41_dir: Path, tmp_path_factory) -> Path:
    return with_control_bounds(
        ms41_dir / CMC, tmp_path_factory.mktemp("controls") / "controls_40000.osim", CONTROLS_40000
    )


@pytest.fixture(scope="module")
def bimanual_osim(ms41_dir: Path, tmp_path_factory) -> Path:
    return bimanual(ms41_dir / CMC, tmp_path_factory.mktemp("bimanual") / "bimanual.osim", offset=OFFSET)


def _tendons(model: mujoco.MjModel) -> list[str]:
    return [model.tendon(i).name for i in range(model.ntendon)]


def _actuator_targets(model: mujoco.MjModel) -> set[str]:
    return {model.tendon(model.actuator_trnid[i, 0]).name for i in range(model.nu)}


def _ligament_omissions(omitted: list[tuple[str, str, str]]) -> dict[str, str]:
    return {name: kind for kind, name, _ in omitted if kind.startswith("Ligament")}


# --- ligaments ---------------------------------------------------------------


def test_ligament_model_is_valid_in_opensim(osim, ligament_osim: Path):
    model = osim.Model(str(ligament_osim))
    state = model.initSystem()
    model.realizePosition(state)
    assert model.getMuscles().getSize() == 50
    for name, (index, *_rest) in LIGAMENTS.items():
        ligament = osim.Ligament.safeDownCast(model.getForceSet().get(name))
        assert ligament is not None and model.getForceSet().getIndex(name) == index
        assert 0.0 < ligament.getLength(state) < 0.1


def test_ligaments_are_reported_as_omitted_with_what_is_lost_and_their_paths_are_passive_tendons(ligament_osim):
    model = read_osim(ligament_osim)
    assert [(r.kind, r.name) for r in model.unconverted] == [("Ligament", n) for n in LIGAMENTS]
    conversion = write_mjcf(model)
    compiled = compile_spec(conversion.spec)
    assert _tendons(compiled) == [p.name for p in model.paths]  # ForceSet order, ligaments included
    assert compiled.nu == 50 and not set(LIGAMENTS) & _actuator_targets(compiled)
    reasons = _ligament_omissions(conversion.omitted)
    assert set(reasons) == set(LIGAMENTS)
    for name, kind in reasons.items():
        assert "pcsa_force * force_length_curve(length / resting_length), is not applied" in kind
        assert f"written as tendon {name!r}, which has no actuator and applies no force" in kind


def test_the_release_model_with_four_ligaments_writes_them_as_omitted(release_dir: Path):
    model = read_osim(release_dir / "Model" / "4.1" / "MOBL_ARMS_41.osim")
    conversion = write_mjcf(model)
    assert set(_ligament_omissions(conversion.omitted)) == {"s_glenohum", "m_glenohum", "i_glenohum", "coracohum"}
    assert len(conversion.tendons) == 54 and len(conversion.spec.actuators) == 50


def test_opensim_samples_the_ligament_paths_and_the_writer_matches_them(osim, ligament_osim: Path):
    from upexdyn_mj import opensim_engine
    from upexdyn_mj.checks.conversion import sample_poses
    from upexdyn_mj.fitting import mujoco_paths
    from upexdyn_mj.runtime.model_info import describe

    model = read_osim(ligament_osim)
    poses = sample_poses(model, 8, seed=5)
    names = list(LIGAMENTS)
    reference = opensim_engine.path_samples(ligament_osim, poses, muscles=names, method="finite_difference")
    assert opensim_engine.path_samples(ligament_osim, poses[:1], moment_arms=False).muscles == [
        p.name for p in model.paths
    ]
    conversion = write_mjcf(model)
    compiled = compile_spec(conversion.spec)
    mine = mujoco_paths.sample_tendons(compiled, describe(conversion.spec), poses, names, reference.coordinates)
    np.testing.assert_allclose(mine.length_m, reference.length_m, rtol=0, atol=5e-4)
    crossed = ~np.isnan(reference.moment_arm_m)
    assert crossed.any()
    np.testing.assert_allclose(mine.moment_arm_m[crossed], reference.moment_arm_m[crossed], rtol=0, atol=5e-4)


def test_convert_no_fit_writes_the_ligament_model(ligament_osim: Path, tmp_path: Path, capsys):
    out = tmp_path / "ligaments.xml"
    assert main(["convert", str(ligament_osim), "-o", str(out), "--no-fit"]) == 0
    loaded = mujoco.MjModel.from_xml_path(str(out))
    assert set(LIGAMENTS) <= set(_tendons(loaded)) and loaded.nu == 50
    assert "52 tendons" in capsys.readouterr().out


def test_conversion_report_lists_the_ligaments_as_omitted(osim, ligament_osim: Path, tmp_path: Path):
    from converters.mjcf.save import save_mjcf
    from upexdyn_mj.checks.conversion import conversion_report

    conversion = write_mjcf(read_osim(ligament_osim))
    out = save_mjcf(conversion.spec, tmp_path / "ligaments.xml")
    report = conversion_report(ligament_osim, out, conversion, poses=5, seed=1)
    omitted = {o["name"]: o["kind"] for o in report["omitted"]}
    assert set(LIGAMENTS) <= set(omitted) and all("is not applied" in omitted[n] for n in LIGAMENTS)
    assert report["kinematics"]["max_position_error_mm"] < 1e-3


@pytest.mark.slow
def test_fitted_convert_with_report_fits_the_ligament_paths(ligament_osim: Path, tmp_path: Path):
    """The user's failing command (``ValueError: 's_glenohum' is not in list``), now with the ligaments fitted."""
    out, report_file = tmp_path / "fitted.xml", tmp_path / "report.json"
    argv = [
        "convert",
        str(ligament_osim),
        "-o",
        str(out),
        "--fit",
        "--report",
        str(report_file),
        "--poses",
        "20",
        "--cache",
        str(tmp_path / "cache"),
    ]
    assert main(argv) == 0
    report = json.loads(report_file.read_text())
    fitted = report["path_fit"]["muscles"]
    for name in LIGAMENTS:
        assert "not_fitted" not in fitted.get(name, {})
        assert report["paths"]["muscles"].get(name, {}).get("length_rms_mm", 0.0) < 0.5
    assert set(LIGAMENTS) <= {o["name"] for o in report["omitted"] if o["kind"].startswith("Ligament (")}
    assert fitted["s_glenohum"]["error_fitted_mm"] < 0.1  # it wraps an ellipsoid: a fitted stand-in
    loaded = mujoco.MjModel.from_xml_path(str(out))
    assert loaded.nu == 50 and set(LIGAMENTS) <= set(_tendons(loaded))


# --- control bounds ----------------------------------------------------------


def _opensim_controls(osim, path: Path) -> dict[str, tuple[float, float]]:
    model = osim.Model(str(path))
    model.initSystem()  # OpenSim 4.6 refuses min_control < minimum_activation here
    muscles = model.getMuscles()
    return {
        muscles.get(i).getName(): (muscles.get(i).getMinControl(), muscles.get(i).getMaxControl())
        for i in range(muscles.getSize())
    }


def test_3x_file_control_bounds_and_ctrlrange_equal_what_opensim_holds(osim, controls_30000_osim: Path):
    expected = _opensim_controls(osim, controls_30000_osim)
    assert len(expected) == 50
    for name, (_, held) in CONTROLS_30000.items():
        assert expected[name] == held, name
    model = read_osim(controls_30000_osim)
    compiled = compile_spec(write_mjcf(model).spec)
    for name, bounds in expected.items():
        assert (model.muscle(name).min_control, model.muscle(name).max_control) == bounds, name
        assert tuple(compiled.actuator(name).ctrlrange) == bounds, name
    assert "min_control" in model.muscle("DELT1").defaulted  # 0 in the file: OpenSim drops it


def test_3x_file_muscles_pack_for_the_runtime_and_the_report(controls_30000_osim: Path, tmp_path: Path):
    """``convert --report`` crashed in pack_muscle (``DELT1_r: min_control < minimum_activation``)."""
    from upexdyn_mj.checks.conversion import muscle_approximations
    from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S
    from upexdyn_mj.runtime.millard_packing import pack_muscle

    model = read_osim(controls_30000_osim)
    for muscle in model.muscles:
        pack_muscle(muscle)
    out = tmp_path / "controls.xml"
    assert main(["convert", str(controls_30000_osim), "-o", str(out), "--no-fit"]) == 0
    section = muscle_approximations(out, controls_30000_osim, None, MUSCLE_TIMESTEP_S)
    assert section is not None and section["timestep_s"] == MUSCLE_TIMESTEP_S


def test_4x_file_with_min_control_below_minimum_activation_is_refused_as_opensim_refuses_it(
    osim, controls_40000_osim: Path
):
    with pytest.raises(RuntimeError, match="Minimum control cannot be less than minimum activation"):
        _opensim_controls(osim, controls_40000_osim)
    with pytest.raises(ModelError) as info:
        read_osim(controls_40000_osim)
    assert info.value.file == str(controls_40000_osim)
    assert info.value.element.endswith("Millard2012EquilibriumMuscle[@name='DELT1']/min_control")
    assert "below its minimum_activation 0.01" in info.value.reason and "OpenSim 4.6 refuses" in info.value.reason


@pytest.mark.parametrize(
    "options", [["--no-fit"], [], ["--no-fit", "--report", "report.json"]], ids=["no-fit", "fitted", "report"]
)
def test_convert_of_the_refused_4x_file_returns_2_naming_file_and_muscle(
    controls_40000_osim: Path, tmp_path: Path, capsys, options: list[str]
):
    options = [str(tmp_path / o) if o.endswith(".json") else o for o in options]
    assert main(["convert", str(controls_40000_osim), "-o", str(tmp_path / "x.xml"), *options]) == 2
    err = capsys.readouterr().err
    assert str(controls_40000_osim) in err and "DELT1" in err and "min_control" in err
    assert not (tmp_path / "x.xml").exists()


@pytest.mark.slow
def test_fitted_convert_with_report_of_the_3x_file(osim, controls_30000_osim: Path, tmp_path: Path):
    out, report_file = tmp_path / "fitted.xml", tmp_path / "report.json"
    argv = [
        "convert",
        str(controls_30000_osim),
        "-o",
        str(out),
        "--fit",
        "--report",
        str(report_file),
        "--poses",
        "20",
        "--cache",
        str(tmp_path / "cache"),
    ]
    assert main(argv) == 0
    report = json.loads(report_file.read_text())
    assert report["muscles"]["timestep_s"] > 0 and report["path_fit"]["poses"] > 0
    loaded = mujoco.MjModel.from_xml_path(str(out))
    for name, bounds in _opensim_controls(osim, controls_30000_osim).items():
        assert tuple(loaded.actuator(name).ctrlrange) == bounds, name


# --- two arms ----------------------------------------------------------------


def test_bimanual_model_is_valid_in_opensim(osim, bimanual_osim: Path, ms41_dir: Path):
    model = osim.Model(str(bimanual_osim))
    model.initSystem()
    original = osim.Model(str(ms41_dir / CMC))
    original.finalizeFromProperties()
    assert model.getMuscles().getSize() == 100
    for count in ("getBodySet", "getJointSet", "getCoordinateSet", "getConstraintSet", "getForceSet"):
        assert getattr(model, count)().getSize() == 2 * getattr(original, count)().getSize(), count


def test_bimanual_writer_has_100_actuators_and_both_arms_coordinates(bimanual_osim: Path, tmp_path: Path):
    model = read_osim(bimanual_osim)
    conversion = write_mjcf(model)
    compiled = compile_spec(conversion.spec)
    assert compiled.nu == 100 and compiled.ntendon == 100
    right = [c.name for c in model.coordinates if not c.name.endswith("_l")]
    assert len(right) == 21 and {f"{c}_l" for c in right} | set(right) == set(conversion.coordinates)
    assert {"DELT1", "DELT1_l", "APL", "APL_l"} <= _actuator_targets(compiled)
    copies = {w.name: w.body for w in model.wrap_objects if w.name.endswith("_l")}
    assert copies and all(body.endswith("_l") for body in copies.values())
    assert not conversion.omitted
    out = tmp_path / "bimanual.xml"
    assert main(["convert", str(bimanual_osim), "-o", str(out), "--no-fit"]) == 0
    assert mujoco.MjModel.from_xml_path(str(out)).nu == 100


def _frames(conversion, path: Path, poses: list[dict[str, float]]):
    """OpenSim's body frames at ``poses``, the body names, and MuJoCo's body-frame positions and rotations."""
    from upexdyn_mj.checks.conversion import mujoco_body_frames
    from upexdyn_mj.opensim_engine import sample_body_frames

    reference = sample_body_frames(path, poses)
    bodies = reference["bodies"][1:]  # ground first: it is the MuJoCo world
    positions, rotations = mujoco_body_frames(compile_spec(conversion.spec), conversion.spec, bodies, poses)
    return reference, bodies, positions, rotations


def test_bimanual_kinematics_match_opensim_and_the_copy_hangs_beside_the_original(osim, bimanual_osim: Path):
    from upexdyn_mj.checks.conversion import sample_poses

    model = read_osim(bimanual_osim)
    conversion = write_mjcf(model)
    default = {c: model.coordinate(c).default_value for c in model.independent_coordinates}
    poses = [default] + sample_poses(model, 8, seed=11)
    reference, bodies, positions, rotations = _frames(conversion, bimanual_osim, poses)
    error_m = np.linalg.norm(positions - reference["position_m"][:, 1:], axis=-1)
    relative = np.einsum("...ji,...jk->...ik", rotations, reference["rotation"][:, 1:])
    error_deg = np.degrees(np.arccos(np.clip((np.trace(relative, axis1=-2, axis2=-1) - 1) / 2, -1, 1)))
    assert len(bodies) == 24
    assert error_m.max() < POSITION_ATOL_M, dict(zip(bodies, error_m.max(axis=0), strict=True))
    assert error_deg.max() < ORIENTATION_ATOL_DEG, dict(zip(bodies, error_deg.max(axis=0), strict=True))
    hand, hand_l = bodies.index("hand"), bodies.index("hand_l")
    np.testing.assert_allclose(positions[0, hand_l] - positions[0, hand], OFFSET, rtol=0, atol=1e-12)
    assert np.linalg.norm(positions[1:, hand_l] - positions[1:, hand] - OFFSET, axis=-1).min() > 0.01


def test_bimanual_copies_have_the_originals_path_lengths_in_both_engines(osim, bimanual_osim: Path):
    """With both arms in the same pose each copied path has its original's length: points, frames, moving and
    conditional points' coordinates and wrap objects were all renamed consistently."""
    from upexdyn_mj import opensim_engine
    from upexdyn_mj.checks.conversion import sample_poses
    from upexdyn_mj.fitting import mujoco_paths
    from upexdyn_mj.runtime.model_info import describe

    model = read_osim(bimanual_osim)
    right = [c for c in model.independent_coordinates if not c.endswith("_l")]
    poses = [{**{c: p[c] for c in right}, **{f"{c}_l": p[c] for c in right}} for p in sample_poses(model, 4, seed=2)]
    reference = opensim_engine.path_samples(bimanual_osim, poses, moment_arms=False)
    names = [m for m in reference.muscles if not m.endswith("_l")]
    assert len(reference.muscles) == 100 and len(names) == 50
    column = {m: k for k, m in enumerate(reference.muscles)}
    original = reference.length_m[:, [column[m] for m in names]]
    np.testing.assert_allclose(reference.length_m[:, [column[f"{m}_l"] for m in names]], original, rtol=0, atol=1e-9)
    conversion = write_mjcf(model)
    mine = mujoco_paths.sample_tendons(
        compile_spec(conversion.spec), describe(conversion.spec), poses, reference.muscles, reference.coordinates
    )
    np.testing.assert_allclose(
        mine.length_m[:, [column[f"{m}_l"] for m in names]],
        mine.length_m[:, [column[m] for m in names]],
        rtol=0,
        atol=1e-9,
    )
