"""Model queries in OpenSim 4.6: body frames at poses, mass properties, motion types, independent coordinates."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from upexdyn_mj.opensim_engine.model import apply_pose, coordinate_names, enforced_couplers, full_pose, load_model

__all__ = ["sample_body_frames", "mass_properties", "coordinate_motion_types", "independent_coordinates"]

_MOTION_TYPES = {1: "rotational", 2: "translational", 3: "coupled"}


def sample_body_frames(model_path: str | os.PathLike[str], poses: Sequence[Mapping[str, float]]) -> dict[str, Any]:
    """Body transforms in ground for a list of poses.

    Each pose gives independent-coordinate values (rad or m; others 0);
    dependent coordinates are made consistent exactly as in
    :func:`run_forward` (coupler functions, checked, assemble fallback).
    Coordinates are not clamped to their ranges.

    Returns:
        ``bodies`` (names, ground first), ``position_m`` (n_pose, n_body, 3):
        body origin in ground; ``rotation`` (n_pose, n_body, 3, 3): R_GB,
        columns are the body axes in ground; ``coordinates`` (n_pose, n_coord)
        in rad or m with ``coordinate_names``.
    """
    osim, model = load_model(model_path)
    couplers = enforced_couplers(osim, model)
    names = coordinate_names(model)
    cs = model.getCoordinateSet()
    for name in names:
        cs.get(name).setDefaultLocked(False)
    state = model.initSystem()
    bset = model.getBodySet()
    frames = [model.getGround()] + [bset.get(i) for i in range(bset.getSize())]
    pos = np.zeros((len(poses), len(frames), 3))
    rot = np.zeros((len(poses), len(frames), 3, 3))
    coords = np.zeros((len(poses), len(names)))
    for k, pose in enumerate(poses):
        apply_pose(model, state, full_pose(osim, model, couplers, pose))
        model.realizePosition(state)
        for j, frame in enumerate(frames):
            xf = frame.getTransformInGround(state)
            pos[k, j] = xf.p().to_numpy()
            mat = xf.R().toMat33()
            rot[k, j] = [[mat.get(r, c) for c in range(3)] for r in range(3)]
        coords[k] = [cs.get(n).getValue(state) for n in names]
    return {
        "bodies": [f.getName() for f in frames],
        "position_m": pos,
        "rotation": rot,
        "coordinates": coords,
        "coordinate_names": names,
    }


def mass_properties(model_path: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """Per body (ground excluded): ``mass_kg``, ``mass_center_m`` (3,) in the
    body frame and ``inertia_about_com`` (3, 3), kg m^2, about the mass centre
    in body-frame axes, as OpenSim 4.6 holds them after loading."""
    _, model = load_model(model_path)
    model.initSystem()
    out: dict[str, dict[str, Any]] = {}
    bset = model.getBodySet()
    for body in (bset.get(i) for i in range(bset.getSize())):
        ixx, iyy, izz = body.getInertia().getMoments().to_numpy()
        ixy, ixz, iyz = body.getInertia().getProducts().to_numpy()
        out[body.getName()] = {
            "mass_kg": float(body.getMass()),
            "mass_center_m": body.getMassCenter().to_numpy().copy(),
            "inertia_about_com": np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]),
        }
    return out


def coordinate_motion_types(model_path: str | os.PathLike[str]) -> dict[str, str]:
    """Coordinate name -> ``"rotational"``, ``"translational"`` or
    ``"coupled"`` (``Coordinate.getMotionType()`` after initSystem)."""
    _, model = load_model(model_path)
    model.initSystem()
    cs = model.getCoordinateSet()
    return {
        cs.get(i).getName(): _MOTION_TYPES.get(int(cs.get(i).getMotionType()), "undefined") for i in range(cs.getSize())
    }


def independent_coordinates(model_path: str | os.PathLike[str]) -> list[str]:
    """Coordinates that are not the dependent coordinate of an enforced
    CoordinateCouplerConstraint, in CoordinateSet order."""
    osim, model = load_model(model_path)
    couplers = enforced_couplers(osim, model)
    return [n for n in coordinate_names(model) if n not in couplers]
