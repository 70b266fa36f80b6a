"""Modules 2 and 3 in MuJoCo against the committed OpenSim 4.6 runs and the published results (slow).

Measured at the issue-3 stop (groundwork for issue 4): the ms41 shoulder follows OpenSim 4.6 within 0.2 deg
RMSE; the elbow follows the published result within 0.5 deg, while OpenSim 4.6 differs from both by 6-11 deg
because of EDCM's torus detour (README, "Muscles").
"""

from __future__ import annotations

import pytest

from upexdyn_mj.experiment import load_experiment, load_family
from upexdyn_mj.runner import Request, run

pytestmark = pytest.mark.slow


def _scores(experiment: str, family: str) -> dict:
    outcome = run(Request(experiment=load_experiment(experiment), family=load_family(family)))
    return next(iter(outcome.metrics["scores"].values()))


@pytest.mark.parametrize("experiment, limit", [("module2_shoulder", 0.25), ("module3_shoulder", 0.1)])
def test_ms41_shoulder_follows_opensim(release_dir, experiment, limit):
    scores = _scores(experiment, "ms41")
    assert scores["opensim"]["rmse_deg"] < limit
    assert scores["published"]["rmse_deg"] < limit


@pytest.mark.parametrize("experiment, limit", [("module2_elbow", 0.6), ("module3_elbow", 0.4)])
def test_ms41_elbow_follows_the_published_result(release_dir, experiment, limit):
    scores = _scores(experiment, "ms41")
    assert scores["published"]["rmse_deg"] < limit
