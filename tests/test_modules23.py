"""Modules 2 and 3 in MuJoCo against the committed OpenSim 4.6 runs and the published results (slow).

The "opensim" reference of a module 2 or 3 experiment is OpenSim 4.6 without EDCM, whose WrapTorus path
OpenSim 4.6 detours by about 85 mm at neutral deviation (the experiment's ``[opensim_reference]``), scored
against a MuJoCo run without EDCM too; the as-is run is scored as "opensim_as_is". Limits sit a little
above the figures measured at the issue-4 stop, so a regression in the muscles, the paths or the
integrator fails here.
"""

from __future__ import annotations

import pytest

from upexdyn_mj.harness.experiments import load_experiment, load_family
from upexdyn_mj.harness.run import Request, run
from upexdyn_mj.harness.scoring import score

# slow; and OpenSim (osim fixture) fits the muscle paths the first time a model runs
pytestmark = pytest.mark.slow


def _scores(experiment: str, family: str) -> dict:
    outcome = run(Request(experiment=load_experiment(experiment), family=load_family(family)))
    return next(iter(outcome.metrics["scores"].values()))


@pytest.mark.parametrize("family, experiment, limit", [
    ("ms41", "module2_shoulder", 0.25), ("ms41", "module3_shoulder", 0.1), ("ms41", "module3_elbow", 0.4),
    ("ms41", "module2_elbow", 0.5), ("ms41", "module2_wrist", 0.1), ("ms41", "module3_wrist", 0.1),
    ("schutte2014", "module2_shoulder", 0.25), ("schutte2014", "module3_shoulder", 0.01),
    ("schutte2014", "module2_elbow", 0.25), ("schutte2014", "module3_elbow", 0.1),
])
def test_follows_opensim_without_edcm(tutorial33_dir, release_dir, osim, family, experiment, limit):
    scores = _scores(experiment, family)
    assert scores["opensim"]["rmse_deg"] < limit
    assert abs(scores["opensim"]["final_mean_deg"] - scores["opensim"]["reference_final_mean_deg"]) < 0.5


@pytest.mark.parametrize("experiment", ["module2_elbow", "module3_elbow"])
def test_ms41_elbow_misses_the_published_result_by_edcms_detour_alone(release_dir, osim, experiment):
    """With OpenSim's own paths (the path engine, the default since issue 11) MuJoCo keeps EDCM's torus detour
    as OpenSim 4.6 has it: the run with every force follows OpenSim 4.6 as is and misses the published run by
    degrees, and the same run without EDCM follows the published run. Measured: 0.043 and 0.038 deg without
    EDCM against published, 0.0032 and 0.0039 deg against OpenSim as is; the limits leave 2-5x over them.
    (Written at issue 4 for the fitted tendons, which cannot follow the detour, this test asserted the
    opposite and failed since the engine became the default.)"""
    outcome = run(Request(experiment=load_experiment(experiment), family=load_family("ms41")))
    coordinate, scores = next(iter(outcome.metrics["scores"].items()))
    published_time_s, published_deg = outcome.references[coordinate]["published"]
    without_edcm = score(outcome.time_s, outcome.without_deg[coordinate], published_time_s, published_deg)
    assert without_edcm.rmse_deg < 0.1
    assert scores["opensim_as_is"]["rmse_deg"] < 0.02
    assert scores["published"]["rmse_deg"] > 5.0  # EDCM's detour, in OpenSim 4.6 and in MuJoCo alike


@pytest.mark.parametrize("experiment", ["module2_wrist", "module3_wrist"])
def test_schutte2014_wrist_is_within_1_2_degrees_of_opensim(tutorial33_dir, osim, experiment):
    """Short of the 0.5 deg RMSE goal (closing note of issue 4), with the final posture within it."""
    scores = _scores(experiment, "schutte2014")["opensim"]
    assert scores["rmse_deg"] < 1.2
    assert abs(scores["final_mean_deg"] - scores["reference_final_mean_deg"]) < 0.5
