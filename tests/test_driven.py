"""Driven runs (modules 4 and 7, ``upexdyn-run forward``): inputs resolved once, the same in both engines."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import MS41, RELEASE
from scipy.integrate import solve_ivp

from upexdyn_mj.cli import main
from upexdyn_mj.errors import DataNotFound
from upexdyn_mj.harness.controls import read_controls
from upexdyn_mj.harness.experiments import load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.run import Request
from upexdyn_mj.harness.states import read_states

MODULE2_4 = (
    RELEASE
    / "Benchmarking Simulations"
    / "3.3 Model with Millard-Schutte Matched Curves"
    / "MOBL_ARMS_module2_4_allmuscles.osim"
)
EMG_ELBOW = MS41 / "InputFiles" / "InputFiles_module4_OSimEMGDrivenSimulation" / "controls_EMG_elbow.sto"
ELBOW = ["--free", "elbow_flexion", "--set", "shoulder_elv=25", "--set", "elbow_flexion=15"]


@pytest.fixture(scope="module")
def module2_4_mjcf(ms41_dir, tmp_path_factory) -> Path:
    """The module 2/4 model converted without path fits: seconds, no OpenSim (the elbow muscles' paths
    are the writer's own, which is all these tests need)."""
    out = tmp_path_factory.mktemp("mjcf") / "module2_4.xml"
    assert main(["convert", str(MODULE2_4), "-o", str(out), "--no-fit"]) == 0
    return out


def test_every_stock_experiment_loads_and_driven_ones_name_their_controls():
    for name in stock_experiments():
        experiment = load_experiment(name)
        assert (experiment.muscles == "driven") == (experiment.module in (4, 7)), name
        assert bool(experiment.controls) == (experiment.muscles == "driven"), name


@pytest.mark.parametrize("family", ["ms41", "schutte2014"])
def test_module7_inputs_resolve_in_each_family(release_dir, tutorial33_dir, family):
    request = Request(experiment=load_experiment("module7_reach"), family=load_family(family))
    controls, states = request.input_path("controls"), request.input_path("states")
    # the tutorial has its own reach states but no CMC controls: ms41's serve (families.toml, inputs_from)
    assert controls.parts[-3:] == ("CompareResults", "Module_6_results", "CMC_results_controls.xml")
    assert controls.is_relative_to(release_dir)
    assert states.is_relative_to(tutorial33_dir if family == "schutte2014" else release_dir)


def test_an_input_no_family_has_names_every_place_looked(release_dir, tutorial33_dir):
    family = load_family("schutte2014")
    with pytest.raises(
        DataNotFound,
        match=r"input file '\{inputs\}/nope.sto' of family schutte2014 not found: "
        r"looked for .*ModelFiles/nope.sto and .*InputFiles/nope.sto",
    ):
        family.input_path("{inputs}/nope.sto")


def test_the_reach_starts_from_the_states_file_and_equilibrates_only_what_it_lacks(ms41_dir):
    from converters.mjcf import write_mjcf
    from converters.osim import read_osim
    from upexdyn_mj.harness.inputs import resolve_start
    from upexdyn_mj.runtime.model_info import describe

    experiment = load_experiment("module7_reach")
    request = Request(experiment=experiment, family=load_family("ms41"))
    model = read_osim(request.model_path())
    info = describe(write_mjcf(model).spec)
    start = resolve_start(
        experiment=experiment,
        muscles=[m.name for m in model.muscles],
        info=info,
        free=experiment.free,
        set_values={"pro_sup": 30.0},
        controls_path=request.input_path("controls"),
        states_path=request.input_path("states"),
        start_s=experiment.start_s,
        duration_s=experiment.duration_s,
    )
    states = read_states(request.input_path("states"), coordinates=list(info.coordinates))
    assert start.time_s == pytest.approx(0.62)
    assert start.values["elv_angle"] == states.values["elv_angle"]  # the states file over the experiment's pose
    assert start.values["pro_sup"] == pytest.approx(math.radians(30.0))  # --set over both
    assert start.values["r_z"] == pytest.approx(math.radians(10.0), abs=1e-6)  # locked where the file has it
    coupled = {n for n, c in info.coordinates.items() if c.dependent and info.root_coordinate(n) in experiment.free}
    assert coupled and set(start.speeds) == set(experiment.free) | coupled  # a locked coordinate does not move
    assert len(start.activations) == 50 and len(start.fiber_lengths_m) == 49 and start.equilibrate
    assert start.notes["equilibrated"] == "1 not in the states file: PECM1"
    assert start.controls is not None and start.controls.curves["DELT1"].use_steps


def test_activations_follow_the_controls_as_the_activation_dynamics_say(module2_4_mjcf):
    """MuJoCo's activation of a driven muscle equals the activation ODE integrated on the control curve
    itself: the controls reach the muscles at the right time and RK4 holds each at its step's middle."""
    import mujoco

    from upexdyn_mj.harness.inputs import Start
    from upexdyn_mj.harness.mujoco_engine import prepare, simulate
    from upexdyn_mj.runtime import millard2012
    from upexdyn_mj.runtime.muscles import _array, muscle_table

    spec = mujoco.MjSpec.from_file(str(module2_4_mjcf))
    values = {"shoulder_elv": math.radians(25), "elbow_flexion": math.radians(15)}
    experiment = prepare(spec, free=["elbow_flexion"], values=values, timestep_s=1e-3)
    controls = read_controls(EMG_ELBOW)
    start = Start(0.0, values, activation=0.0, controls=controls)
    run = simulate(experiment, duration_s=0.5, muscles="driven", start=start)
    table = muscle_table(experiment.model)
    i = experiment.model.actuator("BIClong").id
    p = _array(table.buffer, table.rows[i, 2])
    curve = controls.curves["BIClong"]
    # solve_ivp at tight tolerance on the exact curve; the controls are linear between 5 ms nodes
    exact = solve_ivp(
        lambda t, a: [millard2012.activation_derivative(p, float(curve.at(t)), a[0])],
        (0.0, run.time_s[-1]),
        [0.0],
        t_eval=run.time_s,
        rtol=1e-10,
        atol=1e-12,
        max_step=1e-3,
    )
    ours = run.muscle_states["BIClong/activation"]
    assert ours.max() > 0.05  # the muscle is driven
    # RK4 at 1 ms with the control held at each step's middle: second order where the rate switches between
    # activation and deactivation, 7e-6 here; holding it at the step's start instead (0.5 ms late) errs by
    # about u' * h / 2 = 0.4/s * 0.5 ms = 2e-4, which this tolerance refuses
    np.testing.assert_allclose(ours, exact.y[0], rtol=0, atol=1e-5)


# With the paths computed once per step, the restart's first step has no previous exact path to carry a
# secant from (its moment arms are held for the three stages between): 4e-7 rad and 1.2e-8 m of fibre at
# 0.4 s here.
@pytest.mark.parametrize(
    ("evaluation", "tolerance_rad", "fibre_tolerance_m"), [("stage", 1e-7, 1e-8), ("step", 1e-6, 1e-7)]
)
def test_a_forward_run_continues_from_its_own_states_file(
    module2_4_mjcf, tmp_path, evaluation, tolerance_rad, fibre_tolerance_m
):
    base = [
        "forward",
        "--model",
        str(module2_4_mjcf),
        "--controls",
        str(EMG_ELBOW),
        *ELBOW,
        "--path-evaluation",
        evaluation,
    ]
    assert main([*base, "--duration", "0.4", "--out", str(tmp_path / "whole")]) == 0
    assert main([*base, "--duration", "0.2", "--out", str(tmp_path / "first")]) == 0
    first = tmp_path / "first" / "forward_module2_4" / "states.sto"
    # the second half from the first half's last row: --start picks the row, the file gives the rest
    assert (
        main(
            [
                "forward",
                "--model",
                str(module2_4_mjcf),
                "--controls",
                str(EMG_ELBOW),
                "--free",
                "elbow_flexion",
                "--set",
                "shoulder_elv=25",
                "--states",
                str(first),
                "--start",
                "0.2",
                "--duration",
                "0.2",
                "--path-evaluation",
                evaluation,
                "--out",
                str(tmp_path / "second"),
            ]
        )
        == 0
    )
    whole = read_states(
        tmp_path / "whole" / "forward_module2_4" / "states.sto", at_s=0.4, coordinates=["elbow_flexion"]
    )
    second_dir = tmp_path / "second" / "forward_module2_4"
    second = read_states(second_dir / "states.sto", at_s=0.4, coordinates=["elbow_flexion"])
    # the same steps and controls; only the constraint solver's warm start differs at the restart
    assert second.values["elbow_flexion"] == pytest.approx(whole.values["elbow_flexion"], abs=tolerance_rad)
    assert second.activations == pytest.approx(whole.activations, abs=1e-9)
    assert second.fiber_lengths_m == pytest.approx(whole.fiber_lengths_m, abs=fibre_tolerance_m)
    metrics = json.loads((second_dir / "metrics.json").read_text())
    assert metrics["start_s"] == pytest.approx(0.2) and "states" in metrics["inputs"]


@pytest.mark.parametrize(
    ("change", "pattern"),
    [
        ("unknown", r"control 'NOPE' names no actuator of the model"),
        (
            "short",
            r"--duration 1: the run would end at 1 s, past the end of its controls .*controls.sto at 0.1 s; at most "
            r"0.12 s from the start at 0 s",
        ),
    ],
)
def test_bad_controls_are_refused_with_one_line(module2_4_mjcf, tmp_path, capsys, change, pattern):
    controls = tmp_path / "controls.sto"
    label = "NOPE" if change == "unknown" else "BIClong"
    controls.write_text(
        f"c\nversion=1\nnRows=2\nnColumns=2\nendheader\ntime\t{label}\n0\t0.1\n"
        f"{'1' if change == 'unknown' else '0.1'}\t0.2\n"
    )
    code = main(
        [
            "forward",
            "--model",
            str(module2_4_mjcf),
            "--controls",
            str(controls),
            *ELBOW,
            "--duration",
            "1",
            "--out",
            str(tmp_path / "out"),
        ]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "Traceback" not in err[0]
    assert str(controls) in err[0] and pytest.importorskip("re").search(pattern, err[0])
    assert not (tmp_path / "out").exists()


def test_opensim_cannot_run_an_mjcf(module2_4_mjcf, tmp_path, capsys):
    code = main(
        [
            "forward",
            "--model",
            str(module2_4_mjcf),
            "--controls",
            str(EMG_ELBOW),
            *ELBOW,
            "--engine",
            "opensim",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 2 and "--engine opensim runs the .osim file, not an MJCF" in capsys.readouterr().err


def test_a_states_file_naming_another_models_muscle_is_refused(module2_4_mjcf, tmp_path, capsys):
    states = tmp_path / "states.sto"
    states.write_text(
        "s\nversion=1\nnRows=1\nnColumns=3\ninDegrees=no\nendheader\ntime\telbow_flexion\t"
        "/forceset/NOPE/activation\n0\t0.3\t0.5\n"
    )
    code = main(
        [
            "forward",
            "--model",
            str(module2_4_mjcf),
            "--controls",
            str(EMG_ELBOW),
            "--states",
            str(states),
            "--free",
            "elbow_flexion",
            "--duration",
            "0.1",
            "--out",
            str(tmp_path / "out"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and f"{states}: states for 'NOPE', which is no muscle of the model" in err


def test_opensim_reads_the_states_file(osim, module2_4_mjcf, tmp_path):
    """states.sto of an .osim run has OpenSim 4's state paths; OpenSim's own Storage reads them."""
    from upexdyn_mj.harness.outcome import Outcome
    from upexdyn_mj.harness.results import write_outputs

    columns = {
        "/jointset/elbow/elbow_flexion/value": np.array([0.3, 0.31]),
        "/forceset/BIClong/activation": np.array([0.1, 0.2]),
    }
    outcome = Outcome(
        {"experiment": "x", "family": "f", "engine": "mujoco", "scores": {}, "opensim_without": [], "wall_s": 0.1},
        np.array([0.0, 0.1]),
        {"elbow_flexion": np.array([17.0, 18.0])},
        {"elbow_flexion": {}},
        states_columns=columns,
    )
    write_outputs(outcome, tmp_path)
    storage = osim.Storage(str(tmp_path / "states.sto"))
    labels = [storage.getColumnLabels().get(i) for i in range(storage.getColumnLabels().getSize())]
    assert labels == ["time", *columns] and not storage.isInDegrees()
    table = osim.TimeSeriesTable(str(tmp_path / "states.sto"))
    assert table.getDependentColumn("/forceset/BIClong/activation").to_numpy()[1] == pytest.approx(0.2)


def test_a_recorded_opensim_failure_is_said_instead_of_running_it(tmp_path, monkeypatch):
    """make references records where OpenSim 4.6 fails (the ms41 module 4 wrist: PL's fibre velocity
    does not converge at 1.5 s); a stock MuJoCo run then says so instead of running OpenSim again."""
    from upexdyn_mj.harness import reference_runs

    monkeypatch.setattr(reference_runs, "references_dir", lambda: tmp_path)
    assert reference_runs.recorded_failure("ms41", "module4_wrist") is None
    path = reference_runs.failure_path("ms41", "module4_wrist")
    path.parent.mkdir(parents=True)
    path.write_text("2026-12-15: PL Fiber velocity Newton method did not converge\n")
    note = reference_runs.recorded_failure("ms41", "module4_wrist")
    assert note == (
        f"no OpenSim 4.6 run, as recorded in {path}: 2026-12-15: PL Fiber velocity Newton method did not converge"
    )
