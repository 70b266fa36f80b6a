"""Install the compiled restraints and muscles of a converted model for one ``MjData``."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager

import mujoco
import numpy as np

from converters.mjcf import schema
from upexdyn_mj.errors import InputError, ModelError

__all__ = [
    "installed",
    "callbacks_installed",
    "equilibrate",
    "has_muscles",
    "load_callbacks",
    "PATHS",
    "PATH_EVALUATIONS",
    "default_paths",
]

# MuJoCo's callbacks are process-wide: the first block to enter sets ours and keeps what was there, the
# last to leave puts it back, so blocks may nest or run in several threads at once.
_LOCK = threading.Lock()
_USERS = {"passive": 0, "actuation": 0}
_SAVED: dict[str, tuple] = {}  # type: ignore[type-arg]


def _current(kind: str) -> tuple:  # type: ignore[type-arg]
    if kind == "passive":
        return (mujoco.get_mjcb_passive(),)
    return mujoco.get_mjcb_act_dyn(), mujoco.get_mjcb_act_gain(), mujoco.get_mjcb_act_bias()


def _put(kind: str, callbacks: tuple) -> None:  # type: ignore[type-arg]
    if kind == "passive":
        mujoco.set_mjcb_passive(callbacks[0])
        return
    dyn, gain, bias = callbacks
    mujoco.set_mjcb_act_dyn(dyn)
    mujoco.set_mjcb_act_gain(gain)
    mujoco.set_mjcb_act_bias(bias)


def _mine(kind: str) -> tuple:  # type: ignore[type-arg]
    if kind == "passive":
        from upexdyn_mj.runtime import restraints

        return (restraints.passive_callback(),)
    from upexdyn_mj.runtime import muscles  # compiled (or loaded from numba's cache) on first use only

    return muscles.actuation_callbacks()


@contextmanager
def _ours(kind: str) -> Iterator[None]:
    with _LOCK:
        if _USERS[kind] == 0:
            _SAVED[kind] = _current(kind)
            _put(kind, _mine(kind))
        _USERS[kind] += 1
    try:
        yield
    finally:
        with _LOCK:
            _USERS[kind] -= 1
            if _USERS[kind] == 0:
                _put(kind, _SAVED.pop(kind))


@contextmanager
def callbacks_installed(*, muscles: bool = True) -> Iterator[None]:
    """MuJoCo's callbacks set to the runtime's while the block runs, for the MjData registered by hand
    (:func:`upexdyn_mj.runtime.restraints.register`, :func:`upexdyn_mj.runtime.muscles.register`);
    :func:`installed` does both for one MjData."""
    with ExitStack() as stack:
        stack.enter_context(_ours("passive"))
        if muscles:
            stack.enter_context(_ours("actuation"))
        yield


PATH_EVALUATIONS = ("step", "stage")
"""how often the path engine computes a path exactly: once per time step, or at every evaluation"""
PATHS = schema.PATHS_CHOICES
"""where a muscle's length, speed and moment arms come from: OpenSim's path (the path engine) or MuJoCo's
spatial tendon (the converter's fitted stand-ins)"""


def default_paths(model: mujoco.MjModel | mujoco.MjSpec) -> str:
    """The paths the conversion recorded (``paths:default``); ``mujoco`` for a file from before the choice.

    Raises:
        ValueError: the recorded choice is not one of :data:`PATHS`, or it is ``opensim`` and the
            file holds no ``opensim_path:`` texts (a hand-edited file).
    """
    recorded = schema.texts(model, schema.PATHS).get("default")
    if recorded is None:
        return "mujoco"
    recorded = recorded.strip()
    if recorded not in PATHS:
        raise ModelError(f"the model's {schema.PATHS_DEFAULT} text is {recorded!r}; it must be one of {PATHS}")
    if recorded == "opensim" and not schema.texts(model, schema.OPENSIM_PATH):
        raise ModelError(f"the model's {schema.PATHS_DEFAULT} is 'opensim' but it holds no opensim_path: texts")
    return recorded


@contextmanager
def installed(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    *,
    muscles: bool = True,
    relax: bool = True,
    paths: str | None = None,
    path_evaluation: str = "step",
) -> Iterator[mujoco.MjData]:
    """While the block runs, ``mj_step``, ``mj_forward`` and ``mujoco.rollout`` on ``data`` apply the
    model's CoordinateLimitForce restraints and its Schutte1993/Millard2012 muscles.

    MuJoCo's callbacks (``mjcb_passive``, ``mjcb_act_dyn``, ``mjcb_act_gain``,
    ``mjcb_act_bias``) are process-wide: the first ``installed`` block sets them
    and the last one to end puts back whatever was installed before. Inside,
    they act only on the ``MjData`` registered with them (this one, and any
    other ``installed`` at the same time, in this thread or another, up to
    256); every other ``MjData`` gets no restraint force and zero from user
    actuators, so code with callbacks of its own should not run models of its
    own meanwhile. The registration points at ``data``'s arrays, so keep
    ``data`` (not a copy) inside the block; ``mujoco.rollout`` with this
    ``data`` as its scratch data works.

    ``muscles=False`` installs the restraints alone (user actuators then give
    no force). ``relax``: stiff fibres are relaxed for ``model.opt.timestep``
    as it is on entry (:func:`upexdyn_mj.runtime.muscles.register`). ``paths``
    (:data:`PATHS`; None: :func:`default_paths`): ``opensim`` takes each muscle's
    length, speed and moment arms from OpenSim's own path, computed by the path
    engine (:mod:`upexdyn_mj.runtime.opensim_paths`); its force is in ``actuator_force`` as ever, which
    MuJoCo applies along the tendon (``qfrc_actuator``), and the engine adds the rest of OpenSim's force
    to ``qfrc_passive``; ``mujoco`` from its MuJoCo tendon (refused for a model made without its
    moving-point slides, :mod:`upexdyn_mj.runtime.moving_slides`).
    ``path_evaluation`` (:data:`PATH_EVALUATIONS`): with ``opensim`` paths and RK4, ``step`` computes
    each path once per step and carries it over to the step's other three evaluations
    (:mod:`upexdyn_mj.runtime.opensim_paths.between_steps`), ``stage`` at every evaluation.
    """
    from upexdyn_mj.runtime import restraints
    from upexdyn_mj.runtime.moving_slides import slides_dropped

    with ExitStack() as stack:
        stack.enter_context(restraints.register(model, data, restraints.restraint_table(model)))
        stack.enter_context(_ours("passive"))
        if muscles and has_muscles(model):
            from upexdyn_mj.runtime import muscles as muscle_runtime

            paths = paths or default_paths(model)
            if paths not in PATHS:
                raise InputError(f"paths must be one of {PATHS}, got {paths!r}")
            if paths == "mujoco" and slides_dropped(model):
                raise InputError(
                    "paths='mujoco' on a model made without its moving-point slides (load(..., "
                    "moving_slides=False)): its tendons' moving points would stay put; load it whole"
                )
            if path_evaluation not in PATH_EVALUATIONS:
                raise InputError(f"path_evaluation must be one of {PATH_EVALUATIONS}, got {path_evaluation!r}")
            if paths == "opensim":
                from upexdyn_mj.runtime.opensim_paths import forces

                rk4 = model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
                stack.enter_context(forces.register(model, data, once_per_step=rk4 and path_evaluation == "step"))
            stack.enter_context(muscle_runtime.register(model, data, relax=relax))
            stack.enter_context(_ours("actuation"))
        yield data


def load_callbacks(muscles: bool = True) -> None:
    """Compile the callbacks, or load them from numba's cache, now rather than on first use.

    Importing this module does not do it (an input error should not wait for numba);
    a caller may do it in a thread while it prepares a model.
    """
    from upexdyn_mj.runtime import restraints

    restraints.passive_callback()
    if muscles:
        from upexdyn_mj.runtime import muscles as muscle_runtime

        muscle_runtime.actuation_callbacks()


def has_muscles(model: mujoco.MjModel) -> bool:
    """Whether ``model`` has actuators the muscle callbacks compute."""
    return bool(schema.numerics(model, schema.MUSCLE))


def equilibrate(model: mujoco.MjModel, data: mujoco.MjData, activation: float | np.ndarray | None = None) -> None:
    """Each muscle at ``activation`` (None: its default) and its fibre at equilibrium at the current pose,
    as OpenSim's ``equilibrateMuscles`` does; runs ``mj_forward`` first and after."""
    from upexdyn_mj.runtime import muscles

    mujoco.mj_forward(model, data)
    muscles.equilibrate(model, data, activation)
    mujoco.mj_forward(model, data)
