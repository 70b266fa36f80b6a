"""The muscle check against the committed OpenSim 4.6 answers (reference_results/opensim46/*/muscle_check.json).

The answers are ``upexdyn-run muscles`` output of ours; each is used only for the model file it was made
from (SHA-256), so a changed release file fails loudly here instead of scoring against stale numbers.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from converters.osim import read_osim
from upexdyn_mj.checks import muscle_bench
from upexdyn_mj.checks.muscles import DYNAMIC_RMS_GOAL_PCT, STATIC_GOAL_PCT, load_answers, muscle_check
from upexdyn_mj.cli import main
from upexdyn_mj.config import references_dir

ANSWERS = references_dir()


def _module6_7(family: str, release_dir: Path, tutorial33_dir: Path) -> Path:
    if family == "ms41":
        return (
            release_dir
            / "Benchmarking Simulations"
            / "4.1 Model with Millard-Schutte Matched Curves"
            / "MOBL_ARMS_module6_7_CMC.osim"
        )
    return tutorial33_dir / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim"


@pytest.fixture(scope="module", params=["ms41", "schutte2014"])
def checked(request, release_dir, tutorial33_dir):
    path = _module6_7(request.param, release_dir, tutorial33_dir)
    answers = load_answers(ANSWERS / request.param / "muscle_check.json", path)
    assert answers is not None, f"committed OpenSim answers do not match {path}"
    model = read_osim(path)
    report, _ = muscle_check(model, answers)
    return request.param, report


def test_every_muscle_is_checked(checked):
    family, report = checked
    assert report["summary"]["muscles"] == 50
    kinds = {r["kind"] for r in report["muscles"].values()}
    assert kinds == {"ms41": {"Millard2012EquilibriumMuscle"}, "schutte2014": {"Schutte1993Muscle_Deprecated"}}[family]


def test_static_forces_match_opensim(checked):
    _, report = checked
    worst = {n: r["static_max_pct"] for n, r in report["muscles"].items() if r["static_max_pct"] > STATIC_GOAL_PCT}
    assert not worst


def test_dynamic_forces_match_opensim(checked):
    _, report = checked
    worst = {
        n: r["dynamic_rms_pct"] for n, r in report["muscles"].items() if r["dynamic_rms_pct"] > DYNAMIC_RMS_GOAL_PCT
    }
    assert not worst


def test_stiff_fibres_are_relaxed_and_only_they(checked):
    """Short-tendon muscles are relaxed (RK4 at 0.5 ms would diverge). Millard's long-tendon forearm
    muscles (fibre damping 0.1) are not, nor ms41's rigid-tendon PECM1; Schutte's damping of 0.017
    makes every one of its fibres stiff."""
    family, report = checked
    relaxed = {n for n, r in report["muscles"].items() if r["relaxed_fiber"]}
    assert {"TMAJ", "DELT3", "PQ"} <= relaxed
    if family == "ms41":
        assert not relaxed & {"PECM1", "FDSL", "EDCM", "FCU"}
    else:
        assert len(relaxed) == 50


def test_explicit_integration_of_a_stiff_fibre_fails(release_dir, tutorial33_dir):
    """Why the relaxation exists: without it, schutte2014's PECM1 loses its force at 0.5 ms."""
    path = _module6_7("schutte2014", release_dir, tutorial33_dir)
    answers = load_answers(ANSWERS / "schutte2014" / "muscle_check.json", path)
    model = read_osim(path)
    muscles = [m for m in muscle_bench.checked_muscles(model) if m.name == "PECM1"]
    mj_model = muscle_bench.mujoco_bench(dataclasses.replace(model, muscles=muscles))
    k = answers.muscles.index("PECM1")
    relaxed = muscle_bench.mujoco_trajectory(mj_model, muscles)[:, 0]
    explicit = muscle_bench.mujoco_trajectory(mj_model, muscles, relax=False)[:, 0]
    f_max = muscles[0].max_isometric_force

    def rms(f: np.ndarray) -> float:
        return float(np.sqrt(np.mean((f - answers.trajectory_N[:, k]) ** 2)) / f_max * 100)

    assert rms(relaxed) < DYNAMIC_RMS_GOAL_PCT < 10 < rms(explicit)


def test_cli_writes_the_report(tmp_path, release_dir):
    model = (
        release_dir
        / "Benchmarking Simulations"
        / "4.1 Model with Millard-Schutte Matched Curves"
        / "MOBL_ARMS_module6_7_CMC.osim"
    )
    args = [
        "muscles",
        str(model),
        "--out",
        str(tmp_path),
        "--answers",
        str(ANSWERS / "ms41" / "muscle_check.json"),
        "--no-plots",
    ]
    assert main(args) == 0
    assert (tmp_path / "muscles.json").is_file() and "PECM1" in (tmp_path / "muscles.md").read_text()
    assert main(args) == 2  # nothing is overwritten without --overwrite


def test_conversion_report_lists_the_relaxed_muscles_with_their_errors(tmp_path, tutorial33_dir):
    from converters.mjcf import write_mjcf
    from converters.mjcf.save import save_mjcf
    from upexdyn_mj.checks.conversion import muscle_approximations

    osim_path = tutorial33_dir / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim"
    mjcf = tmp_path / "schutte2014.xml"
    save_mjcf(write_mjcf(read_osim(osim_path)).spec, mjcf)
    section = muscle_approximations(mjcf, osim_path, None, 5e-4)  # the committed answers serve this file
    assert section["timestep_s"] == 5e-4 and len(section["relaxed_fibers"]) == 50
    assert "upexdyn-run muscles" in section["check"]
    errors = section["measured"]["relaxed_muscles"]
    assert set(errors) == set(section["relaxed_fibers"])
    assert max(e["dynamic_rms_pct"] for e in errors.values()) < DYNAMIC_RMS_GOAL_PCT
