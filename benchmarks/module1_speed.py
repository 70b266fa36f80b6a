"""Module 1 speed and step-size benchmark: MuJoCo against OpenSim 4.6 on the same experiments.

Prints, per joint and family, the wall time of a 5 s run in MuJoCo (RK4, 1 ms)
and in OpenSim 4.6 (RK-Merson, accuracy 1e-5), their ratio, and how much
halving MuJoCo's step changes the result (RMSE between the two runs).
"""

from __future__ import annotations

import time

import numpy as np

from converters.mjcf import write_mjcf
from converters.osim import read_osim
from upexdyn_mj import opensim_engine
from upexdyn_mj.harness.experiments import JOINT_EXPERIMENTS, load_experiment, load_family
from upexdyn_mj.harness.mujoco_engine import prepare, simulate
from upexdyn_mj.runtime.model_info import describe

TARGET_WALL_S = 0.2


def main() -> None:
    print(f"{'family':12} {'joint':9} {'mujoco_s':>9} {'opensim_s':>9} {'ratio':>7} {'dt/2 change deg':>16}")
    for family_name in ("ms41", "schutte2014"):
        family = load_family(family_name)
        for joint, name in JOINT_EXPERIMENTS.items():
            experiment = load_experiment(name)
            path = family.model_path(experiment.model)
            spec = write_mjcf(read_osim(path)).spec
            info = describe(spec)
            values = {c: info.coordinates[c].to_internal(v) for c, v in experiment.pose.items()}
            ex = prepare(spec, free=experiment.free, values=values)
            simulate(ex, duration_s=0.01)  # warm the JIT-compiled callback once
            walls = []
            for _ in range(5):
                start = time.perf_counter()
                run = simulate(ex, duration_s=experiment.duration_s)
                walls.append(time.perf_counter() - start)
            half = simulate(
                prepare(spec, free=experiment.free, values=values, timestep_s=0.0005), duration_s=experiment.duration_s
            )
            c = experiment.free[0]
            fine = np.interp(run.time_s, half.time_s, half.coordinates[c])
            change = float(np.degrees(np.sqrt(np.mean((run.coordinates[c] - fine) ** 2))))
            os_run = opensim_engine.run_forward(
                path, free=experiment.free, pose=values, duration_s=experiment.duration_s
            )
            mj = min(walls)
            flag = "" if mj <= TARGET_WALL_S else "  (over the 0.2 s goal)"
            print(
                f"{family_name:12} {joint:9} {mj:9.3f} {os_run.wall_s:9.3f} {os_run.wall_s / mj:7.1f} "
                f"{change:16.5f}{flag}"
            )


if __name__ == "__main__":
    main()
