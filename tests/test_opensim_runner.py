"""Tests of upexdyn_mj.opensim_engine.forward against the release's module 1 results.

Needs OpenSim 4.6 (skipped otherwise) and the MoBL-ARMS release, found at
``$UPEXDYN_RELEASE`` (default: the shared upstream copy; skipped if absent).
The data are read in place, never copied.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("opensim")

from conftest import MS41, RELEASE

from upexdyn_mj import opensim_engine
from upexdyn_mj.harness.storage import read_storage

MODULE1 = MS41 / "MOBL_ARMS_module1_nomuscles.osim"
RESULTS1 = MS41 / "CompareResults" / "Module_1_results"

if not MODULE1.is_file():
    pytest.skip(f"MoBL-ARMS release not found at {RELEASE}", allow_module_level=True)

pytestmark = pytest.mark.requires_release  # each case runs in < 1 s: not "slow"

SEVEN = ("elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion")

# joint -> (free coordinate, pose in rad, reference column stored in degrees?)
# In the 4.1 files the wrist flexion is stored in radians, the rest in degrees.
MODULE1_CASES = {
    "shoulder": ("shoulder_elv", {"shoulder_elv": np.radians(30.0)}, True),
    "elbow": ("elbow_flexion", {"elbow_flexion": np.radians(40.0)}, True),
    "wrist": ("flexion", {"elbow_flexion": np.radians(90.0), "pro_sup": np.radians(90.0)}, False),
}


def _steps(run: opensim_engine.OpenSimRun, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Integrator-step samples (time s, value) of one coordinate."""
    keep = ~run.interpolated
    return run.time_s[keep], run.coordinates[name][keep]


@pytest.fixture(scope="module")
def module1_runs() -> dict[str, opensim_engine.OpenSimRun]:
    """The three module 1 runs (about 2 s wall in total)."""
    return {
        joint: opensim_engine.run_forward(MODULE1, free=[free], pose=pose, duration_s=5.0)
        for joint, (free, pose, _) in MODULE1_CASES.items()
    }


@pytest.mark.parametrize("joint", list(MODULE1_CASES))
def test_module1_matches_compare_results(joint: str, module1_runs: dict) -> None:
    """RMSE against CompareResults (OpenSim interpolated onto its times) <= 1e-3 deg."""
    free, _, ref_in_degrees = MODULE1_CASES[joint]
    ref = read_storage(RESULTS1 / f"Comparison_results_module1{joint}.sto")
    ref_rad = ref.coordinate(free)
    if ref_in_degrees:
        ref_rad = np.radians(ref_rad)
    t, q = _steps(module1_runs[joint], free)
    assert t[0] == 0.0 and t[-1] == pytest.approx(5.0)
    rmse_deg = np.degrees(np.sqrt(np.mean((np.interp(ref.time_s, t, q) - ref_rad) ** 2)))
    assert rmse_deg <= 1e-3, f"{joint}: RMSE {rmse_deg:.3g} deg"
    assert module1_runs[joint].wall_s > 0.0


@pytest.mark.parametrize("joint", list(MODULE1_CASES))
def test_module1_locks_and_couplers(joint: str, module1_runs: dict) -> None:
    """Locked coordinates stay at their pose; all coordinates are reported."""
    free, pose, _ = MODULE1_CASES[joint]
    run = module1_runs[joint]
    names = opensim_engine.sample_body_frames(MODULE1, [pose])["coordinate_names"]
    assert set(run.coordinates) == set(names)
    for name in SEVEN:
        if name != free:
            assert np.ptp(run.coordinates[name]) < 1e-8, name
            assert run.coordinates[name][0] == pytest.approx(pose.get(name, 0.0), abs=1e-12)
    assert np.ptp(run.coordinates[free]) > 0.1
    if joint == "wrist":  # wrist_hand_r3 is a coupled half of flexion
        assert np.ptp(run.coordinates["wrist_hand_r3"]) > 0.1


def test_report_grid(module1_runs: dict) -> None:
    """Every 10 ms grid point is present; step samples and grid are merged."""
    run = module1_runs["elbow"]
    assert np.all(np.diff(run.time_s) > 0)
    grid = np.arange(501) * 0.01
    nearest = np.abs(run.time_s[:, None] - grid[None, :]).min(axis=0)
    assert nearest.max() < 1e-9
    assert run.interpolated.shape == run.time_s.shape
    assert run.interpolated.any() and not run.interpolated.all()
    assert set(run.speeds) == set(run.coordinates)
    assert run.opensim_version.startswith("4.")


def test_initial_state_equals_sampled_pose(module1_runs: dict) -> None:
    """run_forward's initial state equals the sample_body_frames pose."""
    _, pose, _ = MODULE1_CASES["shoulder"]
    frames = opensim_engine.sample_body_frames(MODULE1, [pose])
    run = module1_runs["shoulder"]
    for k, name in enumerate(frames["coordinate_names"]):
        assert run.coordinates[name][0] == pytest.approx(frames["coordinates"][0, k], abs=1e-10)
    # the scapula follows shoulder_elv through its couplers
    assert abs(run.coordinates["sternoclavicular_r2"][0]) > 0.05


def test_sample_body_frames_shapes_and_rotations() -> None:
    poses = [{}, {"elbow_flexion": np.pi / 2, "flexion": 0.5, "deviation": 0.2}]
    out = opensim_engine.sample_body_frames(MODULE1, poses)
    n_body = len(out["bodies"])
    assert out["bodies"][0] == "ground" and "hand" in out["bodies"]
    assert out["position_m"].shape == (2, n_body, 3)
    assert out["rotation"].shape == (2, n_body, 3, 3)
    assert out["coordinates"].shape == (2, len(out["coordinate_names"]))
    rot = out["rotation"]
    assert np.allclose(rot @ np.swapaxes(rot, -1, -2), np.eye(3), atol=1e-12)
    assert np.allclose(out["position_m"][:, 0], 0.0) and np.allclose(rot[:, 0], np.eye(3))
    hand = out["bodies"].index("hand")
    assert not np.allclose(out["position_m"][0, hand], out["position_m"][1, hand])


def test_unknown_or_dependent_names_are_rejected() -> None:
    with pytest.raises(ValueError, match="independent"):
        opensim_engine.run_forward(MODULE1, free=["wrist_hand_r3"], pose={}, duration_s=0.01)
    with pytest.raises(ValueError, match="independent"):
        opensim_engine.sample_body_frames(MODULE1, [{"no_such_coordinate": 1.0}])
    with pytest.raises(ValueError, match="muscles"):
        opensim_engine.run_forward(MODULE1, free=[], pose={}, duration_s=0.01, muscles="x")


def test_motion_types() -> None:
    types = opensim_engine.coordinate_motion_types(MODULE1)
    assert types["deviation"] == "coupled" and types["flexion"] == "coupled"
    assert types["elbow_flexion"] == "rotational"
    assert opensim_engine.independent_coordinates(MODULE1) == list(SEVEN)


def test_mass_properties() -> None:
    props = opensim_engine.mass_properties(MODULE1)
    hand = props["hand"]
    assert hand["mass_kg"] == pytest.approx(0.5819)
    assert hand["mass_center_m"].shape == (3,)
    inertia = hand["inertia_about_com"]
    assert np.allclose(inertia, inertia.T)
    assert np.diag(inertia) == pytest.approx([0.00011, 6e-05, 0.00015])
    assert "ground" not in props
