"""SIMM segments, joints and gencoords to the intermediate model's Body, Joint and Coordinate.

Units: SIMM writes rotations (r1..r3 values, and the y of their functions) in
degrees, and every value of a rotational gencoord (range, default, function
x) in degrees; translations and translational gencoords in metres
(``length_units`` is only a label, FORMAT_NOTES.md section 8). Each is
converted to rad or m where it is read below.

A SIMM joint places the child by the four transforms of its ``order`` (t, r1,
r2, r3 in any sequence), each rotation about its axis as carried along by the
earlier ones (body-fixed) and the translation along the axes as rotated so far
([CV] ``calc_joint_transform``). The intermediate model's CustomJoint does
translations along its parent frame first, then body-fixed rotations. With
``order = Rb t Ra`` (rotations before and after t), the transform is
``X = Rb * T(t) * Ra`` and is mapped exactly:

- Rb constant (the usual ``t`` first): Rb becomes the parent frame's orientation;
  the joint is T then Ra;
- Rb moving, t and Ra constant (``r1 r2 r3 t`` of BothLegs and CrouchGait):
  the joint is Rb, and ``T(t) * Ra`` moves into the child-side frame;
- otherwise: a massless intermediate body ``<joint>_rotations`` carries Rb,
  and the joint proper, T then Ra, connects it to the child.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from converters import functions as fn
from converters.errors import ModelError, UnsupportedElement
from converters.model import Body, Coordinate, Frame, Joint, MotionType, TransformAxis
from converters.rotations import axis_angle, xyz_from_matrix
from converters.simm.functions import resolve, to_model_function
from converters.simm.records import ROTATIONS, Dof, JointFile, SimmJoint, Skipped
from converters.simm.reparametrize import Reparametrization, reparametrize

__all__ = ["Skeleton", "convert_skeleton", "gencoord_motion", "coordinate_scale", "GROUND"]

GROUND = "ground"
DEG = math.pi / 180.0  # SIMM degrees to the model's radians
_UNIT = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


@dataclass(frozen=True)
class Skeleton:
    bodies: tuple[Body, ...]
    joints: tuple[Joint, ...]
    coordinates: tuple[Coordinate, ...]
    motion: dict[str, MotionType]
    """gencoord -> rotational or translational"""
    skipped: tuple[Skipped, ...]
    reparametrized: dict[str, Reparametrization]
    """gencoords carried by the value of one of their DOFs (:mod:`converters.simm.reparametrize`)"""


def coordinate_scale(motion: MotionType) -> float:
    """Gencoord file units to the model's: degrees to rad for a rotational gencoord, m stays m."""
    return DEG if motion is MotionType.ROTATIONAL else 1.0


def _is_direct(jf: JointFile, dof: Dof) -> bool:
    """A 2-point function through the origin with slope +-1 ([IN] ``mark_unconstrained_dof``)."""
    f = jf.functions.get(dof.function) if dof.function is not None else None
    if f is None or len(f.x) != 2 or f.kind not in ("natural_cubic", "linear") or f.x[1] == f.x[0]:
        return False
    slope = (f.y[1] - f.y[0]) / (f.x[1] - f.x[0])
    return abs(abs(slope) - 1.0) < 1e-9 and abs(f.y[0] - slope * f.x[0]) < 1e-9


def gencoord_motion(jf: JointFile) -> dict[str, MotionType]:
    """SIMM's rule ([IN] ``determine_gencoord_type``): the kind of the direct DOF, else rotational if any
    rotation uses the gencoord, else translational. Gencoords no joint uses are left out."""
    direct: dict[str, str] = {}
    users: dict[str, set[str]] = {}
    for joint in jf.joints:
        for dof in joint.dofs.values():
            if dof.gencoord is None:
                continue
            users.setdefault(dof.gencoord, set()).add(dof.name)
            if dof.gencoord not in direct and _is_direct(jf, dof):
                direct[dof.gencoord] = dof.name
    motion = {}
    for name, dofs in users.items():
        rotational = direct[name] in ROTATIONS if name in direct else bool(dofs & set(ROTATIONS))
        motion[name] = MotionType.ROTATIONAL if rotational else MotionType.TRANSLATIONAL
    return motion


def convert_skeleton(jf: JointFile) -> Skeleton:
    """Bodies, joints and coordinates of the tree grown from ground; loops and stray segments are skipped.

    Raises:
        ModelError: a joint uses an undefined gencoord or function, or ground is missing.
        UnsupportedElement: a joint reached from its child side (SIMM inverts it; not converted yet).
    """
    motion = gencoord_motion(jf)
    for joint in jf.joints:
        for dof in joint.dofs.values():
            if dof.gencoord is not None and dof.gencoord not in jf.gencoords:
                raise ModelError(
                    dof.origin.file,
                    dof.origin.element,
                    f"joint {joint.name!r}: {dof.name} uses gencoord {dof.gencoord!r}, which has no "
                    "begingencoord block",
                    sorted(jf.gencoords),
                )
    skipped: list[Skipped] = []
    bodies: list[Body] = []
    joints: list[Joint] = []
    in_tree = {GROUND}
    pending = list(jf.joints)
    while True:
        ready = [j for j in pending if j.parent in in_tree or j.child in in_tree]
        if not ready:
            break
        for joint in ready:
            pending.remove(joint)
            if joint.parent in in_tree and joint.child in in_tree:
                skipped.append(
                    Skipped(
                        "joint",
                        joint.name,
                        "closes a kinematic loop (MuJoCo bodies form a tree; a loop needs a constraint, not converted)",
                        joint.origin,
                    )
                )
                continue
            if joint.parent not in in_tree:
                raise UnsupportedElement(
                    joint.origin.file,
                    joint.origin.element,
                    f"joint {joint.name!r} is reached from its child {joint.child!r}: reversed "
                    "joints (SIMM inverts their transform) are not converted",
                )
            new_joints, new_bodies = _convert_joint(jf, joint, motion)
            joints.extend(new_joints)
            bodies.extend(new_bodies)
            bodies.append(_body(jf, joint.child, joint))
            in_tree.add(joint.child)
    for joint in pending:
        skipped.append(Skipped("joint", joint.name, "not connected to ground", joint.origin))
    for name, segment in jf.segments.items():
        if name not in in_tree:
            skipped.append(Skipped("segment", name, "no joint connects it to ground", segment.origin))
    ranges = {
        n: (gc.range[0] * coordinate_scale(motion[n]), gc.range[1] * coordinate_scale(motion[n]))
        for n, gc in jf.gencoords.items()
        if n in motion
    }
    joints, remaps = reparametrize(joints, ranges, str(jf.joints[0].origin.file) if jf.joints else "")
    remaps = {n: replace(r, file_scale=coordinate_scale(motion[n])) for n, r in remaps.items()}
    coordinates = _coordinates(jf, joints, motion, skipped, remaps)
    return Skeleton(tuple(bodies), tuple(joints), tuple(coordinates), motion, tuple(skipped), remaps)


def _body(jf: JointFile, name: str, joint: SimmJoint) -> Body:
    segment = jf.segments.get(name)
    if segment is None:
        # SIMM creates a segment used by a joint but never defined, without mass ([RM] enter_segment).
        return Body(name, 0.0, (0.0, 0.0, 0.0), (0.0,) * 6, f"{joint.origin} (segment {name}, implicit)")
    i = segment.inertia_kgm2
    # Row-major 3x3 about the mass centre ([EX] copies it to OpenSim's inertia_xx..yz as is).
    if max(abs(i[1] - i[3]), abs(i[2] - i[6]), abs(i[5] - i[7])) > 1e-9 * max(1.0, max(abs(v) for v in i)):
        raise ModelError(segment.origin.file, segment.origin.element, f"inertia of segment {name!r} is not symmetric")
    return Body(
        name,
        segment.mass_kg,
        segment.masscenter_m,
        (i[0], i[4], i[8], i[1], i[2], i[5]),
        f"{segment.origin} (segment {name})",
    )


def _axis_function(jf: JointFile, dof: Dof, motion: dict[str, MotionType]) -> tuple[str | None, fn.Function]:
    """``(coordinate, f)`` with f in the model's units: rad for rotations, m for translations."""
    y_scale = DEG if dof.name in ROTATIONS else 1.0
    if dof.function is None:
        assert dof.value is not None
        return None, fn.Constant(dof.value * y_scale)
    assert dof.gencoord is not None
    simm = resolve(jf.functions, dof.function, dof.origin)
    return dof.gencoord, to_model_function(simm, x_scale=coordinate_scale(motion[dof.gencoord]), y_scale=y_scale)


def _rotations(
    jf: JointFile, joint: SimmJoint, names: tuple[str, ...], motion: dict[str, MotionType], source: str
) -> list[TransformAxis]:
    axes = []
    for name in names:
        coordinate, function = _axis_function(jf, joint.dofs[name], motion)
        axes.append(TransformAxis("rotation", joint.axes[name], coordinate, function, source))
    # OpenSim's layout has three rotations; the unused ones are constant zero.
    axes += [TransformAxis("rotation", _UNIT[k], None, fn.Constant(0.0), source) for k in range(len(names), 3)]
    return axes


def _translations(
    jf: JointFile, joint: SimmJoint, motion: dict[str, MotionType], source: str, zero: bool = False
) -> list[TransformAxis]:
    axes = []
    for k, name in enumerate(("tx", "ty", "tz")):
        coordinate, function = (None, fn.Constant(0.0)) if zero else _axis_function(jf, joint.dofs[name], motion)
        axes.append(TransformAxis("translation", _UNIT[k], coordinate, function, source))
    return axes


def _constant_rotation(joint: SimmJoint, names: tuple[str, ...]) -> np.ndarray:
    """The product of constant rotations, body-fixed in order (each axis carried by the earlier ones)."""
    out = np.eye(3)
    for name in names:
        value = joint.dofs[name].value
        assert value is not None
        out = out @ axis_angle(joint.axes[name], value * DEG)
    return out


def _coordinate_names(axes: list[TransformAxis]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(a.coordinate for a in axes if a.coordinate is not None))


def _convert_joint(jf: JointFile, joint: SimmJoint, motion: dict[str, MotionType]) -> tuple[list[Joint], list[Body]]:
    source = f"{joint.origin} (joint {joint.name})"
    k = joint.order.index("t")
    before, after = joint.order[:k], joint.order[k + 1 :]

    def moving(names: tuple[str, ...]) -> bool:
        return any(joint.dofs[n].is_function for n in names)

    if not moving(before):
        parent = Frame(joint.parent, (0.0, 0.0, 0.0), xyz_from_matrix(_constant_rotation(joint, before)))
        axes = _rotations(jf, joint, after, motion, source) + _translations(jf, joint, motion, source)
        return [
            Joint(joint.name, "CustomJoint", parent, Frame(joint.child), tuple(axes), _coordinate_names(axes), source)
        ], []
    if not moving(("tx", "ty", "tz")) and not moving(after):
        t = np.array([joint.dofs[n].value for n in ("tx", "ty", "tz")], dtype=float)
        after_rotation = _constant_rotation(joint, after)
        # X = Rb * T(t) * Ra: the joint is Rb and the child-side frame F sits at inverse(T(t) Ra) in the child.
        child = Frame(
            joint.child,
            tuple(float(v) for v in -after_rotation.T @ t),  # type: ignore[arg-type]
            xyz_from_matrix(after_rotation.T),
        )
        axes = _rotations(jf, joint, before, motion, source) + _translations(jf, joint, motion, source, zero=True)
        return [
            Joint(joint.name, "CustomJoint", Frame(joint.parent), child, tuple(axes), _coordinate_names(axes), source)
        ], []
    middle = f"{joint.name}_rotations"
    if middle in jf.segments:
        raise ModelError(
            joint.origin.file,
            joint.origin.element,
            f"joint {joint.name!r} needs an intermediate body {middle!r}, but a segment of that name exists",
        )
    first = _rotations(jf, joint, before, motion, source) + _translations(jf, joint, motion, source, zero=True)
    second = _rotations(jf, joint, after, motion, source) + _translations(jf, joint, motion, source)
    body = Body(middle, 0.0, (0.0, 0.0, 0.0), (0.0,) * 6, f"{source}: rotations before t")
    return [
        Joint(
            middle, "CustomJoint", Frame(joint.parent), Frame(middle), tuple(first), _coordinate_names(first), source
        ),
        Joint(
            joint.name,
            "CustomJoint",
            Frame(middle),
            Frame(joint.child),
            tuple(second),
            _coordinate_names(second),
            source,
        ),
    ], [body]


def _coordinates(
    jf: JointFile,
    joints: list[Joint],
    motion: dict[str, MotionType],
    skipped: list[Skipped],
    remaps: dict[str, Reparametrization],
) -> list[Coordinate]:
    owner: dict[str, str] = {name: r.joint for name, r in remaps.items()}
    for joint in joints:
        for name in joint.coordinates:
            owner.setdefault(name, joint.name)
    out = []
    for name, gc in jf.gencoords.items():
        if name not in owner:
            skipped.append(Skipped("gencoord", name, "drives no DOF of a converted joint", gc.origin))
            continue
        scale = coordinate_scale(motion[name])
        lo, hi = gc.range
        if gc.default_value is not None and lo <= gc.default_value <= hi:
            default = gc.default_value
        else:
            # [IN] init_gencoords: outside the range, start at 0 if the range holds it, else at the range start.
            default = 0.0 if lo <= 0.0 <= hi else lo
        kind, value, limits = motion[name], default * scale, (lo * scale, hi * scale)
        if name in remaps:
            r = remaps[name]
            ends = sorted((r.to_u(limits[0]), r.to_u(limits[1])))
            kind = MotionType.ROTATIONAL if r.axis_kind == "rotation" else MotionType.TRANSLATIONAL
            value, limits = r.to_u(value), (ends[0], ends[1])
            skipped.append(
                Skipped(
                    "gencoord",
                    name,
                    "no DOF is an affine function of it: its coordinate is the "
                    f"{r.axis_kind} of joint {r.joint} (a function of the gencoord), and its other "
                    f"DOFs are splines of that (resampling error up to {r.max_error:.2e} rad or m)",
                    gc.origin,
                )
            )
        out.append(
            Coordinate(
                name,
                owner[name],
                kind,
                value,
                limits,
                locked=gc.locked,
                clamped=gc.clamped,
                source=f"{gc.origin} (gencoord {name})",
            )
        )
    return out
