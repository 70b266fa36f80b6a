"""Write the intermediate model as MJCF through ``mujoco.MjSpec``.

Layout of the result:
- one MuJoCo body per OpenSim body, whose frame is the body's *joint* frame
  (the child-side frame of the joint to its parent); the OpenSim body frame is
  a site of the same name, and the inertia is re-expressed in the joint frame;
- per moving transform axis one hinge or slide at the body origin: slides
  first, then hinges, in OpenSim's order, which reproduces Simbody's
  function-based mobilizer (translate in the parent frame, then rotate
  body-fixed); constant axes are folded into the body's pos/quat;
- joint equalities for dependent axes (see :mod:`converters.mjcf.coupling`);
- ``<custom>`` numerics that describe, for the harness and the runtime, how
  coordinates map to joints (``coordinate:<name>``) and every
  CoordinateLimitForce in SI units (``restraint:<name>``), with the coordinate
  it acts on in a ``<text>`` of the same name;
- one spatial tendon per path (:mod:`converters.mjcf.muscle_paths`) and, for
  the muscle models the runtime computes, one actuator on it
  (:mod:`converters.mjcf.actuators`); a ligament's path is a tendon without
  actuator, its force listed in ``Conversion.omitted`` as not applied;
- bone meshes or capsules to look at (:mod:`converters.mjcf.visuals`: no mass, no contact);
- no joint limits, armature, damping or contacts that OpenSim lacks
  (wrap geoms collide with nothing; moving-point slides carry a tiny armature).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from converters.errors import ModelError
from converters.mjcf import schema
from converters.mjcf.actuators import add_muscles
from converters.mjcf.compile import compile_spec
from converters.mjcf.coupling import (
    EQUALITY_SOLIMP,
    EQUALITY_SOLREF,
    AxisJoint,
    CoordinateJoint,
    JointCoupling,
    add_joint_equality,
    chain_value,
    coordinate_chain,
    plan_joints,
)
from converters.mjcf.muscle_paths import PathNote, PathOptions, add_paths
from converters.mjcf.opensim_paths import add_opensim_paths
from converters.mjcf.path_fit import PathFit
from converters.mjcf.tendons import MovingAxis, TendonPlan
from converters.mjcf.transforms import quat_from_matrix
from converters.mjcf.visuals import add_visuals
from converters.model import Approximation, Body, CoordinateLimitForce, Joint, Model, MotionType, RawComponent
from converters.rotations import axis_angle

__all__ = [
    "Approximation",
    "Conversion",
    "write_mjcf",
    "record_default_paths",
    "restraint_si",
    "MOTION_CODES",
    "EQUALITY_SOLREF",
    "EQUALITY_SOLIMP",
]

MOTION_CODES = {motion: schema.MOTION_CODES[motion.value] for motion in MotionType}
# What the MJCF loses with each kind of force the reader keeps raw (added to its ``omitted`` entry).
# Ligament: applying its force needs a runtime callback (upexdyn_mj.runtime), which has none for it yet.
_LOST = {
    "Ligament": "its passive tension, pcsa_force * force_length_curve(length / resting_length), is not applied",
}
_MIN_MASS_KG = 1e-12
_MIN_INERTIA = 1e-14


@dataclass
class Conversion:
    """The MjSpec and what the writer had to approximate or leave out."""

    spec: mujoco.MjSpec
    coordinates: dict[str, CoordinateJoint]
    couplings: list[JointCoupling]
    body_frames: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    """4x4 pose of each OpenSim body frame in its MuJoCo body's frame"""
    approximations: list[Approximation] = field(default_factory=list)
    omitted: list[tuple[str, str, str]] = field(default_factory=list)
    """(kind, name, source) of components not converted; ``kind`` says, in parentheses, why or what is lost"""
    tendons: list[TendonPlan] = field(default_factory=list)
    moving_axes: list[MovingAxis] = field(default_factory=list)
    path_notes: list[PathNote] = field(default_factory=list)
    source: Model | None = None
    """the intermediate model it was written from (:func:`upexdyn_mj.convert` reads the file once and keeps it)"""
    path_fit: PathFit | None = None
    """what fitting the plain-MuJoCo tendons against OpenSim chose, None where they were not fitted"""


def restraint_si(force: CoordinateLimitForce, motion: MotionType) -> tuple[float, ...]:
    """``(q_upper, q_lower, k_upper, k_lower, damping, transition)`` in SI units.

    OpenSim (CoordinateLimitForce::extendConnectToModel) scales by deg->rad only
    for rotational coordinates; coupled ones keep the file's numbers as radians.
    """
    w = np.pi / 180.0 if motion is MotionType.ROTATIONAL else 1.0
    return (
        w * force.upper_limit,
        w * force.lower_limit,
        force.upper_stiffness / w,
        force.lower_stiffness / w,
        force.damping / w,
        w * force.transition,
    )


def write_mjcf(
    model: Model,
    *,
    timestep_s: float = 0.001,
    paths: PathOptions | None = None,
    default_paths: str = "opensim",
    mesh_files: Mapping[str, str | Path] | None = None,
) -> Conversion:
    """Build an MjSpec of ``model``: skeleton, coordinate couplings, restraints and muscle paths.

    ``default_paths`` (:data:`schema.PATHS_CHOICES`) is recorded as ``paths:default``: the paths the
    runtime uses unless a run says otherwise (``mujoco`` for a model without muscle paths).
    ``mesh_files`` gives, by the name a model's mesh has in its file, a file MuJoCo reads
    (:func:`converters.meshes.mujoco_mesh_file`); bodies without one are drawn as capsules.
    """
    if default_paths not in schema.PATHS_CHOICES:
        raise ValueError(f"default_paths must be one of {schema.PATHS_CHOICES}, got {default_paths!r}")
    axis_joints, coordinates, couplings = plan_joints(model)
    spec = mujoco.MjSpec()
    spec.modelname = model.name
    spec.compiler.degree = False
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.balanceinertia = False
    spec.compiler.boundmass = 0.0
    spec.compiler.boundinertia = 0.0
    spec.option.gravity = np.array(model.gravity_m_s2)
    spec.option.timestep = timestep_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    conversion = Conversion(spec, coordinates, couplings, approximations=list(model.approximations))
    by_joint: dict[str, list[AxisJoint]] = {}
    for aj in axis_joints:
        by_joint.setdefault(aj.joint, []).append(aj)
    conversion.body_frames = _add_bodies(model, spec, by_joint, conversion.approximations)
    conversion.omitted.extend(add_visuals(model, spec, conversion.body_frames, mesh_files))
    _add_couplings(model, spec, conversion)
    _add_coordinate_data(model, spec, coordinates)
    _add_restraints(model, spec)

    def default_qpos(compiled: mujoco.MjModel, moving: list[MovingAxis]) -> NDArray[np.float64]:
        return _default_qpos(model, compiled, axis_joints, moving)

    conversion.tendons, conversion.moving_axes, conversion.path_notes = add_paths(
        model, spec, conversion.body_frames, coordinates, default_qpos, paths
    )
    add_opensim_paths(model, spec, conversion.body_frames, list(model.paths))
    spec.add_text(name=schema.PATHS_DEFAULT, data=default_paths if model.paths else "mujoco")
    conversion.omitted.extend(add_muscles(model, spec))
    compiled = compile_spec(spec)
    spec.add_key(name="default", qpos=default_qpos(compiled, conversion.moving_axes))
    conversion.omitted.extend(_omission(model, c) for c in model.unconverted)
    return conversion


def record_default_paths(spec: mujoco.MjSpec, choice: str) -> None:
    """Set the ``paths:default`` text of a converted spec (:data:`schema.PATHS_CHOICES`).

    Raises:
        ValueError: an unknown choice, or ``opensim`` for a spec without OpenSim's paths.
    """
    if choice not in schema.PATHS_CHOICES:
        raise ValueError(f"paths must be one of {schema.PATHS_CHOICES}, got {choice!r}")
    if choice == "opensim" and not schema.texts(spec, schema.OPENSIM_PATH):
        raise ValueError("this model has no muscle paths for the path engine; its paths can only be 'mujoco'")
    for text in spec.texts:
        if text.name == schema.PATHS_DEFAULT:
            text.data = choice
            return
    spec.add_text(name=schema.PATHS_DEFAULT, data=choice)


def _omission(model: Model, component: RawComponent) -> tuple[str, str, str]:
    """``(kind (what is lost), name, source)`` of a component the MJCF leaves out."""
    notes = [_LOST[component.kind]] if component.kind in _LOST else []
    if any(p.name == component.name for p in model.paths):
        # The path is kept so its length (and the fitted wrapping) is in the MJCF for a later force model.
        notes.append(f"its path is written as tendon {component.name!r}, which has no actuator and applies no force")
    kind = f"{component.kind} ({'; '.join(notes)})" if notes else component.kind
    return kind, component.name, component.source


def _add_bodies(
    model: Model, spec: mujoco.MjSpec, by_joint: dict[str, list[AxisJoint]], approximations: list[Approximation]
) -> dict[str, NDArray[np.float64]]:
    children: dict[str, list[Joint]] = {}
    for joint in model.joints:
        children.setdefault(joint.parent.body, []).append(joint)
    # Pose of each OpenSim body frame in its MuJoCo body's frame.
    body_in_mj: dict[str, NDArray[np.float64]] = {model.ground: np.eye(4)}
    mj_bodies = {model.ground: spec.worldbody}
    queue = deque([model.ground])
    while queue:
        parent = queue.popleft()
        for joint in children.get(parent, []):
            parent_frame = body_in_mj[parent] @ joint.parent.matrix
            child_joint_frame = joint.child.matrix
            body = model.body(joint.child.body)
            mj_body = mj_bodies[parent].add_body(name=body.name)
            mj_body.info = joint.source
            _add_axes(mj_body, parent_frame, by_joint.get(joint.name, []), joint)
            body_in_mj[body.name] = np.linalg.inv(child_joint_frame)
            approximation = _set_inertia(spec, mj_body, body, body_in_mj[body.name])
            if approximation is not None:
                approximations.append(approximation)
            site = mj_body.add_site(
                name=body.name, pos=body_in_mj[body.name][:3, 3], quat=quat_from_matrix(body_in_mj[body.name][:3, :3])
            )
            site.info = body.source
            mj_bodies[body.name] = mj_body
            queue.append(body.name)
    if len(mj_bodies) != len(model.bodies) + 1:
        missing = sorted({b.name for b in model.bodies} - set(mj_bodies))
        raise ModelError(model.source_file, "/", f"bodies not connected to ground: {', '.join(missing)}")
    return body_in_mj


def _add_axes(mj_body: mujoco.MjsBody, frame: NDArray[np.float64], moving: list[AxisJoint], joint: Joint) -> None:
    """Add the joints of ``joint`` to ``mj_body``, folding constant axes into its pose."""
    rotation, position = frame[:3, :3].copy(), frame[:3, 3].copy()
    moving_by_axis = {id(aj.axis): aj for aj in moving}
    added: list[mujoco.MjsJoint] = []
    ordered = [a for a in joint.axes if a.kind == "translation"] + [a for a in joint.axes if a.kind == "rotation"]
    for axis in ordered:
        direction = np.asarray(axis.axis, dtype=float) / np.linalg.norm(axis.axis)
        aj = moving_by_axis.get(id(axis))
        if aj is None:
            value = float(axis.function.value(0.0))
            if value == 0.0:
                continue
            if axis.kind == "translation":
                position = position + rotation @ (direction * value)
            else:
                turn = axis_angle(direction, value)
                rotation = rotation @ turn
                for earlier in added:
                    earlier.axis = turn.T @ np.asarray(earlier.axis)
            continue
        kind = mujoco.mjtJoint.mjJNT_SLIDE if axis.kind == "translation" else mujoco.mjtJoint.mjJNT_HINGE
        mj_joint = mj_body.add_joint(name=aj.name, type=kind, axis=direction, pos=[0, 0, 0])
        mj_joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
        mj_joint.info = axis.source
        added.append(mj_joint)
    mj_body.pos = position
    mj_body.quat = quat_from_matrix(rotation)


def _set_inertia(
    spec: mujoco.MjSpec, mj_body: mujoco.MjsBody, body: Body, body_in_mj: NDArray[np.float64]
) -> Approximation | None:
    """Inertial of ``body`` in its MuJoCo body frame.

    MuJoCo's compiler rejects inertias that violate the triangle inequality,
    which OpenSim accepts (MoBL-ARMS's clavicle and scapula do). For those the
    MJCF holds the nearest valid tensor (same principal axes, smallest moment
    raised) and the exact one in numeric ``inertia:<body>``, which
    :func:`converters.mjcf.compile_spec` writes back after compiling.
    """
    rotation, origin = body_in_mj[:3, :3], body_in_mj[:3, 3]
    inertia = rotation @ body.inertia_matrix @ rotation.T
    mj_body.explicitinertial = True
    mj_body.mass = body.mass_kg
    if body.mass_kg < _MIN_MASS_KG or np.linalg.eigvalsh(inertia)[0] < _MIN_INERTIA:
        # MuJoCo refuses moving bodies without mass; OpenSim accepts them (e.g. a massless thorax
        # on a locked joint). Give the least mass and inertia MuJoCo takes, and say so.
        mj_body.mass = max(body.mass_kg, _MIN_MASS_KG)
        mj_body.ipos = origin + rotation @ np.asarray(body.mass_center_m)
        # OpenSim 4.6 reports zero inertia for a massless body, whatever the file says.
        moments = np.linalg.eigvalsh(inertia) if body.mass_kg > 0 else np.zeros(3)
        mj_body.inertia = np.maximum(moments, _MIN_INERTIA)
        return Approximation(
            f"body {body.name} has (nearly) no mass or inertia; MJCF gives it "
            f"{_MIN_MASS_KG} kg and {_MIN_INERTIA} kg m^2",
            body.source,
            _MIN_MASS_KG,
            "kg",
        )
    mj_body.ipos = origin + rotation @ np.asarray(body.mass_center_m)
    moments, axes = np.linalg.eigh(inertia)
    deficit = moments[2] - moments[0] - moments[1]
    if deficit <= 0.0:
        mj_body.fullinertia = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]
        return None
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    valid = moments.copy()
    valid[0] += deficit * (1.0 + 1e-9)
    mj_body.inertia = valid
    mj_body.iquat = quat_from_matrix(axes)
    spec.add_numeric(
        name=schema.name_of(schema.INERTIA, body.name),
        data=[inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]],
    )
    return Approximation(
        f"inertia of {body.name} violates the triangle inequality; the MJCF <inertial> raises its smallest "
        "principal moment, compile_spec restores the exact tensor",
        body.source,
        float(valid[0] - moments[0]),
        "kg m^2 (in the MJCF only; 0 after compile_spec)",
    )


def _add_couplings(model: Model, spec: mujoco.MjSpec, conversion: Conversion) -> None:
    for coupling in conversion.couplings:
        add_joint_equality(spec, coupling.joint, coupling.root_joint, coupling.coefficients, coupling.source)
        if coupling.max_error > 0.0:
            conversion.approximations.append(
                Approximation(
                    f"joint {coupling.joint} follows {coupling.root_coordinate} through a quartic fit",
                    coupling.source,
                    coupling.max_error,
                    "rad" if "rotation" in coupling.joint else "m",
                )
            )


def _add_coordinate_data(model: Model, spec: mujoco.MjSpec, coordinates: dict[str, CoordinateJoint]) -> None:
    for name, cj in coordinates.items():
        coordinate = model.coordinate(name)
        lo, hi = coordinate.range
        spec.add_numeric(
            name=schema.name_of(schema.COORDINATE, name),
            data=[
                cj.slope,
                cj.offset,
                MOTION_CODES[coordinate.motion_type],
                lo,
                hi,
                coordinate.default_value,
                1.0 if name in model.dependent_coordinates else 0.0,
            ],
        )


def _add_restraints(model: Model, spec: mujoco.MjSpec) -> None:
    for force in model.limit_forces:
        motion = model.coordinate(force.coordinate).motion_type
        spec.add_numeric(name=schema.name_of(schema.RESTRAINT, force.name), data=list(restraint_si(force, motion)))
        spec.add_text(name=schema.name_of(schema.RESTRAINT, force.name), data=force.coordinate)


def _default_qpos(
    model: Model, compiled: mujoco.MjModel, axis_joints: list[AxisJoint], moving: list[MovingAxis]
) -> NDArray[np.float64]:
    """OpenSim's default pose, every axis and moving point computed exactly from its functions."""
    qpos = compiled.qpos0.copy()
    for aj in axis_joints:
        assert aj.axis.coordinate is not None
        root, chain = coordinate_chain(model, aj.axis.coordinate)
        q = chain_value(chain, np.array(model.coordinate(root).default_value))
        qpos[compiled.joint(aj.name).qposadr[0]] = float(aj.axis.function.value(q))
    for axis in moving:
        root, chain = coordinate_chain(model, axis.coordinate)
        q = chain_value(chain, np.array(model.coordinate(root).default_value))
        qpos[compiled.joint(axis.joint).qposadr[0]] = float(axis.function.value(q)) - axis.shift_m
    return qpos
