"""Conversion report: the MJCF measured against OpenSim 4.6 (``upexdyn-run convert --report``)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from converters.mjcf import Conversion, compile_spec
from converters.model import Model
from converters.osim import read_osim
from upexdyn_mj import opensim_engine
from upexdyn_mj.errors import OpenSimUnavailable
from upexdyn_mj.runtime.model_info import describe

__all__ = [
    "conversion_report",
    "sample_poses",
    "mujoco_body_frames",
    "path_approximations",
    "muscle_approximations",
    "measure_muscles",
]


def sample_poses(model: Model, n: int, seed: int) -> list[dict[str, float]]:
    """``n`` uniform random poses of the independent coordinates within their ranges [rad or m]."""
    rng = np.random.default_rng(seed)
    names = model.independent_coordinates
    ranges = np.array([model.coordinate(c).range for c in names])
    ranges = np.clip(ranges, -np.pi, np.pi)
    values = rng.uniform(ranges[:, 0], ranges[:, 1], size=(n, len(names)))
    return [dict(zip(names, row, strict=True)) for row in values]


def mujoco_body_frames(
    mj_model: mujoco.MjModel, spec: mujoco.MjSpec, bodies: list[str], poses: list[dict[str, float]]
) -> tuple[np.ndarray, np.ndarray]:
    """Positions (n, b, 3) [m] and rotations (n, b, 3, 3) of OpenSim body frames (sites) in MuJoCo."""
    info = describe(spec)
    data = mujoco.MjData(mj_model)
    positions = np.zeros((len(poses), len(bodies), 3))
    rotations = np.tile(np.eye(3), (len(poses), len(bodies), 1, 1))
    sites = _site_names(mj_model)  # every converted body has a site of its name; ground has none
    for i, pose in enumerate(poses):
        for joint, value in info.joint_values(pose).items():
            data.qpos[mj_model.joint(joint).qposadr[0]] = value
        mujoco.mj_kinematics(mj_model, data)
        for j, body in enumerate(bodies):
            if body in sites:
                positions[i, j] = data.site(body).xpos
                rotations[i, j] = data.site(body).xmat.reshape(3, 3)
    return positions, rotations


def _site_names(model: mujoco.MjModel) -> set[str]:
    return {model.site(i).name for i in range(model.nsite)}


def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    relative = np.einsum("...ji,...jk->...ik", a, b)
    cos = (np.trace(relative, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def conversion_report(
    osim_path: Path, mjcf_path: Path, conversion: Conversion, *, poses: int = 500, seed: int = 0
) -> dict:
    """Kinematics at ``poses`` random poses, mass properties, approximations and omissions.

    A SIMM model has no OpenSim counterpart: :func:`upexdyn_mj.checks.simm_conversion.simm_conversion_report`.
    """
    model = conversion.source or read_osim(osim_path)  # upexdyn_mj.convert's conversions carry the model read
    spec = mujoco.MjSpec.from_file(str(mjcf_path))  # the file as written, not the in-memory spec
    mj_model = compile_spec(spec)
    samples = sample_poses(model, poses, seed)
    report: dict = {"model": str(osim_path), "mjcf": str(mjcf_path), "seed": seed}
    try:
        frames = opensim_engine.sample_body_frames(osim_path, samples)
    except OpenSimUnavailable as exc:
        report["kinematics"] = {"poses": 0, "note": f"not measured: {exc}"}
        return report
    bodies = [b for b in frames["bodies"] if b != model.ground]
    index = [frames["bodies"].index(b) for b in bodies]
    positions, rotations = mujoco_body_frames(mj_model, spec, bodies, samples)
    pos_err_mm = 1e3 * np.linalg.norm(positions - frames["position_m"][:, index], axis=-1)
    rot_err_deg = _angle_deg(rotations, frames["rotation"][:, index])
    report["kinematics"] = {
        "poses": poses,
        "max_position_error_mm": float(pos_err_mm.max()),
        "rms_position_error_mm": float(np.sqrt(np.mean(pos_err_mm**2))),
        "max_orientation_error_deg": float(rot_err_deg.max()),
        "rms_orientation_error_deg": float(np.sqrt(np.mean(rot_err_deg**2))),
        "per_body": {
            b: {
                "max_position_error_mm": float(pos_err_mm[:, j].max()),
                "max_orientation_error_deg": float(rot_err_deg[:, j].max()),
            }
            for j, b in enumerate(bodies)
        },
    }
    report["mass"] = _mass_report(osim_path, mj_model, bodies)
    report["approximations"] = [
        {"what": a.what, "source": a.source, "max_error": a.max_error, "unit": a.unit}
        for a in conversion.approximations
    ]
    report["omitted"] = [{"kind": k, "name": n, "source": s} for k, n, s in conversion.omitted]
    report["not_converted_by_design"] = [
        "contacts: disabled, as in the benchmark (bone meshes and capsules are drawn only: no mass, no contact)"
    ]
    return report


def _mass_report(osim_path: Path, mj_model: mujoco.MjModel, bodies: list[str]) -> dict:
    reference = opensim_engine.mass_properties(osim_path)
    max_inertia = 0.0
    max_com = 0.0
    for body in bodies:
        b = mj_model.body(body)
        site = mj_model.site(body)
        r_site = np.empty(9)
        mujoco.mju_quat2Mat(r_site, site.quat)
        r_site = r_site.reshape(3, 3)  # OpenSim body frame in MuJoCo body frame
        r_inertia = np.empty(9)
        mujoco.mju_quat2Mat(r_inertia, mj_model.body_iquat[b.id])
        r_inertia = r_inertia.reshape(3, 3)
        tensor_mj = r_inertia @ np.diag(mj_model.body_inertia[b.id]) @ r_inertia.T
        tensor = r_site.T @ tensor_mj @ r_site
        com = r_site.T @ (mj_model.body_ipos[b.id] - site.pos)
        max_inertia = max(max_inertia, float(np.abs(tensor - reference[body]["inertia_about_com"]).max()))
        max_com = max(max_com, float(np.abs(com - reference[body]["mass_center_m"]).max()))
    total = float(sum(r["mass_kg"] for r in reference.values()))
    return {
        "total_mass_kg": {"opensim": total, "mujoco": float(mj_model.body_mass.sum())},
        "total_mass_difference_kg": abs(total - float(mj_model.body_mass.sum())),
        "max_inertia_difference_kg_m2": max_inertia,
        "max_mass_center_difference_m": max_com,
    }


def path_approximations(model_path: Path, conversion: Conversion, cache: Path | None) -> dict:
    """Each path's approximations with their measured effect (a short path check: 10-point sweeps, 100 poses)."""
    from upexdyn_mj.checks.paths import path_report

    report, _ = path_report(
        model_path,
        conversion.source or read_osim(model_path),
        conversion,
        cache_dir=cache,
        sweep_points=10,
        random_poses=100,
    )
    muscles = {}
    for name, m in report["muscles"].items():
        if not m["causes"]:
            continue
        worst = max(m["coordinates"].items(), key=lambda kv: kv[1]["moment_arm_rms_mm"], default=(None, {}))
        muscles[name] = {
            "approximations": m["causes"],
            "length_rms_mm": m["length_rms_mm"],
            "length_max_mm": m["length_max_mm"],
            "worst_moment_arm": worst[0],
            "moment_arm_rms_mm": worst[1].get("moment_arm_rms_mm"),
            "invalid_reference_poses": m["invalid_reference_poses"],
        }
    return {
        "check": "upexdyn-run paths for the full report",
        "poses": report["poses"],
        "summary": report["summary"],
        "muscles": muscles,
    }


def measure_muscles(
    compiled: mujoco.MjModel, model_path: Path, model: Model | None, cache: Path | None, timestep_s: float
) -> tuple[list[str], dict | None] | None:
    """(the muscles the runtime relaxes at ``timestep_s``, the muscle check of ``model_path`` against OpenSim's
    stored answers (``cache``'s, else the committed ones; None where none were made from the file)); None for
    a model without muscles. ``model``: the file as read already (None: read here)."""
    from upexdyn_mj.checks.muscles import cached_answers_path, load_answers, muscle_check
    from upexdyn_mj.config import references_dir
    from upexdyn_mj.runtime.muscles import muscle_table, relaxation_steps

    table = muscle_table(compiled)
    if not np.any(table.rows[:, 0]):
        return None
    steps = relaxation_steps(table, timestep_s)
    relaxed = [compiled.actuator(i).name for i in range(compiled.nu) if steps[i] > 0]
    stored = [cached_answers_path(cache, model_path)] if cache else []
    stored += sorted(references_dir().glob("*/muscle_check.json"))
    answers = next((a for a in (load_answers(p, model_path) for p in stored) if a is not None), None)
    if answers is None:
        return relaxed, None
    report, _ = muscle_check(model if model is not None else read_osim(model_path), answers)
    return relaxed, report


def muscle_approximations(
    mjcf: Path, model_path: Path, cache: Path | None, timestep_s: float, model: Model | None = None
) -> dict | None:
    """The muscles the runtime relaxes at ``timestep_s``, with their measured force errors when
    OpenSim's muscle-check answers for ``model_path`` are at hand (``cache`` or the committed ones);
    ``model``: the file as read already (None: read here)."""
    measured = measure_muscles(mujoco.MjModel.from_xml_path(str(mjcf)), model_path, model, cache, timestep_s)
    if measured is None:
        return None
    relaxed, report = measured
    section = {
        "timestep_s": timestep_s,
        "integrator": "RK4",
        "relaxed_fibers": relaxed,
        "approximation": "stiff fibres are taken at their backward-Euler point "
        "(upexdyn_mj.runtime.muscles, relaxed fibres)",
        "check": "upexdyn-run muscles MODEL --out DIR measures every muscle's force error against OpenSim 4.6",
    }
    if report is None:
        section["measured"] = "not measured: no OpenSim answers for this file (upexdyn-run muscles ... --cache DIR)"
        return section
    section["measured"] = {
        "summary": report["summary"],
        "relaxed_muscles": {
            n: {k: report["muscles"][n][k] for k in ("static_max_pct", "dynamic_rms_pct", "dynamic_max_pct")}
            for n in relaxed
        },
    }
    return section
