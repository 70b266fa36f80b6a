"""The reference platform: forward simulations and model queries in OpenSim 4.6.

``opensim`` (PyPI 4.6) is imported lazily; without it a ``RuntimeError`` says
how to install it.  On first use OpenSim's file log sink is removed (else each
run writes ``opensim.log`` into the current directory) and the log level is set
from ``UPEXDYN_OPENSIM_LOG`` (default ``error``: the models reference .vtp
meshes that are not beside them, one warning each).

Units: OpenSim internal units throughout: s, rad (rotational *and* coupled
coordinates), m, kg, kg m^2.  Nothing is converted to degrees here.

"Dependent" coordinates are those driven by an enforced
``CoordinateCouplerConstraint`` (MoBL-ARMS: 13 clavicle, scapula, humerus,
shoulder1_r2, wrist_hand_r1/r3); all others are "independent".  A pose gives
independent values (missing ones 0); dependent values are computed as
``scale_factor * f(independent)`` and the constraint errors are checked
(``model.assemble`` is the fallback).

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

__all__ = [
    "OpenSimRun",
    "coordinate_motion_types",
    "independent_coordinates",
    "mass_properties",
    "run_forward",
    "sample_body_frames",
]

_INSTALL_MSG = "OpenSim 4.6 is not installed: pip install 'upexdyn-mj[opensim]'"
_POSE_TOL = 1e-8  # rad or m: allowed constraint error / pose deviation
_MAX_STEP_S = 1.0  # ForwardTool setup of the release (module 1-3 setups)
_MIN_STEP_S = 1e-8
_STEP_LIMIT = 20000
_HERMITE_JOINTS = frozenset({"CustomJoint", "PinJoint", "SliderJoint"})
_MOTION_TYPES = {1: "rotational", 2: "translational", 3: "coupled"}
_logging_configured = False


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


def _opensim() -> Any:
    """Import opensim (lazily) and configure its logging once."""
    global _logging_configured
    try:
        import opensim
    except ImportError as exc:
        raise RuntimeError(_INSTALL_MSG) from exc
    if not _logging_configured:
        opensim.Logger.removeFileSink()
        opensim.Logger.setLevelString(os.environ.get("UPEXDYN_OPENSIM_LOG", "error"))
        _logging_configured = True
    return opensim


def _load(model_path: str | os.PathLike[str]) -> tuple[Any, Any]:
    """(opensim module, Model loaded from ``model_path``; old formats upgraded)."""
    osim, path = _opensim(), os.fspath(model_path)
    if not os.path.isfile(path):
        raise FileNotFoundError(path)
    return osim, osim.Model(path)


def _coordinate_names(model: Any) -> list[str]:
    """All coordinate names in CoordinateSet order."""
    cs = model.getCoordinateSet()
    return [cs.get(i).getName() for i in range(cs.getSize())]


def _couplers(osim: Any, model: Any) -> dict[str, tuple[Any, list[str], float]]:
    """Enforced couplers: dependent -> (constraint, independent names, scale)."""
    out: dict[str, tuple[Any, list[str], float]] = {}
    cset = model.getConstraintSet()
    for i in range(cset.getSize()):
        cc = osim.CoordinateCouplerConstraint.safeDownCast(cset.get(i))
        if cc is None or not cc.get_isEnforced():
            continue
        names = cc.getIndependentCoordinateNames()
        ind = [names.get(k) for k in range(names.getSize())]
        scale = float(cc.getPropertyByName("scale_factor").toString())
        out[cc.getDependentCoordinateName()] = (cc, ind, scale)
    return out


def _check_names(kind: str, names: Sequence[str], allowed: Sequence[str]) -> None:
    """Raise ValueError if a requested name is not an independent coordinate."""
    if bad := [n for n in names if n not in allowed]:
        raise ValueError(f"{kind} {bad} are not independent coordinates of the "
                         f"model; independent coordinates: {list(allowed)}")


def _full_pose(osim: Any, model: Any, couplers: Mapping[str, tuple[Any, list[str], float]],
               pose: Mapping[str, float]) -> dict[str, float]:
    """Values for all coordinates: independent from ``pose`` (default 0),
    dependent from the coupler functions (resolved in dependency order)."""
    names = _coordinate_names(model)
    independent = [n for n in names if n not in couplers]
    _check_names("pose keys", list(pose), independent)
    values = {n: float(pose.get(n, 0.0)) for n in independent}
    pending = [n for n in names if n in couplers]
    while pending:
        ready = [d for d in pending if all(x in values for x in couplers[d][1])]
        if not ready:
            raise ValueError(f"cyclic coordinate couplers among {pending}")
        for dep in ready:
            cc, ind, scale = couplers[dep]
            x = osim.Vector([values[n] for n in ind])
            values[dep] = scale * cc.getFunction().calcValue(x)
        pending = [d for d in pending if d not in ready]
    return values


def _constraint_errors(model: Any, state: Any) -> float:
    """Largest position- or velocity-level constraint error in ``state``."""
    model.realizeVelocity(state)
    errs = np.concatenate([state.getQErr().to_numpy(), state.getUErr().to_numpy()])
    return float(np.abs(errs).max(initial=0.0))


def _apply_pose(model: Any, state: Any, values: Mapping[str, float]) -> None:
    """Put ``values`` (all coordinates) into ``state`` with zero speeds and
    check the constraints; unlocked coordinates are set, locked ones checked."""
    cs = model.getCoordinateSet()
    for name, value in values.items():
        coord = cs.get(name)
        if not coord.getLocked(state):
            coord.setValue(state, value, False)
        elif abs(coord.getValue(state) - value) > _POSE_TOL:
            raise RuntimeError(f"locked coordinate {name} is at "
                               f"{coord.getValue(state)}, expected {value}")
        coord.setSpeedValue(state, 0.0)
    if _constraint_errors(model, state) > _POSE_TOL:
        model.assemble(state)
        if (err := _constraint_errors(model, state)) > _POSE_TOL:
            raise RuntimeError(f"pose violates the model constraints by {err:g}")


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
    osim, model = _load(model_path)
    couplers = _couplers(osim, model)
    independent = [n for n in _coordinate_names(model) if n not in couplers]
    _check_names("free", list(free), independent)
    values = _full_pose(osim, model, couplers, pose)
    _configure(model, couplers, values, free)
    _disable_forces(model, disable_forces)
    _prepare_muscles(model, muscles)
    state = model.initSystem()
    _apply_pose(model, state, values)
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


def sample_body_frames(
    model_path: str | os.PathLike[str], poses: Sequence[Mapping[str, float]]
) -> dict[str, Any]:
    """Body transforms in ground for a list of poses.

    Each pose gives independent-coordinate values (rad or m; others 0);
    dependent coordinates are made consistent exactly as in
    :func:`run_forward` (coupler functions, checked, assemble fallback).
    Coordinates are not clamped to their ranges.

    Returns:
        ``bodies`` (names, ground first), ``position_m`` (n_pose, n_body, 3):
        body origin in ground; ``rotation`` (n_pose, n_body, 3, 3): R_GB,
        columns are the body axes in ground; ``coordinates`` (n_pose, n_coord)
        in rad or m with ``coordinate_names``.
    """
    osim, model = _load(model_path)
    couplers = _couplers(osim, model)
    names = _coordinate_names(model)
    cs = model.getCoordinateSet()
    for name in names:
        cs.get(name).setDefaultLocked(False)
    state = model.initSystem()
    bset = model.getBodySet()
    frames = [model.getGround()] + [bset.get(i) for i in range(bset.getSize())]
    pos = np.zeros((len(poses), len(frames), 3))
    rot = np.zeros((len(poses), len(frames), 3, 3))
    coords = np.zeros((len(poses), len(names)))
    for k, pose in enumerate(poses):
        _apply_pose(model, state, _full_pose(osim, model, couplers, pose))
        model.realizePosition(state)
        for j, frame in enumerate(frames):
            xf = frame.getTransformInGround(state)
            pos[k, j] = xf.p().to_numpy()
            mat = xf.R().toMat33()
            rot[k, j] = [[mat.get(r, c) for c in range(3)] for r in range(3)]
        coords[k] = [cs.get(n).getValue(state) for n in names]
    return {"bodies": [f.getName() for f in frames], "position_m": pos,
            "rotation": rot, "coordinates": coords, "coordinate_names": names}


def mass_properties(model_path: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """Per body (ground excluded): ``mass_kg``, ``mass_center_m`` (3,) in the
    body frame and ``inertia_about_com`` (3, 3), kg m^2, about the mass centre
    in body-frame axes, as OpenSim 4.6 holds them after loading."""
    _, model = _load(model_path)
    model.initSystem()
    out: dict[str, dict[str, Any]] = {}
    bset = model.getBodySet()
    for body in (bset.get(i) for i in range(bset.getSize())):
        ixx, iyy, izz = body.getInertia().getMoments().to_numpy()
        ixy, ixz, iyz = body.getInertia().getProducts().to_numpy()
        out[body.getName()] = {
            "mass_kg": float(body.getMass()),
            "mass_center_m": body.getMassCenter().to_numpy().copy(),
            "inertia_about_com": np.array([[ixx, ixy, ixz], [ixy, iyy, iyz],
                                           [ixz, iyz, izz]]),
        }
    return out


def coordinate_motion_types(model_path: str | os.PathLike[str]) -> dict[str, str]:
    """Coordinate name -> ``"rotational"``, ``"translational"`` or
    ``"coupled"`` (``Coordinate.getMotionType()`` after initSystem)."""
    _, model = _load(model_path)
    model.initSystem()
    cs = model.getCoordinateSet()
    return {cs.get(i).getName(): _MOTION_TYPES.get(int(cs.get(i).getMotionType()),
                                                   "undefined")
            for i in range(cs.getSize())}


def independent_coordinates(model_path: str | os.PathLike[str]) -> list[str]:
    """Coordinates that are not the dependent coordinate of an enforced
    CoordinateCouplerConstraint, in CoordinateSet order."""
    osim, model = _load(model_path)
    couplers = _couplers(osim, model)
    return [n for n in _coordinate_names(model) if n not in couplers]
