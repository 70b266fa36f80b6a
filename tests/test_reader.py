"""converters.osim.read_osim: every shipped model reads; motion types match OpenSim; broken files fail clearly."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from conftest import BROKEN, DEMO_OSIM, DEMO_OSIM_30000, osim_id, release_osim_files

from converters.errors import ConversionError, ModelError, ParseError, UnsupportedElement
from converters.model import Model, MotionType
from converters.osim import read_osim

RELEASE_FILES = release_osim_files()


@pytest.mark.requires_release
@pytest.mark.parametrize("path", RELEASE_FILES, ids=[osim_id(p) for p in RELEASE_FILES])
def test_every_release_and_tutorial33_osim_reads_into_a_connected_model(path: Path):
    model = read_osim(path)
    assert isinstance(model, Model)
    assert model.bodies and model.joints and model.coordinates
    body_names = {b.name for b in model.bodies}
    assert len(body_names) == len(model.bodies), "body names are unique"
    for joint in model.joints:
        assert joint.child.body in body_names
        assert joint.parent.body in body_names | {model.ground}
    coordinate_names = {c.name for c in model.coordinates}
    for coupler in model.couplers:
        assert coupler.dependent in coordinate_names and coupler.independent in coordinate_names
    for force in model.limit_forces:
        assert force.coordinate in coordinate_names
    for coordinate in model.coordinates:
        assert isinstance(coordinate.motion_type, MotionType)
        assert coordinate.motion_type.value in {"rotational", "translational", "coupled"}


def test_release_file_list_is_not_empty_when_release_is_present(release_dir, tutorial33_dir):
    assert len(RELEASE_FILES) >= 10


@pytest.mark.parametrize("path", [DEMO_OSIM, DEMO_OSIM_30000], ids=["demo_40000", "demo_30000"])
def test_demo_arm_reads_in_both_file_formats_with_the_same_coordinates(path: Path):
    model = read_osim(path)
    reference = read_osim(DEMO_OSIM)
    assert [c.name for c in model.coordinates] == [c.name for c in reference.coordinates]
    assert [b.name for b in model.bodies] == [b.name for b in reference.bodies]
    for a, b in zip(model.bodies, reference.bodies, strict=True):
        assert a.mass_kg == pytest.approx(b.mass_kg, rel=0, abs=1e-12)


def _motion_type_cases() -> list[tuple[str, Path]]:
    from conftest import MS41, TUTORIAL33

    return [
        ("ms41_module1", MS41 / "MOBL_ARMS_module1_nomuscles.osim"),
        ("schutte2014_module1", TUTORIAL33 / "ModelFiles" / "MoBL_ARMS_module1_nomuscles.osim"),
        ("demo", DEMO_OSIM),
        ("demo_30000", DEMO_OSIM_30000),
    ]


@pytest.mark.parametrize("label,path", _motion_type_cases(), ids=[c[0] for c in _motion_type_cases()])
def test_motion_type_of_every_coordinate_equals_opensim_getMotionType(osim, label, path: Path):
    if not path.is_file():
        pytest.skip(f"{path} not found")
    from upexdyn_mj.opensim_engine import coordinate_motion_types

    expected = coordinate_motion_types(path)
    ours = {c.name: c.motion_type.value for c in read_osim(path).coordinates}
    assert ours == expected


# file -> (error class, regex the message must contain besides the file name)
BROKEN_CASES = {
    "missing_mass.osim": (ParseError, r"Body\[@name='forearm'\].*mass"),
    "bad_float.osim": (ParseError, r"Body\[@name='upper_arm'\]/mass_center.*-O\.152"),
    "unknown_joint.osim": (UnsupportedElement, r"FooJoint\[@name='elbow'\]"),
    "unknown_function.osim": (UnsupportedElement, r"TransformAxis\[@name='rotation3'\]/FooFunction"),
    "dangling_coordinate.osim": (ModelError, r"CoordinateLimitForce\[@name='wrist_flex_damping'\].*wrist_flexion"),
    "not_xml.osim": (ParseError, r"line 258"),
    "wrong_root.osim": (ParseError, r"/OpenSimModel.*OpenSimDocument"),
}


def test_every_broken_fixture_has_a_case():
    assert {p.name for p in BROKEN.glob("*.osim")} == set(BROKEN_CASES)


@pytest.mark.parametrize("name", sorted(BROKEN_CASES))
def test_broken_fixture_raises_conversion_error_naming_file_and_offending_element(name: str):
    error_class, element = BROKEN_CASES[name]
    path = BROKEN / name
    with pytest.raises(error_class, match=re.escape(name) + ".*" + element) as info:
        read_osim(path)
    assert isinstance(info.value, ConversionError)
    assert info.value.file.endswith(name)
