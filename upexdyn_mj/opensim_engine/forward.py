"""Forward simulations in OpenSim 4.6, as the release's ForwardTool runs them.

Units, coordinates and poses: :mod:`upexdyn_mj.opensim_engine.model`.

OpenSim 4.6 facts this module relies on (checked on the MoBL-ARMS files):

* A lock is a Simbody ``PrescribedMotion`` constraint ``q = c`` (hence also
  ``u = 0``).  ``Coordinate.setLocked(state, True)`` copies ``c`` from the
  value in that state at call time into a function owned by the System (shared
  by all states), and ``setValue`` on a locked coordinate is refused with a
  one-time warning, so a pose set after locking silently does nothing.  Locks
  are therefore set through the properties (``setDefaultValue`` +
  ``setDefaultLocked`` before ``initSystem()``, whose state initialisation
  sets ``q`` to the default, then locks it).
* ``initSystem()`` assembles a constrained model, moving unlocked coordinates,
  the free one included (by ~1e-10 rad); the exact pose is re-applied after.
* Chunked integration (``manager.integrate(t)`` per report time) changes the
  result: each call stops the integrator exactly at ``t``, so the steps differ
  from the release's one-shot ForwardTool run.  Module 1 chunked at 10 ms was
  0.003-0.011 deg RMSE (elbow max 0.05 deg) off CompareResults; one
  ``integrate(duration_s)`` reproduces the published step times and matches to
  1e-5..2e-4 deg.  ``run_forward`` therefore integrates once and adds the
  uniform grid by cubic Hermite interpolation between steps with the speeds as
  derivatives (valid where ``qdot == u``: CustomJoint, PinJoint, SliderJoint;
  other joints get linear interpolation), flagged in ``OpenSimRun.interpolated``.
  Against an accuracy-1e-10 run, grid points and steps err alike (<= 0.004 deg).
* ``getMotionType()`` is derived from the joint's transform axes (the 3.x
  ``<motion_type>`` element is ignored): ``flexion`` and ``deviation`` drive
  spline axes and are ``Coupled`` in the 4.1 *and* 2014 Schutte files.  Coupled
  values are written in radians even in ``inDegrees=yes`` files, and
  ``CoordinateLimitForce`` converts limits, stiffness, transition and damping
  from degrees only for ``Rotational`` coordinates.  The 4.1 files store the
  wrist limit forces in radians; the 2014 files store degrees, which 4.6 reads
  as radians: their wrist has no ligament limit (60 "rad") and 1/57 of the
  intended damping.
* ``clamped`` ranges are not enforced during forward integration (the module 1
  wrist without ``flexion_ligaments`` passes its 70 deg range).
* ``Body.getInertia()`` is the ``inertia`` property: about the mass centre, in
  body axes (checked with the kinetic energy of a pin-jointed body).
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from upexdyn_mj.opensim_engine.controls import ControlNodes, add_prescribed_controller
from upexdyn_mj.opensim_engine.model import (
    apply_pose,
    check_independent,
    coordinate_names,
    enforced_couplers,
    full_pose,
    load_model,
)

__all__ = ["OpenSimRun", "run_forward"]

_MAX_STEP_S = 1.0  # ForwardTool setup of the release (module 1-3 setups)
_MIN_STEP_S = 1e-8
_STEP_LIMIT = 20000
_HERMITE_JOINTS = frozenset({"CustomJoint", "PinJoint", "SliderJoint"})


@dataclass(frozen=True)
class OpenSimRun:
    """Result of :func:`run_forward`.

    Attributes:
        time_s: (n,) s: every integrator step recorded, merged with the grid.
        coordinates: name -> (n,) value, rad or m, for every coordinate of the
            model (free, locked and dependent).
        wall_s: wall-clock time of the integration alone, s.
        opensim_version: ``opensim.GetVersion()``.
        speeds: name -> (n,) speed, rad/s or m/s.
        interpolated: (n,) bool, True at grid points that are not steps.
        muscle_states: muscle activations and fibre lengths (linear between steps).
    """

    time_s: np.ndarray
    coordinates: dict[str, np.ndarray]
    wall_s: float
    opensim_version: str
    speeds: dict[str, np.ndarray] = field(default_factory=dict)
    interpolated: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    muscle_states: dict[str, np.ndarray] = field(default_factory=dict)
    """``<muscle>/activation`` and ``<muscle>/fiber_length`` [m] -> (n,)"""


def _configure(model: Any, couplers: Mapping[str, Any], values: Mapping[str, float], free: Sequence[str]) -> None:
    """Set default values, zero speeds and locks before ``initSystem``."""
    cs = model.getCoordinateSet()
    for name, value in values.items():
        cs.get(name).setDefaultValue(value)
        cs.get(name).setDefaultSpeedValue(0.0)
        cs.get(name).setDefaultLocked(name not in couplers and name not in free)


def _disable_forces(model: Any, names: Sequence[str]) -> None:
    """Switch off the named forces (``appliesForce`` false) before initSystem."""
    fs = model.getForceSet()
    available = [fs.get(i).getName() for i in range(fs.getSize())]
    if missing := [n for n in names if n not in available]:
        raise ValueError(f"forces {missing} not in the model; available: {available}")
    for name in names:
        fs.get(name).set_appliesForce(False)


MUSCLE_MODES = ("none", "passive", "driven")


def _prepare_muscles(osim: Any, model: Any, muscles: str, controls: Mapping[str, ControlNodes] | None) -> None:
    """``none``: leave the model; ``passive``: disable every controller, so all
    actuator controls (muscle excitations) are OpenSim's default, 0; ``driven``:
    the model's controllers replaced by one giving ``controls``."""
    if muscles not in MUSCLE_MODES:
        raise ValueError(f"muscles must be one of {MUSCLE_MODES}, got {muscles!r}")
    if (muscles == "driven") != (controls is not None):
        raise ValueError("controls are given with muscles='driven', and only then")
    cset = model.getControllerSet()
    for i in range(cset.getSize() if muscles != "none" else 0):
        cset.get(i).set_enabled(False)
    if controls is not None:
        add_prescribed_controller(osim, model, controls)


def _start_muscles(
    model: Any,
    state: Any,
    initial_activation: float | None,
    activations: Mapping[str, float],
    fiber_lengths_m: Mapping[str, float],
    equilibrate: bool,
) -> None:
    """Activations (every muscle's, then those named), fibres at equilibrium, then the fibre lengths named.

    States are set by path (``/forceset/<muscle>/activation``), which every muscle class
    has; ``Muscle::setActivation`` clamps to a Millard muscle's minimum activation, the
    state value is what a states file gives and is set as it is.
    """
    muscle_set = model.getMuscles()
    paths = {
        muscle_set.get(i).getName(): muscle_set.get(i).getAbsolutePathString() for i in range(muscle_set.getSize())
    }
    if missing := sorted((set(activations) | set(fiber_lengths_m)) - set(paths)):
        raise ValueError(f"initial states for {missing}, which are no muscles of the model")
    if initial_activation is not None:
        # Muscle::setActivation (Millard clamps to its minimum; Schutte has no default_activation property)
        for i in range(muscle_set.getSize()):
            muscle_set.get(i).setActivation(state, float(initial_activation))
    for name, value in activations.items():
        model.setStateVariableValue(state, f"{paths[name]}/activation", float(value))
    if equilibrate:
        model.equilibrateMuscles(state)
    for name, value in fiber_lengths_m.items():
        model.setStateVariableValue(state, f"{paths[name]}/fiber_length", float(value))


def _make_manager(osim: Any, model: Any, accuracy: float) -> Any:
    """A Manager with the release's ForwardTool integrator settings."""
    manager = osim.Manager(model)
    manager.setIntegratorMethod(osim.Manager.IntegratorMethod_RungeKuttaMerson)
    manager.setIntegratorAccuracy(accuracy)
    manager.setIntegratorMaximumStepSize(_MAX_STEP_S)
    manager.setIntegratorMinimumStepSize(_MIN_STEP_S)
    manager.setIntegratorInternalStepLimit(_STEP_LIMIT)
    return manager


def _states_arrays(model: Any, table: Any) -> tuple[np.ndarray, dict, dict, dict]:
    """Times (s), coordinate values and speeds, and muscle states (``<muscle>/activation``,
    ``<muscle>/fiber_length``) from a Manager states table, with repeated time stamps
    removed (the last sample wins)."""
    t = np.asarray(table.getIndependentColumn(), dtype=float)
    keep = np.append(np.diff(t) > 0, True)
    cs = model.getCoordinateSet()
    paths = {cs.get(i).getName(): cs.get(i).getAbsolutePathString() for i in range(cs.getSize())}
    q = {n: table.getDependentColumn(p + "/value").to_numpy()[keep] for n, p in paths.items()}
    u = {n: table.getDependentColumn(p + "/speed").to_numpy()[keep] for n, p in paths.items()}
    labels = set(table.getColumnLabels())
    muscle_set = model.getMuscles()
    muscle_states = {}
    for i in range(muscle_set.getSize()):
        muscle = muscle_set.get(i)
        for state in ("activation", "fiber_length"):
            if (label := f"{muscle.getAbsolutePathString()}/{state}") in labels:
                muscle_states[f"{muscle.getName()}/{state}"] = table.getDependentColumn(label).to_numpy()[keep]
    return t[keep], q, u, muscle_states


def _hermite(t: np.ndarray, y: np.ndarray, dy: np.ndarray, tq: np.ndarray) -> np.ndarray:
    """Cubic Hermite interpolation of samples (t, y, dy/dt) at times ``tq``."""
    k = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, t.size - 2)
    h = t[k + 1] - t[k]
    s = (tq - t[k]) / h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * y[k] + h10 * h * dy[k] + h01 * y[k + 1] + h11 * h * dy[k + 1]


def _with_grid(
    t: np.ndarray, q: dict, u: dict, dt: float, hermite: Mapping[str, bool], linear: dict
) -> tuple[np.ndarray, dict, dict, dict, np.ndarray]:
    """Merge the uniform grid t[0] + k*dt (<= t[-1]) into the step samples;
    grid points within 1e-9 s of a step are not added (the step is kept); ``linear`` values are
    interpolated linearly."""
    grid = t[0] + np.arange(int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1) * dt
    idx = np.searchsorted(t, grid)
    gap = np.minimum(np.abs(grid - t[np.clip(idx - 1, 0, t.size - 1)]), np.abs(grid - t[np.clip(idx, 0, t.size - 1)]))
    new = grid[gap > 1e-9] if t.size > 1 else grid[:0]
    order = np.argsort(np.concatenate([t, new]), kind="stable")
    mask = np.concatenate([np.zeros(t.size, bool), np.ones(new.size, bool)])[order]
    out_q, out_u = {}, {}
    for name, values in q.items():
        speed = u[name]
        qn = _hermite(t, values, speed, new) if hermite[name] else np.interp(new, t, values)
        out_q[name] = np.concatenate([values, qn])[order]
        out_u[name] = np.concatenate([speed, np.interp(new, t, speed)])[order]
    out_linear = {name: np.concatenate([v, np.interp(new, t, v)])[order] for name, v in linear.items()}
    return np.concatenate([t, new])[order], out_q, out_u, out_linear, mask


def _set_speeds(model, state, speeds: Mapping[str, float]) -> None:  # type: ignore[no-untyped-def]
    """Initial speeds of the unlocked coordinates among ``speeds`` [rad/s or m/s]."""
    cs = model.getCoordinateSet()
    for name, speed in speeds.items():
        if not cs.get(name).getLocked(state):
            cs.get(name).setSpeedValue(state, float(speed))


def _reported(model, manager, report_dt_s: float):  # type: ignore[no-untyped-def]
    """(t, q, u, muscle states, interpolated) of every integrator step plus the report grid."""
    cs = model.getCoordinateSet()
    t, q, u, muscle_states = _states_arrays(model, manager.getStatesTable())
    hermite = {
        cs.get(i).getName(): cs.get(i).getJoint().getConcreteClassName() in _HERMITE_JOINTS for i in range(cs.getSize())
    }  # qdot == u
    return _with_grid(t, q, u, report_dt_s, hermite, muscle_states)


def run_forward(
    model_path: str | os.PathLike[str],
    *,
    free: Sequence[str],
    pose: Mapping[str, float],
    duration_s: float,
    accuracy: float = 1e-5,
    report_dt_s: float = 0.01,
    disable_forces: Sequence[str] = (),
    muscles: str = "none",
    initial_activation: float | None = None,
    controls: Mapping[str, ControlNodes] | None = None,
    start_s: float = 0.0,
    speeds: Mapping[str, float] | None = None,
    activations: Mapping[str, float] | None = None,
    fiber_lengths_m: Mapping[str, float] | None = None,
    equilibrate: bool = True,
) -> OpenSimRun:
    """Forward-simulate a model from rest (benchmark module 1; reused later).

    Independent coordinates named in ``free`` are unlocked, all other
    independent coordinates are locked at their pose value; dependent
    (coupled) coordinates stay unlocked and follow their constraints.

    Args:
        model_path: ``.osim`` file.
        free: independent coordinates left free.
        pose: initial values of independent coordinates, rad or m (others 0).
        duration_s: simulated time, s (from ``start_s``).
        accuracy: RungeKuttaMerson accuracy (the release used 1e-5).
        report_dt_s: spacing of the uniform report grid, s.
        disable_forces: names of forces in the ForceSet to switch off.
        initial_activation: every muscle's activation at the start (None: the file's).
        muscles: ``"none"`` (leave the model as it is), ``"passive"``
            (controllers disabled, so excitations are 0) or ``"driven"`` (the
            model's controllers replaced by a PrescribedController giving
            ``controls``, actuator name -> curve, as a ControlSetController would).
            With muscles, activations start at the file's ``default_activation``
            (or ``initial_activation``, then ``activations`` by muscle), fibres
            at equilibrium (``model.equilibrateMuscles``, if ``equilibrate``),
            then at ``fiber_lengths_m`` by muscle.
        start_s: the time the run starts at, s (controls are read from it on).
        speeds: initial speeds of unlocked coordinates, rad/s or m/s (others 0).

    Returns:
        An :class:`OpenSimRun` with all integrator steps plus the grid.
    """
    if duration_s < 0 or report_dt_s <= 0:
        raise ValueError(f"bad duration_s={duration_s} or report_dt_s={report_dt_s}")
    osim, model = load_model(model_path)
    couplers = enforced_couplers(osim, model)
    independent = [n for n in coordinate_names(model) if n not in couplers]
    check_independent("free", list(free), independent)
    values = full_pose(osim, model, couplers, pose)
    _configure(model, couplers, values, free)
    _disable_forces(model, disable_forces)
    _prepare_muscles(osim, model, muscles, controls)
    state = model.initSystem()
    state.setTime(float(start_s))
    apply_pose(model, state, values)
    _set_speeds(model, state, speeds or {})
    if muscles != "none":
        _start_muscles(model, state, initial_activation, activations or {}, fiber_lengths_m or {}, equilibrate)
    manager = _make_manager(osim, model, accuracy)
    manager.initialize(state)
    start = time.perf_counter()
    manager.integrate(float(start_s + duration_s))
    wall = time.perf_counter() - start
    t, q, u, muscle_states, mask = _reported(model, manager, float(report_dt_s))
    return OpenSimRun(
        time_s=t,
        coordinates=q,
        wall_s=wall,
        opensim_version=osim.GetVersion(),
        speeds=u,
        interpolated=mask,
        muscle_states=muscle_states,
    )
