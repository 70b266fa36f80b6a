"""Controls over time as an OpenSim 4.6 PrescribedController.

The release's setups drive their muscles with a ControlSetController, which the
``opensim`` package does not wrap. A PrescribedController with one function per
actuator gives the same control at every time, built from the curve's nodes:

- linear and extrapolated: a ``PiecewiseLinearFunction`` on the nodes (it
  continues its first and last segments, as ``ControlLinear`` does);
- linear and held: the same with a node 10^3 s beyond each end at the end value;
- steps (``use_steps``): ``ControlLinear`` gives on ``(t[i-1], t[i]]`` the value
  of node ``i``; a ``PiecewiseConstantFunction`` gives on ``[x[k], x[k+1]]`` the
  value ``y[k]``, so its nodes are shifted by one, with a node just before the
  first to hold the first value (checked in ``tests/test_controls.py``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np

__all__ = ["ControlNodes", "control_function", "add_prescribed_controller"]

_HOLD_S = 1e3  # beyond any simulation: a node that far at the end value holds it
_BEFORE_S = 1e-9  # the node before the first of a step curve


class ControlNodes(Protocol):
    """What a control curve gives (``upexdyn_mj.harness.controls.ControlCurve`` is one)."""

    time_s: np.ndarray
    value: np.ndarray
    use_steps: bool
    extrapolate: bool


def control_function(osim: Any, curve: ControlNodes) -> Any:
    """The OpenSim function of time equal to ``curve`` at every time."""
    x, y = np.asarray(curve.time_s, dtype=float), np.asarray(curve.value, dtype=float)
    if len(x) == 1:
        return osim.Constant(float(y[0]))
    if curve.use_steps:
        x = np.concatenate([[x[0] - _BEFORE_S], x])
        y = np.concatenate([y, y[-1:]])
        function = osim.PiecewiseConstantFunction()
    else:
        if not curve.extrapolate:
            x = np.concatenate([[x[0] - _HOLD_S], x, [x[-1] + _HOLD_S]])
            y = np.concatenate([y[:1], y, y[-1:]])
        function = osim.PiecewiseLinearFunction()
    for t, v in zip(x, y, strict=True):
        function.addPoint(float(t), float(v))
    return function


def add_prescribed_controller(osim: Any, model: Any, controls: Mapping[str, ControlNodes]) -> None:
    """A PrescribedController giving each named actuator its control (before ``initSystem``)."""
    controller = osim.PrescribedController()
    controller.setName("upexdyn_controls")
    actuators = model.getActuators()
    for name, curve in controls.items():
        controller.addActuator(actuators.get(name))
        controller.prescribeControlForActuator(name, control_function(osim, curve))
    model.addController(controller)
