"""Install the compiled restraints and muscles of a converted model for one ``MjData``."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import ExitStack, contextmanager

import mujoco
import numpy as np

from converters.mjcf import schema
from upexdyn_mj.runtime import restraints

__all__ = ["installed", "equilibrate", "has_muscles"]


@contextmanager
def installed(model: mujoco.MjModel, data: mujoco.MjData, *, muscles: bool = True,
              relax: bool = True) -> Iterator[mujoco.MjData]:
    """While the block runs, ``mj_step``, ``mj_forward`` and ``mujoco.rollout`` on ``data`` apply the
    model's CoordinateLimitForce restraints and its Schutte1993/Millard2012 muscles.

    MuJoCo's callbacks (``mjcb_passive``, ``mjcb_act_dyn``, ``mjcb_act_gain``,
    ``mjcb_act_bias``) are process-wide: this sets all four, and puts back
    whatever was installed before when the block ends. Inside the block they
    act only on the ``MjData`` registered with them (this one, and any other
    ``installed`` at the same time, up to 256); every other ``MjData`` gets no
    restraint force and zero from user actuators, so code with callbacks of its
    own should not run models of its own inside the block. Nested blocks are
    fine. The registration points at ``data``'s arrays, so keep ``data`` (not a
    copy) inside the block; ``mujoco.rollout`` with this ``data`` as its
    scratch data works.

    ``muscles=False`` installs the restraints alone (user actuators then give
    no force). ``relax``: stiff fibres are relaxed for ``model.opt.timestep``
    as it is on entry (:func:`upexdyn_mj.runtime.muscles.register`).
    """
    with ExitStack() as stack:
        stack.enter_context(restraints.register(model, data, restraints.restraint_table(model)))
        previous = mujoco.get_mjcb_passive()
        mujoco.set_mjcb_passive(restraints.passive_callback())
        stack.callback(mujoco.set_mjcb_passive, previous)
        if muscles and has_muscles(model):
            from upexdyn_mj.runtime import muscles as muscle_runtime  # compiled on first use only

            stack.enter_context(muscle_runtime.register(model, data, relax=relax))
            stack.enter_context(muscle_runtime.installed())
        yield data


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
