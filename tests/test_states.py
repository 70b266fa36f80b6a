"""Initial states files: both column styles, degrees, and what is left to the experiment (groundwork, issue 10)."""

from __future__ import annotations

import math

import pytest
from conftest import MS41

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.states import describe_states, read_states

REACH_STATES = MS41 / "InputFiles" / "InputFiles_module7_CMCDrivenFowardSimulation" / "CMC_Reach8_states_abbrev.sto"
CMC = MS41 / "MOBL_ARMS_module6_7_CMC.osim"


def test_every_column_of_the_reach_states_is_a_state_variable_of_the_model(osim, ms41_dir):
    states = read_states(REACH_STATES)
    assert states.time_s == pytest.approx(0.62) and not states.ignored
    # the release's file gives 50 activations but 49 fibre lengths: PECM1's is left to equilibration
    assert len(states.activations) == 50 and set(states.activations) - set(states.fiber_lengths_m) == {"PECM1"}
    assert set(states.values) == set(states.speeds) and states.values["r_z"] == pytest.approx(0.17453293)
    model = osim.Model(str(CMC))
    model.initSystem()
    names = model.getStateVariableNames()
    variables = {names.get(i) for i in range(names.getSize())}
    coordinate_paths = {
        c.getName(): c.getAbsolutePathString()
        for c in (model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize()))
    }
    ours = {f"{coordinate_paths[c]}/value" for c in states.values}
    ours |= {f"{coordinate_paths[c]}/speed" for c in states.speeds}
    ours |= {f"/forceset/{m}/activation" for m in states.activations}
    ours |= {f"/forceset/{m}/fiber_length" for m in states.fiber_lengths_m}
    assert ours <= variables and len(ours) == 141  # every column, read as the variable OpenSim names it
    assert states.not_given(coordinate_paths, states.activations)["fiber_lengths"] == ["PECM1"]


def test_short_names_and_degrees(tmp_path):
    path = tmp_path / "states.sto"
    path.write_text(
        "states\nversion=1\nnRows=2\nnColumns=7\ninDegrees=yes\nendheader\n"
        "time\telbow_flexion\telbow_flexion_u\tflexion\tr_x\tBIC.activation\tBIC.fiber_length\n"
        "0\t90\t10\t0.5\t0.1\t0.2\t0.11\n1\t45\t0\t0.4\t0.1\t0.3\t0.12\n"
    )
    states = read_states(path, at_s=0.0, coordinates={"elbow_flexion", "flexion", "r_x"}, rotational={"elbow_flexion"})
    assert states.values["elbow_flexion"] == pytest.approx(math.pi / 2)
    assert states.speeds["elbow_flexion"] == pytest.approx(math.radians(10))
    assert states.values["flexion"] == 0.5 and states.values["r_x"] == 0.1  # coupled and translational: as written
    assert states.activations == {"BIC": 0.2} and states.fiber_lengths_m == {"BIC": 0.11}
    assert read_states(path, at_s=1.0, coordinates={"elbow_flexion"}).values["elbow_flexion"] == 45.0  # not rotational
    given = states.not_given({"elbow_flexion", "flexion", "r_x", "pro_sup"}, {"BIC", "TRI"})
    assert given == {
        "values": ["pro_sup"],
        "speeds": ["flexion", "pro_sup", "r_x"],
        "activations": ["TRI"],
        "fiber_lengths": ["TRI"],
    }
    assert (
        "left to the experiment or equilibration: 1 values, 3 speeds, 1 activations, 1 fiber_lengths"
        in describe_states(states, given)
    )


def test_a_time_that_is_no_row_or_a_missing_file_is_refused(tmp_path):
    path = tmp_path / "states.sto"
    path.write_text("states\nversion=1\nnRows=1\nnColumns=2\nendheader\ntime\t/forceset/BIC/activation\n0.5\t0.2\n")
    assert read_states(path).activations == {"BIC": 0.2}
    with pytest.raises(InputError, match=r"no row at 0.6 s \(rows 0.5-0.5 s\)"):
        read_states(path, at_s=0.6)
    with pytest.raises(InputError, match="no such states file"):
        read_states(tmp_path / "none.sto")
