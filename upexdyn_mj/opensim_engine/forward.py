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
    """

    time_s: np.ndarray
    coordinates: dict[str, np.ndarray]
    wall_s: float
    opensim_version: str
    speeds: dict[str, np.ndarray] = field(default_factory=dict)
    interpolated: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))


def _configure(model: Any, couplers: Mapping[str, Any], values: Mapping[str, float],
               free: Sequence[str]) -> None:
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


def _prepare_muscles(model: Any, muscles: str) -> None:
    """``none``: leave the model; ``passive``: disable every controller, so all
    actuator controls (muscle excitations) are OpenSim's default, 0."""
    if muscles not in ("none", "passive"):
        raise ValueError(f"muscles must be 'none' or 'passive', got {muscles!r}")
    cset = model.getControllerSet()
    for i in range(cset.getSize() if muscles == "passive" else 0):
        cset.get(i).set_enabled(False)


def _make_manager(osim: Any, model: Any, accuracy: float) -> Any:
    """A Manager with the release's ForwardTool integrator settings."""
    manager = osim.Manager(model)
    manager.setIntegratorMethod(osim.Manager.IntegratorMethod_RungeKuttaMerson)
    manager.setIntegratorAccuracy(accuracy)
    manager.setIntegratorMaximumStepSize(_MAX_STEP_S)
    manager.setIntegratorMinimumStepSize(_MIN_STEP_S)
    manager.setIntegratorInternalStepLimit(_STEP_LIMIT)
    return manager


def _states_arrays(model: Any, table: Any) -> tuple[np.ndarray, dict, dict]:
    """Times (s), coordinate values and speeds from a Manager states table,
    with repeated time stamps removed (the last sample wins)."""
    t = np.asarray(table.getIndependentColumn(), dtype=float)
    keep = np.append(np.diff(t) > 0, True)
    cs = model.getCoordinateSet()
    paths = {cs.get(i).getName(): cs.get(i).getAbsolutePathString()
             for i in range(cs.getSize())}
    q = {n: table.getDependentColumn(p + "/value").to_numpy()[keep]
         for n, p in paths.items()}
    u = {n: table.getDependentColumn(p + "/speed").to_numpy()[keep]
         for n, p in paths.items()}
    return t[keep], q, u


def _hermite(t: np.ndarray, y: np.ndarray, dy: np.ndarray, tq: np.ndarray) -> np.ndarray:
    """Cubic Hermite interpolation of samples (t, y, dy/dt) at times ``tq``."""
    k = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, t.size - 2)
    h = t[k + 1] - t[k]
    s = (tq - t[k]) / h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * y[k] + h10 * h * dy[k] + h01 * y[k + 1] + h11 * h * dy[k + 1]


def _with_grid(t: np.ndarray, q: dict, u: dict, dt: float, hermite: Mapping[str, bool]
               ) -> tuple[np.ndarray, dict, dict, np.ndarray]:
    """Merge the uniform grid k*dt (0 <= k*dt <= t[-1]) into the step samples;
    grid points within 1e-9 s of a step are not added (the step is kept)."""
    grid = np.arange(int(np.floor(t[-1] / dt + 1e-9)) + 1) * dt
    idx = np.searchsorted(t, grid)
    gap = np.minimum(np.abs(grid - t[np.clip(idx - 1, 0, t.size - 1)]),
                     np.abs(grid - t[np.clip(idx, 0, t.size - 1)]))
    new = grid[gap > 1e-9] if t.size > 1 else grid[:0]
    order = np.argsort(np.concatenate([t, new]), kind="stable")
    mask = np.concatenate([np.zeros(t.size, bool), np.ones(new.size, bool)])[order]
    out_q, out_u = {}, {}
    for name, values in q.items():
        speed = u[name]
        qn = _hermite(t, values, speed, new) if hermite[name] else np.interp(new, t, values)
        out_q[name] = np.concatenate([values, qn])[order]
        out_u[name] = np.concatenate([speed, np.interp(new, t, speed)])[order]
    return np.concatenate([t, new])[order], out_q, out_u, mask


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
) -> OpenSimRun:
    """Forward-simulate a model from rest (benchmark module 1; reused later).

    Independent coordinates named in ``free`` are unlocked, all other
    independent coordinates are locked at their pose value; dependent
    (coupled) coordinates stay unlocked and follow their constraints.

    Args:
        model_path: ``.osim`` file.
        free: independent coordinates left free.
        pose: initial values of independent coordinates, rad or m (others 0).
        duration_s: simulated time, s (starts at 0).
        accuracy: RungeKuttaMerson accuracy (the release used 1e-5).
        report_dt_s: spacing of the uniform report grid, s.
        disable_forces: names of forces in the ForceSet to switch off.
        initial_activation: every muscle's activation at the start (None: the file's).
        muscles: ``"none"`` (leave the model as it is) or ``"passive"``
            (controllers disabled, so excitations are 0; activations start at
            the file's ``default_activation``; ``model.equilibrateMuscles``).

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
    _prepare_muscles(model, muscles)
    state = model.initSystem()
    apply_pose(model, state, values)
    if muscles == "passive" and initial_activation is not None:
        # Muscle::setActivation (Millard clamps to its minimum; Schutte has no default_activation property)
        muscle_set = model.getMuscles()
        for i in range(muscle_set.getSize()):
            muscle_set.get(i).setActivation(state, float(initial_activation))
    if muscles == "passive":
        model.equilibrateMuscles(state)
    manager = _make_manager(osim, model, accuracy)
    state.setTime(0.0)
    manager.initialize(state)
    start = time.perf_counter()
    manager.integrate(float(duration_s))
    wall = time.perf_counter() - start
    t, q, u = _states_arrays(model, manager.getStatesTable())
    cs = model.getCoordinateSet()
    hermite = {cs.get(i).getName(): cs.get(i).getJoint().getConcreteClassName()
               in _HERMITE_JOINTS for i in range(cs.getSize())}  # qdot == u
    t, q, u, mask = _with_grid(t, q, u, float(report_dt_s), hermite)
    return OpenSimRun(time_s=t, coordinates=q, wall_s=wall,
                      opensim_version=osim.GetVersion(), speeds=u, interpolated=mask)
