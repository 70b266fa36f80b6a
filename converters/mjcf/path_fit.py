"""Fit a tendon's stand-in wrap geoms to reference lengths and moment arms.

Where MuJoCo cannot reproduce an OpenSim wrap object (an ellipsoid, a torus,
two objects on one segment), the writer places a sphere or cylinder. Here each
such geom of one tendon gets a centre offset, a radius scale and (cylinders) a
tilt, found by least squares on reference samples: lengths and moment arms at
given poses, computed by the reference platform. Only that tendon's private
geoms and side sites move, so muscles are fitted one at a time.

The reference is plain arrays (this module knows nothing of OpenSim); the
residual is in millimetres, lengths and moment arms weighted alike.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.mjcf.transforms import matrix_from_quat, quat_from_matrix
from converters.rotations import axis_angle

__all__ = ["FitTarget", "FitResult", "PathFit", "fit_tendon", "residual_mm", "tendon_lengths_and_arms"]

_MM = 1e3
_SHIFT_SCALE_M = 0.01  # prior: stand-ins move by about a centimetre at most
_PRIOR_WEIGHT = 0.05


@dataclass
class PathFit:
    """What a reference-driven conversion chose and fitted, per muscle (:func:`upexdyn_mj.fitting.fit.fit_paths`)."""

    muscles: dict[str, dict] = field(default_factory=dict)
    poses: int = 0
    opensim_s: float = 0.0
    """wall time of the reference's samples [s]"""
    fit_s: float = 0.0
    """wall time of the choices and fits [s]"""
    stages_s: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class FitTarget:
    """Reference samples for one tendon.

    ``qpos`` (n, nq) are the poses in the MuJoCo model, ``velocity_maps``
    (n, n_coordinate, nv) the joint velocities per unit coordinate velocity
    at each pose, ``length_m`` (n,) and ``moment_arm_m`` (n, n_coordinate) the
    reference values (NaN where the coordinate is not crossed or the
    reference is not valid at that pose: such samples do not count).
    """

    qpos: NDArray[np.float64]
    velocity_maps: NDArray[np.float64]
    length_m: NDArray[np.float64]
    moment_arm_m: NDArray[np.float64]
    coordinate_values: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    """(n,) value of each independent coordinate at the poses, and ``coordinates`` their map columns"""
    coordinates: tuple[str, ...] = ()


@dataclass(frozen=True)
class FitResult:
    geoms: dict[str, dict[str, list[float]]]
    """per geom: pos, quat, size; per side site (key ``site:<name>``): pos"""
    rms_before_mm: float
    rms_after_mm: float
    evaluations: int
    extra: tuple[float, ...] = ()
    """the fitted ``extra`` parameters"""


def tendon_lengths_and_arms(
    model: mujoco.MjModel, data: mujoco.MjData, tendon: int, target: FitTarget
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Length (n,) and moment arms (n, n_coordinate) of ``tendon`` at the target's poses."""
    n = target.qpos.shape[0]
    lengths = np.zeros(n)
    arms = np.zeros((n, target.velocity_maps.shape[1]))
    start, count = model.ten_J_rowadr[tendon], model.ten_J_rownnz[tendon]
    columns = model.ten_J_colind[start : start + count]
    for i in range(n):
        data.qpos[:] = target.qpos[i]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        lengths[i] = data.ten_length[tendon]
        row = data.ten_J[start : start + count]
        arms[i] = -(target.velocity_maps[i][:, columns] @ row)
    return lengths, arms


@dataclass
class _Geom:
    id: int
    pos0: NDArray[np.float64]
    rot0: NDArray[np.float64]
    radius0: float
    cylinder: bool
    side: int | None
    side_offset0: NDArray[np.float64] | None


def residual_mm(model: mujoco.MjModel, data: mujoco.MjData, tendon: int, target: FitTarget) -> NDArray[np.float64]:
    lengths, arms = tendon_lengths_and_arms(model, data, tendon, target)
    r_length = np.nan_to_num(lengths - target.length_m) * _MM
    mask = np.isfinite(target.moment_arm_m)
    r_arm = (arms - np.nan_to_num(target.moment_arm_m))[mask] * _MM
    return np.concatenate([r_length, r_arm])


def _apply(model: mujoco.MjModel, geoms: list[_Geom], x: NDArray[np.float64]) -> None:
    k = 0
    for g in geoms:
        shift = x[k : k + 3] * _SHIFT_SCALE_M
        scale = float(np.exp(x[k + 3]))
        k += 4
        rot = g.rot0
        if g.cylinder:
            tilt = np.array([x[k], x[k + 1], 0.0])
            k += 2
            angle = float(np.linalg.norm(tilt))
            if angle > 1e-12:
                rot = g.rot0 @ axis_angle(tilt, angle)
        model.geom_pos[g.id] = g.pos0 + g.rot0 @ shift
        model.geom_quat[g.id] = quat_from_matrix(rot)
        model.geom_size[g.id, 0] = g.radius0 * scale
        if g.side is not None and g.side_offset0 is not None:
            model.site_pos[g.side] = model.geom_pos[g.id] + rot @ (g.rot0.T @ g.side_offset0) * scale


def _cost(r: NDArray[np.float64]) -> float:
    """soft-L1 cost with a 1 mm scale, as least_squares minimises it"""
    return float(np.sum(2.0 * (np.sqrt(1.0 + r**2) - 1.0)))


def _geom_state(model: mujoco.MjModel, geom_name: str, side_name: str | None) -> _Geom:
    """A stand-in geom (and its side site) as it is before the fit."""
    g = model.geom(geom_name).id
    side = model.site(side_name).id if side_name else None
    return _Geom(
        g,
        model.geom_pos[g].copy(),
        matrix_from_quat(model.geom_quat[g]),
        float(model.geom_size[g, 0]),
        int(model.geom_type[g]) == int(mujoco.mjtGeom.mjGEOM_CYLINDER),
        side,
        None if side is None else model.site_pos[side] - model.geom_pos[g],
    )


def _fitted(
    model: mujoco.MjModel,
    geoms: list[tuple[str, str | None]],
    state: list[_Geom],
    sites: list[str],
    site_ids: list[int],
    site_pos0: NDArray[np.float64],
) -> dict[str, dict[str, list[float]]]:
    """The fitted geoms' pose and size and the sites' positions, by name (:attr:`FitResult.geoms`)."""
    out: dict[str, dict[str, list[float]]] = {}
    for (geom_name, side_name), g in zip(geoms, state, strict=True):
        out[geom_name] = {
            "pos": model.geom_pos[g.id].tolist(),
            "quat": model.geom_quat[g.id].tolist(),
            "size": model.geom_size[g.id].tolist(),
        }
        if side_name and g.side is not None:
            out[f"site:{side_name}"] = {"pos": model.site_pos[g.side].tolist()}
    for name, i, p0 in zip(sites, site_ids, site_pos0, strict=True):
        out[f"site:{name}"] = {"pos": model.site_pos[i].tolist(), "offset": (model.site_pos[i] - p0).tolist()}
    return out


def fit_tendon(
    model: mujoco.MjModel,
    tendon: str,
    geoms: list[tuple[str, str | None]],
    target: FitTarget,
    *,
    sites: list[str] = (),
    extra: tuple[int, Callable[[NDArray[np.float64]], None]] | None = None,
    max_evaluations: int = 400,
) -> FitResult:
    """Fit ``geoms`` (geom name, side site name or None) and the positions of ``sites`` of ``tendon``.

    ``extra`` is ``(n, apply)``: n more parameters, which ``apply`` turns into
    changes of ``target.qpos`` and ``target.velocity_maps`` (a moving point's
    polynomial, for example). ``model`` is updated in place. The loss is soft-L1 with a 1 mm scale, so
    the few reference samples where OpenSim's own wrapping jumps do not pull
    the fit away from the many where it is smooth.
    """
    data = mujoco.MjData(model)
    t_id = model.tendon(tendon).id
    state = [_geom_state(model, geom_name, side_name) for geom_name, side_name in geoms]
    site_ids = [model.site(name).id for name in sites]
    site_pos0 = model.site_pos[site_ids].copy()
    n_geom = sum(6 if g.cylinder else 4 for g in state)
    n_sites = 3 * len(site_ids)
    n_extra, apply_extra = extra if extra is not None else (0, None)
    n_params = n_geom + n_sites + n_extra
    before = residual_mm(model, data, t_id, target)

    def apply(x: NDArray[np.float64]) -> None:
        _apply(model, state, x[:n_geom])
        if site_ids:
            model.site_pos[site_ids] = site_pos0 + x[n_geom : n_geom + n_sites].reshape(-1, 3) * _SHIFT_SCALE_M
        if apply_extra is not None:
            apply_extra(x[n_geom + n_sites :])

    def fun(x: NDArray[np.float64]) -> NDArray[np.float64]:
        apply(x)
        return np.concatenate([residual_mm(model, data, t_id, target), _PRIOR_WEIGHT * x * np.sqrt(len(before))])

    from scipy.optimize import least_squares  # here: importing this module (a model run does) needs no scipy

    x0 = np.zeros(n_params)
    solution = least_squares(
        fun, x0, method="trf", diff_step=1e-3, max_nfev=max_evaluations, x_scale=1.0, loss="soft_l1", f_scale=1.0
    )
    best = solution.x if _cost(fun(solution.x)) < _cost(fun(x0)) else x0
    apply(best)
    after = residual_mm(model, data, t_id, target)
    return FitResult(
        _fitted(model, geoms, state, sites, site_ids, site_pos0),
        float(np.sqrt(np.mean(before**2))),
        float(np.sqrt(np.mean(after**2))),
        solution.nfev,
        tuple(float(v) for v in best[n_geom + n_sites :]),
    )
