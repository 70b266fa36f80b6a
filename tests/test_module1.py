"""Module 1 (gravity, no muscles): MuJoCo trajectories vs the published results and OpenSim 4.6."""

from __future__ import annotations

import pytest

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.experiments import load_experiment, load_family
from upexdyn_mj.harness.run import Request, run

RMSE_DEG = 0.05


def _scores(outcome, coordinate: str) -> dict:
    return outcome.metrics["scores"][coordinate]


@pytest.fixture(scope="module")
def ms41(release_dir):
    return load_family("ms41")


@pytest.fixture(scope="module")
def schutte2014(tutorial33_dir):
    return load_family("schutte2014")


@pytest.mark.requires_release
@pytest.mark.parametrize(
    "experiment,coordinate",
    [
        ("module1_wrist", "flexion"),
        ("module1_elbow", "elbow_flexion"),
        ("module1_shoulder", "shoulder_elv"),
    ],
)
def test_module1_ms41_matches_published_and_opensim_within_0_05_deg(osim, ms41, experiment, coordinate):
    outcome = run(Request(experiment=load_experiment(experiment), family=ms41))
    scores = _scores(outcome, coordinate)
    assert scores["published"] is not None, "ms41 publishes module 1 results"
    assert scores["published"]["rmse_deg"] <= RMSE_DEG
    assert scores["opensim"]["rmse_deg"] <= RMSE_DEG
    assert outcome.metrics["stock"] is True


@pytest.mark.requires_release
def test_module1_schutte2014_elbow_matches_opensim_within_0_05_deg(osim, schutte2014):
    outcome = run(Request(experiment=load_experiment("module1_elbow"), family=schutte2014))
    scores = _scores(outcome, "elbow_flexion")
    assert scores["published"] is None, "the 2014 tutorial publishes no module 1 results"
    assert scores["opensim"]["rmse_deg"] <= RMSE_DEG


@pytest.mark.requires_release
def test_module1_ms41_elbow_from_70_deg_matches_live_opensim_within_0_05_deg(osim, ms41):
    outcome = run(Request(experiment=load_experiment("module1_elbow"), family=ms41, set_values={"elbow_flexion": 70.0}))
    assert outcome.metrics["stock"] is False
    assert outcome.metrics["pose"]["elbow_flexion"] == 70.0
    assert outcome.trajectory_deg["elbow_flexion"][0] == pytest.approx(70.0, abs=1e-9)
    assert _scores(outcome, "elbow_flexion")["opensim"]["rmse_deg"] <= RMSE_DEG


@pytest.mark.requires_release  # about 1 s with the live OpenSim run: not "slow"
def test_module1_ms41_shoulder_from_60_deg_matches_live_opensim_within_0_05_deg(osim, ms41):
    outcome = run(
        Request(experiment=load_experiment("module1_shoulder"), family=ms41, set_values={"shoulder_elv": 60.0})
    )
    assert outcome.trajectory_deg["shoulder_elv"][0] == pytest.approx(60.0, abs=1e-9)
    assert _scores(outcome, "shoulder_elv")["opensim"]["rmse_deg"] <= RMSE_DEG


@pytest.mark.parametrize("experiment", ["module1_elbow", "module1_shoulder", "module1_wrist"])
def test_module1_demo_arm_matches_opensim_within_0_05_deg(experiment):
    demo = load_family("demo")
    ex = load_experiment(experiment).for_family(demo)
    outcome = run(Request(experiment=ex, family=demo))
    for coordinate in ex.free:
        scores = _scores(outcome, coordinate)
        assert scores["published"] is None
        assert scores["opensim"] is not None, "a committed or live OpenSim reference exists for the demo"
        assert scores["opensim"]["rmse_deg"] <= RMSE_DEG, coordinate


def test_set_values_for_a_dependent_or_unknown_coordinate_are_refused_naming_the_choices():
    demo = load_family("demo")
    ex = load_experiment("module1_elbow").for_family(demo)
    with pytest.raises(InputError, match="not an independent coordinate"):
        run(Request(experiment=ex, family=demo, set_values={"no_such_coordinate": 1.0}))
