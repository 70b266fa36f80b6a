"""The muscle-path choice a conversion records (``paths:default``) and how runs take it."""

from __future__ import annotations

import json

import mujoco
import pytest

from converters.mjcf import record_default_paths, schema, write_mjcf
from converters.mjcf.save import save_mjcf
from converters.osim import read_osim
from upexdyn_mj.cli import main
from upexdyn_mj.runtime.install import default_paths


@pytest.fixture
def demo_spec(demo_osim) -> mujoco.MjSpec:
    return write_mjcf(read_osim(demo_osim)).spec


def test_a_conversion_records_opensim_paths_and_the_choice_survives_the_xml(demo_spec, tmp_path):
    assert schema.texts(demo_spec, schema.PATHS) == {"default": "opensim"}
    assert default_paths(demo_spec) == "opensim"
    record_default_paths(demo_spec, "mujoco")
    save_mjcf(demo_spec, tmp_path / "demo.xml")
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "demo.xml"))
    assert default_paths(model) == "mujoco"


def test_a_file_from_before_the_choice_runs_its_tendons(demo_spec):
    for text in list(demo_spec.texts):
        if text.name == schema.PATHS_DEFAULT:
            demo_spec.delete(text)
    assert default_paths(demo_spec) == "mujoco"


def test_a_hand_edited_choice_is_refused_naming_the_text(demo_spec):
    for text in demo_spec.texts:
        if text.name == schema.PATHS_DEFAULT:
            text.data = "exact"
    with pytest.raises(ValueError, match="paths:default.*'exact'"):
        default_paths(demo_spec)


def test_opensim_paths_need_the_paths_of_the_engine(demo_spec):
    for text in list(demo_spec.texts):
        if text.name.startswith(schema.OPENSIM_PATH + ":"):
            demo_spec.delete(text)
    with pytest.raises(ValueError, match="no opensim_path"):
        default_paths(demo_spec)
    with pytest.raises(ValueError, match="only be 'mujoco'"):
        record_default_paths(demo_spec, "opensim")
    with pytest.raises(ValueError, match="must be one of"):
        record_default_paths(demo_spec, "fitted")


def test_convert_records_the_paths_option_and_a_run_takes_it(demo_osim, tmp_path, capsys):
    # the demo arm's muscles apply no force (as module 1's); a user's copy with them switched on
    source = tmp_path / "demo_muscles.osim"
    source.write_text(
        demo_osim.read_text().replace("<appliesForce>false</appliesForce>", "<appliesForce>true</appliesForce>")
    )
    target = tmp_path / "demo.xml"
    assert main(["convert", str(source), "-o", str(target), "--no-fit", "--paths", "mujoco"]) == 0
    assert default_paths(mujoco.MjModel.from_xml_path(str(target))) == "mujoco"
    controls = tmp_path / "controls.sto"
    controls.write_text(
        "controls\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\ntime\tDEM_BIC\n0\t0.2\n1\t0.2\n"
    )
    for paths in (None, "opensim"):
        out = tmp_path / f"run_{paths}"
        args = [
            "forward",
            "--model",
            str(target),
            "--controls",
            str(controls),
            "--duration",
            "0.05",
            "--out",
            str(out),
        ] + ([] if paths is None else ["--paths", paths])
        assert main(args) == 0, capsys.readouterr().err
        metrics = json.loads(next(out.glob("*/metrics.json")).read_text())
        assert metrics["paths"] == (paths or "mujoco")
