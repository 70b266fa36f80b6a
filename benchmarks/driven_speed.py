"""Driven runs (module 4 EMG, module 7 reach): speed against OpenSim 4.6 on the same run, and step halving.

Per family and experiment, in one run of this script:

- **process**: the median wall time of 3 fresh ``upexdyn-run emg|reach`` processes, the whole
  command as a user runs it (its OpenSim 4.6 reference read from reference_results/, never run);
- **mujoco**: the simulation alone (``wall_s`` of the like-for-like run, in its metrics);
- **opensim**: OpenSim 4.6 on the same inputs (the experiment's comparison run: RK-Merson,
  accuracy 1e-5, the forces its ``[opensim_reference]`` leaves out switched off), integration only;
- the ratio opensim / mujoco, and the figures (RMSE and maximum difference against OpenSim 4.6, like
  for like) at the experiment's step and at half of it: the issue's goal is a change under a tenth
  of each figure.

Goals (issue 10): every module 4 process <= 2 s, the reach <= 3 s, >= 50x faster than OpenSim 4.6.
OpenSim takes 1-3 minutes per module 4 run and 5-10 for the reach; ``--experiment`` limits the run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from upexdyn_mj.harness.experiments import EMG_EXPERIMENTS, REACH_EXPERIMENT, load_experiment, load_family
from upexdyn_mj.harness.reference_runs import recorded_failure, reference_path
from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S, Request, run

PROCESS_GOAL_S = {"module4": 2.0, "module7": 3.0}
RATIO_GOAL = 50.0
COMMANDS = {name: ["emg", "--joint", joint] for joint, name in EMG_EXPERIMENTS.items()}
COMMANDS[REACH_EXPERIMENT] = ["reach"]


def process_wall_s(command: list[str], family: str, repeats: int = 3) -> float:
    cli = Path(sys.executable).with_name("upexdyn-run")
    walls = []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(repeats + 1):  # the first fills numba's cache if it is cold
            start = time.perf_counter()
            subprocess.run(
                [str(cli), *command, "--family", family, "--out", out, "--overwrite"],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            walls.append(time.perf_counter() - start)
    return statistics.median(walls[1:])


def figures(request: Request) -> dict[str, tuple[float, float]]:
    """Per free coordinate (RMSE, max) [deg] of MuJoCo like for like against the committed OpenSim run."""
    metrics = run(request).metrics
    return {
        c: (s["opensim"]["rmse_deg"], s["opensim"]["max_abs_deg"])
        for c, s in metrics["scores"].items()
        if s.get("opensim")
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--family", action="append", help="default: ms41 and schutte2014")
    parser.add_argument("--experiment", action="append", help="default: module4_* and module7_reach")
    parser.add_argument("--paths", default="mujoco", choices=("mujoco", "opensim"), help="MuJoCo's muscle paths")
    parser.add_argument(
        "--no-opensim",
        action="store_true",
        help="take OpenSim 4.6's wall time from the reference's provenance instead of running it",
    )
    args = parser.parse_args()
    print(
        f"{'family':12} {'experiment':17} {'process_s':>9} {'mujoco_s':>8} {'opensim_s':>9} {'ratio':>6}  "
        "figures vs OpenSim 4.6 (RMSE/max deg) at dt and dt/2"
    )
    for family_name in args.family or ["ms41", "schutte2014"]:
        family = load_family(family_name)
        for name in args.experiment or list(COMMANDS):
            experiment = load_experiment(name)
            if (failure := recorded_failure(family_name, name)) is not None:
                print(f"{family_name:12} {name:17} {failure}")
                continue
            if not reference_path(family_name, name).exists():
                print(f"{family_name:12} {name:17} no committed OpenSim 4.6 reference: make references first")
                continue
            process = process_wall_s([*COMMANDS[name], "--paths", args.paths], family_name)
            step = experiment.timestep_s or MUSCLE_TIMESTEP_S
            request = Request(experiment=experiment, family=family, paths=args.paths)
            outcome = run(request)
            mujoco_s = outcome.metrics.get("like_for_like_wall_s", outcome.metrics["wall_s"])
            at_step = {
                c: (s["opensim"]["rmse_deg"], s["opensim"]["max_abs_deg"])
                for c, s in outcome.metrics["scores"].items()
                if s.get("opensim")
            }
            at_half = figures(replace(request, timestep_s=step / 2))
            if args.no_opensim:
                book = json.loads((reference_path(family_name, name).parent / "provenance.json").read_text())
                opensim_s = book[reference_path(family_name, name).name]["wall_s"]
            else:
                opensim_s = run(replace(request, engine="opensim")).metrics["wall_s"]
            module = f"module{experiment.module}"
            flags = [f"process over {PROCESS_GOAL_S[module]:g} s"] * (process > PROCESS_GOAL_S[module])
            flags += [f"under {RATIO_GOAL:g}x"] * (opensim_s / mujoco_s < RATIO_GOAL)
            shown = []
            for c, (rmse, peak) in at_step.items():
                half_rmse, half_peak = at_half[c]
                shown.append(f"{c} {rmse:.3f}/{peak:.3f} -> {half_rmse:.3f}/{half_peak:.3f}")
                if abs(half_rmse - rmse) > 0.1 * rmse or abs(half_peak - peak) > 0.1 * peak:
                    flags.append(f"halving moves {c}'s figures by more than a tenth")
            print(
                f"{family_name:12} {name:17} {process:9.2f} {mujoco_s:8.3f} {opensim_s:9.1f} "
                f"{opensim_s / mujoco_s:6.0f}  {'; '.join(shown)}  {'; '.join(flags)}",
                flush=True,
            )
            print(
                json.dumps(
                    {
                        "family": family_name,
                        "experiment": name,
                        "process_s": process,
                        "mujoco_s": mujoco_s,
                        "opensim_s": opensim_s,
                        "figures": at_step,
                        "figures_half_step": at_half,
                    }
                ),
                file=sys.stderr,
            )


if __name__ == "__main__":
    main()
