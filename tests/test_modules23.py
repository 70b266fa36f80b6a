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


def _bound(measured_deg: float) -> float:
    """Twice a figure measured here, plus 0.002 deg for another machine's rounding (the [regression] rule)."""
    return 2.0 * measured_deg + 0.002


# (RMSE, |final posture - OpenSim's|) [deg] like for like against OpenSim 4.6, measured 2026-12-22
MEASURED_DEG = {
    ("ms41", "module2_shoulder"): (0.0128, 0.0104),
    ("ms41", "module3_shoulder"): (0.0148, 0.0225),
    ("ms41", "module3_elbow"): (0.0039, 0.00013),
    ("ms41", "module2_elbow"): (0.0018, 0.00006),
    ("ms41", "module2_wrist"): (0.0001, 0.00002),
    ("ms41", "module3_wrist"): (0.00003, 0.00002),
    ("schutte2014", "module2_shoulder"): (0.0158, 0.0123),
    ("schutte2014", "module3_shoulder"): (0.00065, 0.00045),
    ("schutte2014", "module2_elbow"): (0.1352, 0.0414),
    ("schutte2014", "module3_elbow"): (0.0087, 0.00033),
}


@pytest.mark.parametrize("family, experiment", list(MEASURED_DEG))
def test_follows_opensim_without_edcm(tutorial33_dir, release_dir, osim, family, experiment):
    scores = _scores(experiment, family)
    rmse_deg, final_deg = MEASURED_DEG[family, experiment]
    assert scores["opensim"]["rmse_deg"] < _bound(rmse_deg)
    assert abs(scores["opensim"]["final_mean_deg"] - scores["opensim"]["reference_final_mean_deg"]) < _bound(final_deg)


@pytest.mark.parametrize("experiment", ["module2_elbow", "module3_elbow"])
def test_ms41_elbow_misses_the_published_result_by_edcms_detour_alone(release_dir, osim, experiment):
    """With OpenSim's own paths (the path engine, the default since issue 11) MuJoCo keeps EDCM's torus detour
    as OpenSim 4.6 has it: the run with every force follows OpenSim 4.6 as is and misses the published run by
    degrees, and the same run without EDCM follows the published run. Measured: 0.043 and 0.038 deg without
    EDCM against published, 0.0032 and 0.0039 deg against OpenSim as is; the limits are twice the larger plus
    0.002 deg.
    (Written at issue 4 for the fitted tendons, which cannot follow the detour, this test asserted the
    opposite and failed since the engine became the default.)"""
    outcome = run(Request(experiment=load_experiment(experiment), family=load_family("ms41")))
    coordinate, scores = next(iter(outcome.metrics["scores"].items()))
    published_time_s, published_deg = outcome.references[coordinate]["published"]
    without_edcm = score(outcome.time_s, outcome.without_deg[coordinate], published_time_s, published_deg)
    assert without_edcm.rmse_deg < _bound(0.043)
    assert scores["opensim_as_is"]["rmse_deg"] < _bound(0.0039)
    assert scores["published"]["rmse_deg"] > 5.0  # EDCM's detour, in OpenSim 4.6 and in MuJoCo alike


@pytest.mark.parametrize(
    "experiment, rmse_deg, final_deg", [("module2_wrist", 0.0411, 0.0184), ("module3_wrist", 0.0485, 0.0211)]
)
def test_schutte2014_wrist_follows_opensim(tutorial33_dir, osim, experiment, rmse_deg, final_deg):
    """Like for like against OpenSim 4.6 (measured 2026-12-22; 1.2 deg when the fitted tendons ran it, issue 4)."""
    scores = _scores(experiment, "schutte2014")["opensim"]
    assert scores["rmse_deg"] < _bound(rmse_deg)
    assert abs(scores["final_mean_deg"] - scores["reference_final_mean_deg"]) < _bound(final_deg)
