"""The models OpenSim-path runs step: their size, what preparing them costs and what a step costs, with the
moving path points' slides and without them (issue 20, "No dynamics the engine does not need").

Per experiment (``--experiment``, default module 2 elbow, module 4 elbow, module 2 shoulder and the reach,
ms41): degrees of freedom, equalities and bodies of the prepared model both ways, the best of ``--repeat``
times of ``prepare`` (locking, compiling, leaving out the idle muscles), and the best of ``--repeat`` rounds
of ``--steps`` RK4 steps from the start pose, muscles passive on OpenSim's paths (and without muscles:
MuJoCo's own share), per step. Then the whole module 6/7
model through :func:`upexdyn_mj.load` with every coordinate free, both ways, the same figures at 1 ms.

On a shared machine time the variants in one session, interleaved (this script does), best of several.
"""

from __future__ import annotations

import argparse
import contextlib
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

import upexdyn_mj
from converters.mjcf.save import save_mjcf
from upexdyn_mj.harness.experiments import load_experiment, load_family
from upexdyn_mj.harness.models import writer_spec
from upexdyn_mj.harness.mujoco_engine import ExperimentModel, prepare
from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S
from upexdyn_mj.harness.subject import read_subject
from upexdyn_mj.runtime.install import equilibrate, installed
from upexdyn_mj.runtime.model_info import describe

EXPERIMENTS = ("module2_elbow", "module4_elbow", "module2_shoulder", "module7_reach")


def _step_costs(
    models: dict[bool, mujoco.MjModel],
    starts: dict[bool, np.ndarray],
    activation: float | None,
    steps: int,
    repeat: int,
    muscles: bool = True,
) -> dict[bool, float]:
    """Best seconds per ``mj_step`` of each model, muscles passive on OpenSim's paths (``muscles``; else the
    restraints alone: MuJoCo's own share) from ``starts`` (qpos), over ``repeat`` rounds of ``steps`` steps
    taken in turn (a load spike spoils a round, not a variant)."""
    datas = {k: mujoco.MjData(m) for k, m in models.items()}
    state = mujoco.mjtState.mjSTATE_FULLPHYSICS
    saved = {}
    best = dict.fromkeys(models, float("inf"))
    with contextlib.ExitStack() as stack:
        for k, model in models.items():
            data = datas[k]
            data.qpos[:] = starts[k]
            stack.enter_context(installed(model, data, muscles=muscles))
            if muscles:
                equilibrate(model, data, activation)
            saved[k] = np.empty(mujoco.mj_stateSize(model, state))
            mujoco.mj_getState(model, data, saved[k], state)
            mujoco.mj_step(model, data)  # first calls
        for _ in range(repeat):
            for k, model in models.items():
                data = datas[k]
                mujoco.mj_setState(model, data, saved[k], state)
                start = time.perf_counter()
                for _ in range(steps):
                    mujoco.mj_step(model, data)
                best[k] = min(best[k], (time.perf_counter() - start) / steps)
    return best


def experiment_rows(name: str, family_name: str, steps: int, repeat: int) -> None:
    experiment = load_experiment(name)
    path = load_family(family_name).model_path(experiment.model)
    spec = writer_spec(read_subject(path).osim)  # as harness.run does for OpenSim's paths
    info = describe(spec)
    values = {c: info.coordinates[c].to_internal(v) for c, v in experiment.pose.items()}
    step = experiment.timestep_s or MUSCLE_TIMESTEP_S
    prepared: dict[bool, ExperimentModel] = {}
    timings: dict[bool, float] = {}
    for _ in range(repeat):  # interleaved: the two variants see the same load
        for slides in (True, False):
            start = time.perf_counter()
            prepared[slides] = prepare(spec, free=experiment.free, values=values, timestep_s=step, moving_slides=slides)
            timings[slides] = min(timings.get(slides, float("inf")), time.perf_counter() - start)
    models, starts = {k: e.model for k, e in prepared.items()}, {k: e.initial_qpos for k, e in prepared.items()}
    costs = _step_costs(models, starts, experiment.initial_activation, steps, repeat)
    bare = _step_costs(models, starts, None, steps, repeat, muscles=False)
    for slides in (True, False):
        m = prepared[slides].model
        print(
            f"{name} [{family_name}] {'with' if slides else 'without'} slides: nv {m.nv}, equalities {m.neq}, "
            f"bodies {m.nbody}, muscles {m.nu}; prepare {timings[slides] * 1e3:.0f} ms; "
            f"{costs[slides] * 1e6:.0f} us per {m.opt.timestep:g} s RK4 step (passive, OpenSim's paths), "
            f"{bare[slides] * 1e6:.0f} us without muscles"
        )


def whole_model_rows(family_name: str, steps: int, repeat: int) -> None:
    path = load_family(family_name).model_path("module6_7")
    with tempfile.TemporaryDirectory() as folder:
        mjcf = save_mjcf(writer_spec(read_subject(path).osim), Path(folder) / "module6_7.xml")
        models = {slides: upexdyn_mj.load(mjcf, moving_slides=slides) for slides in (True, False)}
    for model in models.values():
        model.opt.timestep, model.opt.integrator = 1e-3, mujoco.mjtIntegrator.mjINT_RK4
    # the file's default pose (its keyframe, which MuJoCo keeps in step with deleted joints), else qpos0
    starts = {k: (m.key("default").qpos.copy() if m.nkey else m.qpos0.copy()) for k, m in models.items()}
    costs = _step_costs(models, starts, None, steps, repeat)
    bare = _step_costs(models, starts, None, steps, repeat, muscles=False)
    for slides, model in models.items():
        print(
            f"module6_7 [{family_name}] through load(moving_slides={slides}), every coordinate free: nv {model.nv}, "
            f"equalities {model.neq}, bodies {model.nbody}; {costs[slides] * 1e6:.0f} us per 1 ms RK4 step, "
            f"{1e-3 / costs[slides]:.3f} simulated s per s; {bare[slides] * 1e6:.0f} us without muscles"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--experiment", action="append", choices=EXPERIMENTS)
    parser.add_argument("--family", default="ms41")
    parser.add_argument("--steps", type=int, default=100, help="steps per timed round")
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--no-whole-model", action="store_true")
    args = parser.parse_args()
    for name in args.experiment or EXPERIMENTS:
        experiment_rows(name, args.family, args.steps, args.repeat)
    if not args.no_whole_model:
        whole_model_rows(args.family, args.steps, args.repeat)


if __name__ == "__main__":
    main()
