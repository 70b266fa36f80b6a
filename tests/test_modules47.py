"""Modules 4 and 7: the committed OpenSim 4.6 runs against the published ones, and MuJoCo against them (slow).

Why OpenSim 4.6 misses the published module 4 (issue 10, item 5): EDCM's torus detour. Without EDCM,
OpenSim 4.6 reproduces the published EMG-driven elbow and shoulder of the release (the ms33 module 2/4
file, whose published results ms41 shares); these tests read the committed runs, no OpenSim needed.
"""

from __future__ import annotations

import numpy as np
import pytest

from upexdyn_mj.harness.experiments import load_experiment, load_family
from upexdyn_mj.harness.reference_runs import reference_path, stored_run
from upexdyn_mj.harness.run import Request, run
from upexdyn_mj.harness.scoring import score
from upexdyn_mj.harness.storage import read_storage


@pytest.mark.parametrize(
    ("experiment", "limit_deg"),
    [
        # measured: elbow 0.062 deg RMSE (max 0.17), shoulder 0.0013 (max 0.0035); the published runs are
        # sampled sparsely and the reference at its own steps, so the limits leave twice that
        ("module4_elbow", 0.15),
        ("module4_shoulder", 0.005),
    ],
)
def test_opensim_without_edcm_reproduces_the_published_module4(release_dir, experiment, limit_deg):
    family = load_family("ms41")
    spec = load_experiment(experiment)
    published = read_storage(family.published_path(spec.published))
    time_s, ours = stored_run(reference_path("ms41", experiment), spec.free)
    for coordinate in spec.free:
        figures = score(time_s, ours[coordinate], published.time_s, np.asarray(published.coordinate(coordinate)))
        assert figures.rmse_deg < limit_deg, coordinate


def _scores(experiment: str, family: str, paths: str) -> dict:
    outcome = run(Request(experiment=load_experiment(experiment), family=load_family(family), paths=paths))
    return outcome.metrics["scores"]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("family", "experiment", "paths", "rmse_deg", "max_deg"),
    [
        # the path engine: OpenSim's own paths; measured 0.018/0.045 (elbow) and 0.005/0.011 (shoulder)
        ("ms41", "module4_elbow", "opensim", 0.05, 0.1),
        ("ms41", "module4_shoulder", "opensim", 0.02, 0.05),
    ],
)
def test_module4_follows_opensim_like_for_like(
    release_dir, tutorial33_dir, osim, family, experiment, paths, rmse_deg, max_deg
):
    for coordinate, entry in _scores(experiment, family, paths).items():
        assert entry["opensim"]["rmse_deg"] < rmse_deg, coordinate
        assert entry["opensim"]["max_abs_deg"] < max_deg, coordinate
