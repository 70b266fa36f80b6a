"""Issue 19, item 4: each bad input refused before any work, in one line naming the option or file and what is
wrong, exit code 2, no traceback, nothing written."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from conftest import DEMO_OSIM, MS41

from upexdyn_mj.cli import main

GRAVITY = ["gravity", "--joint", "elbow", "--model", "demo"]
EMG_ELBOW = MS41 / "InputFiles" / "InputFiles_module4_OSimEMGDrivenSimulation" / "controls_EMG_elbow.sto"


class _Reached(Exception):
    """The simulation was reached: every check before it passed."""


def _reach(*args, **kwargs):
    raise _Reached


def _must_not_run(*args, **kwargs):
    raise AssertionError("the simulation ran although the input was bad")


@pytest.fixture
def no_simulation(monkeypatch):
    from upexdyn_mj.harness import mujoco_engine
    from upexdyn_mj.harness import run as harness_run

    monkeypatch.setattr(mujoco_engine, "simulate", _must_not_run)
    monkeypatch.setattr(harness_run.reference_runs, "opensim_forward", _must_not_run)


def _refused(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The one line ``main(argv)`` prints on stderr after refusing with exit code 2 (nothing on stdout)."""
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    captured = capsys.readouterr()
    assert code == 2, captured
    assert "Traceback" not in captured.err and not captured.out.strip(), captured
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("upexdyn-run: error: ")
    return lines[0]


def _storage(path: Path, labels: list[str], rows: list[list[float | str]]) -> Path:
    body = "\n".join("\t".join(str(x) for x in row) for row in rows)
    path.write_text(
        f"t\nversion=1\nnRows={len(rows)}\nnColumns={len(labels)}\ninDegrees=no\nendheader\n"
        f"{chr(9).join(labels)}\n{body}\n"
    )
    return path


# --- 1. a duration beyond what the inputs cover, or beyond the stated maximum without --long


@pytest.mark.parametrize("duration", ["1e9", "60.5"])
def test_a_gravity_run_longer_than_the_maximum_is_refused_without_long(duration, tmp_path, capsys, no_simulation):
    line = _refused([*GRAVITY, "--duration", duration, "--out", str(tmp_path / "out")], capsys)
    assert re.search(
        r"--duration \S+: longer than 60 s of simulated time, the most a run without time-limited "
        r"inputs takes unless --long is given$",
        line,
    ), line
    assert not (tmp_path / "out").exists()


def test_long_lets_a_run_past_the_maximum(tmp_path, monkeypatch):
    from upexdyn_mj.harness import mujoco_engine

    monkeypatch.setattr(mujoco_engine, "simulate", _reach)
    with pytest.raises(_Reached):
        main([*GRAVITY, "--duration", "61", "--long", "--out", str(tmp_path / "out")])


def test_an_emg_run_past_its_controls_is_refused_before_any_work(
    release_dir, tmp_path, capsys, no_simulation, monkeypatch
):
    from upexdyn_mj.harness import run as harness_run

    # the refusal comes before the model is converted (minutes for a first fit with --paths mujoco)
    monkeypatch.setattr(harness_run, "fitted_spec", _must_not_run)
    monkeypatch.setattr(harness_run, "writer_spec", _must_not_run)
    line = _refused(["emg", "--joint", "elbow", "--duration", "7", "--out", str(tmp_path / "out")], capsys)
    # the release's EMG ends at 6.505015314 s (6.50501 to six digits); a run may go 0.02 s past (Controls.check)
    assert line.endswith(
        f"--duration 7: the run would end at 7 s, past the end of its controls {EMG_ELBOW} at "
        "6.50501 s; at most 6.52501 s from the start at 0 s"
    ), line
    assert not (tmp_path / "out").exists()


def test_a_forward_run_past_its_controls_is_refused(tmp_path, capsys, no_simulation):
    controls = _storage(tmp_path / "c.sto", ["time", "DEM_BIC"], [[0, 0.1], [1, 0.2]])
    line = _refused(
        [
            "forward",
            "--model",
            str(DEMO_OSIM),
            "--controls",
            str(controls),
            "--duration",
            "1.5",
            "--out",
            str(tmp_path / "out"),
        ],
        capsys,
    )
    assert line.endswith(
        f"--duration 1.5: the run would end at 1.5 s, past the end of its controls {controls} at "
        "1 s; at most 1.02 s from the start at 0 s"
    ), line


# --- 2. non-finite values in a states or controls file


@pytest.mark.parametrize(
    ("column", "value"),
    [("elbow_flexion", "nan"), ("elbow_flexion_u", "inf"), ("/forceset/DEM_BIC/activation", "-inf")],
)
def test_a_non_finite_state_is_refused_naming_file_column_and_row(column, value, tmp_path, capsys, no_simulation):
    states = _storage(tmp_path / "s.sto", ["time", column], [[0.0, value], [0.1, 0.3]])
    controls = _storage(tmp_path / "c.sto", ["time", "DEM_BIC"], [[0, 0.1], [1, 0.2]])
    line = _refused(
        [
            "forward",
            "--model",
            str(DEMO_OSIM),
            "--controls",
            str(controls),
            "--states",
            str(states),
            "--duration",
            "0.5",
            "--out",
            str(tmp_path / "out"),
        ],
        capsys,
    )
    assert line.endswith(f"{states}: column {column!r}, data row 1 (t = 0 s): {float(value)} is not a finite number"), (
        line
    )
    assert not (tmp_path / "out").exists()


def test_a_non_finite_control_is_refused_naming_file_column_and_row(tmp_path, capsys, no_simulation):
    controls = _storage(
        tmp_path / "c.sto", ["time", "DEM_BIC", "DEM_TRI"], [[0, 0.1, 0.0], [0.5, 0.2, "NaN"], [1, 0.2, 0.0]]
    )
    line = _refused(
        [
            "forward",
            "--model",
            str(DEMO_OSIM),
            "--controls",
            str(controls),
            "--duration",
            "0.5",
            "--out",
            str(tmp_path / "out"),
        ],
        capsys,
    )
    assert line.endswith(f"{controls}: column 'DEM_TRI', data row 2 (t = 0.5 s): nan is not a finite number"), line


def test_a_non_finite_control_node_of_a_control_set_is_refused(tmp_path, capsys, no_simulation):
    controls = tmp_path / "controls.xml"
    controls.write_text(
        '<OpenSimDocument><ControlSet name="c"><objects><ControlLinear name="DEM_BIC.excitation">'
        "<x_nodes><ControlLinearNode><t>0</t><value>0.1</value></ControlLinearNode>"
        "<ControlLinearNode><t>1</t><value>inf</value></ControlLinearNode></x_nodes>"
        "</ControlLinear></objects></ControlSet></OpenSimDocument>"
    )
    line = _refused(
        [
            "forward",
            "--model",
            str(DEMO_OSIM),
            "--controls",
            str(controls),
            "--duration",
            "0.5",
            "--out",
            str(tmp_path / "out"),
        ],
        capsys,
    )
    assert (
        f"{controls}: /OpenSimDocument/ControlSet/objects/ControlLinear/x_nodes/ControlLinearNode[2]/value: "
        "'inf' is not a finite number" in line
    ), line


# --- 4. an empty coordinate name in --free


@pytest.mark.parametrize("free", ["elbow_flexion,,shoulder_elv", "elbow_flexion,", ","])
def test_an_empty_name_in_free_is_refused(free, tmp_path, capsys, no_simulation):
    line = _refused([*GRAVITY, "--free", free, "--out", str(tmp_path / "out")], capsys)
    assert line.endswith(f"--free {free!r}: an empty coordinate name; give names separated by single commas"), line


# --- 5. convert (and its siblings paths, muscles): the file first, before any work is announced


@pytest.mark.parametrize(
    "command", [["convert", "-o", "{tmp}/out.xml"], ["paths", "--out", "{tmp}/out"], ["muscles", "--out", "{tmp}/out"]]
)
@pytest.mark.parametrize("name", ["notes.txt", "missing.osim"])
def test_a_model_command_checks_its_file_first(command, name, tmp_path, capsys):
    model = tmp_path / name
    if name.endswith(".txt"):
        model.write_text("not a model\n")
    argv = [command[0], str(model), *(a.replace("{tmp}", str(tmp_path)) for a in command[1:])]
    line = _refused(argv, capsys)  # one line: no "fitting muscle paths..." before it
    what = "unknown model file type '.txt' (valid: .osim, .jnt)" if name.endswith(".txt") else "no such model file"
    assert line.endswith(f"{model}: {what}"), line
    assert sorted(p.name for p in tmp_path.iterdir()) == ([name] if name.endswith(".txt") else [])


def test_convert_refuses_a_muscle_file_for_an_osim(tmp_path, capsys):
    msl = tmp_path / "arm.msl"
    msl.write_text("")
    line = _refused(["convert", str(DEMO_OSIM), "--msl", str(msl), "-o", str(tmp_path / "out.xml")], capsys)
    assert line.endswith(f"--msl {msl}: a muscle file goes with a SIMM joint file (.jnt), not demo_arm.osim"), line
    assert not (tmp_path / "out.xml").exists()


# --- 6. view: the file first, then the display


@pytest.mark.parametrize(
    ("name", "what"), [("MISSING.osim", "no such model file"), ("notes.txt", "unknown model file type '.txt'")]
)
def test_view_checks_the_model_before_the_display(name, what, tmp_path, capsys, monkeypatch):
    from upexdyn_mj.pictures import gl

    monkeypatch.setattr(gl, "has_display", lambda: False)
    model = tmp_path / name
    if name.endswith(".txt"):
        model.write_text("")
    line = _refused(["view", str(model)], capsys)
    assert f"{model}: {what}" in line and "display" not in line, line


def test_view_checks_its_geometry_folder_before_the_display(tmp_path, capsys, monkeypatch):
    from upexdyn_mj.pictures import gl

    monkeypatch.setattr(gl, "has_display", lambda: False)
    line = _refused(["view", "demo", "--geometry", str(tmp_path / "nowhere")], capsys)
    assert line.endswith(f"--geometry {tmp_path / 'nowhere'}: no such folder"), line


# --- 3. a time step above the largest stable one for the model


def test_a_step_above_the_models_stable_step_is_refused_with_its_source(tmp_path, capsys, no_simulation):
    line = _refused([*GRAVITY, "--timestep", "1", "--out", str(tmp_path / "out")], capsys)
    assert re.search(
        r"--timestep 1: above the largest stable RK4 step of this model, 0\.0\d+ s, set by the restraint "
        r".+ on elbow_flexion \(stiffness .* N m/rad at .* rad, its stiffest within the range, damping "
        r".*, effective inertia .* kg m\^2 at the start pose\): RK4 is stable while",
        line,
    ), line
    assert not (tmp_path / "out").exists()


def test_the_step_check_names_an_experiments_own_step(tmp_path, capsys, no_simulation, monkeypatch):
    from dataclasses import replace

    from upexdyn_mj.harness import experiments

    load = experiments.load_experiment
    monkeypatch.setattr(experiments, "load_experiment", lambda name: replace(load(name), timestep_s=1.0))
    line = _refused([*GRAVITY, "--out", str(tmp_path / "out")], capsys)
    assert re.search(r"module1_elbow\.toml: timestep_s = 1: above the largest stable RK4 step", line), line


def test_opensim_takes_no_timestep(tmp_path, capsys, no_simulation):
    line = _refused([*GRAVITY, "--engine", "opensim", "--timestep", "0.001", "--out", str(tmp_path)], capsys)
    assert line.endswith(
        "--timestep 0.001: sets MuJoCo's RK4 step; --engine opensim integrates with OpenSim's own "
        "error-controlled RungeKuttaMerson (accuracy 1e-05), which takes no fixed step"
    ), line


# --- siblings: the same holes in the other options and commands


def test_a_step_count_past_the_most_a_run_keeps_is_refused_without_long(tmp_path, capsys, no_simulation):
    line = _refused([*GRAVITY, "--timestep", "1e-6", "--out", str(tmp_path / "out")], capsys)
    # module 1's 5 s at 1 us: 5 million steps, each step's state kept in memory
    assert line.endswith(
        "module1_elbow.toml: duration_s = 5 at a step of 1e-06 s: 5,000,000 steps, more than the "
        "1,000,000 a run takes unless --long is given (each step's state is kept in memory)"
    ), line


@pytest.mark.parametrize("start", ["nan", "-1"])
def test_a_start_time_that_is_no_time_is_refused(start, tmp_path, capsys, no_simulation):
    controls = _storage(tmp_path / "c.sto", ["time", "DEM_BIC"], [[0, 0.1], [1, 0.2]])
    line = _refused(
        [
            "forward",
            "--model",
            str(DEMO_OSIM),
            "--controls",
            str(controls),
            "--start",
            start,
            "--out",
            str(tmp_path / "out"),
        ],
        capsys,
    )
    assert line.endswith(f"--start must be a time >= 0 s, got {float(start)}"), line


def test_a_states_file_without_rows_is_refused(tmp_path, capsys, no_simulation):
    controls = _storage(tmp_path / "c.sto", ["time", "DEM_BIC"], [[0, 0.1], [1, 0.2]])
    states = _storage(tmp_path / "s.sto", ["time", "elbow_flexion"], [])
    line = _refused(
        [
            "forward",
            "--model",
            str(DEMO_OSIM),
            "--controls",
            str(controls),
            "--states",
            str(states),
            "--out",
            str(tmp_path / "out"),
        ],
        capsys,
    )
    assert line.endswith(f"--states {states}: no rows"), line


@pytest.mark.parametrize(
    ("rows", "what"),
    [
        ([[0.0, 1.0], [0.5, "nan"]], "column 'elbow_flexion', data row 2 (t = 0.5 s): nan is not a finite number"),
        ([], "no rows"),
    ],
)
def test_compare_refuses_a_file_it_could_score_only_as_nan(rows, what, tmp_path, capsys):
    good = _storage(tmp_path / "good.sto", ["time", "elbow_flexion"], [[0.0, 1.0], [0.5, 1.0], [1.0, 1.0]])
    bad = _storage(tmp_path / "bad.sto", ["time", "elbow_flexion"], rows)
    assert _refused(["compare", str(bad), str(good)], capsys).endswith(f"{bad}: {what}")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["convert", str(DEMO_OSIM), "-o", "{tmp}/d.xml", "--no-fit", "--report", "{tmp}/r.json", "--poses", "-3"],
            "--poses must be at least 0, got -3",
        ),
        (
            ["convert", str(DEMO_OSIM), "-o", "{tmp}/d.xml", "--no-fit", "--seed", "-1"],
            "--seed must be at least 0, got -1",
        ),
        (
            ["paths", str(DEMO_OSIM), "--out", "{tmp}/p", "--no-fit", "--sweep-points", "0"],
            "--sweep-points must be at least 2, got 0",
        ),
        (
            ["paths", str(DEMO_OSIM), "--out", "{tmp}/p", "--no-fit", "--random-poses", "-1"],
            "--random-poses must be at least 1, got -1",
        ),
    ],
)
def test_a_count_that_is_no_count_is_refused_before_the_conversion(argv, message, tmp_path, capsys):
    line = _refused([a.replace("{tmp}", str(tmp_path)) for a in argv], capsys)
    assert line.endswith(message), line
    assert not any(tmp_path.iterdir())
