"""Simulated seconds per wall-clock second: the ms41 module 6/7 model against MyoSuite's myoArm, in one run.

- **ms41 module 6/7**: the fitted conversion the harness caches, loaded through :func:`upexdyn_mj.load`
  with every coordinate free and without the fitted tendons' moving-point slides (``moving_slides=False``:
  OpenSim's paths compute moving points themselves), OpenSim's paths (the model's recorded choice) and its
  compliant-tendon muscles, under :func:`upexdyn_mj.installed`, fibres equilibrated first;
- **the same model in MuJoCo alone**: no callbacks (no muscle force, no restraints), the floor that this
  model's integrator and time step set, whatever the muscles and paths cost;
- **myoArm** (``myo_sim.load_model("myoarm")``, 63 muscles on MuJoCo's own tendons, rigid tendons):
  plain MuJoCo. It comes from the optional extra ``pip install -e '.[peer]'`` (myo-sim); without it
  its row says so and the rest runs.

Both are driven by the same kind of input: excitations uniform in [0, 1], drawn again every 50 ms
(seeded), each model at the time step and integrator its own file gives. A short untimed run first
loads the compiled callbacks, so that the rate is the stepping alone.
"""

from __future__ import annotations

import argparse
import time
import warnings
from dataclasses import dataclass

import mujoco
import numpy as np

EXCITATION_PERIOD_S = 0.05
WARM_UP_S = 0.01


@dataclass(frozen=True)
class Rate:
    """How fast one model ran: ``simulated_s`` of its time in ``wall_s`` of the clock's."""

    model: str
    simulated_s: float
    wall_s: float
    timestep_s: float
    integrator: str
    nv: int
    muscles: int
    stopped: str | None = None
    """why the run stopped before ``simulated_s`` was asked (non-finite state), else None"""

    @property
    def per_wall_s(self) -> float:
        """simulated seconds per wall-clock second"""
        return self.simulated_s / self.wall_s

    @property
    def step_us(self) -> float:
        return 1e6 * self.wall_s * self.timestep_s / self.simulated_s


def drive(
    name: str, model: mujoco.MjModel, data: mujoco.MjData, simulated_s: float, repeats: int = 3, seed: int = 0
) -> Rate:
    """Step ``model`` ``repeats`` times for ``simulated_s`` under random excitations, from one state (after an
    untimed warm-up); the median wall time, since one timing of a second or less moves by half on a busy host."""
    rng = np.random.default_rng(seed)
    steps_per_draw = max(1, round(EXCITATION_PERIOD_S / model.opt.timestep))
    _steps(model, data, round(WARM_UP_S / model.opt.timestep), steps_per_draw, rng)
    start_state = _state(model, data)
    walls, stopped = [], None
    for k in range(repeats):
        mujoco.mj_setState(model, data, start_state, mujoco.mjtState.mjSTATE_INTEGRATION)
        start = time.perf_counter()
        stopped = _steps(
            model, data, round(simulated_s / model.opt.timestep), steps_per_draw, np.random.default_rng(seed + 1 + k)
        )
        walls.append(time.perf_counter() - start)
    simulated = data.time - start_state[0]
    return Rate(
        model=name,
        simulated_s=simulated,
        wall_s=float(np.median(walls)),
        timestep_s=model.opt.timestep,
        integrator=mujoco.mjtIntegrator(model.opt.integrator).name.removeprefix("mjINT_"),
        nv=model.nv,
        muscles=model.nu,
        stopped=stopped,
    )


def _state(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    state = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_INTEGRATION))
    mujoco.mj_getState(model, data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
    return state


def _steps(
    model: mujoco.MjModel, data: mujoco.MjData, steps: int, steps_per_draw: int, rng: np.random.Generator
) -> str | None:
    for k in range(steps):
        if k % steps_per_draw == 0:
            data.ctrl[:] = rng.uniform(0.0, 1.0, model.nu)
        mujoco.mj_step(model, data)
        if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
            return f"non-finite state at t = {data.time:.4f} s"
    return None


def ms41_module6_7(simulated_s: float) -> tuple[Rate, Rate]:
    """The converted ms41 module 6/7 model as a user steps it (the fit runs once if it is not cached), and
    the same model in MuJoCo alone."""
    import upexdyn_mj
    from upexdyn_mj.harness.experiments import load_experiment, load_family
    from upexdyn_mj.harness.models import fitted_spec, fitted_spec_path
    from upexdyn_mj.harness.run import Request
    from upexdyn_mj.runtime.mujoco_warnings import quiet

    source = Request(experiment=load_experiment("module7_reach"), family=load_family("ms41")).model_path()
    fitted_spec(source, announce=print)
    model = upexdyn_mj.load(fitted_spec_path(source), moving_slides=False)
    data = mujoco.MjData(model)
    with quiet(), upexdyn_mj.installed(model, data):
        upexdyn_mj.equilibrate(model, data)
        ours = drive("ms41 module 6/7", model, data, simulated_s)
    with quiet():
        alone = drive("ms41 module 6/7 in MuJoCo alone (no callbacks)", model, mujoco.MjData(model), simulated_s)
    return ours, alone


def myoarm(simulated_s: float) -> Rate | str:
    """MyoSuite's myoArm in plain MuJoCo, or why it cannot run here."""
    try:
        import myo_sim
    except ImportError:
        return "myoArm skipped: myo-sim is not installed (pip install -e '.[peer]')"
    from upexdyn_mj.runtime.mujoco_warnings import quiet

    # myo-sim's note (and MuJoCo's) on how it composes the spec: nothing a rate depends on
    with warnings.catch_warnings(), quiet():
        warnings.simplefilter("ignore", UserWarning)
        model = myo_sim.load_model("myoarm")
        return drive(f"myoArm (myo-sim {myo_sim.__version__})", model, mujoco.MjData(model), simulated_s)


def describe(rate: Rate) -> str:
    stopped = f", stopped: {rate.stopped}" if rate.stopped else ""
    return (
        f"{rate.model}: {rate.per_wall_s:.3g} simulated s per s ({rate.step_us:.0f} us per "
        f"{1e3 * rate.timestep_s:g} ms {rate.integrator} step; nv {rate.nv}, {rate.muscles} muscles{stopped})"
    )


def limits(ours: Rate, alone: Rate, peer: Rate) -> str:
    """What bounds the ratio: MuJoCo's own step at this model's integrator, and the callbacks' share."""
    callbacks_us = ours.step_us - alone.step_us
    return (
        f"MuJoCo alone would be at {alone.per_wall_s / peer.per_wall_s:.2g}x myoArm's rate ({alone.step_us:.0f} us "
        f"per {1e3 * alone.timestep_s:g} ms {alone.integrator} step against myoArm's {peer.step_us:.0f} us per "
        f"{1e3 * peer.timestep_s:g} ms); the muscles and OpenSim's paths add {callbacks_us:.0f} us per step "
        f"({callbacks_us / ours.step_us:.0%} of it)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--ms41-s", type=float, default=1.0, help="simulated seconds of ms41 module 6/7")
    parser.add_argument("--myoarm-s", type=float, default=10.0, help="simulated seconds of myoArm")
    args = parser.parse_args()
    (ours, alone), peer = ms41_module6_7(args.ms41_s), myoarm(args.myoarm_s)
    print(describe(ours))
    print(describe(alone))
    print(peer if isinstance(peer, str) else describe(peer))
    if not isinstance(peer, str):
        print(f"ratio: {ours.per_wall_s / peer.per_wall_s:.3g}x myoArm's rate; {limits(ours, alone, peer)}")


if __name__ == "__main__":
    main()
