"""converters.osim.paths: muscle paths and wrap objects, checked against the files and against OpenSim 4.6."""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pytest
from conftest import DEMO_OSIM, DEMO_OSIM_30000, RELEASE, TUTORIAL33, osim_id
from lxml import etree

from converters.errors import ConversionError, ModelError, ParseError, UnsupportedElement
from converters.model import Frame, Model
from converters.osim import read_osim

MS41_CMC = "MOBL_ARMS_module6_7_CMC.osim"
# Every .osim shipped with the data, including CompareResults/ copies that conftest.release_osim_files leaves out.
ALL_UPSTREAM = sorted(p for base in (RELEASE, TUTORIAL33) if base.is_dir() for p in base.rglob("*.osim"))


@pytest.fixture(scope="module")
def ms41(ms41_dir: Path) -> Model:
    return read_osim(ms41_dir / MS41_CMC)


def _points(model: Model):
    return [p for path in model.paths for p in path.points]


# --- the 4.1 Millard-Schutte CMC model ----------------------------------------


def test_ms41_counts_equal_the_element_counts_of_the_file(ms41: Model, ms41_dir: Path):
    root = etree.parse(str(ms41_dir / MS41_CMC)).getroot()
    points = _points(ms41)
    assert len(ms41.paths) == 50 == len(root.findall(".//GeometryPath"))
    assert sum(p.active_range is not None for p in points) == 11 == len(root.findall(".//ConditionalPathPoint"))
    assert sum(p.moving is not None for p in points) == 23 == len(root.findall(".//MovingPathPoint"))
    assert len(points) == 280 + 23 + 11
    assert sum(len(p.wraps) for p in ms41.paths) == 122 == len(root.findall(".//PathWrap"))
    kinds = Counter(w.kind for w in ms41.wrap_objects)
    assert kinds == {"cylinder": 49, "ellipsoid": 23, "sphere": 4, "torus": 11}
    assert len({w.name for w in ms41.wrap_objects}) == len(ms41.wrap_objects) == 87


def test_ms41_muscles_are_read_and_each_has_its_path(ms41: Model):
    muscles = {(m.kind, m.name) for m in ms41.muscles}
    assert not ms41.unconverted
    for path in ms41.paths:
        assert path.owner_kind == "Millard2012EquilibriumMuscle"
        assert (path.owner_kind, path.name) in muscles
    source = ms41.path("DELT2").source
    assert source.endswith("Millard2012EquilibriumMuscle[@name='DELT2']/GeometryPath[@name='geometrypath']")


def test_ms41_fixed_point_location_and_frame(ms41: Model):
    point = ms41.path("DELT2").points[2]
    assert point.name == "DELT2-P3"
    assert point.frame == Frame("scapula")
    assert point.location_m == (5.0000000000000002e-05, 0.0029399999999999999, 0.022329999999999999)
    assert point.moving is None and point.active_range is None


def test_ms41_moving_point_functions_equal_opensim(ms41: Model, ms41_dir: Path, osim):
    ours = ms41.path("DELT2").points[1]
    assert ours.name == "default" and ours.frame == Frame("humerus")
    assert [f.coordinate for f in ours.moving] == ["shoulder_rot"] * 3
    model = osim.Model(str(ms41_dir / MS41_CMC))
    theirs = osim.MovingPathPoint.safeDownCast(
        osim.Muscle.safeDownCast(model.getForceSet().get("DELT2")).getGeometryPath().getPathPointSet().get(1)
    )
    getters = (theirs.get_x_location, theirs.get_y_location, theirs.get_z_location)
    default = ms41.coordinate("shoulder_rot").default_value
    for axis, (function, get) in enumerate(zip(ours.moving, getters, strict=True)):
        assert ours.location_m[axis] == pytest.approx(get().calcValue(osim.Vector(1, default)), abs=1e-15)
        for q in (-1.5708, -1.0, -0.851248, 0.0, 0.349066):
            assert float(function.function.value(q)) == pytest.approx(get().calcValue(osim.Vector(1, q)), abs=1e-15)
    # the 3.3 file caches this location in <location> 0.00691635 -0.0604436 0.0271336
    assert ours.location_m == pytest.approx((0.00691635, -0.0604436, 0.0271336), abs=5e-8)


def test_ms41_conditional_point_range(ms41: Model):
    first, second = (p for p in ms41.path("TMAJ").points if p.active_range is not None)
    assert first.frame == Frame("humerus")
    assert first.location_m == (0.0089999999999999993, -0.053999999999999999, -0.0089999999999999993)
    assert (first.active_range.coordinate, first.active_range.lo, first.active_range.hi) == (
        "shoulder_rot",
        0.261799,
        2.0943999999999998,
    )
    assert second.active_range.coordinate == "elv_angle"
    assert (second.active_range.lo, second.active_range.hi) == (-1.6580600000000001, -0.17453299999999999)


def test_ms41_wrap_objects_and_path_wraps(ms41: Model):
    cylinder = ms41.wrap_object("TRIlongglen")
    assert (cylinder.kind, cylinder.body, cylinder.quadrant, cylinder.active) == ("cylinder", "scapula", "+x", True)
    assert cylinder.dimensions_m == (0.0030000000000000001, 0.029999999999999999)
    assert cylinder.translation_m == (-0.035900000000000001, -0.0309, -0.0132)
    assert cylinder.orientation_xyz_rad == (1.3753200000000001, -0.29461199999999999, 2.4359600000000001)
    torus = ms41.wrap_object("Delt3")
    assert (torus.kind, torus.body) == ("torus", "scapula")
    assert torus.dimensions_m == (0.040000000000000001, 0.059999999999999998)  # inner, outer
    assert ms41.wrap_object("Thorax").dimensions_m == (0.10000000000000001, 0.13500000000000001, 0.080000000000000002)
    assert ms41.wrap_object("PEC23hh").dimensions_m == (0.02,)
    assert sorted(w.name for w in ms41.wrap_objects if not w.active) == ["Secondmd", "Secondpm", "_2ndmcp"]
    assert {w.quadrant for w in ms41.wrap_objects} == {"all", "+x", "-x", "+y", "-y", "+z", "-z"}
    wraps = ms41.path("DELT1").wraps
    assert [(w.wrap_object, w.method, w.point_range) for w in wraps] == [
        ("delt2hum", "hybrid", (-1, -1)),
        ("DELT1hh", "hybrid", (2, 3)),
    ]


# --- every shipped file, and every point and wrap against OpenSim ------------


@pytest.mark.requires_release
@pytest.mark.parametrize("path", ALL_UPSTREAM, ids=[osim_id(p) for p in ALL_UPSTREAM])
def test_every_upstream_osim_reads_one_path_per_force_geometry_path(path: Path):
    model = read_osim(path)
    root = etree.parse(str(path)).getroot()
    forces = root.findall("Model/ForceSet/objects/*/GeometryPath")
    # The 3.3 tutorial files also hold empty template GeometryPaths in <defaults>; they belong to no force.
    templates = root.findall("Model/defaults//GeometryPath")
    assert len(forces) + len(templates) == len(root.findall(".//GeometryPath"))
    assert [p.name for p in model.paths] == [g.getparent().get("name") for g in forces]
    assert len(model.wrap_objects) == len(root.findall(".//WrapObjectSet/objects/*"))
    wrap_names = {w.name for w in model.wrap_objects}
    bodies = {b.name for b in model.bodies} | {model.ground}
    coordinates = {c.name for c in model.coordinates}
    for gp in model.paths:
        assert len(gp.points) >= 2
        assert all(p.frame.body in bodies for p in gp.points)
        assert all(w.wrap_object in wrap_names for w in gp.wraps)
        for p in gp.points:
            assert all(f.coordinate in coordinates for f in p.moving or ())
            assert p.active_range is None or p.active_range.coordinate in coordinates


def _opensim_cases() -> list[Path]:
    return [
        RELEASE / "Benchmarking Simulations" / "4.1 Model with Millard-Schutte Matched Curves" / MS41_CMC,
        RELEASE / "Model" / "3.3" / "MOBL_ARMS_33.osim",
        TUTORIAL33 / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim",
    ]


@pytest.mark.requires_release
@pytest.mark.parametrize("path", _opensim_cases(), ids=osim_id)
def test_every_point_and_wrap_equals_what_opensim_reads(path: Path, osim):
    if not path.is_file():
        pytest.skip(f"{path} not found")
    ours = read_osim(path)
    model = osim.Model(str(path))
    state = model.initSystem()
    for gp in ours.paths:
        force = model.getForceSet().get(gp.name)
        owner = osim.PathActuator.safeDownCast(force) or osim.Ligament.safeDownCast(force)  # MOBL_ARMS_33 has ligaments
        theirs = owner.getGeometryPath()
        points = theirs.getPathPointSet()
        assert points.getSize() == len(gp.points)
        for i, point in enumerate(gp.points):
            other = points.get(i)
            assert other.getParentFrame().getName() == point.frame.body
            if point.moving is not None:
                moving = osim.MovingPathPoint.safeDownCast(other)
                getters = (moving.get_x_location, moving.get_y_location, moving.get_z_location)
                for axis, (function, get) in enumerate(zip(point.moving, getters, strict=True)):
                    q = ours.coordinate(function.coordinate).default_value
                    assert point.location_m[axis] == pytest.approx(get().calcValue(osim.Vector(1, q)), abs=1e-12)
            elif point.active_range is not None:
                conditional = osim.ConditionalPathPoint.safeDownCast(other)
                assert conditional.getCoordinate().getName() == point.active_range.coordinate
                assert (conditional.get_range(0), conditional.get_range(1)) == (
                    point.active_range.lo,
                    point.active_range.hi,
                )
            else:
                location = other.getLocation(state)
                assert tuple(location.get(k) for k in range(3)) == point.location_m
        wraps = theirs.getWrapSet()
        assert [
            (
                wraps.get(j).getWrapObject().getName(),
                wraps.get(j).getMethodName(),
                (wraps.get(j).getStartPoint(), wraps.get(j).getEndPoint()),
            )
            for j in range(wraps.getSize())
        ] == [(w.wrap_object, w.method, w.point_range) for w in gp.wraps]
    for wrap in ours.wrap_objects:
        frame = model.getGround() if wrap.body == ours.ground else model.getBodySet().get(wrap.body)
        other = frame.getWrapObject(wrap.name)
        assert other.get_active() == wrap.active
        assert tuple(other.get_translation().get(k) for k in range(3)) == wrap.translation_m
        assert tuple(other.get_xyz_body_rotation().get(k) for k in range(3)) == wrap.orientation_xyz_rad
        quadrant = other.get_quadrant().lower()
        assert (f"+{quadrant}" if quadrant in ("x", "y", "z") else quadrant) == wrap.quadrant
        assert (
            other.getConcreteClassName()
            == {"sphere": "WrapSphere", "cylinder": "WrapCylinder", "ellipsoid": "WrapEllipsoid", "torus": "WrapTorus"}[
                wrap.kind
            ]
        )


# --- small demo-arm fixtures, written into tmp_path ---------------------------

_WRAPS_40000 = """<WrapCylinder name="elbow_cyl"><active>false</active><xyz_body_rotation>0 0 1.5</xyz_body_rotation>
<translation>0 -0.29 0</translation><quadrant>X</quadrant><radius>0.02</radius><length>0.1</length></WrapCylinder>"""
_GROUND_WRAP = '<WrapSphere name="ground_ball"><radius>0.05</radius></WrapSphere>'
_CONDITIONAL_40000 = """<ConditionalPathPoint name="via">
<socket_parent_frame>/jointset/elbow/upper_arm_offset</socket_parent_frame><location>0.02 0.01 0</location>
<socket_coordinate>/jointset/elbow/elbow_flexion</socket_coordinate><range>0.5 2.5</range></ConditionalPathPoint>"""
_MOVING_40000 = """<MovingPathPoint name="insertion"><socket_parent_frame>/bodyset/forearm</socket_parent_frame>
<socket_x_coordinate>/jointset/elbow/elbow_flexion</socket_x_coordinate>
<socket_y_coordinate>/jointset/elbow/elbow_flexion</socket_y_coordinate>
<socket_z_coordinate>/jointset/elbow/elbow_flexion</socket_z_coordinate>
<x_location><LinearFunction><coefficients>0.01 0.02</coefficients></LinearFunction></x_location>
<y_location><Constant><value>-0.03</value></Constant></y_location>
<z_location><PiecewiseLinearFunction><x>0 2.5</x><y>0.004 0.025</y></PiecewiseLinearFunction></z_location>
</MovingPathPoint>"""
_MUSCLE_40000 = f"""<Millard2012EquilibriumMuscle name="demo_flexor"><GeometryPath name="path">
<PathPointSet><objects><PathPoint name="origin"><socket_parent_frame>/bodyset/upper_arm</socket_parent_frame>
<location>0.01 -0.05 0</location></PathPoint>{_CONDITIONAL_40000}{_MOVING_40000}</objects></PathPointSet>
<PathWrapSet><objects><PathWrap name="elbow_wrap"><wrap_object>elbow_cyl</wrap_object><method>midpoint</method>
<range>1 3</range></PathWrap></objects></PathWrapSet></GeometryPath>
<max_isometric_force>100</max_isometric_force></Millard2012EquilibriumMuscle>"""


def _without_demo_paths(text: str) -> str:
    """The demo arm's text without its own muscles and wrap objects (the fixtures below add their own)."""
    text = re.sub(r"\n\t*<Millard2012EquilibriumMuscle .*?</Millard2012EquilibriumMuscle>", "", text, flags=re.S)
    wraps = r"<objects>\s*<Wrap(?:Sphere|Cylinder|Ellipsoid|Torus) .*?</objects>"
    text = re.sub(wraps, "<objects />", text, flags=re.S)
    assert "Muscle" not in text and "<Wrap" not in text.replace("<WrapObjectSet", "")
    return text


def _fill_objects(text: str, anchor: str, content: str) -> str:
    """Put ``content`` into the first empty ``<objects />`` after ``anchor``."""
    holder = text.index("<objects />", text.index(anchor))
    return text[:holder] + f"<objects>{content}</objects>" + text[holder + len("<objects />") :]


def _demo_with_muscle() -> str:
    """demo_arm.osim with a wrap object on upper_arm and on ground and one muscle on the elbow."""
    text = _fill_objects(_without_demo_paths(DEMO_OSIM.read_text()), '<Ground name="ground">', _GROUND_WRAP)
    text = _fill_objects(text, '<Body name="upper_arm">', _WRAPS_40000)
    forces = '<ForceSet name="forceset">\n\t\t\t<objects>'
    text = text.replace(forces, f'<ForceSet name="forceset"><objects>{_MUSCLE_40000}')
    assert text.count("demo_flexor") == 1 and text.count("ground_ball") == 1 and text.count("elbow_cyl") == 2
    return text


def test_demo_muscle_reads_all_three_point_types_and_both_wraps(tmp_path: Path):
    path = tmp_path / "demo_with_muscle.osim"
    path.write_text(_demo_with_muscle())
    model = read_osim(path)
    (gp,) = model.paths
    assert (gp.name, gp.owner_kind) == ("demo_flexor", "Millard2012EquilibriumMuscle")
    assert ("Millard2012EquilibriumMuscle", "demo_flexor") in {(m.kind, m.name) for m in model.muscles}
    origin, via, insertion = gp.points
    assert (origin.frame, origin.location_m) == (Frame("upper_arm"), (0.01, -0.05, 0.0))
    # the conditional point sits on the elbow joint's offset frame, resolved to the body it is fixed to
    assert via.frame == Frame("upper_arm", (0.0058, -0.2915, -0.0124), (0.065, -0.17, 0.021))
    assert (via.active_range.coordinate, via.active_range.lo, via.active_range.hi) == ("elbow_flexion", 0.5, 2.5)
    assert insertion.frame == Frame("forearm")
    assert insertion.location_m == pytest.approx((0.02, -0.03, 0.004))  # the functions at elbow_flexion = 0
    assert float(insertion.moving[2].function.value(2.5)) == pytest.approx(0.025)
    assert [(w.wrap_object, w.method, w.point_range) for w in gp.wraps] == [("elbow_cyl", "midpoint", (1, 3))]
    cylinder, ball = model.wrap_object("elbow_cyl"), model.wrap_object("ground_ball")
    assert (cylinder.body, cylinder.quadrant, cylinder.active, cylinder.dimensions_m) == (
        "upper_arm",
        "+x",
        False,
        (0.02, 0.1),
    )
    assert (ball.body, ball.quadrant, ball.active, ball.translation_m) == ("ground", "all", True, (0.0, 0.0, 0.0))


def test_demo_muscle_in_format_30000_reads_bare_body_and_coordinate_names(tmp_path: Path):
    conditional = (
        '<ConditionalPathPoint name="via"><location>0.02 0.01 0</location><body>upper_arm</body>'
        "<range>0.5 2.5</range><coordinate>elbow_flexion</coordinate></ConditionalPathPoint>"
    )
    moving = (
        _MOVING_40000.replace(
            "<socket_parent_frame>/bodyset/forearm</socket_parent_frame>",
            "<location>9 9 9</location><body>forearm</body>",
        )
        .replace("socket_", "")
        .replace("/jointset/elbow/", "")
    )
    muscle = (
        _MUSCLE_40000.replace(_CONDITIONAL_40000, conditional)
        .replace(_MOVING_40000, moving)
        .replace("<socket_parent_frame>/bodyset/upper_arm</socket_parent_frame>", "<body>upper_arm</body>")
    )
    text = _fill_objects(_without_demo_paths(DEMO_OSIM_30000.read_text()), '<Body name="upper_arm">', _WRAPS_40000)
    text = text.replace("<ForceSet>\n\t\t\t<objects>", f"<ForceSet><objects>{muscle}", 1)
    assert text.count("demo_flexor") == 1
    path = tmp_path / "demo_30000_with_muscle.osim"
    path.write_text(text)
    (gp,) = read_osim(path).paths
    origin, via, insertion = gp.points
    assert (origin.frame, via.frame, insertion.frame) == (Frame("upper_arm"), Frame("upper_arm"), Frame("forearm"))
    assert via.active_range.coordinate == "elbow_flexion"
    assert [f.coordinate for f in insertion.moving] == ["elbow_flexion"] * 3
    assert insertion.location_m == pytest.approx((0.02, -0.03, 0.004))  # not the cached <location>
    assert gp.wraps[0].wrap_object == "elbow_cyl"


# name -> (substitutions on the good demo text, error class, regex the message must match after the file name)
_MUSCLE = r"Millard2012EquilibriumMuscle\[@name='demo_flexor'\]/GeometryPath\[@name='path'\]"
BROKEN_PATH_CASES = {
    "missing_wrap_object": (
        [("<wrap_object>elbow_cyl</wrap_object>", "<wrap_object>no_such_wrap</wrap_object>")],
        ModelError,
        _MUSCLE + r"/PathWrapSet/objects/PathWrap\[@name='elbow_wrap'\]: "
        r"unknown wrap object 'no_such_wrap' \(valid: elbow_cyl, ground_ball\)",
    ),
    "unknown_point_type": (
        [('<PathPoint name="origin">', '<FooPathPoint name="origin">'), ("</PathPoint>", "</FooPathPoint>")],
        UnsupportedElement,
        _MUSCLE + r"/PathPointSet/objects/FooPathPoint\[@name='origin'\]",
    ),
    "unknown_wrap_type": (
        [
            ('<WrapCylinder name="elbow_cyl">', '<WrapDoubleCylinderObst name="elbow_cyl">'),
            ("</WrapCylinder>", "</WrapDoubleCylinderObst>"),
        ],
        UnsupportedElement,
        r"Body\[@name='upper_arm'\].*WrapDoubleCylinderObst\[@name='elbow_cyl'\]",
    ),
    "unknown_body": (
        [("/bodyset/upper_arm</socket_parent_frame>", "/bodyset/upper_arm_typo</socket_parent_frame>")],
        ModelError,
        _MUSCLE + r".*PathPoint\[@name='origin'\].*upper_arm_typo",
    ),
    "duplicate_wrap_name": (
        [('<WrapSphere name="ground_ball">', '<WrapSphere name="elbow_cyl">')],
        ModelError,
        r"Body\[@name='upper_arm'\].*WrapCylinder\[@name='elbow_cyl'\].*'ground'",
    ),
    "moving_unknown_coordinate": (
        [("<socket_y_coordinate>/jointset/elbow/elbow_flexion", "<socket_y_coordinate>/jointset/elbow/elbow_flex")],
        ModelError,
        _MUSCLE + r".*MovingPathPoint\[@name='insertion'\].*'/jointset/elbow/elbow_flex'",
    ),
    "conditional_unknown_coordinate": (
        [("<socket_coordinate>/jointset/elbow/elbow_flexion", "<socket_coordinate>elbow_flex")],
        ModelError,
        _MUSCLE + r".*ConditionalPathPoint\[@name='via'\].*'elbow_flex'",
    ),
    "one_point": (
        [(_CONDITIONAL_40000, ""), (_MOVING_40000, "")],
        ModelError,
        _MUSCLE + r": .*at least 2 points, got 1",
    ),
    "bad_quadrant": (
        [("<quadrant>X</quadrant>", "<quadrant>north</quadrant>")],
        ParseError,
        r"WrapCylinder\[@name='elbow_cyl'\]/quadrant.*'north'",
    ),
    "bad_method": (
        [("<method>midpoint</method>", "<method>spiral</method>")],
        ParseError,
        r"PathWrap\[@name='elbow_wrap'\]/method.*'spiral'",
    ),
    "negative_radius": (
        [("<radius>0.02</radius>", "<radius>-0.02</radius>")],
        ParseError,
        r"WrapCylinder\[@name='elbow_cyl'\]: .*positive",
    ),
}


@pytest.mark.parametrize("name", sorted(BROKEN_PATH_CASES))
def test_broken_path_fixture_raises_error_naming_file_and_element(tmp_path: Path, name: str):
    substitutions, error_class, element = BROKEN_PATH_CASES[name]
    text = _demo_with_muscle()
    for old, new in substitutions:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / f"{name}.osim"
    path.write_text(text)
    with pytest.raises(error_class, match=re.escape(str(path)) + ": /OpenSimDocument/.*" + element) as info:
        read_osim(path)
    assert isinstance(info.value, ConversionError)
    assert info.value.file == str(path)
