"""Where a muscle run's time goes: one MuJoCo evaluation taken apart, for the gravity experiments.

Per experiment (module 2 or 3, ``--joint``, ``--family``): the locked model's size
(degrees of freedom, equalities, tendons, sites), the microseconds of each stage
of ``mj_forward`` (RK4 evaluates it four times a step) with the runtime's
callbacks installed, the muscles' share (``mj_fwdActuation`` with and without
them), and the best of ``--repeat`` simulations of the experiment (``wall_s``
as the harness reports it), with the ``none`` run (no callbacks) beside it.

On a shared machine time the variants in one session, interleaved, best of several.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import mujoco

from upexdyn_mj.harness.experiments import experiment_name, load_experiment, load_family
from upexdyn_mj.harness.models import fitted_spec
from upexdyn_mj.harness.mujoco_engine import ExperimentModel, prepare, simulate
from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S
from upexdyn_mj.runtime.install import equilibrate, installed
from upexdyn_mj.runtime.model_info import describe

STAGES: dict[str, Callable[[mujoco.MjModel, mujoco.MjData], None]] = {
    "mj_forward": mujoco.mj_forward,
    "  position": mujoco.mj_fwdPosition,
    "    kinematics": mujoco.mj_kinematics,
    "    tendons": mujoco.mj_tendon,
    "    constraint rows": mujoco.mj_makeConstraint,
    "  velocity": mujoco.mj_fwdVelocity,
    "  actuation (muscles)": mujoco.mj_fwdActuation,
    "  acceleration": mujoco.mj_fwdAcceleration,
    "  constraint solver": mujoco.mj_fwdConstraint,
}


def _per_call_us(
    function: Callable[[mujoco.MjModel, mujoco.MjData], None],
    model: mujoco.MjModel,
    data: mujoco.MjData,
    calls: int = 2000,
    repeat: int = 3,
) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(calls):
            function(model, data)
        best = min(best, (time.perf_counter() - start) / calls)
    return best * 1e6


def profile(experiment_model: ExperimentModel, activation: float | None) -> dict[str, float]:
    """Microseconds per call of each of :data:`STAGES` at the initial state, muscles passive."""
    model = experiment_model.model
    data = mujoco.MjData(model)
    data.qpos[:] = experiment_model.initial_qpos
    with installed(model, data):
        data.ctrl[:] = 0.0
        equilibrate(model, data, activation)
        out = {name: _per_call_us(stage, model, data) for name, stage in STAGES.items()}
    mujoco.mj_forward(model, data)
    out["  actuation without callbacks"] = _per_call_us(mujoco.mj_fwdActuation, model, data)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--joint", action="append", choices=["shoulder", "elbow", "wrist"])
    parser.add_argument("--module", type=int, default=2, choices=[2, 3])
    parser.add_argument("--family", default="ms41")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    family = load_family(args.family)
    for joint in args.joint or ["shoulder", "elbow"]:
        experiment = load_experiment(experiment_name(joint, {2: "passive", 3: "identical"}[args.module]))
        spec = fitted_spec(family.model_path(experiment.model))
        info = describe(spec)
        values = {c: info.coordinates[c].to_internal(v) for c, v in experiment.pose.items()}
        ex = prepare(spec, free=experiment.free, values=values, timestep_s=experiment.timestep_s or MUSCLE_TIMESTEP_S)
        m = ex.model
        print(
            f"{experiment.name} [{args.family}]: nv {m.nv}, equalities {m.neq}, tendons {m.ntendon} "
            f"({m.nwrap} path elements), sites {m.nsite}, geoms {m.ngeom}, muscles {m.nu} "
            f"({len(ex.idle_muscles)} idle ones left out)"
        )
        for name, us in profile(ex, experiment.initial_activation).items():
            print(f"  {name:32} {us:8.2f} us")
        simulate(ex, duration_s=0.01, muscles="passive", activation=experiment.initial_activation)  # first calls
        for muscles in ("passive", "none"):
            walls = [
                simulate(
                    ex, duration_s=experiment.duration_s, muscles=muscles, activation=experiment.initial_activation
                ).wall_s
                for _ in range(args.repeat)
            ]
            print(
                f"  {experiment.duration_s:g} s simulated, muscles {muscles}: best {min(walls):.3f} s wall "
                f"of {', '.join(f'{w:.3f}' for w in walls)}"
            )


if __name__ == "__main__":
    main()
