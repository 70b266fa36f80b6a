"""Muscle-tendon lengths and moment arms of a converted model, as MuJoCo computes them.

The moment arm about an independent coordinate ``c`` is OpenSim's
``-dL/dc`` with every coupled joint and moving-point slide following ``c``:
``-ten_J @ dqpos/dc``, where ``dqpos/dc`` comes from the joint equalities
(each a polynomial of its root joint). This is what MuJoCo's dynamics does
with a tendon force once its equality constraints hold, so it is the moment
arm an actuator on the tendon will have.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from upexdyn_mj.runtime.model_info import ModelInfo

__all__ = ["TendonSamples", "sample_tendons", "pose_arrays", "joint_velocity_maps", "valid_reference"]


@dataclass
class TendonSamples:
    """MuJoCo's side of :class:`upexdyn_mj.opensim_engine.PathSamples`: the same first four fields."""

    muscles: list[str]
    """tendon names: each muscle's tendon is named after it"""
    coordinates: list[str]
    length_m: np.ndarray
    """(n_pose, n_tendon)"""
    moment_arm_m: np.ndarray
    """(n_pose, n_tendon, n_coordinate)"""
    straight_m: np.ndarray
    """(n_pose, n_tendon) length of the polyline through the tendon's sites, wraps ignored"""


def joint_velocity_maps(
    model: mujoco.MjModel, info: ModelInfo, qpos: Mapping[str, float], coordinates: Sequence[str]
) -> np.ndarray:
    """(n_coordinate, nv): d qvel / d coordinate at the pose ``qpos`` (by joint name)."""
    out = np.zeros((len(coordinates), model.nv))
    column = {name: k for k, name in enumerate(coordinates)}
    for name, c in info.coordinates.items():
        if not c.dependent and name in column:
            out[column[name], model.jnt_dofadr[model.joint(c.joint).id]] = c.slope
    for coupling in info.couplings:
        root = info.coordinate_of_joint(coupling.root_joint)
        if root not in column:
            continue
        slope = info.coordinates[root].slope
        derivative = np.polynomial.polynomial.polyder(coupling.coefficients)
        value = np.polynomial.polynomial.polyval(qpos[coupling.root_joint], derivative)
        out[column[root], model.jnt_dofadr[model.joint(coupling.joint).id]] = value * slope
    return out


def _dense_tendon_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """(ntendon, nv) from MuJoCo's sparse ``ten_J`` (sparsity in ``model.ten_J_*``)."""
    dense = np.zeros((model.ntendon, model.nv))
    for t in range(model.ntendon):
        start, count = model.ten_J_rowadr[t], model.ten_J_rownnz[t]
        dense[t, model.ten_J_colind[start : start + count]] = data.ten_J[start : start + count]
    return dense


def pose_arrays(
    model: mujoco.MjModel, info: ModelInfo, poses: Sequence[Mapping[str, float]], coordinates: Sequence[str]
) -> tuple[np.ndarray, np.ndarray]:
    """qpos (n, nq) of ``poses`` (independent values, rad or m; others 0) and the velocity maps
    (n, n_coordinate, nv) of :func:`joint_velocity_maps` there."""
    qpos = np.zeros((len(poses), model.nq))
    maps = np.zeros((len(poses), len(coordinates), model.nv))
    for i, pose in enumerate(poses):
        joints = info.joint_values(dict(pose))
        for joint, value in joints.items():
            qpos[i, model.jnt_qposadr[model.joint(joint).id]] = value
        maps[i] = joint_velocity_maps(model, info, joints, coordinates)
    return qpos, maps


def sample_tendons(
    model: mujoco.MjModel,
    info: ModelInfo,
    poses: Sequence[Mapping[str, float]],
    tendons: Sequence[str] | None = None,
    coordinates: Sequence[str] | None = None,
) -> TendonSamples:
    """Lengths and moment arms at ``poses`` (independent coordinate values, rad or m; others 0)."""
    names = list(tendons) if tendons is not None else [model.tendon(i).name for i in range(model.ntendon)]
    coords = list(coordinates) if coordinates is not None else list(info.independent)
    ids = [model.tendon(n).id for n in names]
    data = mujoco.MjData(model)
    lengths = np.zeros((len(poses), len(ids)))
    arms = np.zeros((len(poses), len(ids), len(coords)))
    straight = np.zeros((len(poses), len(ids)))
    sites = [_tendon_sites(model, t) for t in ids]
    all_qpos, all_maps = pose_arrays(model, info, poses, coords)
    for i, (qpos, maps) in enumerate(zip(all_qpos, all_maps, strict=True)):
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        jac = _dense_tendon_jacobian(model, data)[ids]
        lengths[i] = data.ten_length[ids]
        arms[i] = -(jac @ maps.T)
        for k, site_ids in enumerate(sites):
            straight[i, k] = np.linalg.norm(np.diff(data.site_xpos[site_ids], axis=0), axis=1).sum()
    return TendonSamples(names, coords, lengths, arms, straight)


def _tendon_sites(model: mujoco.MjModel, tendon: int) -> list[int]:
    adr, num = model.tendon_adr[tendon], model.tendon_num[tendon]
    return [
        int(model.wrap_objid[i])
        for i in range(adr, adr + num)
        if int(model.wrap_type[i]) == int(mujoco.mjtWrap.mjWRAP_SITE)
    ]


MAX_DETOUR_M = 0.07


def valid_reference(
    reference_length_m: np.ndarray, straight_m: np.ndarray, suspect: np.ndarray | None = None
) -> np.ndarray:
    """Where a reference length is believable: finite and at most 7 cm longer than the straight path.

    OpenSim 4.6's wrapping sometimes fails: an ellipsoid returns wrap points
    metres away (TMIN reaches 97 m at extreme shoulder elevation) or NaN, and a
    torus, which always "wraps", can be applied to a segment far from its ring
    and pull the path there and back (EDCM: +85 mm at zero wrist deviation,
    jumping back at -10 and +2 deg). The longest wrap of MoBL-ARMS that is
    not such a failure (SUP, up to about 300 deg round the radius) adds 6 cm,
    so a reference more than 7 cm beyond the straight path counts as a
    reference failure, not as a conversion error; the report says how many.
    ``suspect`` adds the reference's own flags
    (:attr:`upexdyn_mj.opensim_engine.paths.PathSamples.suspect`: lengths beyond fibre
    plus tendon slack length, moment arms beyond 10 cm, and lengths shorter
    than the polyline through OpenSim's own path points).
    """
    valid = np.isfinite(reference_length_m) & (reference_length_m <= straight_m + MAX_DETOUR_M)
    return valid if suspect is None else valid & ~suspect
