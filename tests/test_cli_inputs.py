"""Bad input to upexdyn-run: exit code 2, one line naming the input and what is wrong, no traceback, nothing written."""

from __future__ import annotations

import argparse
import re
import shutil
from pathlib import Path

import pytest
from conftest import DEMO_OSIM, REPO

from upexdyn_mj.cli import build_parser, main

GRAVITY = ["gravity", "--joint", "elbow", "--model", "demo"]


def _refused(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The one line ``main(argv)`` prints on stderr after refusing with exit code 2."""
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("upexdyn-run")
    return lines[0]


@pytest.mark.parametrize(
    ("option", "value", "pattern"),
    [
        ("--duration", "0", r"--duration must be a positive number of seconds, got 0"),
        ("--duration", "-1", r"--duration must be a positive number of seconds, got -1"),
        ("--duration", "nan", r"--duration must be a positive number of seconds, got nan"),
        ("--timestep", "0", r"--timestep must be a positive number of seconds, got 0"),
        ("--timestep", "-0.001", r"--timestep must be a positive number of seconds, got -0.001"),
        ("--timestep", "nan", r"--timestep must be a positive number of seconds, got nan"),
        (
            "--set",
            "elbow_flexion=200",
            r"--set elbow_flexion=200: outside the range of elbow_flexion in demo_arm.osim, "
            r"\[0, 143.239\] deg",
        ),
        ("--set", "elbow_flexion=nan", r"--set elbow_flexion=nan: outside the range"),
        ("--set", "no_such=1", r"'no_such' is not an independent coordinate; choose from \["),
        ("--set", "elbow_flexion", r"--set expects COORD=VALUE"),
        ("--family", "nope", r"argument --family: invalid choice: 'nope' \(choose from 'ms41', 'ms33', 'millard41', "),
        ("--joint", "knee", r"argument --joint: invalid choice: 'knee'"),
    ],
)
def test_bad_option_is_refused_before_any_work(option, value, pattern, tmp_path, capsys, monkeypatch):
    from upexdyn_mj.harness import mujoco_engine

    monkeypatch.setattr(mujoco_engine, "simulate", _must_not_run)
    line = _refused([*GRAVITY, option, value, "--out", str(tmp_path / "out")], capsys)
    assert re.search(pattern, line), line
    assert not (tmp_path / "out").exists()


def _must_not_run(*args, **kwargs):
    raise AssertionError("the simulation ran although the input was bad")


@pytest.mark.parametrize(
    ("tag", "value", "what"),
    [
        ("mass", "nan", "mass of body 'upper_arm' must be a finite number >= 0, got nan"),
        ("inertia", "nan 0.01 0.001 0 0 0", "inertia of body 'upper_arm' must be finite, got nan"),
    ],
)
def test_nan_in_the_model_names_the_body_and_its_element(tag, value, what, tmp_path, capsys):
    text = DEMO_OSIM.read_text()
    body = text.index('<Body name="upper_arm">')
    start = text.index(f"<{tag}>", body) + len(tag) + 2
    model = tmp_path / "nan_arm.osim"
    model.write_text(text[:start] + value + text[text.index(f"</{tag}>", start) :])
    line = _refused(["gravity", "--joint", "elbow", "--model", str(model), "--out", str(tmp_path / "out")], capsys)
    assert f"{model}: " in line and f"Body[@name='upper_arm']/{tag}" in line and what in line, line
    assert not (tmp_path / "out").exists()


def test_out_that_is_a_file_or_under_a_file_or_not_writable(tmp_path, capsys, monkeypatch):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert _refused([*GRAVITY, "--out", str(blocker)], capsys).endswith(f"--out {blocker}: is a file, not a folder")
    line = _refused([*GRAVITY, "--out", str(blocker / "sub")], capsys)
    assert line.endswith(f"{blocker} is a file, not a folder")
    import upexdyn_mj.cli.options as options

    # root may write anywhere, so the refusal of a read-only folder is shown through os.access
    monkeypatch.setattr(options.os, "access", lambda path, mode: Path(path) != tmp_path)
    assert _refused([*GRAVITY, "--out", str(tmp_path / "new")], capsys).endswith(f"{tmp_path} is not writable")
    assert not (tmp_path / "new").exists()


def test_existing_results_are_refused_before_the_simulation(tmp_path, capsys, monkeypatch):
    from upexdyn_mj.harness import mujoco_engine

    run_dir = tmp_path / "module1_elbow_demo"
    run_dir.mkdir()
    (run_dir / "metrics.json").write_text("keep")
    monkeypatch.setattr(mujoco_engine, "simulate", _must_not_run)
    line = _refused([*GRAVITY, "--out", str(tmp_path)], capsys)
    assert line.endswith(f"{run_dir / 'metrics.json'} exists; pass --overwrite to replace it")
    assert (run_dir / "metrics.json").read_text() == "keep" and sorted(p.name for p in run_dir.iterdir()) == [
        "metrics.json"
    ]


def test_a_model_file_run_is_labelled_by_the_model(tmp_path, capsys):
    model = tmp_path / "my_arm.osim"
    shutil.copy(DEMO_OSIM, model)
    assert main(["gravity", "--joint", "elbow", "--model", str(model), "--out", str(tmp_path / "out")]) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["module1_elbow_my_arm"]
    line = _refused(
        ["gravity", "--joint", "elbow", "--model", str(tmp_path / "missing.osim"), "--out", str(tmp_path / "out")],
        capsys,
    )
    assert line.endswith(f"--model {tmp_path / 'missing.osim'}: no such file")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda text: "durration_s = 5.0\n" + text, "unknown key 'durration_s'; known keys: name, module"),
        (lambda text: re.sub(r"(?m)^duration_s = .*\n", "", text), "missing key 'duration_s'"),
        (
            lambda text: text.replace('free = ["elbow_flexion"]', 'free = "elbow_flexion"'),
            "'free' must be list, got 'elbow_flexion'",
        ),
    ],
)
def test_experiment_files_are_checked_on_load(edit, message, tmp_path, capsys, monkeypatch):
    project = tmp_path / "project"
    shutil.copytree(REPO / "experiments", project / "experiments")
    shutil.copytree(REPO / "assets" / "osim", project / "assets" / "osim")
    experiment = project / "experiments" / "module1_elbow.toml"
    experiment.write_text(edit(experiment.read_text()))
    monkeypatch.setenv("UPEXDYN_PROJECT", str(project))
    line = _refused([*GRAVITY, "--out", str(tmp_path / "out")], capsys)
    assert f"{experiment}: " in line and message in line, line


@pytest.mark.parametrize(
    ("options", "message"),
    [
        # a non-stock run (--duration): no committed reference, so OpenSim runs live; its failure is no "no reference"
        (["--duration", "0.1"], "OpenSim 4.6 failed on the reference run of module1_elbow"),
        (["--engine", "opensim"], "OpenSim 4.6 failed on module1_elbow"),
    ],
)
def test_an_opensim_failure_is_an_error_of_one_line(options, message, tmp_path, capsys, monkeypatch):
    from upexdyn_mj import opensim_engine

    def fail(*args, **kwargs):
        raise RuntimeError("SimTK Exception thrown at Assembler.cpp: assembly failed")

    monkeypatch.setattr(opensim_engine, "run_forward", fail)
    line = _refused([*GRAVITY, *options, "--out", str(tmp_path)], capsys)
    assert message in line and "assembly failed" in line
    assert not any(tmp_path.iterdir())


def _subcommands() -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


@pytest.mark.parametrize("command", ["gravity", "convert", "paths", "muscles"])
def test_help_describes_every_option_and_shows_defaults(command, capsys):
    parser = _subcommands()[command]
    for action in parser._actions:
        assert action.help, f"{command} {action.option_strings or action.dest} has no help"
    with pytest.raises(SystemExit):
        parser.parse_args(["--help"])
    text = capsys.readouterr().out
    if command == "gravity":
        assert "(default: ms41)" in text and "(default: results)" in text
    if command == "convert":
        assert "(default: 500)" in text
