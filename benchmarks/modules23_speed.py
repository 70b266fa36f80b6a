"""Modules 2 and 3 speed and step-size benchmark: MuJoCo against OpenSim 4.6 on the same experiments.

Per family, joint and module: the wall time of the 5 s run in MuJoCo (RK4 at the
experiment's ``timestep_s`` or ``harness.run.MUSCLE_TIMESTEP_S``, muscles passive, fitted paths) and in OpenSim 4.6
(the experiment's comparison run: RK-Merson, accuracy 1e-5, without the forces
its ``[opensim_reference]`` leaves out), their ratio, and the largest change of
the MuJoCo result when the step is halved (goal: under a tenth of the 0.5 deg
figure). ``--modules 2`` limits the run; OpenSim takes minutes in all.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from upexdyn_mj import opensim_engine
from upexdyn_mj.harness.experiments import JOINT_EXPERIMENTS, experiment_name, load_experiment, load_family
from upexdyn_mj.harness.models import fitted_spec
from upexdyn_mj.harness.mujoco_engine import prepare, simulate
from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S
from upexdyn_mj.runtime.model_info import describe

TARGET_WALL_S = 1.0
TARGET_RATIO = 50.0
HALVING_LIMIT_DEG = 0.05


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--modules", default="2,3")
    parser.add_argument("--family", action="append")
    args = parser.parse_args()
    modules = {2: "passive", 3: "identical"}
    print(f"{'family':12} {'experiment':18} {'mujoco_s':>9} {'opensim_s':>9} {'ratio':>7} {'dt/2 max change deg':>20}")
    for family_name in args.family or ["ms41", "schutte2014"]:
        family = load_family(family_name)
        for module in (int(m) for m in args.modules.split(",")):
            for joint in JOINT_EXPERIMENTS:
                experiment = load_experiment(experiment_name(joint, modules[module]))
                path = family.model_path(experiment.model)
                spec = fitted_spec(path)
                info = describe(spec)
                values = {c: info.coordinates[c].to_internal(v) for c, v in experiment.pose.items()}
                step = experiment.timestep_s or MUSCLE_TIMESTEP_S
                ex = prepare(spec, free=experiment.free, values=values, timestep_s=step)
                ex.paths = "mujoco"  # the fitted tendons; benchmarks/paths_choice.py measures the path engine
                activation = experiment.initial_activation
                simulate(ex, duration_s=0.01, muscles="passive", activation=activation)  # JIT, first-call costs
                walls = []
                for _ in range(3):
                    start = time.perf_counter()
                    run = simulate(ex, duration_s=experiment.duration_s, muscles="passive", activation=activation)
                    walls.append(time.perf_counter() - start)
                fine_ex = prepare(spec, free=experiment.free, values=values, timestep_s=step / 2)
                fine_ex.paths = "mujoco"
                half = simulate(fine_ex, duration_s=experiment.duration_s, muscles="passive", activation=activation)
                c = experiment.free[0]
                fine = np.interp(run.time_s, half.time_s, half.coordinates[c])
                change = float(np.degrees(np.max(np.abs(run.coordinates[c] - fine))))
                os_run = opensim_engine.run_forward(
                    path,
                    free=experiment.free,
                    pose=values,
                    duration_s=experiment.duration_s,
                    muscles="passive",
                    disable_forces=experiment.opensim_without,
                    initial_activation=activation,
                )
                mj = min(walls)
                flags = [f"over the {TARGET_WALL_S:g} s goal"] * (mj > TARGET_WALL_S)
                flags += [f"under {TARGET_RATIO:g}x"] * (os_run.wall_s / mj < TARGET_RATIO)
                flags += [f"halving over {HALVING_LIMIT_DEG} deg"] * (change > HALVING_LIMIT_DEG)
                print(
                    f"{family_name:12} {experiment.name:18} {mj:9.3f} {os_run.wall_s:9.2f} "
                    f"{os_run.wall_s / mj:7.1f} {change:20.4f}  {'; '.join(flags)}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
