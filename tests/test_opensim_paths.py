"""Tests of upexdyn_mj.opensim_engine.paths on the ms41 CMC model (module 6/7) and the demo arm.

Needs OpenSim 4.6 and the MoBL-ARMS release (skipped otherwise; read in place).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("opensim")

from upexdyn_mj.fitting import poses as pose_sets
from upexdyn_mj.opensim_engine import paths as op

SEVEN = ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"]
SHOULDER = SEVEN[:3]
POSE = {
    "elv_angle": 0.5,
    "shoulder_elv": 0.8,
    "shoulder_rot": 0.3,
    "elbow_flexion": 1.2,
    "pro_sup": 0.4,
    "deviation": 0.1,
    "flexion": 0.3,
}


@pytest.fixture(scope="module")
def cmc(ms41_dir: Path) -> Path:
    return ms41_dir / "MOBL_ARMS_module6_7_CMC.osim"


@pytest.fixture(scope="module")
def crossed(cmc: Path) -> dict[str, list[str]]:
    return op.crossed_coordinates(cmc)


def _default_pose(osim, path: Path) -> dict[str, float]:
    model = osim.Model(str(path))  # keep the model alive while its coordinates are read
    cs = model.getCoordinateSet()
    return {n: cs.get(n).getDefaultValue() for n in op.coordinate_ranges(path, include_locked=True)}


@pytest.mark.requires_release
def test_default_pose_lengths_equal_getLength(osim, cmc: Path) -> None:
    model = osim.Model(str(cmc))
    state = model.initSystem()
    muscles = model.getMuscles()
    expected = {muscles.get(i).getName(): muscles.get(i).getLength(state) for i in range(muscles.getSize())}
    samples = op.path_samples(cmc, [_default_pose(osim, cmc)], moment_arms=False)
    assert samples.muscles == list(expected)  # 50 muscles, ForceSet order
    assert len(samples.muscles) == 50
    np.testing.assert_allclose(samples.length_m[0], list(expected.values()), rtol=0, atol=1e-9)
    assert np.isnan(samples.moment_arm_m).all()
    assert samples.coordinates == ["r_z", *SEVEN] and samples.opensim_version.startswith("4.6")


@pytest.mark.requires_release
def test_crossed_coordinates_topology(crossed: dict[str, list[str]]) -> None:
    assert crossed["BIClong"] == [*SHOULDER, "elbow_flexion", "pro_sup"]
    assert crossed["TRIlat"] == ["elbow_flexion"]
    assert crossed["ECRB"] == ["elbow_flexion", "pro_sup", "deviation", "flexion"]
    assert crossed["FDPL"] == ["pro_sup", "deviation", "flexion"]  # ulna -> hand
    assert crossed["SUP"] == ["pro_sup"] and crossed["DELT1"] == SHOULDER


@pytest.mark.requires_release
def test_crossed_coordinates_match_moment_arms(cmc: Path, crossed: dict[str, list[str]]) -> None:
    """Every pair outside ``crossed`` has zero moment arm at random poses; every pair in it has some."""
    everything = {m: SEVEN for m in crossed}
    poses = pose_sets.random_poses(cmc, 4, seed=3)
    fd = op.path_samples(cmc, poses, moment_arms=everything, method="finite_difference")
    ma = op.path_samples(cmc, poses, moment_arms=everything)
    for i, muscle in enumerate(fd.muscles):
        for j, coord in enumerate(fd.coordinates[1:], start=1):
            fd_max, ma_max = np.abs(fd.moment_arm_m[:, i, j]).max(), np.abs(ma.moment_arm_m[:, i, j]).max()
            if coord in crossed[muscle]:
                assert fd_max > 1e-5 and ma_max > 1e-5, (muscle, coord)
            else:  # iterative wraps give ~1e-13 m length noise; computeMomentArm leaks ~1e-5 m
                assert fd_max < 1e-6 and ma_max < 1e-4, (muscle, coord, fd_max, ma_max)  # (two wraps: PQ)


@pytest.mark.requires_release
@pytest.mark.parametrize(
    "muscle, coord",
    [
        ("DELT1", "shoulder_elv"),
        ("CORB", "shoulder_elv"),
        ("BRA", "elbow_flexion"),
        ("ECRB", "elbow_flexion"),
        ("EDCM", "elbow_flexion"),
    ],
)
def test_finite_difference_agrees_with_computeMomentArm(cmc: Path, muscle: str, coord: str) -> None:
    """Pairs without moving points beside same-body points, and without ellipsoid or torus wraps acting."""
    poses = [
        POSE,
        {"shoulder_elv": 0.3},
        {"elv_angle": 1.0, "shoulder_elv": 1.6, "shoulder_rot": 0.5, "elbow_flexion": 0.6, "pro_sup": -0.5},
    ]
    spec = {muscle: [coord]}
    ma = op.path_samples(cmc, poses, muscles=[muscle], moment_arms=spec)
    fd = op.path_samples(cmc, poses, muscles=[muscle], moment_arms=spec, method="finite_difference")
    j = ma.coordinates.index(coord)
    np.testing.assert_allclose(fd.moment_arm_m[:, 0, j], ma.moment_arm_m[:, 0, j], rtol=0, atol=1e-6)
    assert np.abs(ma.moment_arm_m[:, 0, j]).max() > 1e-3


@pytest.mark.requires_release
def test_coupled_moment_arm_includes_shoulder_girdle(osim, cmc: Path) -> None:
    """computeMomentArm about shoulder_elv = -dL/dq with clavicle and scapula following the couplers."""
    from upexdyn_mj.opensim_engine.model import full_pose

    ses = op._Session(cmc)
    gp = ses.paths["DELT1"]
    ses.set_pose(POSE)
    ma = gp.computeMomentArm(ses.state, ses.cs.get("shoulder_elv"))
    full, h, lengths = full_pose(ses.osim, ses.model, ses.couplers, POSE), 1e-6, []
    for sign in (1, -1):  # girdle held still: only shoulder_elv moves
        for name, value in {**full, "shoulder_elv": full["shoulder_elv"] + sign * h}.items():
            ses.cs.get(name).setValue(ses.state, value, False)
        ses.model.realizePosition(ses.state)
        lengths.append(gp.getLength(ses.state))
    still = -(lengths[0] - lengths[1]) / (2 * h)
    fd = op.path_samples(cmc, [POSE], muscles=["DELT1"], method="finite_difference")
    j = fd.coordinates.index("shoulder_elv")
    assert fd.moment_arm_m[0, 0, j] == pytest.approx(ma, abs=1e-8)
    assert abs(still - ma) > 0.3 * abs(ma)  # 21.9 vs 14.6 mm


@pytest.mark.requires_release
def test_known_computeMomentArm_discrepancies(cmc: Path) -> None:
    """Moving points next to same-body points (APL) and the SUP cylinder: computeMomentArm != -dL/dq."""
    spec = {"APL": ["flexion"], "SUP": ["pro_sup"]}
    ma = op.path_samples(cmc, [POSE], muscles=list(spec), moment_arms=spec)
    fd = op.path_samples(cmc, [POSE], muscles=list(spec), moment_arms=spec, method="finite_difference")
    apl, sup = (fd.coordinates.index(c) for c in ("flexion", "pro_sup"))
    assert fd.moment_arm_m[0, 0, apl] == pytest.approx(0.00953, abs=1e-5)
    assert ma.moment_arm_m[0, 0, apl] == pytest.approx(0.00624, abs=1e-5)
    assert fd.moment_arm_m[0, 1, sup] > 0 > ma.moment_arm_m[0, 1, sup]


@pytest.mark.requires_release
def test_finite_difference_next_to_conditional_jump(cmc: Path) -> None:
    """BRA's conditional points switch off below elbow_flexion = -1e-5 (length jumps 5 mm)."""
    poses = [{"elbow_flexion": q} for q in (-0.95e-5, -1.05e-5, -3e-5, 0.0)]
    spec = {"BRA": ["elbow_flexion"]}
    fd = op.path_samples(cmc, poses, muscles=["BRA"], moment_arms=spec, method="finite_difference")
    ma = op.path_samples(cmc, poses, muscles=["BRA"], moment_arms=spec)
    j = fd.coordinates.index("elbow_flexion")
    assert fd.length_m[0, 0] - fd.length_m[1, 0] > 4e-3
    np.testing.assert_allclose(fd.moment_arm_m[:, 0, j], ma.moment_arm_m[:, 0, j], rtol=0, atol=1e-6)
    assert not fd.suspect.any()


@pytest.mark.requires_release
def test_wrapping_reports_triceps_cylinder(cmc: Path) -> None:
    poses = [{"elbow_flexion": 0.0}, {"elbow_flexion": 1.5}]
    samples = op.path_samples(cmc, poses, muscles=["TRIlat", "BIClong"], moment_arms=False, wrapping=True)
    assert samples.wrapping[0][0] == [] and samples.wrapping[1][0] == [("TRI", 3)]  # TRIlat P4-P5
    assert ("BIClong", 1) in samples.wrapping[1][1]  # range "2 5", 1-based
    points = op.path_points_in_ground(cmc, poses, "TRIlat")
    assert [p.shape for p in points] == [(5, 3), (7, 3)]  # 5 path points + 2 tangent points
    polyline = np.linalg.norm(np.diff(points[0], axis=0), axis=1).sum()
    assert polyline == pytest.approx(samples.length_m[0, 0], abs=1e-12)


@pytest.mark.requires_release
def test_sweep_and_random_poses(cmc: Path, osim) -> None:
    ranges = pose_sets.coordinate_ranges(cmc)
    # drawn from the file as read, no OpenSim: the same ranges, in the same order, as OpenSim 4.6's
    assert list(ranges.items()) == list(op.coordinate_ranges(cmc).items())
    assert list(ranges) == SEVEN  # r_z is locked in the file
    assert ranges["shoulder_elv"] == pytest.approx((0.0, np.pi))
    base = {c: 0.1 for c in SEVEN}
    sweeps = pose_sets.sweep_poses(cmc, base, points=30)
    assert len(sweeps) == 7 * 30 and [c for c, _ in sweeps[::30]] == SEVEN
    for coord, pose in sweeps:
        assert all(pose[c] == 0.1 for c in SEVEN if c != coord)
    assert sweeps[30][1]["shoulder_elv"] == 0.0 and sweeps[59][1]["shoulder_elv"] == pytest.approx(np.pi)
    assert pose_sets.sweep_poses({"a": (0.0, 1.0)}, {}, points=3) == [
        ("a", {"a": 0.0}),
        ("a", {"a": 0.5}),
        ("a", {"a": 1.0}),
    ]
    poses = pose_sets.random_poses(ranges, 50, seed=1)
    assert poses == pose_sets.random_poses(cmc, 50, seed=1)
    for c, (lo, hi) in ranges.items():
        assert all(lo <= p[c] <= hi for p in poses)


@pytest.mark.requires_release
def test_cache_round_trip(cmc: Path, tmp_path: Path) -> None:
    kwargs = {"muscles": ["TRIlat", "BRA"], "wrapping": True, "cache_dir": tmp_path}
    first = op.path_samples(cmc, [POSE], **kwargs)
    again = op.path_samples(cmc, [POSE], **kwargs)
    assert len(list(tmp_path.glob("*.npz"))) == 1 and again.wall_s == first.wall_s
    assert again.muscles == first.muscles and again.wrapping == first.wrapping
    np.testing.assert_array_equal(again.moment_arm_m, first.moment_arm_m)
    op.path_samples(cmc, [POSE], method="finite_difference", **kwargs)
    assert len(list(tmp_path.glob("*.npz"))) == 2


@pytest.mark.requires_release
def test_bad_requests(cmc: Path) -> None:
    with pytest.raises(ValueError, match="not path actuators"):
        op.path_samples(cmc, [{}], muscles=["nope"])
    with pytest.raises(ValueError, match="not independent"):
        op.path_samples(cmc, [{}], muscles=["BRA"], moment_arms={"BRA": ["wrist_hand_r1"]})
    with pytest.raises(ValueError, match="method"):
        op.path_samples(cmc, [{}], method="exact")


def test_demo_arm(osim, demo_osim: Path) -> None:
    crossed = op.crossed_coordinates(demo_osim)
    if not crossed:
        pytest.skip("the demo arm has no path actuators yet")
    poses = pose_sets.random_poses(demo_osim, 3, seed=0)
    ma = op.path_samples(demo_osim, poses)
    fd = op.path_samples(demo_osim, poses, method="finite_difference")
    assert np.isfinite(ma.length_m).all() and (ma.length_m > 0).all()
    asked = ~np.isnan(ma.moment_arm_m)
    np.testing.assert_array_equal(asked, ~np.isnan(fd.moment_arm_m))
    np.testing.assert_allclose(fd.moment_arm_m[asked], ma.moment_arm_m[asked], rtol=0, atol=1e-3)


@pytest.mark.slow
@pytest.mark.requires_release
def test_ms41_benchmark_set(osim, cmc: Path) -> None:
    """The scoring set: 7 sweeps x 30 + 200 random poses, every crossed pair (~2 x 20 s)."""
    poses = [p for _, p in pose_sets.sweep_poses(cmc, _default_pose(osim, cmc), 30)]
    poses += pose_sets.random_poses(cmc, 200, 0)
    ma = op.path_samples(cmc, poses)
    fd = op.path_samples(cmc, poses, method="finite_difference")
    assert ma.moment_arm_m.shape == (410, 50, 8) and np.isfinite(ma.length_m[~ma.suspect]).all()
    assert np.nanmax(ma.length_m) > 100  # TMIN at random poses (119 m): failed wrapping
    assert (~np.isnan(ma.moment_arm_m)).sum() == 410 * 151  # crossed pairs
    ok = ~(ma.suspect | fd.suspect)
    # 0.972 on the sweeps: TMIN alone (1 of 50) is shorter than its own polyline at most poses
    assert ok[:210].mean() > 0.96 and ok[210:].mean() > 0.9
    assert np.isnan(fd.moment_arm_m).sum() - np.isnan(ma.moment_arm_m).sum() < 100  # jumps on both sides
    close = (np.abs(fd.moment_arm_m - ma.moment_arm_m) <= 1e-6)[:, :, 4]  # elbow_flexion
    assert 0.6 < close[ok & ~np.isnan(ma.moment_arm_m[:, :, 4])].mean() < 0.8  # not where wraps act
