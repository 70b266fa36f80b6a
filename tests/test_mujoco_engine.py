"""The harness's MuJoCo engine: like-for-like models and simulations in threads, equal to the plain way."""

from __future__ import annotations

import numpy as np
import pytest

from converters.mjcf import write_mjcf
from converters.osim import read_osim
from upexdyn_mj.harness.mujoco_engine import prepare, simulate, simulate_all, without_actuators

POSE = {"elbow_flexion": np.deg2rad(40.0)}


@pytest.fixture(scope="module")
def spec(tutorial33_dir):
    return write_mjcf(read_osim(tutorial33_dir / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim")).spec


def test_without_actuators_equals_preparing_the_spec_without_them(spec):
    """Locking once and dropping EDCM after gives the model that dropping it first gave, bit for bit."""
    edited = spec.copy()
    edited.delete(edited.actuator("EDCM"))
    before = prepare(edited, free=["elbow_flexion"], values=POSE, timestep_s=1e-3)
    after = without_actuators(prepare(spec, free=["elbow_flexion"], values=POSE, timestep_s=1e-3), ["EDCM"])
    assert "EDCM" not in {after.model.actuator(i).name for i in range(after.model.nu)}
    assert after.idle_muscles == before.idle_muscles
    runs = [simulate(ex, duration_s=0.2, muscles="passive", activation=0.0) for ex in (before, after)]
    np.testing.assert_array_equal(runs[0].coordinates["elbow_flexion"], runs[1].coordinates["elbow_flexion"])


def test_simulations_in_threads_equal_one_after_the_other(spec):
    ex = prepare(spec, free=["elbow_flexion"], values=POSE, timestep_s=1e-3)
    runs = [ex, without_actuators(ex, ["BIClong"])]  # a muscle that pulls here: the two runs differ
    serial = [simulate(r, duration_s=0.3, muscles="passive", activation=0.0) for r in runs]
    imported = []
    threaded = simulate_all(runs, 0.3, "passive", 0.0, after_start=lambda: imported.append(True))
    assert imported == [True]
    for one, other in zip(serial, threaded, strict=True):
        np.testing.assert_array_equal(one.coordinates["elbow_flexion"], other.coordinates["elbow_flexion"])
    assert np.abs(serial[0].coordinates["elbow_flexion"] - serial[1].coordinates["elbow_flexion"]).max() > 1e-4


def test_leaving_out_an_unknown_actuator_is_an_input_error(spec):
    from upexdyn_mj.errors import InputError

    ex = prepare(spec, free=["elbow_flexion"], values=POSE)
    with pytest.raises(InputError, match="'NOPE', which is no actuator"):
        without_actuators(ex, ["NOPE"])


def test_a_run_rolled_out_in_chunks_is_the_one_rollout_to_the_bit(spec, monkeypatch):
    """Chunks (so a reset run is given up early) carry state and constraint warm start over exactly."""
    from upexdyn_mj.harness import chunks

    ex = prepare(spec, free=["elbow_flexion"], values=POSE, timestep_s=1e-3)
    monkeypatch.setattr(chunks, "CHUNK_S", 0.04)  # 10 chunks of 40 steps, the last one short
    chunked = simulate(ex, duration_s=0.37, muscles="passive", activation=0.0)
    monkeypatch.setattr(chunks, "CHUNK_S", 10.0)
    whole = simulate(ex, duration_s=0.37, muscles="passive", activation=0.0)
    assert len(whole.time_s) == 371
    np.testing.assert_array_equal(chunked.time_s, whole.time_s)
    np.testing.assert_array_equal(chunked.coordinates["elbow_flexion"], whole.coordinates["elbow_flexion"])
    np.testing.assert_array_equal(
        chunked.muscle_states["BIClong/fiber_length"], whole.muscle_states["BIClong/fiber_length"]
    )
