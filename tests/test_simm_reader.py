"""The SIMM reader on tiny hand-written files: preprocessor, expressions, functions, joints, muscles, errors.

Every broken construct must raise an error that names the file and the line (in an included file: that
file and its line), so a user can find the spot in an editor.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from converters import functions as fn
from converters.errors import ConversionError, ModelError, ParseError, UnsupportedElement
from converters.mjcf import compile_spec, write_mjcf
from converters.model import MotionType
from converters.readers import read_model
from converters.simm import read_simm
from converters.simm.expressions import ExpressionError, evaluate
from converters.simm.functions import SimmFunction, to_model_function
from converters.simm.jointfile import read_joint_file
from converters.simm.kinematics import segment_poses
from converters.simm.preprocess import preprocess
from upexdyn_mj.checks.conversion import mujoco_body_frames

_SEGMENTS = """
beginsegment ground
endsegment
beginsegment upper
mass 2.0
masscenter 0.0 -0.1 0.0
inertia 0.02 0.0 0.0
        0.0 0.01 0.0
        0.0 0.0 0.02
bone humerus.asc
endsegment
beginsegment lower
mass 1.0
masscenter 0.0 -0.1 0.0
inertia 0.01 0.0 0.0 0.0 0.005 0.0 0.0 0.0 0.01
endsegment
"""
_SHOULDER = """
beginjoint shoulder
segments ground upper
order t r1 r2 r3
axis1 0 0 1
axis2 1 0 0
axis3 0 1 0
tx constant 0.0
ty constant 1.0
tz constant 0.0
r1 function f1(shoulder_flex)
r2 constant 0.0
r3 constant 0.0
endjoint
"""
_GENCOORDS = """
begingencoord shoulder_flex
range -90 120
default_value 30
endgencoord
begingencoord elbow_flex
range 0 150
default_value 200
minrestraint f43
maxrestraint f43
endgencoord
beginfunction f1
(-360, -360)
(360, 360)
endfunction
beginfunction f43
(0, 0)
(10, 20)
(30, 70)
endfunction
"""


def _elbow(order: str = "t r1 r2 r3", tx: str = "constant 0.0", r2: str = "constant 10.0") -> str:
    return f"""
beginjoint elbow
segments upper lower
order {order}
axis1 0 0 1
axis2 1 0 0
axis3 0 1 0
tx {tx}
ty constant -0.3
tz constant 0.02
r1 function f1(elbow_flex)
r2 {r2}
r3 constant -5.0
endjoint
"""


def _model_text(elbow: str | None = None) -> str:
    return "name tiny arm\ngravity -Y\nbone_path bones\n" + _SEGMENTS + _SHOULDER + (elbow or _elbow()) + _GENCOORDS


_MUSCLES = """
begindynamicparameters
timescale
activation1
activation2
damping
enddynamicparameters
beginmuscle defaultmuscle
max_contraction_velocity 8.0
timescale 0.1
muscle_model 4
pennation_angle 5.0
endmuscle
beginmuscle biceps
beginpoints
0.0 -0.05 0.0 segment upper
0.01 -0.2 0.0 segment upper ranges 1 elbow_flex (90.0, 150.0)
0.0 -0.05 0.0 segment lower
endpoints
max_force 500.0
optimal_fiber_length 0.12
tendon_slack_length 0.2
damping 0.08
endmuscle
beginmuscle thelen
beginpoints
0.0 -0.05 0.0 segment upper
0.0 -0.05 0.0 segment lower
endpoints
muscle_model 9
endmuscle
"""


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text))
    return path


def _error_at(error: pytest.ExceptionInfo[ConversionError], path: Path, line: int) -> None:
    message = str(error.value)
    assert str(path) in message and f"line {line}:" in message, message


# --- preprocessor and expressions ----------------------------------------------------------


def test_brace_expressions_are_printed_with_six_decimals_as_acpp_does():
    assert evaluate("0.3229 * 75.0") == pytest.approx(24.2175)
    assert evaluate("1 + 2 * 3") == 7.0
    assert evaluate("-(2 - 5) / 2") == 1.5


def test_brace_expressions_refuse_what_is_not_arithmetic():
    with pytest.raises(ExpressionError, match="division by zero"):
        evaluate("1 / 0")
    with pytest.raises(ExpressionError):
        evaluate("2 && 3")  # logic only in #if


def test_preprocessor_expands_macros_into_braces_innermost_first(tmp_path):
    path = _write(
        tmp_path,
        "m.jnt",
        """\
        #define BODY_MASS 75.0
        #define LOWER {0.0162 * BODY_MASS}
        mass {0.5 * LOWER}
        third {1 / 3}
        """,
    )
    lines = [line.text for line in preprocess(path)]
    # 0.0162 * 75 = 1.215 printed "1.215000"; 0.5 * 1.215 = 0.6075; 1/3 rounded to 6 decimals as %lf prints it.
    assert lines == ["mass 0.607500", "third 0.333333"]


def test_preprocessor_conditions_and_comments_keep_line_numbers(tmp_path):
    path = _write(
        tmp_path,
        "m.jnt",
        """\
        /* a comment
           over two lines */
        #ifndef LEFT
          #define LEFT 1
        #endif
        #if LEFT && !(RIGHT || defined(NOTHING))
        left yes
        #elif RIGHT
        right yes
        #else
        neither
        #endif
        #ifdef RIGHT
        never
        #endif
        mass \\
        2.0
        """,
    )
    lines = preprocess(path)
    # backslash-newline joins lines, as in cpp; the joined line keeps the number of its first part
    assert [(line.text.split(), line.origin.line) for line in lines] == [(["left", "yes"], 7), (["mass", "2.0"], 16)]
    assert [line.text for line in preprocess(path, defines={"LEFT": "0", "RIGHT": "1"})][0] == "right yes"


def test_include_is_relative_to_the_including_file_and_errors_name_the_included_file(tmp_path):
    _write(tmp_path, "parts/inner.jnt", "#define SIZE 2.5\nsize SIZE\n{1 + }\n")
    outer = _write(tmp_path, "outer.jnt", '#include "parts/inner.jnt"\n')
    with pytest.raises(ParseError, match="bad expression") as error:
        preprocess(outer)
    _error_at(error, tmp_path / "parts" / "inner.jnt", 3)
    _write(tmp_path, "parts/inner.jnt", "#define SIZE 2.5\nsize SIZE\n")
    assert [(line.text, line.origin.file.name, line.origin.line) for line in preprocess(outer)] == [
        ("size 2.5", "inner.jnt", 2)
    ]


# --- functions ---------------------------------------------------------------------------


def test_function_kinds_map_to_the_converters_functions_with_units_scaled():
    knots = (0.0, 30.0, 60.0, 90.0)
    values = (0.0, 10.0, 40.0, 45.0)
    cubic = to_model_function(
        SimmFunction(3, "natural_cubic", knots, values, None),
        x_scale=math.pi / 180,  # type: ignore[arg-type]
        y_scale=math.pi / 180,
    )
    plain = fn.CubicSpline(knots, values)
    # A spline of rescaled knots is the rescaled spline: exact to rounding (rtol 1e-12).
    xs = np.linspace(-10.0, 100.0, 23)
    np.testing.assert_allclose(cubic.value(np.radians(xs)), np.radians(plain.value(xs)), rtol=1e-12, atol=1e-14)
    linear = to_model_function(SimmFunction(4, "linear", knots, values, None))  # type: ignore[arg-type]
    assert float(linear.value(45.0)) == pytest.approx(25.0, rel=1e-12)
    step = to_model_function(SimmFunction(5, "step", knots, values, None))  # type: ignore[arg-type]
    np.testing.assert_array_equal(step.value([-5.0, 0.0, 59.9, 60.0, 200.0]), [0.0, 0.0, 10.0, 40.0, 45.0])


def test_gcv_spline_without_smoothing_interpolates_and_keeps_quadratics_exact():
    x = tuple(float(v) for v in range(8))
    y = tuple(0.5 * v * v - v for v in x)
    gcv = to_model_function(SimmFunction(6, "gcv", x, y, None))  # type: ignore[arg-type]
    # A natural quintic spline reproduces polynomials of degree <= 2 (its null space), inside and outside.
    xs = np.linspace(-2.0, 9.0, 45)
    np.testing.assert_allclose(gcv.value(xs), 0.5 * xs**2 - xs, atol=1e-9)
    np.testing.assert_allclose(gcv.derivative(xs), xs - 1.0, atol=1e-8)


# --- joints and gencoords ----------------------------------------------------------------------


def test_segments_gencoords_and_units(tmp_path):
    path = _write(tmp_path, "arm.jnt", _model_text())
    model = read_simm(path)
    upper = model.body("upper")
    assert upper.mass_kg == 2.0 and upper.inertia_kgm2 == (0.02, 0.01, 0.02, 0.0, 0.0, 0.0)
    shoulder = model.coordinate("shoulder_flex")
    assert shoulder.motion_type is MotionType.ROTATIONAL
    assert shoulder.range == pytest.approx((math.radians(-90), math.radians(120)), rel=1e-15)
    assert shoulder.default_value == pytest.approx(math.radians(30), rel=1e-15)
    assert shoulder.clamped  # SIMM's default
    # a default outside the range: 0 when the range holds it ([IN] init_gencoords)
    assert model.coordinate("elbow_flex").default_value == 0.0
    assert model.gravity_m_s2 == (0.0, -9.80665, 0.0)
    assert [m.file for m in model.meshes] == ["humerus.asc"] and model.mesh_dirs[0] == str(tmp_path / "bones")
    assert not [u for u in model.unconverted if "restraint" in u.kind]


def test_restraint_functions_become_a_fitted_limit_force_with_its_error_measured(tmp_path):
    from upexdyn_mj.runtime.restraints import limit_force

    model = read_simm(_write(tmp_path, "arm.jnt", _model_text()))
    (force,) = model.limit_forces
    # limits at the range ends in the file's degrees, as an .osim's CoordinateLimitForce has them
    assert (force.coordinate, force.lower_limit, force.upper_limit, force.damping) == ("elbow_flex", 0.0, 150.0, 0.0)
    (approximation,) = model.approximations
    assert approximation.unit == "N m" and "elbow_flex" in approximation.what
    assert "gencoord elbow_flex" in approximation.source
    # The measured error is the largest difference from SIMM's torque (f43, a natural cubic through
    # (0,0) (10,20) (30,70), applied as -f43(q - 150 deg) above the range) over 0-30 deg past the limit.
    f43 = fn.CubicSpline((0.0, 10.0, 30.0), (0.0, 20.0, 70.0), kind="NaturalCubicSpline")
    past = np.linspace(0.0, 30.0, 301)
    applied = np.array(
        [
            limit_force(
                np.radians(150.0 + x),
                0.0,
                np.radians(150.0),
                0.0,
                np.degrees(force.upper_stiffness),
                np.degrees(force.lower_stiffness),
                0.0,
                np.radians(force.transition),
            )
            for x in past
        ]
    )
    error = np.abs(applied + f43.value(past)).max()
    assert error == pytest.approx(approximation.max_error, rel=0.05)  # sampled on 200 points against 301 here
    assert 0.5 < error < 5.0  # f43 bends (slope 2 then 2.5 N m/deg): no straight force fits it exactly


@pytest.mark.parametrize(
    ("order", "tx", "r2", "joints"),
    [
        ("t r1 r2 r3", "constant 0.0", "constant 10.0", 2),  # t first: a CustomJoint as is
        ("r3 r1 t r2", "constant 0.01", "constant 10.0", 2),  # constant rotations before t: the parent frame
        ("r1 r2 r3 t", "constant 0.01", "function f1(shoulder_flex)", 2),  # moving rotations, constant t: child frame
        ("r1 t r2 r3", "function f1(shoulder_flex)", "function f1(shoulder_flex)", 3),  # else: an intermediate body
    ],
)
def test_every_order_of_t_and_rotations_matches_simms_joint_transform(tmp_path, order, tx, r2, joints):
    """MuJoCo's body poses against converters.simm.kinematics (SIMM's calc_joint_transform) at random poses.

    The functions are identities, so the writer needs no fit: agreement to 1e-9 m and 1e-7 deg.
    """
    path = _write(tmp_path, "arm.jnt", _model_text(_elbow(order, tx, r2)))
    model = read_simm(path)
    assert len(model.joints) == joints
    conversion = write_mjcf(model)
    compiled = compile_spec(conversion.spec)
    rng = np.random.default_rng(7)
    poses = [
        {"shoulder_flex": float(rng.uniform(-1.5, 2.0)), "elbow_flex": float(rng.uniform(0.0, 2.6))} for _ in range(20)
    ]
    bodies = ["upper", "lower"]
    positions, rotations = mujoco_body_frames(compiled, conversion.spec, bodies, poses)
    records = read_joint_file(preprocess(path), str(path))
    for i, pose in enumerate(poses):
        frames = segment_poses(records, pose)
        for j, body in enumerate(bodies):
            np.testing.assert_allclose(positions[i, j], frames[body][:3, 3], atol=1e-9)
            np.testing.assert_allclose(rotations[i, j], frames[body][:3, :3], atol=1e-9)


# --- muscles -------------------------------------------------------------------------------


def test_muscles_inherit_from_defaultmuscle_and_convert_units(tmp_path):
    jnt = _write(tmp_path, "arm.jnt", _model_text())
    _write(tmp_path, "arm.msl", _MUSCLES)
    model = read_model(jnt)  # the .msl of the same stem beside it
    biceps = model.muscle("biceps")
    assert biceps.kind == "Schutte1993Muscle_Deprecated"
    assert biceps.max_isometric_force == 500.0 and biceps.max_contraction_velocity == 8.0  # inherited
    assert biceps.pennation_angle_at_optimal == pytest.approx(math.radians(5.0), rel=1e-15)
    assert (biceps.time_scale, biceps.damping) == (0.1, 0.08)
    assert set(biceps.defaulted) >= {"activation1", "tendon_force_length_curve"}
    conditional = model.path("biceps").points[1].active_range
    assert conditional is not None and conditional.lo == pytest.approx(math.radians(90.0), rel=1e-15)
    assert [m.name for m in model.muscles] == ["biceps"]  # Thelen (model 9) is listed, not converted
    (thelen,) = [u for u in model.unconverted if u.name == "thelen"]
    assert "muscle_model 9" in thelen.kind and model.path("thelen").owner_kind == "Thelen2003Muscle"
    write_mjcf(model)


# --- broken constructs: each names its file and line -----------------------------------------------


def test_unknown_keyword_names_file_and_line(tmp_path):
    path = _write(tmp_path, "arm.jnt", _model_text().replace("mass 1.0", "mas 1.0"))
    with pytest.raises(ParseError, match="unknown keyword 'mas' in segment 'lower'") as error:
        read_simm(path)
    _error_at(error, path, _model_text().splitlines().index("mass 1.0") + 1)


def test_missing_function_names_file_and_line(tmp_path):
    text = _model_text().replace("r1 function f1(shoulder_flex)", "r1 function f77(shoulder_flex)")
    path = _write(tmp_path, "arm.jnt", text)
    with pytest.raises(ModelError, match="function f77 is used but defined in neither") as error:
        read_simm(path)
    _error_at(error, path, text.splitlines().index("r1 function f77(shoulder_flex)") + 1)


def test_unbalanced_block_names_the_line_that_opens_it(tmp_path):
    text = _model_text().replace("endjoint\n\nbeginjoint elbow", "\nbeginjoint elbow", 1)
    lines = text.splitlines()
    path = _write(tmp_path, "arm.jnt", text)
    with pytest.raises(ParseError, match="unknown keyword 'beginjoint' in joint 'shoulder'") as error:
        read_simm(path)
    _error_at(error, path, lines.index("beginjoint elbow") + 1)
    cut = _model_text()[: _model_text().index("endgencoord")]  # the file ends inside a block
    path = _write(tmp_path, "cut.jnt", cut)
    with pytest.raises(ParseError, match="'begingencoord' is unfinished: the file ends where endgencoord") as error:
        read_simm(path)
    _error_at(error, path, cut.splitlines().index("begingencoord shoulder_flex") + 1)
    path = _write(tmp_path, "files.jnt", "beginsegment s\nbeginfiles\na.asc\n")
    with pytest.raises(ParseError, match="'beginfiles' is never closed with 'endfiles'") as error:
        read_simm(path)
    _error_at(error, path, 2)


def test_undefined_segment_names_file_and_line(tmp_path):
    jnt = _write(tmp_path, "arm.jnt", _model_text())
    text = _MUSCLES.replace(
        "0.0 -0.05 0.0 segment lower\nendpoints\nmax_force", "0.0 -0.05 0.0 segment forearm\nendpoints\nmax_force"
    )
    msl = _write(tmp_path, "other.msl", text)
    with pytest.raises(ModelError, match="point 3 is on undefined segment 'forearm'") as error:
        read_simm(jnt, msl)
    _error_at(error, msl, text.splitlines().index("0.0 -0.05 0.0 segment forearm") + 1)


def test_bad_expression_names_file_and_line(tmp_path):
    text = _model_text().replace("mass 2.0", "mass {2.0 * (1 + }")
    path = _write(tmp_path, "arm.jnt", text)
    with pytest.raises(ParseError, match="bad expression") as error:
        read_simm(path)
    _error_at(error, path, text.splitlines().index("mass {2.0 * (1 + }") + 1)


def test_include_not_found_names_the_including_file_and_line(tmp_path):
    path = _write(tmp_path, "arm.jnt", '/* model */\n\n#include "missing.jnt"\n' + _model_text())
    with pytest.raises(ParseError, match="#include file not found") as error:
        read_simm(path)
    _error_at(error, path, 3)


def test_unbalanced_if_and_unknown_directive_name_their_line(tmp_path):
    path = _write(tmp_path, "a.jnt", "name x\n#if 1\nname y\n")
    with pytest.raises(ParseError, match="#if without a matching #endif") as error:
        preprocess(path)
    _error_at(error, path, 2)
    path = _write(tmp_path, "b.jnt", "name x\n#pragma once\n")
    with pytest.raises(UnsupportedElement, match="#pragma") as error:
        preprocess(path)
    _error_at(error, path, 2)


def test_read_model_picks_the_reader_by_suffix(tmp_path):
    path = _write(tmp_path, "arm.txt", "")
    with pytest.raises(UnsupportedElement, match="unknown model file type"):
        read_model(path)
    with pytest.raises(UnsupportedElement, match="--msl"):
        read_model(_write(tmp_path, "m.osim", ""), msl=path)


def test_wrap_objects_and_moving_points(tmp_path):
    wrap = """
beginwrapobject elbow_cyl
wraptype cylinder
segment upper
xyz_body_rotation 90.0 0.0 0.0
translation 0.0 -0.3 0.0
radius 0.02
height 0.08
quadrant -y
endwrapobject
"""
    jnt = _write(tmp_path, "arm.jnt", _model_text() + wrap)
    muscles = _MUSCLES.replace(
        "0.01 -0.2 0.0 segment upper ranges 1 elbow_flex (90.0, 150.0)", "f1(elbow_flex) -0.2 0.0 segment upper"
    )
    muscles = muscles.replace(
        "damping 0.08", "damping 0.08\nwrapobject elbow_cyl midpoint range 1 3\nwrapobject nowhere"
    )
    model = read_simm(jnt, _write(tmp_path, "arm.msl", muscles))
    (cyl,) = model.wrap_objects
    assert cyl.kind == "cylinder" and cyl.dimensions_m == (0.02, 0.08) and cyl.quadrant == "-y"
    assert cyl.orientation_xyz_rad == pytest.approx((math.pi / 2, 0.0, 0.0), abs=1e-15)
    path = model.path("biceps")
    assert [(w.wrap_object, w.method, w.point_range) for w in path.wraps] == [("elbow_cyl", "midpoint", (1, 3))]
    moving = path.points[1].moving
    assert moving is not None and moving[0].coordinate == "elbow_flex"
    # f1 is the identity in degrees: x [m] = elbow_flex [deg], so d x / d q [rad] = 180 / pi
    assert float(moving[0].function.derivative(0.3)) == pytest.approx(180.0 / math.pi, rel=1e-12)
    assert any(u.kind.startswith("SIMM wrapobject") and "nowhere" in u.name for u in model.unconverted)
    write_mjcf(model)


def test_blocks_read_but_not_converted_are_listed(tmp_path):
    constraint = """
beginconstraintobject scapula_glide
constrainttype ellipsoid
segment upper
radius 0.1 0.2 0.1
beginpoints
p1 0.0 0.0 0.0 1.0 upper
endpoints
endconstraintobject
beginmaterial bone_mat
ambient 0.1 0.1 0.1
endmaterial
"""
    jnt = _write(tmp_path, "arm.jnt", _model_text() + constraint)
    msl = _write(
        tmp_path, "arm.msl", _MUSCLES + "beginligament acl\nbeginpoints\n0 0 0 segment upper\nendpoints\nendligament\n"
    )
    kinds = {u.kind.split(" (")[0]: u for u in read_simm(jnt, msl).unconverted}
    assert kinds["SIMM constraintobject"].name == "scapula_glide"
    assert kinds["SIMM ligament"].name == "acl"
    assert not any("material" in kind for kind in kinds)  # display blocks are ignored by design
