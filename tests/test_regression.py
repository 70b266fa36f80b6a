"""CI's cross-platform regression checks: every stock experiment of every family in MuJoCo against its
committed OpenSim 4.6 run, within the tolerance its experiment file gives (``[regression]``)."""

from __future__ import annotations

import numpy as np
import pytest

from converters.mjcf import schema
from upexdyn_mj.checks.regression import regressions
from upexdyn_mj.harness.experiments import load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.reference_runs import recorded_failure, reference_path
from upexdyn_mj.harness.run import Request, run

FAMILIES = ("ms41", "schutte2014")


@pytest.mark.parametrize("name", stock_experiments())
@pytest.mark.parametrize("family", FAMILIES)
def test_mujoco_stays_within_its_tolerance_of_opensim(family, name, release_dir, tutorial33_dir):
    if (failure := recorded_failure(family, name)) is not None:
        pytest.skip(failure)
    if not reference_path(family, name).exists():
        pytest.skip(f"no committed OpenSim 4.6 run of {name} [{family}]")
    experiment = load_experiment(name)
    metrics = run(Request(experiment=experiment, family=load_family(family))).metrics
    found = regressions(metrics, experiment, family)
    assert not found, "\n".join(found)


def _stiffer(factor: float, restraint: str):
    """A writer_spec that scales one CoordinateLimitForce's two stiffnesses by ``factor``."""
    from upexdyn_mj.harness.models import writer_spec

    def edited(model):
        spec = writer_spec(model)
        for numeric in spec.numerics:
            if numeric.name == schema.name_of(schema.RESTRAINT, restraint):
                data = np.array(numeric.data, dtype=float)
                for field in ("upper_stiffness", "lower_stiffness"):
                    data[schema.RESTRAINT_FIELDS.index(field)] *= factor
                numeric.data = data
                return spec
        raise AssertionError(f"no restraint {restraint!r}")

    return edited


def test_a_restraint_10_percent_stiffer_fails_the_check_naming_experiment_coordinate_and_figure(
    monkeypatch, release_dir
):
    """Module 1's elbow falls onto its flexion restraint; 10% more stiffness moves the run beyond the
    tolerance its file gives, and the check says where and by how much."""
    from upexdyn_mj.harness import run as run_module

    experiment = load_experiment("module1_elbow")
    restraint = _elbow_restraint()
    monkeypatch.setattr(run_module, "writer_spec", _stiffer(1.1, restraint))
    metrics = run(Request(experiment=experiment, family=load_family("ms41"))).metrics
    found = regressions(metrics, experiment, "ms41")
    assert len(found) == 1
    assert found[0].startswith("module1_elbow [ms41] elbow_flexion: RMSE ") and "exceeds its tolerance" in found[0]


def _elbow_restraint() -> str:
    from converters.osim import read_osim
    from upexdyn_mj.harness.models import writer_spec

    family = load_family("ms41")
    spec = writer_spec(read_osim(family.model_path(load_experiment("module1_elbow").model)))
    acts_on = schema.texts(spec, schema.RESTRAINT)
    names = [name for name, coordinate in acts_on.items() if coordinate == "elbow_flexion"]
    assert names, "the elbow has a CoordinateLimitForce"
    return names[0]


def test_an_experiment_without_a_tolerance_for_a_family_is_a_regression_too():
    experiment = load_experiment("module1_elbow")
    found = regressions({"scores": {}}, experiment, "millard41")
    assert found == [f"module1_elbow [millard41]: {experiment.source} gives no [regression] rmse_deg.millard41"]
