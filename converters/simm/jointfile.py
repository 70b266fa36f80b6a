"""Read a SIMM joint file (``.jnt``) into :class:`~converters.simm.records.JointFile` records.

Top-level keywords, segments, joints, gencoords, functions and wrap objects
as SIMM 4-7's ``readmodel.c`` reads them (FORMAT_NOTES.md section 2). Values
stay in file units here. What the conversion leaves out is recorded as
:class:`~converters.simm.records.Skipped`, except the purely visual settings
of :data:`VISUAL_KEYWORDS`, which are ignored by design. An unknown keyword
is an error naming its file and line (SIMM itself would skip it with a
warning; silently skipping could hide a misspelt ``mass``).
"""

from __future__ import annotations

import math

from converters.errors import ParseError
from converters.simm.functions import FUNCTION_TAGS, function_number, read_function
from converters.simm.preprocess import Line
from converters.simm.records import (
    DOF_NAMES,
    Dof,
    JointFile,
    SimmGencoord,
    SimmJoint,
    SimmSegment,
    SimmWrapObject,
    Skipped,
)
from converters.simm.tokens import Token, Tokens

__all__ = ["read_joint_file", "VISUAL_KEYWORDS", "SKIPPED_BLOCKS"]

# Display, GUI and solver settings with no bearing on the model's mechanics: ignored, each with the rest of
# its line. Display-only keywords inside segments, gencoords and wrap objects are in the _*_VISUAL tuples.
VISUAL_KEYWORDS = (
    "marker_visibility",
    "marker_radius",
    "masscenter_visibility",
    "inertia_visibility",
    "MV_gear",
    "motion_speed",
    "background_color",
    "rotation_axes_color",
    "segment_axes_color",
    "vertex_label_color",
    "crosshairs_color",
    "window_position",
    "window_size",
    "no_trackball",
    "read_script_file",
    "write_script_file",
    "crosshair_visibility",
    "muscle_point_visibility",
    "shadow_visibility",
    "solver_accuracy",
    "solver_max_iterations",
    "solver_method",
    "solver_joint_limits",
    "solver_orient_body",
    "solver_fg_contact",
    "IK_solver",
    "inverse_kinematics_solver",
    "loop_tolerance",
    "loop_weight",
    "constraint_tolerance",
    "force_units",
    "length_units",
    "translation_units",
    "HTR_translation_units",
    "motion_file",
)
# Blocks read past as a whole. Display blocks are ignored; the others are listed as not converted.
_DISPLAY_BLOCKS = {
    "beginmaterial": "endmaterial",
    "beginview": "endview",
    "begincamera": "endcamera",
    "beginworldobject": "endworldobject",
    "beginmotionobject": "endmotionobject",
    "beginpose": "endpose",
}
SKIPPED_BLOCKS = {
    "beginconstraintobject": ("endconstraintobject", "an IK-solver constraint surface, not a dynamics constraint"),
    "begincontact": ("endcontact", "contact and spring elements are not converted"),
    "begindeformity": ("enddeformity", "deformities (bone shape changes) are not converted"),
}
_SEGMENT_VISUAL = (
    "material",
    "drawmode",
    "shadow",
    "shadowcolor",
    "axes",
    "axes_length",
    "show_axes",
    "show_masscenter",
    "show_inertia",
)
_SEGMENT_SKIPPED = (
    "marker",
    "htr_o",
    "htr_x",
    "htr_y",
    "gait_scale",
    "mocap_segment",
    "mocap_scale_to_segment",
    "mocap_adjustment_xform",
    "lengthstart",
    "lengthend",
    "force_matte",
    "pts_file",
    "inherit_scale",
    "scale_one_to_one",
    "scale_chain",
    "deform",
)
# GUI keys and visibility, motion-capture mapping, and the IK solver's tolerance: no bearing on dynamics.
_GENCOORD_IGNORED = ("keys", "visible", "mocap_value", "mocap_adjust", "tolerance")
_GRAVITY = (
    "X",
    "+X",
    "-X",
    "Y",
    "+Y",
    "-Y",
    "Z",
    "+Z",
    "-Z",
    "x",
    "+x",
    "-x",
    "y",
    "+y",
    "-y",
    "z",
    "+z",
    "-z",
    "zero",
    "none",
)


def read_joint_file(lines: list[Line], file: str) -> JointFile:
    """The records of a preprocessed joint file.

    Raises:
        ParseError: an unknown keyword, an unbalanced begin/end block, a missing or unreadable value.
    """
    tokens = Tokens(lines, file)
    out = JointFile()
    while not tokens.at_end():
        token = tokens.next("a keyword")
        word = token.text
        if word.startswith("#"):
            tokens.rest_of_line(token)  # SIMM skips a '#' line that survived the preprocessor
        elif word == "name":
            out.name = tokens.rest_of_line(token)
        elif word == "gravity":
            value = tokens.next("a gravity axis", token)
            if value.text not in _GRAVITY:
                raise tokens.error(
                    value, f"gravity must be an axis or zero/none, got {value.text!r}", alternatives=_GRAVITY
                )
            out.gravity = value.text
        elif word == "bone_path":
            out.bone_path = tokens.rest_of_line(token)
        elif word == "muscle_file":
            out.muscle_file = tokens.rest_of_line(token)
        elif word in VISUAL_KEYWORDS:
            tokens.rest_of_line(token)
        elif word == "beginsegment":
            segment = _segment(tokens, token, out)
            out.segments[segment.name] = segment
        elif word == "beginjoint":
            out.joints.append(_joint(tokens, token))
        elif word == "begingencoord":
            gencoord = _gencoord(tokens, token, out)
            if gencoord.name in out.gencoords:
                raise tokens.error(
                    token,
                    f"gencoord {gencoord.name!r} is defined twice (first at line "
                    f"{out.gencoords[gencoord.name].origin.line})",
                )
            out.gencoords[gencoord.name] = gencoord
        elif word in FUNCTION_TAGS:
            function = read_function(tokens, token)
            out.functions[function.number] = function  # a later definition replaces an earlier one, as in SIMM
        elif word == "beginwrapobject":
            wrap = _wrap_object(tokens, token)
            out.wrap_objects[wrap.name] = wrap
        elif word in _DISPLAY_BLOCKS:
            tokens.until(_DISPLAY_BLOCKS[word], token, "block")
        elif word in SKIPPED_BLOCKS:
            end, why = SKIPPED_BLOCKS[word]
            body = tokens.until(end, token, "block")
            out.skipped.append(Skipped(word[len("begin") :], body[0].text if body else "", why, token.origin))
        else:
            raise tokens.error(token, f"unknown keyword {word!r} in a joint file")
    return out


def _vector(tokens: Tokens, token: Token, what: str) -> tuple[float, float, float]:
    x, y, z = tokens.numbers(3, what, token)
    return (x, y, z)


def _segment(tokens: Tokens, begin: Token, out: JointFile) -> SimmSegment:
    name = tokens.next("a segment name", begin).text
    mass, center = 0.0, (0.0, 0.0, 0.0)
    inertia: tuple[float, ...] = (0.0,) * 9
    bones: list[str] = []
    scale = (1.0, 1.0, 1.0)
    while (token := tokens.next("endsegment", begin)).text != "endsegment":
        word = token.text
        if word == "mass":
            mass = tokens.number("mass", token)
            if mass < 0:
                raise tokens.error(token, f"mass of segment {name!r} must not be negative, got {mass}")
        elif word == "masscenter":
            center = _vector(tokens, token, "masscenter")
        elif word == "inertia":
            inertia = tokens.numbers(9, "inertia (9 numbers)", token)
        elif word == "bone":
            # "bone FILE [material] [drawmode]": the extras are display settings.
            words = tokens.rest_of_line(token).split()
            if not words:
                raise tokens.error(token, f"bone of segment {name!r} names no file")
            bones.append(words[0])
        elif word == "beginfiles":
            bones.extend(t.text for t in tokens.until("endfiles", token, "block"))
        elif word == "scale":
            scale = _vector(tokens, token, "scale")
        elif word == "begingroups":
            tokens.until("endgroups", token, "block")
        elif word == "begindeform":
            tokens.until("enddeform", token, "block")
            out.skipped.append(Skipped("deform", name, "bone deformations are not converted", token.origin))
        elif word in _SEGMENT_VISUAL:
            tokens.rest_of_line(token)
        elif word in _SEGMENT_SKIPPED:
            rest = tokens.rest_of_line(token)
            # A marker's name ends at a TAB ([RM] read_marker), so it may hold spaces.
            label = f"{rest.split(chr(9))[0].strip()} on {name}" if word == "marker" else name
            out.skipped.append(
                Skipped(word, label, _SEGMENT_WHY.get(word, "mocap and scaling data are not converted"), token.origin)
            )
        else:
            raise tokens.error(token, f"unknown keyword {word!r} in segment {name!r}")
    return SimmSegment(name, mass, center, inertia, tuple(bones), scale, begin.origin)


_SEGMENT_WHY = {"marker": "markers are for motion capture, not dynamics", "force_matte": "contact is not converted"}


def _joint(tokens: Tokens, begin: Token) -> SimmJoint:
    name = tokens.next("a joint name", begin).text
    parent = child = ""
    order: tuple[str, ...] = ("t", "r1", "r2", "r3")
    axes: dict[str, tuple[float, float, float]] = {}
    dofs: dict[str, Dof] = {}
    loop = False
    while (token := tokens.next("endjoint", begin)).text != "endjoint":
        word = token.text
        if word == "segments":
            parent, child = tokens.next("the parent segment", token).text, tokens.next("the child segment", token).text
        elif word == "order":
            # SIMM ignores unknown tokens here ([RM] read_order); a converter must not guess, so it refuses them.
            order = tuple(tokens.rest_of_line(token).split())
            if sorted(order) != ["r1", "r2", "r3", "t"]:
                raise tokens.error(
                    token, f"order of joint {name!r} must be a permutation of t r1 r2 r3, got {' '.join(order)!r}"
                )
        elif word in ("axis1", "axis2", "axis3"):
            axis = _vector(tokens, token, word)
            norm = math.sqrt(sum(v * v for v in axis))
            if norm == 0.0:
                raise tokens.error(token, f"{word} of joint {name!r} is the zero vector")
            axes["r" + word[-1]] = (axis[0] / norm, axis[1] / norm, axis[2] / norm)
        elif word in DOF_NAMES:
            dofs[word] = _dof(tokens, token, word)
        elif word == "loopjoint":
            loop = True
        elif word in ("show", "type", "mocap_segment"):
            tokens.rest_of_line(token)
        elif word == "pretransform":
            tokens.numbers(16, "pretransform (16 numbers)", token)
            raise tokens.error(token, f"joint {name!r}: pretransform is not supported")
        else:
            raise tokens.error(token, f"unknown keyword {word!r} in joint {name!r}")
    missing = [d for d in DOF_NAMES if d not in dofs] + [a for a in ("r1", "r2", "r3") if a not in axes]
    if not parent or missing:
        lacking = (["segments"] if not parent else []) + [m if m in DOF_NAMES else "axis" + m[1] for m in missing]
        what = ", ".join(lacking)
        raise tokens.error(begin, f"joint {name!r} lacks {what} (SIMM needs segments, all six DOFs and three axes)")
    return SimmJoint(name, parent, child, order, axes, dofs, loop, begin.origin)


def _dof(tokens: Tokens, token: Token, name: str) -> Dof:
    kind = tokens.next("constant or function", token)
    if kind.text == "constant":
        return Dof(name, tokens.number(f"the value of {name}", kind), None, None, token.origin)
    if kind.text != "function":
        raise tokens.error(kind, f"{name} must be 'constant VALUE' or 'function fN(gencoord)', got {kind.text!r}")
    # The joint-file reader collects characters up to ')', so spaces may sit inside the parentheses.
    parts = [tokens.next("fN(gencoord)", kind)]
    while ")" not in parts[-1].text:
        parts.append(tokens.next("the ')' closing fN(gencoord)", kind))
    text = " ".join(p.text for p in parts)
    head, paren, rest = text.partition("(")
    gencoord = rest.rpartition(")")[0].strip()
    if not paren or not gencoord or " " in gencoord:
        raise tokens.error(parts[0], f"{name} must be 'function fN(gencoord)', got {text!r}")
    return Dof(name, None, function_number(tokens, parts[0], head.strip()), gencoord, token.origin)


def _restraint(tokens: Tokens, token: Token) -> tuple[int, object]:
    name = tokens.next("a function name f<number>", token)
    return function_number(tokens, name), name.origin


def _gencoord(tokens: Tokens, begin: Token, out: JointFile) -> SimmGencoord:
    name = tokens.next("a gencoord name", begin).text
    values: dict = {
        "range": None,
        "default_value": None,
        "clamped": True,
        "locked": False,
        "restraint": None,
        "min_restraint": None,
        "max_restraint": None,
        "active": None,
    }
    while (token := tokens.next("endgencoord", begin)).text != "endgencoord":
        word = token.text
        if word == "range":
            a, b = tokens.numbers(2, "range (2 numbers)", token)
            values["range"] = (min(a, b), max(a, b))  # SIMM takes either order
        elif word == "default_value":
            values["default_value"] = tokens.number("default_value", token)
        elif word == "unclamped":
            values["clamped"] = False
        elif word in ("clamped", "locked", "active"):
            values[word] = tokens.flag(word, token)
        elif word in ("restraint", "minrestraint", "maxrestraint"):
            key = {"restraint": "restraint", "minrestraint": "min_restraint", "maxrestraint": "max_restraint"}[word]
            values[key] = _restraint(tokens, token)
        elif word in ("pd_stiffness", "PD_stiffness"):
            # The Dynamics Pipeline's gain for tracking a prescribed gencoord; 0 (the usual value) does nothing.
            if tokens.number(word, token) != 0.0:
                out.skipped.append(
                    Skipped("pd_stiffness", name, "the Pipeline's PD tracking gain is not converted", token.origin)
                )
        elif word == "wrap":
            pass  # the value wraps around 360 deg in SIMM's GUI; a simulation's angle is not wrapped
        elif word == "begingroups":
            tokens.until("endgroups", token, "block")
        elif word in _GENCOORD_IGNORED:
            tokens.rest_of_line(token)
        else:
            raise tokens.error(token, f"unknown keyword {word!r} in gencoord {name!r}")
    if values["range"] is None:
        raise tokens.error(begin, f"gencoord {name!r} has no range (SIMM requires one)")
    # "active" is forced to no without a whole-range restraint function ([RM] read_gencoord).
    active = bool(values["active"]) if values["restraint"] is not None else False
    return SimmGencoord(
        name,
        values["range"],
        values["default_value"],
        values["clamped"],
        values["locked"],
        values["restraint"],
        values["min_restraint"],
        values["max_restraint"],
        active,
        begin.origin,
    )


_WRAP_TYPES = ("sphere", "cylinder", "ellipsoid", "torus")
_WRAP_METHODS = ("hybrid", "midpoint", "axial")
_QUADRANTS = ("none", "full", "all", "x", "+x", "-x", "y", "+y", "-y", "z", "+z", "-z")


def _wrap_object(tokens: Tokens, begin: Token) -> SimmWrapObject:
    name = tokens.next("a wrap object name", begin).text
    v: dict = {
        "kind": "sphere",
        "method": "hybrid",
        "segment": "",
        "body": None,
        "space": None,
        "axis": None,
        "angle": None,
        "translation": (0.0, 0.0, 0.0),
        "radius": (0.05,),
        "height": 0.1,
        "quadrant": "all",
        "active": True,
    }
    while (token := tokens.next("endwrapobject", begin)).text != "endwrapobject":
        word = token.text
        if word in ("wraptype", "wrapmethod", "quadrant"):
            value = tokens.next(word, token)
            allowed = {"wraptype": _WRAP_TYPES, "wrapmethod": _WRAP_METHODS, "quadrant": _QUADRANTS}[word]
            if value.text not in allowed:
                raise tokens.error(value, f"unknown {word} {value.text!r}", alternatives=allowed)
            v[{"wraptype": "kind", "wrapmethod": "method", "quadrant": "quadrant"}[word]] = value.text
        elif word == "segment":
            v["segment"] = tokens.next("a segment name", token).text
        elif word in ("xyz_body_rotation", "xyz_space_rotation", "rotationaxis"):
            v[{"xyz_body_rotation": "body", "xyz_space_rotation": "space", "rotationaxis": "axis"}[word]] = _vector(
                tokens, token, word
            )
        elif word == "rotationangle":
            v["angle"] = tokens.number(word, token)
        elif word in ("translation", "translate"):
            v["translation"] = _vector(tokens, token, word)
        elif word == "radius":
            radii = [tokens.number("radius", token)]
            while len(radii) < 3 and tokens.is_number():
                radii.append(tokens.number("radius", token))
            if any(r <= 0 for r in radii):
                raise tokens.error(token, f"radius of wrap object {name!r} must be positive, got {radii}")
            v["radius"] = tuple(radii)
        elif word == "height":
            v["height"] = tokens.number(word, token)
        elif word == "active":
            v["active"] = tokens.flag(word, token)
        elif word in ("visible", "show_wrap_pts"):
            tokens.next(word, token)
        elif word == "rotation":
            raise tokens.error(
                token, "the old wrap-object keyword 'rotation' is refused by SIMM too; use xyz_body_rotation"
            )
        else:
            raise tokens.error(token, f"unknown keyword {word!r} in wrap object {name!r}")
    if not v["segment"]:
        raise ParseError(begin.origin.file, begin.origin.element, f"wrap object {name!r} has no segment")
    return SimmWrapObject(
        name,
        v["kind"],
        v["method"],
        v["segment"],
        v["body"],
        v["space"],
        v["axis"],
        v["angle"],
        v["translation"],
        v["radius"],
        v["height"],
        v["quadrant"],
        v["active"],
        begin.origin,
    )
