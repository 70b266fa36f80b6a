"""The reference-driven conversion and the muscle-path fidelity report, on the committed demo arm.

``fit_paths`` (``upexdyn-run convert``) chooses segments and conditional points and fits the
stand-ins against OpenSim 4.6; ``path_report`` / ``write_path_report`` (``upexdyn-run paths``) score every
muscle's length and moment arms. The demo arm's six muscles cover every path feature (see
``tests/test_demo_paths.py``): DEM_BIC (moving point), DEM_TRI (cylinder), DEM_DELT (sphere) convert exactly;
DEM_PEC (ellipsoid), DEM_ECR (torus) and DEM_BRA (conditional point) are approximated and fitted.

Measured (demo, OpenSim 4.6): the whole conversion takes ~0.8 s (OpenSim 0.4 s, fitting 0.4 s, 210 poses);
at this file's 100 random poses (seed 7) the length RMS goes from 2.17 to 0.37 mm (DEM_PEC; its sphere
stand-in wraps at none of the fitting poses, so this is the straight path), 2.40 to 0.69 mm (DEM_BRA,
conditional point left out) and 0.61 to 0.055 mm (DEM_ECR); the exact muscles stay below 1e-3 mm.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import DEMO_OSIM

from converters.mjcf import Conversion, compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj import opensim_engine
from upexdyn_mj.checks.paths import moving_point_caveats, path_report, write_path_report
from upexdyn_mj.cli import main
from upexdyn_mj.fitting import mujoco_paths
from upexdyn_mj.fitting.fit import PathFit, fit_paths
from upexdyn_mj.fitting.poses import random_poses
from upexdyn_mj.runtime.model_info import describe

MUSCLES = ("DEM_BIC", "DEM_TRI", "DEM_DELT", "DEM_PEC", "DEM_BRA", "DEM_ECR")
EXACT = ("DEM_BIC", "DEM_TRI", "DEM_DELT")  # no ellipsoid, torus or conditional point: MuJoCo is exact
FITTED = ("DEM_PEC", "DEM_BRA", "DEM_ECR")  # ellipsoid, conditional point, torus
EXACT_MM = 0.05
SWEEP_POINTS = 8
RANDOM_POSES = 20
N_CHECK = 100
CHECK_SEED = 7  # neither the fitting seed (1000) nor the report's (0)
SUMMARY_KEYS = {
    "muscles",
    "pairs",
    "length_rms_median_mm",
    "length_rms_worst_mm",
    "muscles_length_rms_over_1mm",
    "moment_arm_rms_median_mm",
    "moment_arm_rms_worst_mm",
    "pairs_moment_arm_rms_over_1mm",
    "moment_arm_rms_median_mm_vs_dLdq",
    "pairs_moment_arm_rms_over_1mm_vs_dLdq",
    "muscles_with_jumps",
}
ARM_KEYS = {"moment_arm_rms_mm", "moment_arm_max_mm", "moment_arm_rms_mm_vs_dLdq", "opensim_drops_moving_point"}


@pytest.fixture(scope="module")
def cache(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("opensim_cache")


@pytest.fixture(scope="module")
def model():
    return read_osim(DEMO_OSIM)


@pytest.fixture(scope="module")
def fitted(osim, cache) -> tuple[Conversion, PathFit]:
    return fit_paths(DEMO_OSIM, cache_dir=cache)


@pytest.fixture(scope="module")
def report(fitted, model, cache) -> tuple[dict, dict]:
    conversion, _ = fitted
    return path_report(
        DEMO_OSIM, model, conversion, cache_dir=cache, sweep_points=SWEEP_POINTS, random_poses=RANDOM_POSES
    )


def _length_rms_mm(conversion: Conversion, poses, reference) -> dict[str, float]:
    mine = mujoco_paths.sample_tendons(
        compile_spec(conversion.spec), describe(conversion.spec), poses, reference.muscles, reference.coordinates
    )
    valid = mujoco_paths.valid_reference(reference.length_m, mine.straight_m)
    error = np.where(valid, mine.length_m - reference.length_m, np.nan) * 1e3
    return {name: float(np.sqrt(np.nanmean(error[:, k] ** 2))) for k, name in enumerate(reference.muscles)}


# --- fit_paths ----------------------------------------------------------


def test_convert_with_reference_writes_one_tendon_per_muscle_and_fits_the_stand_ins(fitted):
    conversion, fit = fitted
    assert isinstance(conversion, Conversion) and isinstance(fit, PathFit)
    assert [plan.tendon for plan in conversion.tendons] == list(MUSCLES)
    mj_model = compile_spec(conversion.spec)
    assert [mj_model.tendon(i).name for i in range(mj_model.ntendon)] == list(MUSCLES)
    assert fit.poses > 0 and fit.opensim_s > 0 and fit.fit_s > 0
    # only the approximated muscles need choices or fits; the exact ones are written as they are
    assert set(fit.muscles) == set(FITTED)
    for muscle, wrap in (("DEM_PEC", "thorax_ellipsoid"), ("DEM_ECR", "wrist_torus")):
        entry = fit.muscles[muscle]
        assert wrap in entry["stand_ins"]
        assert entry["error_chosen_mm"] <= entry["error_writer_mm"]
        assert entry["error_fitted_mm"] <= entry["error_chosen_mm"] + 0.01  # the fit minimises soft-L1, not RMS
    assert fit.muscles["DEM_ECR"]["error_fitted_mm"] < fit.muscles["DEM_ECR"]["error_writer_mm"]
    bra = fit.muscles["DEM_BRA"]
    assert set(bra["conditionals"]) == {"DEM_BRA-P2"}
    assert bra["conditionals"]["DEM_BRA-P2"] in ("active", "omit", "slide")
    if "chosen_over" in bra:  # sliding won only after both were fitted
        assert bra["conditionals"]["DEM_BRA-P2"] == "slide"
        assert bra["error_fitted_mm"] < float(bra["chosen_over"].split()[0])
    else:  # otherwise the best choice before fitting stands
        assert bra["length_rms_mm_by_choice"][bra["conditionals"]["DEM_BRA-P2"]] == min(
            bra["length_rms_mm_by_choice"].values()
        )
    assert not any("invalid_reference_poses" in e for e in fit.muscles.values())  # OpenSim never fails on the demo


def test_without_fit_convert_with_reference_is_the_writer_alone(osim):
    conversion, fit = fit_paths(DEMO_OSIM, fit=False)
    assert fit.muscles == {} and fit.poses == 0
    assert [plan.tendon for plan in conversion.tendons] == list(MUSCLES)


def test_fitted_conversion_is_no_worse_than_the_writer_alone(osim, fitted, model, cache):
    poses = random_poses(DEMO_OSIM, N_CHECK, CHECK_SEED)
    reference = opensim_engine.path_samples(DEMO_OSIM, poses, moment_arms=False, cache_dir=cache)
    before = _length_rms_mm(write_mjcf(model), poses, reference)
    after = _length_rms_mm(fitted[0], poses, reference)
    for muscle in EXACT:
        assert before[muscle] < EXACT_MM and after[muscle] < EXACT_MM, muscle
    for muscle in FITTED:
        assert after[muscle] <= before[muscle] + 0.01, (muscle, before[muscle], after[muscle])
    assert sum(after[m] ** 2 for m in FITTED) < 0.5 * sum(before[m] ** 2 for m in FITTED), (before, after)


# --- path_report -----------------------------------------------------------------------


def test_report_has_lengths_and_moment_arms_per_muscle_and_coordinate(report):
    data, arrays = report
    assert list(data["muscles"]) == list(MUSCLES)
    assert data["opensim_version"].startswith("4.6")
    n_sweeps = data["poses"]["sweeps"]
    assert data["poses"] == {
        "sweeps": n_sweeps,
        "sweep_points": SWEEP_POINTS,
        "random": RANDOM_POSES,
        "total": n_sweeps * SWEEP_POINTS + RANDOM_POSES,
    }
    sweeps = arrays["plan"].sweeps  # every coordinate swept at every posture of experiments/paths.toml
    coordinates = set(opensim_engine.coordinate_ranges(DEMO_OSIM))
    assert {c for _, c, _ in sweeps} == coordinates
    assert n_sweeps == len(sweeps) == len({p for p, _, _ in sweeps}) * len(coordinates)
    assert len(arrays["plan"].poses) == data["poses"]["total"]
    for name, entry in data["muscles"].items():
        assert 0 <= entry["length_rms_mm"] <= entry["length_max_mm"], name
        assert entry["invalid_reference_poses"] == 0, name
        assert entry["coordinates"], f"{name} crosses no coordinate"
        for coordinate, arm in entry["coordinates"].items():
            assert set(arm) == ARM_KEYS, (name, coordinate)
            assert 0 <= arm["moment_arm_rms_mm"] <= arm["moment_arm_max_mm"], (name, coordinate)
            assert arm["opensim_drops_moving_point"] is False  # the demo's moving point has no same-body neighbour
    assert set(data["muscles"]["DEM_BIC"]["coordinates"]) == {"shoulder_elv", "elbow_flexion"}
    assert set(data["muscles"]["DEM_ECR"]["coordinates"]) == {"wrist_dev", "wrist_flex"}
    for muscle in FITTED:
        assert data["muscles"][muscle]["causes"], f"{muscle}'s approximation is not explained"


@pytest.mark.parametrize("muscle", EXACT)
def test_report_finds_the_exact_muscles_within_0_05_mm(report, muscle):
    entry = report[0]["muscles"][muscle]
    assert entry["length_rms_mm"] < EXACT_MM and entry["length_max_mm"] < EXACT_MM
    for coordinate, arm in entry["coordinates"].items():
        assert arm["moment_arm_rms_mm"] < EXACT_MM and arm["moment_arm_max_mm"] < EXACT_MM, coordinate
        assert arm["moment_arm_rms_mm_vs_dLdq"] < EXACT_MM, coordinate
    assert entry["jumps"] == [] and entry["causes"] == []


def test_report_summary(report):
    data, _ = report
    summary = data["summary"]
    assert SUMMARY_KEYS <= set(summary), SUMMARY_KEYS - set(summary)
    assert summary["muscles"] == len(MUSCLES)
    assert summary["pairs"] == sum(len(m["coordinates"]) for m in data["muscles"].values())
    lengths = [m["length_rms_mm"] for m in data["muscles"].values()]
    assert summary["length_rms_worst_mm"] == pytest.approx(max(lengths))
    assert summary["length_rms_median_mm"] == pytest.approx(float(np.median(lengths)))
    assert summary["muscles_length_rms_over_1mm"] == sum(v > 1 for v in lengths)
    assert summary["length_rms_worst_mm"] < 5.0  # the fitted stand-ins stay within millimetres
    assert set(summary["muscles_with_jumps"]) <= set(FITTED)


def test_write_path_report_writes_json_markdown_and_plots_and_refuses_to_overwrite(report, tmp_path):
    data, arrays = report
    out = tmp_path / "paths"
    write_path_report(data, arrays, out)
    written = json.loads((out / "paths.json").read_text())
    assert written["summary"] == data["summary"] and list(written["muscles"]) == list(MUSCLES)
    markdown = (out / "paths.md").read_text()
    assert markdown.startswith("# Muscle paths: MuJoCo vs OpenSim 4.6")
    assert "## Worst ten muscles" in markdown
    rows = [line for line in markdown.splitlines() if line.startswith("| DEM_")]
    assert len(rows) == min(10, len(MUSCLES))

    def worst(name: str) -> float:  # ranked by the larger of length RMS and the worst moment-arm RMS
        m = data["muscles"][name]
        return max([m["length_rms_mm"], *(a["moment_arm_rms_mm"] for a in m["coordinates"].values())])

    assert [row.split("|")[1].strip() for row in rows] == sorted(MUSCLES, key=worst, reverse=True)
    for muscle in MUSCLES:
        png = out / "plots" / f"{muscle}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", muscle
    first = (out / "paths.md").read_text()
    with pytest.raises(FileExistsError):
        write_path_report(data, arrays, out, plots=False)
    assert (out / "paths.md").read_text() == first
    (out / "paths.md").write_text("old")
    write_path_report(data, arrays, out, plots=False, overwrite=True)
    assert (out / "paths.md").read_text() == first


# --- upexdyn-run paths -----------------------------------------------------------------


def test_cli_paths_writes_the_report_and_refuses_a_second_run(osim, tmp_path, cache, capsys):
    out = tmp_path / "paths"
    argv = [
        "paths",
        str(DEMO_OSIM),
        "--out",
        str(out),
        "--sweep-points",
        "6",
        "--random-poses",
        "10",
        "--no-plots",
        "--cache",
        str(cache),
    ]
    assert main(argv) == 0
    assert "wrote" in capsys.readouterr().out
    data = json.loads((out / "paths.json").read_text())
    assert list(data["muscles"]) == list(MUSCLES)
    assert data["poses"]["sweep_points"] == 6 and data["poses"]["random"] == 10
    assert (out / "paths.md").is_file() and not (out / "plots").exists()
    first = (out / "paths.json").read_text()
    assert main(argv) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (out / "paths.json").read_text() == first
    assert main(argv + ["--overwrite"]) == 0


# --- OpenSim's computeMomentArm and moving points ---------------------------------------------


def _demo_with_biceps_insertion_on_the_forearm(tmp_path: Path) -> Path:
    """The demo with a fixed point after DEM_BIC's moving point, on the moving point's own body (forearm)."""
    text = DEMO_OSIM.read_text()
    anchor = "</MovingPathPoint>"
    assert text.count(anchor) == 1
    extra = (
        '\n\t\t\t\t\t\t\t\t<PathPoint name="DEM_BIC-P5">'
        "\n\t\t\t\t\t\t\t\t\t<socket_parent_frame>/bodyset/forearm</socket_parent_frame>"
        "\n\t\t\t\t\t\t\t\t\t<location>0.008 -0.1 0.002</location>"
        "\n\t\t\t\t\t\t\t\t</PathPoint>"
    )
    variant = tmp_path / "demo_arm_bic_p5.osim"
    variant.write_text(text.replace(anchor, anchor + extra))
    return variant


def test_moving_point_caveats_only_where_a_neighbour_is_on_the_same_body(model, tmp_path):
    assert moving_point_caveats(model) == {}  # DEM_BIC-P4 (forearm) follows P3 on upper_arm
    variant = read_osim(_demo_with_biceps_insertion_on_the_forearm(tmp_path))
    assert [p.name for p in variant.path("DEM_BIC").points][-2:] == ["DEM_BIC-P4", "DEM_BIC-P5"]
    assert moving_point_caveats(variant) == {"DEM_BIC": ["elbow_flexion"]}


def test_report_flags_where_opensim_drops_the_moving_point_term(osim, tmp_path):
    """With a same-body neighbour OpenSim's computeMomentArm misses the moving point's motion (mm), while
    MuJoCo still equals OpenSim's -dL/dq; the report says which comparison to believe."""
    path = _demo_with_biceps_insertion_on_the_forearm(tmp_path)
    variant = read_osim(path)
    data, _ = path_report(path, variant, write_mjcf(variant), sweep_points=6, random_poses=10)
    biceps = data["muscles"]["DEM_BIC"]
    assert biceps["length_rms_mm"] < EXACT_MM
    elbow, shoulder = biceps["coordinates"]["elbow_flexion"], biceps["coordinates"]["shoulder_elv"]
    assert elbow["opensim_drops_moving_point"] and not shoulder["opensim_drops_moving_point"]
    assert elbow["moment_arm_rms_mm"] > 1.0  # against computeMomentArm
    assert elbow["moment_arm_rms_mm_vs_dLdq"] < EXACT_MM  # against OpenSim's own -dL/dq
    assert shoulder["moment_arm_rms_mm"] < EXACT_MM
