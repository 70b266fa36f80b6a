"""Conversion report of a SIMM model: the MJCF measured against SIMM's own joint transform, not OpenSim.

A SIMM model has no OpenSim counterpart, so the kinematics are compared with
:mod:`converters.simm.kinematics` (the reader's independent evaluation of
SIMM's ``calc_joint_transform`` from the file's records) and the mass
properties with the joint file's segments as read. The report says so in its
``reference`` entry.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from converters.mjcf import Conversion, compile_spec
from converters.simm import default_muscle_file, read_simm
from converters.simm.jointfile import read_joint_file
from converters.simm.kinematics import path_lengths_m, segment_poses
from converters.simm.musclefile import read_muscle_file
from converters.simm.preprocess import preprocess
from converters.simm.records import JointFile
from upexdyn_mj.checks.conversion import mujoco_body_frames, sample_poses
from upexdyn_mj.fitting.engine_paths import sample_engine
from upexdyn_mj.fitting.mujoco_paths import sample_tendons
from upexdyn_mj.runtime.model_info import describe

__all__ = ["simm_conversion_report", "REFERENCE"]

REFERENCE = (
    "SIMM's joint transform evaluated from the .jnt records (converters.simm.kinematics), and the "
    "segments' mass properties as read; no OpenSim comparison: a SIMM model has no .osim"
)


def _path_check(
    mj_model: mujoco.MjModel,
    spec: mujoco.MjSpec,
    coordinates: tuple[str, ...],
    records: JointFile,
    msl: Path | None,
    poses: list[dict[str, float]],
) -> dict:
    """Path lengths of the path engine and of the spatial tendons against SIMM's straight-line paths."""
    if msl is None:
        return {"note": "no muscle file"}
    muscles = read_muscle_file(preprocess(msl), str(msl)).muscles
    tendons = {mj_model.tendon(i).name for i in range(mj_model.ntendon)}
    names = [m.name for m in muscles if m.name in tendons]
    if not names or not poses:
        return {"note": "no muscle paths"}
    info = describe(spec)
    reference = np.array(
        [
            [lengths.get(n, np.nan) for n in names]
            for lengths in (path_lengths_m(records, muscles, pose) for pose in poses)
        ]
    )
    out: dict = {
        "reference": "SIMM's straight lines through the active points (converters.simm.kinematics)",
        "poses": len(poses),
    }
    for label, sample in (("path_engine", sample_engine), ("mujoco_tendons", sample_tendons)):
        error_mm = 1e3 * np.abs(sample(mj_model, info, poses, names, list(coordinates)).length_m - reference)
        out[label] = {
            "max_length_error_mm": float(np.nanmax(error_mm)),
            "median_length_error_mm": float(np.nanmedian(error_mm)),
        }
    return out


def simm_conversion_report(
    jnt_path: Path, mjcf_path: Path, conversion: Conversion, *, msl: Path | None = None, poses: int = 500, seed: int = 0
) -> dict:
    """Kinematics at ``poses`` random poses against SIMM's transform, mass properties, approximations, omissions."""
    model = read_simm(jnt_path, msl)
    spec = mujoco.MjSpec.from_file(str(mjcf_path))  # the file as written, not the in-memory spec
    mj_model = compile_spec(spec)
    records = read_joint_file(preprocess(jnt_path), str(jnt_path))
    samples = sample_poses(model, poses, seed)
    bodies = [b.name for b in model.bodies if b.name in records.segments or b.name in {j.child for j in records.joints}]
    positions, rotations = mujoco_body_frames(mj_model, spec, bodies, samples)
    reference_p = np.zeros_like(positions)
    reference_r = np.zeros_like(rotations)
    for i, pose in enumerate(samples):
        frames = segment_poses(records, pose)
        for j, body in enumerate(bodies):
            reference_p[i, j], reference_r[i, j] = frames[body][:3, 3], frames[body][:3, :3]
    pos_err_mm = 1e3 * np.linalg.norm(positions - reference_p, axis=-1)
    relative = np.einsum("...ji,...jk->...ik", rotations, reference_r)
    cos = (np.trace(relative, axis1=-2, axis2=-1) - 1.0) / 2.0
    rot_err_deg = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    report: dict = {
        "model": str(jnt_path),
        "muscle_file": str(msl) if msl else None,
        "mjcf": str(mjcf_path),
        "seed": seed,
        "reference": REFERENCE,
    }
    report["kinematics"] = {
        "poses": poses,
        "max_position_error_mm": float(pos_err_mm.max(initial=0.0)),
        "rms_position_error_mm": float(np.sqrt(np.mean(pos_err_mm**2))) if pos_err_mm.size else 0.0,
        "max_orientation_error_deg": float(rot_err_deg.max(initial=0.0)),
        "rms_orientation_error_deg": float(np.sqrt(np.mean(rot_err_deg**2))) if rot_err_deg.size else 0.0,
        "per_body": {
            b: {
                "max_position_error_mm": float(pos_err_mm[:, j].max()),
                "max_orientation_error_deg": float(rot_err_deg[:, j].max()),
            }
            for j, b in enumerate(bodies)
        },
    }
    file_mass = float(sum(s.mass_kg for name, s in records.segments.items() if name in set(bodies)))
    report["mass"] = {
        "total_mass_kg": {"simm": file_mass, "mujoco": float(mj_model.body_mass.sum())},
        "total_mass_difference_kg": abs(file_mass - float(mj_model.body_mass.sum())),
    }
    report["paths"] = _path_check(
        mj_model,
        spec,
        model.independent_coordinates,
        records,
        msl or default_muscle_file(jnt_path, records.muscle_file),
        samples[:50],
    )
    report["approximations"] = [
        {"what": a.what, "source": a.source, "max_error": a.max_error, "unit": a.unit}
        for a in conversion.approximations
    ]
    report["omitted"] = [{"kind": k, "name": n, "source": s} for k, n, s in conversion.omitted]
    report["not_converted_by_design"] = [
        "SIMM display settings (colours, materials, cameras, drawmodes, views): "
        "converters.simm.jointfile.VISUAL_KEYWORDS"
    ]
    return report
