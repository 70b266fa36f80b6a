"""Controls files read as OpenSim 4.6's ControlSetController applies them, checked against OpenSim itself."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import MS41

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.controls import ControlCurve, read_controls

EMG = MS41 / "InputFiles" / "InputFiles_module4_OSimEMGDrivenSimulation"
CMC_CONTROLS = MS41 / "CompareResults" / "Module_6_results" / "CMC_results_controls.xml"
NODES = ((1.0, 1.0), (2.0, 3.0), (3.0, 2.0))
TIMES = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 5.0)  # before, on, between and after the nodes


def _opensim_values(control, times) -> np.ndarray:
    return np.array([control.getControlValue(float(t)) for t in times])


@pytest.mark.parametrize("use_steps", [False, True])
@pytest.mark.parametrize("extrapolate", [False, True])
def test_a_curve_equals_opensims_control_linear(osim, use_steps, extrapolate):
    control = osim.ControlLinear()
    control.setUseSteps(use_steps)
    control.setExtrapolate(extrapolate)
    for t, v in NODES:
        control.setControlValue(t, v)
    ours = ControlCurve("c", np.array([t for t, _ in NODES]), np.array([v for _, v in NODES]), use_steps, extrapolate)
    np.testing.assert_allclose(ours.at(np.array(TIMES)), _opensim_values(control, TIMES), rtol=0, atol=1e-15)


def _times(controls, n: int = 400, margin_s: float = 0.2) -> np.ndarray:
    first, last = controls.span_s
    rng = np.random.default_rng(0)
    nodes = next(iter(controls.curves.values())).time_s
    # random times, the node times themselves, and times beyond both ends
    return np.concatenate([rng.uniform(first - margin_s, last + margin_s, n), nodes[::7]])


@pytest.mark.parametrize("joint", ["shoulder", "elbow", "wrist"])
def test_emg_controls_equal_opensims_control_set_from_the_storage(osim, ms41_dir, joint):
    path = EMG / f"controls_EMG_{joint}.sto"
    controls = read_controls(path)
    # the span the header's nRows gives: 1303 rows (to 6.505 s) or, for the wrist, 1307 (to 6.52 s)
    assert len(controls.curves) == 50 and controls.span_s == pytest.approx((0.0, 6.51), abs=0.011)
    reference = osim.ControlSet(osim.Storage(str(path)))
    times = _times(controls)
    for i in range(reference.getSize()):
        control = reference.get(i)
        ours = controls.curves[control.getName()]
        np.testing.assert_allclose(
            ours.at(times), _opensim_values(control, times), rtol=0, atol=1e-12, err_msg=control.getName()
        )


def test_cmc_step_controls_equal_opensims_control_set(osim, ms41_dir):
    controls = read_controls(CMC_CONTROLS)
    curve = controls.curves["DELT1"]  # the XML names it DELT1.excitation, as the controller looks it up
    assert curve.use_steps and curve.extrapolate and curve.default_min == pytest.approx(0.02)
    reference = osim.ControlSet(str(CMC_CONTROLS))
    times = _times(controls)
    for i in range(reference.getSize()):
        control = reference.get(i)
        ours = controls.curves[control.getName().removesuffix(".excitation")]
        np.testing.assert_allclose(
            ours.at(times), _opensim_values(control, times), rtol=0, atol=1e-12, err_msg=control.getName()
        )


def test_controls_at_fills_actuators_without_a_control_with_zero(ms41_dir):
    controls = read_controls(EMG / "controls_EMG_elbow.sto")
    values = controls.at([0.0, 3.0], ["TRIlat", "NOT_CONTROLLED"])
    assert values.shape == (2, 2) and values[0, 0] == pytest.approx(0.019913181) and not values[:, 1].any()


def test_a_control_naming_no_actuator_or_a_short_span_is_refused(ms41_dir):
    controls = read_controls(EMG / "controls_EMG_elbow.sto")
    muscles = list(controls.curves)
    controls.check(muscles, 0.0, 6.52)  # module 4's run: 15 ms past the last row, extrapolated as OpenSim does
    with pytest.raises(InputError, match=r"control 'BRA' names no actuator of the model"):
        controls.check([m for m in muscles if m != "BRA"], 0.0, 6.5)
    with pytest.raises(InputError, match=r"the controls span 0-6.505\d* s, shorter than the run \(0-7 s\)"):
        controls.check(muscles, 0.0, 7.0)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "controls\nversion=1\nnRows=3\nnColumns=2\nendheader\ntime\tA\n0\t0\n0.2\t1\n0.1\t0\n",
            r"time column: time is not increasing at node 2 \(0.2 s then 0.1 s\)",
        ),
        ("controls\nversion=1\nnRows=1\nnColumns=2\nendheader\ntime\tA\n0\tx\n", r":7: non-numeric value"),
        (
            "<OpenSimDocument><ControlSet><objects><ControlLinear name='A'><x_nodes><ControlLinearNode><t>0</t>"
            "</ControlLinearNode></x_nodes></ControlLinear></objects></ControlSet></OpenSimDocument>",
            r"ControlLinear(\[@name='A'\])?/x_nodes: a ControlLinearNode lacks <t> or <value>",
        ),
        (
            "<OpenSimDocument><ControlSet><objects><ControlLinear name='A'><x_nodes><ControlLinearNode><t>0</t>"
            "<value>1</value></ControlLinearNode></x_nodes><max_nodes><ControlLinearNode><t>1</t><value>x</value>"
            "</ControlLinearNode></max_nodes></ControlLinear></objects></ControlSet></OpenSimDocument>",
            r"ControlLinear(\[@name='A'\])?/max_nodes/ControlLinearNode/value: not a number: 'x'",
        ),
        (
            "<OpenSimDocument><ControlSet><objects><ControlSpline name='A'/></objects></ControlSet></OpenSimDocument>",
            r"<ControlSpline> is not supported",
        ),
        ("<OpenSimDocument><ControlSet><objects>", r"not well-formed XML"),
    ],
)
def test_bad_controls_files_name_the_file_and_what_is_wrong(tmp_path, text, message):
    path = tmp_path / ("controls.xml" if text.startswith("<") else "controls.sto")
    path.write_text(text)
    with pytest.raises(InputError, match=message) as raised:
        read_controls(path)
    assert str(path) in str(raised.value)


@pytest.mark.parametrize("use_steps", [False, True])
@pytest.mark.parametrize("extrapolate", [False, True])
def test_the_prescribed_function_equals_opensims_control_linear(osim, use_steps, extrapolate):
    # the OpenSim runs drive muscles with a PrescribedController (the package wraps no ControlSetController)
    from upexdyn_mj.opensim_engine.controls import control_function

    control = osim.ControlLinear()
    control.setUseSteps(use_steps)
    control.setExtrapolate(extrapolate)
    for t, v in NODES:
        control.setControlValue(t, v)
    curve = ControlCurve("c", np.array([t for t, _ in NODES]), np.array([v for _, v in NODES]), use_steps, extrapolate)
    function = control_function(osim, curve)
    # off the nodes: at a node itself a step curve may take either neighbour's value in a binary search
    times = np.array([t + 1e-6 for t in TIMES] + [t - 1e-6 for t in TIMES])
    values = np.array([function.calcValue(osim.Vector(1, float(t))) for t in times])
    np.testing.assert_allclose(values, _opensim_values(control, times), rtol=0, atol=1e-12)


def test_bound_nodes_are_read_where_present_and_labels_may_be_paths(tmp_path):
    path = tmp_path / "controls.xml"
    path.write_text(
        "<OpenSimDocument><ControlSet><objects><ControlLinear name='/forceset/A.excitation'><x_nodes>"
        "<ControlLinearNode><t>0</t><value>0.5</value></ControlLinearNode></x_nodes><min_nodes>"
        "<ControlLinearNode><t>0</t><value>0.1</value></ControlLinearNode><ControlLinearNode><t>1</t>"
        "<value>0.2</value></ControlLinearNode></min_nodes><max_nodes/></ControlLinear></objects></ControlSet>"
        "</OpenSimDocument>"
    )
    curve = read_controls(path).curves["A"]  # the path and the .excitation suffix both name actuator A
    assert set(curve.bound_nodes) == {"min"}
    np.testing.assert_array_equal(curve.bound_nodes["min"][1], [0.1, 0.2])
