"""upexdyn_mj.cli.main: outputs, refusal to overwrite, data-location errors, convert."""

from __future__ import annotations

import json
import shutil

import mujoco
import pytest
from conftest import REPO

from upexdyn_mj.cli import main

METRIC_KEYS = {"experiment", "family", "engine", "coordinates", "sim_time_s", "wall_s", "scores"}


def test_gravity_elbow_demo_writes_trajectory_metrics_and_plot(tmp_path, capsys):
    assert main(["gravity", "--joint", "elbow", "--model", "demo", "--out", str(tmp_path)]) == 0
    out = tmp_path / "module1_elbow_demo"
    for name in ("trajectory.csv", "metrics.json", "plot.png"):
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name
    assert not (out / "start.png").exists() and not (out / "end.png").exists(), "pictures are drawn on request"
    metrics = json.loads((out / "metrics.json").read_text())
    assert METRIC_KEYS <= set(metrics)
    assert metrics["experiment"] == "module1_elbow"
    assert metrics["family"] == "demo"
    assert metrics["engine"] == "mujoco"
    assert metrics["sim_time_s"] > 0 and metrics["wall_s"] > 0
    header = (out / "trajectory.csv").read_text().splitlines()[0]
    for coordinate in metrics["coordinates"]:
        assert coordinate in header
    assert "RMSE" in capsys.readouterr().out


def test_pictures_are_drawn_with_pictures_and_an_overwrite_without_them_leaves_none_of_the_old(tmp_path):
    argv = ["gravity", "--joint", "elbow", "--model", "demo", "--duration", "0.2", "--out", str(tmp_path)]
    out = tmp_path / "module1_elbow_demo"
    assert main(argv + ["--pictures"]) == 0
    assert (out / "start.png").stat().st_size > 0 and (out / "end.png").stat().st_size > 0
    assert main(argv + ["--overwrite"]) == 0
    assert (out / "plot.png").is_file() and not (out / "start.png").exists() and not (out / "end.png").exists()


def test_gravity_second_run_without_overwrite_returns_2_and_keeps_the_first(tmp_path, capsys):
    argv = ["gravity", "--joint", "elbow", "--model", "demo", "--out", str(tmp_path)]
    assert main(argv) == 0
    metrics = tmp_path / "module1_elbow_demo" / "metrics.json"
    first = metrics.read_text()
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "upexdyn-run: error" in err
    assert metrics.read_text() == first
    assert main(argv + ["--overwrite"]) == 0


def test_gravity_without_the_release_returns_2_and_explains_where_to_get_it(tmp_path, monkeypatch, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.setenv("UPEXDYN_RELEASE", str(empty))
    assert main(["gravity", "--joint", "wrist", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "UPEXDYN_RELEASE" in err
    assert "--model demo" in err
    assert not (tmp_path / "out").exists()


def test_gravity_without_the_data_returns_2_and_says_where_it_looked(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("UPEXDYN_RELEASE", raising=False)
    project = tmp_path / "project"  # the experiment files, with no ../shared/upstream beside them
    shutil.copytree(REPO / "experiments", project / "experiments")
    monkeypatch.setenv("UPEXDYN_PROJECT", str(project))
    monkeypatch.chdir(project)
    assert main(["gravity", "--joint", "wrist", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "UPEXDYN_RELEASE" in err and "--release" in err and "shared/upstream" in err
    assert not (tmp_path / "out").exists()


def test_gravity_finds_the_data_beside_the_repository_without_any_variable(release_dir, tmp_path, monkeypatch, capsys):
    """README's first command, as a new user types it: from the repository root, nothing set."""
    if release_dir.resolve() != (REPO.parent / "shared" / "upstream" / release_dir.name).resolve():
        pytest.skip("the data are not at the default location on this machine")
    monkeypatch.delenv("UPEXDYN_RELEASE", raising=False)
    monkeypatch.delenv("UPEXDYN_PROJECT", raising=False)
    monkeypatch.chdir(REPO)
    assert main(["gravity", "--joint", "wrist", "--out", str(tmp_path)]) == 0
    assert "flexion vs published: RMSE" in capsys.readouterr().out


def test_convert_demo_writes_mjcf_that_mujoco_loads_with_all_coordinates(tmp_path, demo_osim, osim, capsys):
    from converters.osim import read_osim

    target = tmp_path / "demo.xml"
    assert main(["convert", str(demo_osim), "-o", str(target)]) == 0
    model = mujoco.MjModel.from_xml_path(str(target))
    source = read_osim(demo_osim)
    for body in source.bodies:
        assert model.body(body.name).id > 0
        assert model.body_mass[model.body(body.name).id] == pytest.approx(body.mass_kg, rel=0, abs=1e-9)
    assert "wrote" in capsys.readouterr().out


def test_convert_of_a_model_without_muscles_records_mujoco_paths_and_refuses_opensim(tmp_path, demo_osim, capsys):
    # A fixture made from the demo arm: its ForceSet (muscles and restraints) removed.
    import re

    from upexdyn_mj.runtime.install import default_paths

    bare = tmp_path / "bare.osim"
    bare.write_text(re.sub(r"<ForceSet.*?</ForceSet>", "", demo_osim.read_text(), flags=re.S))
    target = tmp_path / "bare.xml"
    assert main(["convert", str(bare), "-o", str(target)]) == 0
    assert default_paths(mujoco.MjSpec.from_file(str(target))) == "mujoco"
    capsys.readouterr()
    assert main(["convert", str(bare), "-o", str(target), "--overwrite", "--paths", "opensim"]) == 2
    err = capsys.readouterr().err
    assert "--paths opensim" in err and "no muscle paths for the path engine" in err


def test_convert_refuses_to_overwrite_an_existing_file(tmp_path, demo_osim, capsys):
    target = tmp_path / "demo.xml"
    target.write_text("keep")
    assert main(["convert", str(demo_osim), "-o", str(target)]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert target.read_text() == "keep"


def test_convert_broken_model_returns_2_naming_the_file(tmp_path, capsys):
    from conftest import BROKEN

    assert main(["convert", str(BROKEN / "unknown_joint.osim"), "-o", str(tmp_path / "x.xml")]) == 2
    err = capsys.readouterr().err
    assert "unknown_joint.osim" in err and "FooJoint" in err


def test_a_run_of_a_converted_mjcf_says_opensim_reads_only_the_osim(tmp_path, capsys):
    mjcf = REPO / "assets" / "mjcf" / "demo_arm.xml"
    assert main(["gravity", "--joint", "elbow", "--model", str(mjcf), "--pictures", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "elbow_flexion vs opensim: not run: OpenSim reads the .osim, not this MJCF" in out
    assert (tmp_path / "module1_elbow_demo_arm" / "end.png").is_file()
