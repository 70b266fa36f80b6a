"""The MuJoCo engine of the harness: a converted model locked to an experiment, run forward with the runtime."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from converters.mjcf import compile_spec
from upexdyn_mj.errors import InputError, SimulationFailed
from upexdyn_mj.harness import machine_load
from upexdyn_mj.harness.chunks import rollout_in_chunks
from upexdyn_mj.harness.inputs import Start
from upexdyn_mj.harness.machine_load import MachineLoad
from upexdyn_mj.harness.run_progress import RunProgress
from upexdyn_mj.runtime.install import default_paths, equilibrate, installed, load_callbacks
from upexdyn_mj.runtime.locking import lock_coordinates
from upexdyn_mj.runtime.model_info import ModelInfo, describe
from upexdyn_mj.runtime.mujoco_warnings import quiet
from upexdyn_mj.runtime.pruning import left_out

__all__ = [
    "MujocoRun",
    "ExperimentModel",
    "prepare",
    "without_actuators",
    "simulate",
    "simulate_all",
    "start_loading_callbacks",
]


@dataclass(frozen=True)
class MujocoRun:
    time_s: np.ndarray
    """(n,)"""
    coordinates: dict[str, np.ndarray]
    """free coordinate values, each (n,) [rad or m]"""
    wall_s: float
    timestep_s: float
    integrator: str
    speeds: dict[str, np.ndarray] = field(default_factory=dict)
    """free coordinate speeds, each (n,) [rad/s or m/s]"""
    muscle_states: dict[str, np.ndarray] = field(default_factory=dict)
    """``<muscle>/activation`` and ``<muscle>/fiber_length`` [m], each (n,), as OpenSim names its states"""
    path_evaluation: str | None = None
    """with the path engine, how it ran: ``step`` or ``stage`` (``stage`` too where ``step`` failed)"""
    notes: tuple[str, ...] = ()
    load: MachineLoad | None = None
    """how much CPU other processes took while ``wall_s`` was timed"""


@dataclass
class ExperimentModel:
    """A compiled per-experiment model and how to read coordinates out of it."""

    model: mujoco.MjModel
    info: ModelInfo
    free: tuple[str, ...]
    initial_qpos: np.ndarray
    idle_muscles: tuple[str, ...] = ()
    """muscles left out because their paths span no free coordinate (no force on the motion)"""
    spec: mujoco.MjSpec | None = None
    """the locked spec ``model`` was compiled from"""
    values: dict[str, float] = field(default_factory=dict)
    """the independent coordinate values the model was locked at [rad or m]"""
    paths: str | None = None
    """muscle paths from OpenSim's path (``opensim``) or MuJoCo's tendons (``mujoco``); None: the model's
    default (:func:`upexdyn_mj.runtime.install.default_paths`)"""
    path_evaluation: str = "step"
    """with ``opensim`` paths: exact once per step (``step``) or at every RK4 stage (``stage``)"""

    def coordinate_values(self, qpos: np.ndarray) -> dict[str, np.ndarray]:
        """Free coordinate values from qpos of shape (..., nq)."""
        out = {}
        for name in self.free:
            c = self.info.coordinates[name]
            out[name] = c.from_qpos(qpos[..., self.model.joint(c.joint).qposadr[0]])
        return out

    def coordinate_speeds(self, qvel: np.ndarray) -> dict[str, np.ndarray]:
        """Free coordinate speeds from qvel of shape (..., nv) (``qpos = slope * value + offset``)."""
        return {
            name: qvel[..., self.model.joint(self.info.coordinates[name].joint).dofadr[0]]
            / self.info.coordinates[name].slope
            for name in self.free
        }

    def initial_qvel(self, speeds: Mapping[str, float], step: float = 1e-6) -> np.ndarray:
        """qvel of every remaining joint for free coordinate ``speeds``: dependent joints move with the
        coupling's derivative (a central difference of the joint values, exact for its polynomial to
        the step squared)."""
        qvel = np.zeros(self.model.nv)
        if not any(speeds.values()):
            return qvel
        plus = self.info.joint_values(
            {n: self.values.get(n, 0.0) + step * speeds.get(n, 0.0) for n in set(self.values) | set(speeds)}
        )
        minus = self.info.joint_values(
            {n: self.values.get(n, 0.0) - step * speeds.get(n, 0.0) for n in set(self.values) | set(speeds)}
        )
        for j in range(self.model.njnt):
            name = self.model.joint(j).name
            qvel[self.model.jnt_dofadr[j]] = (plus[name] - minus[name]) / (2 * step)
        return qvel


def prepare(
    spec: mujoco.MjSpec,
    *,
    free: Iterable[str],
    values: Mapping[str, float],
    timestep_s: float | None = None,
    integrator: str | None = None,
    drop_idle_muscles: bool = True,
    moving_slides: bool = True,
) -> ExperimentModel:
    """Lock, compile and set the initial pose; ``values`` in rad or m.

    ``drop_idle_muscles``: leave out the muscles (actuator and tendon) that span no free coordinate.
    ``moving_slides``: False leaves out the moving path points' slides, which only MuJoCo's tendons need
    (:func:`~upexdyn_mj.runtime.locking.lock_coordinates`): for runs on OpenSim's paths or without muscles.
    """
    kept = tuple(free)
    info = describe(spec)
    idle: tuple[str, ...] = ()
    cut = None
    if drop_idle_muscles and len(spec.actuators):
        # chosen on the whole model, so that they go in the locking's own deletions (one per body)
        whole = compile_spec(spec)
        joint_values = info.joint_values(dict(values))
        qpos = whole.qpos0.copy()
        for j in range(whole.njnt):
            qpos[whole.jnt_qposadr[j]] = joint_values[whole.joint(j).name]
        moving = [whole.jnt_dofadr[j] for j in range(whole.njnt) if info.root_coordinate(whole.joint(j).name) in kept]
        idle = _idle_muscles(whole, qpos, moving)
        cut = left_out(spec, whole, idle)  # with the path sites and wrap geoms only they used
    edited, info, joint_qpos = lock_coordinates(
        spec, free=kept, values=values, moving_slides=moving_slides, leave_out=cut
    )
    if timestep_s is not None:
        edited.option.timestep = timestep_s
    if integrator is not None:
        edited.option.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator.upper()}")
    model = compile_spec(edited)
    qpos = model.qpos0.copy()
    for name, value in joint_qpos.items():
        qpos[model.joint(name).qposadr[0]] = value
    return ExperimentModel(model, info, kept, qpos, idle, edited, dict(values))


def without_actuators(experiment: ExperimentModel, names: Iterable[str]) -> ExperimentModel:
    """The same experiment with the actuators ``names`` left out (their tendons stay and pull nothing).

    Equal to preparing the spec without them: locking and the idle-muscle choice do
    not depend on other actuators, so this only skips doing them again.
    """
    if experiment.spec is None:
        raise ValueError("the experiment model keeps no spec: make it with prepare()")
    edited = experiment.spec.copy()
    for name in names:
        actuator = edited.actuator(name)
        if actuator is None and name not in experiment.idle_muscles:
            raise InputError(f"[opensim_reference] leaves out {name!r}, which is no actuator of the model")
        if actuator is not None:
            edited.delete(actuator)
    return replace(experiment, model=compile_spec(edited), spec=edited)


def _idle_muscles(
    model: mujoco.MjModel, qpos: np.ndarray, dofs: Iterable[int] | None = None, poses: int = 3, seed: int = 0
) -> tuple[str, ...]:
    """Muscle actuators whose tendon Jacobian is zero on ``dofs`` (default: every one) at ``qpos`` and at
    random poses about it (the joints of ``dofs`` moved).

    With the locked coordinates folded away (or, in the whole model, with ``dofs`` those of the joints that
    move with the free coordinates, slides of moving points among them), such a tendon spans no joint that is
    left, so its muscle applies no generalized force and leaving it out changes nothing else (a quarter to a
    half of the 50 muscles in a one-joint experiment, and as large a share of the tendon and muscle cost).
    """
    data = mujoco.MjData(model)
    rng = np.random.default_rng(seed)
    moving = np.zeros(model.ntendon, dtype=bool)
    counted = np.zeros(model.nv, dtype=bool)
    counted[list(range(model.nv)) if dofs is None else list(dofs)] = True
    shaken = np.zeros(model.nq, dtype=bool)  # the qpos of the joints of those dofs
    shaken[[model.jnt_qposadr[model.dof_jntid[d]] for d in np.flatnonzero(counted)]] = True
    for k in range(poses + 1):
        data.qpos[:] = qpos if k == 0 else qpos + np.where(shaken, rng.uniform(-0.3, 0.3, model.nq), 0.0)
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        for t in range(model.ntendon):  # ten_J is sparse (ten_J_rowadr, ten_J_rownnz, ten_J_colind)
            row = slice(model.ten_J_rowadr[t], model.ten_J_rowadr[t] + model.ten_J_rownnz[t])
            on = counted[model.ten_J_colind[row]]
            moving[t] |= np.abs(data.ten_J[row][on]).max(initial=0.0) > 1e-12
    return tuple(
        model.actuator(i).name
        for i in range(model.nu)
        if model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_TENDON and not moving[model.actuator_trnid[i, 0]]
    )


def _control_table(experiment: ExperimentModel, start: Start, nstep: int) -> np.ndarray | None:
    """ctrl per step, (nstep, nu): each control at the middle of its step, which RK4 holds over the step
    (the mean over the step of a control linear in time; step controls change on the 10 ms node times)."""
    if start.controls is None:
        return None
    model = experiment.model
    h = model.opt.timestep
    times = start.time_s + (np.arange(nstep) + 0.5) * h
    names = [model.actuator(i).name for i in range(model.nu)]
    # as they are: OpenSim 4.6's controllers do not clamp a muscle's control to its min_control/max_control
    # (a Millard muscle of the module 2/4 file, min_control 0.01, stays at activation 0 under a control 0),
    # and the muscle callbacks read ctrl itself, not MuJoCo's clamped copy
    return start.controls.at(times, names)


def _set_muscle_start(model: mujoco.MjModel, data: mujoco.MjData, start: Start) -> None:
    """Activations (every muscle's, then the named), equilibrium fibres, then the named fibre lengths."""
    named = {model.actuator(i).name: i for i in range(model.nu)}
    equilibrate(model, data, start.activation)
    if start.activations or not start.equilibrate:
        activation = data.act[model.actuator_actadr].copy()
        for name, value in start.activations.items():
            if name in named:  # muscles left out (idle or like for like) are not in the model
                activation[named[name]] = value
        if start.equilibrate:
            equilibrate(model, data, activation)
        else:
            data.act[model.actuator_actadr] = activation
    for name, value in start.fiber_lengths_m.items():
        if name in named and model.actuator_actnum[named[name]] == 2:
            data.act[model.actuator_actadr[named[name]] + 1] = value
    mujoco.mj_forward(model, data)


def _muscle_states(model: mujoco.MjModel, act: np.ndarray) -> dict[str, np.ndarray]:
    out = {}
    for i in range(model.nu):
        if model.actuator_actnum[i] >= 1 and model.actuator_dyntype[i] == mujoco.mjtDyn.mjDYN_USER:
            name, adr = model.actuator(i).name, model.actuator_actadr[i]
            out[f"{name}/activation"] = act[:, adr]
            if model.actuator_actnum[i] == 2:
                out[f"{name}/fiber_length"] = act[:, adr + 1]
    return out


def simulate(
    experiment: ExperimentModel,
    *,
    duration_s: float,
    muscles: str = "none",
    activation: float | None = 0.0,
    start: Start | None = None,
    progress: Callable[[float], None] | None = None,
) -> MujocoRun:
    """:func:`simulate_once`, saying how the path engine ran (:attr:`MujocoRun.path_evaluation`).

    With the engine once per step, a chunk of the run MuJoCo resets is run again at every stage, not the
    whole run (:func:`~upexdyn_mj.harness.chunks.rollout_in_chunks`): where the motion is well posed the
    carry-over (:mod:`upexdyn_mj.runtime.opensim_paths.between_steps`) changes a run by about 1e-4 deg;
    where it is not (the schutte2014 wrists and reach as is, whose paths jump: ECRL by 19 cm at flexion
    -41.05 deg) any change of the evaluations is another realization of the motion, which may miss the
    blow-up the first one met, as the run at every stage from the start did. Where the chunk fails at every
    stage too, the whole run is run again at every stage (the run says so, :attr:`MujocoRun.notes`).
    """
    # None: the model's recorded paths, as installed() takes them
    engine = muscles != "none" and (experiment.paths or default_paths(experiment.model)) == "opensim"
    began = time.perf_counter()
    try:
        run = simulate_once(
            experiment, duration_s=duration_s, muscles=muscles, activation=activation, start=start, progress=progress
        )
    except SimulationFailed as failure:
        if not engine or experiment.path_evaluation != "step":
            raise
        # the last resort, where the chunk run again at every stage failed too: the whole run at every stage
        # (the schutte2014 module 3 wrist as is once the moving points' slides were dropped: at 2.608 s)
        lost_s = time.perf_counter() - began
        run = simulate_once(
            replace(experiment, path_evaluation="stage"),
            duration_s=duration_s,
            muscles=muscles,
            activation=activation,
            start=start,
            progress=progress,
        )
        return replace(
            run,
            path_evaluation="stage",
            wall_s=run.wall_s + lost_s,  # the user waited for both
            notes=(
                f"with the path engine once per step, and that chunk at every stage: {failure.summary};"
                " the whole run again computing every stage",
            ),
        )
    return replace(run, path_evaluation=experiment.path_evaluation if engine else None)


def simulate_once(
    experiment: ExperimentModel,
    *,
    duration_s: float,
    muscles: str = "none",
    activation: float | None = 0.0,
    start: Start | None = None,
    progress: Callable[[float], None] | None = None,
) -> MujocoRun:
    """Integrate from the initial pose (at rest unless ``start`` gives speeds); records every step.

    ``muscles``: ``"none"`` leaves actuators without callbacks (no force);
    ``"passive"`` runs every muscle actuator with excitation 0 from
    ``activation`` (None: each muscle's default_activation) and its isometric fibre length
    (OpenSim's equilibrateMuscles); ``"driven"`` takes the excitations from ``start.controls``.
    ``start`` (which then gives the activations too): the start time, speeds, muscle states and controls.
    ``progress`` hears the simulated time done [s] after each chunk.
    """
    if muscles not in ("none", "passive", "driven"):
        raise ValueError(f"muscles must be 'none', 'passive' or 'driven', got {muscles!r}")
    if (muscles == "driven") != (start is not None and start.controls is not None):
        raise ValueError("a 'driven' run needs start.controls, and only it has them")
    start = start or Start(0.0, dict(experiment.values), activation=activation)
    model = experiment.model
    data = mujoco.MjData(model)
    data.time = start.time_s
    data.qpos[:] = experiment.initial_qpos
    data.qvel[:] = experiment.initial_qvel(start.speeds)
    mujoco.mj_forward(model, data)
    nstep = int(round(duration_s / model.opt.timestep))
    controls = _control_table(experiment, start, nstep)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    # MuJoCo's warnings off the console and out of MUJOCO_LOG.TXT: a failure is diagnosed from the run
    with (
        quiet(),
        installed(
            model, data, muscles=muscles != "none", paths=experiment.paths, path_evaluation=experiment.path_evaluation
        ),
    ):
        data.ctrl[:] = 0.0 if controls is None else controls[0]
        if muscles != "none":
            _set_muscle_start(model, data, start)
        mujoco.mj_getState(model, data, state0, spec)
        began = machine_load.sample()
        begin = time.perf_counter()
        states, notes = rollout_in_chunks(model, data, state0, controls, nstep, progress)
        wall = time.perf_counter() - begin
        load = MachineLoad.between(began, machine_load.sample())
    # FULLPHYSICS is time, qpos, qvel, act, ... in the order of the mjtState bits
    qpos_at = 1
    qvel_at = qpos_at + model.nq
    act_at = qvel_at + model.nv
    integrator = mujoco.mjtIntegrator(model.opt.integrator).name.removeprefix("mjINT_")
    return MujocoRun(
        states[:, 0],
        experiment.coordinate_values(states[:, qpos_at:qvel_at]),
        wall,
        model.opt.timestep,
        integrator,
        experiment.coordinate_speeds(states[:, qvel_at:act_at]),
        _muscle_states(model, states[:, act_at : act_at + model.na]),
        notes=notes,
        load=load,
    )


def start_loading_callbacks(*, muscles: bool) -> threading.Thread | None:
    """Load the compiled callbacks (numba's cache, 0.3-1 s) in a thread of their own, so that the loading
    overlaps the model's preparation: LLVM lets go of the GIL while it reads and links the code.

    :func:`simulate_all` loads them again, which waits for an import still under way here; a failure here
    is left to that call to raise, where the user sees it (the thread keeps quiet). Once per process (None
    when a load of these callbacks, or of more, was started before).
    """

    def load() -> None:
        try:
            load_callbacks(muscles)
        except Exception:  # raised again in the main thread, by simulate_all's own call
            pass

    with _STARTED_LOCK:
        if True in _STARTED or muscles in _STARTED:  # started already, these callbacks or more
            return None
        _STARTED.add(muscles)
    thread = threading.Thread(target=load, name="upexdyn-callbacks", daemon=True)
    thread.start()
    return thread


_STARTED: set[bool] = set()
"""the ``muscles`` of every :func:`start_loading_callbacks` of this process: a load starts once"""
_STARTED_LOCK = threading.Lock()


def simulate_all(
    runs: list[ExperimentModel],
    duration_s: float,
    muscles: str,
    activation: float | None,
    after_start: Callable[[], None] | None = None,
    start: Start | None = None,
) -> list[MujocoRun]:
    """Each experiment model run from rest, in threads of their own (``mujoco.rollout`` lets go of the GIL,
    and the runtime serves several MjData at once), so the like-for-like run costs little wall time;
    ``after_start`` runs in this thread meanwhile. A single run has its thread too: this one waits on it,
    which a signal interrupts, where a ``rollout`` call here would hold off the handler for its chunk."""
    load_callbacks(muscles != "none")  # before the threads: both would wait on the one import
    progress = RunProgress(duration_s)  # the first run's: its twin goes at the same pace
    try:
        with ThreadPoolExecutor(max_workers=len(runs)) as pool:
            futures = [
                pool.submit(
                    simulate,
                    r,
                    duration_s=duration_s,
                    muscles=muscles,
                    activation=activation,
                    start=start,
                    progress=progress if k == 0 else None,
                )
                for k, r in enumerate(runs)
            ]
            if after_start is not None:
                after_start()
            return [f.result() for f in futures]
    finally:
        progress.close()
