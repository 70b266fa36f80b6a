"""MuJoCo's three ways with muscle paths, side by side on every muscle experiment: speed and fidelity.

For each family and experiment of modules 2, 3, 4 and 7, in one run of this script, the MuJoCo run with

- ``mujoco``: the converter's fitted spatial tendons;
- ``opensim/step``: the path engine (OpenSim 4.6's own paths) once per RK4 step, carried over between
  (the default);
- ``opensim/stage``: the path engine at every RK4 evaluation;

each with its simulation wall time [s] and its RMSE against the committed OpenSim 4.6 runs like for
like and as is [deg, worst coordinate], beside OpenSim 4.6's own wall time for the run (from the
references' provenance) and the ratio. Goals (issue 11): module 2 elbow <= 1 s, the EMG runs
<= 2 s; modules 2 and 3 <= 0.5 deg and module 4 <= 1 deg against OpenSim 4.6 as is, every joint.
``--json FILE`` also writes every row; ``--readme README.md`` pastes the table into the README's ``status``
block, with the date and machine.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from upexdyn_mj.harness.experiments import load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.machine_load import MachineLoad, sample
from upexdyn_mj.harness.reference_runs import recorded_failure, reference_wall_s
from upexdyn_mj.harness.run import Request, run
from upexdyn_mj.report.readme import measured_on, replace_block

MODES = {"mujoco": ("mujoco", "step"), "opensim/step": ("opensim", "step"), "opensim/stage": ("opensim", "stage")}
SPEED_GOAL_S = {"module2_elbow": 1.0, "module4_shoulder": 2.0, "module4_elbow": 2.0, "module4_wrist": 2.0}


def _worst(metrics: dict, reference: str) -> float | None:
    values = [s[reference]["rmse_deg"] for s in metrics["scores"].values() if s.get(reference)]
    return max(values) if values else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--family", action="append", help="default: ms41 and schutte2014")
    parser.add_argument("--experiment", action="append", help="default: every muscle experiment")
    parser.add_argument("--mode", action="append", choices=list(MODES), help="default: all three")
    parser.add_argument("--json", type=Path, help="write every row here too")
    parser.add_argument("--readme", type=Path, help="paste the table into this README's status block")
    args = parser.parse_args()
    names = args.experiment or [n for n in stock_experiments() if load_experiment(n).muscles != "none"]
    rows = []
    print(
        f"{'family':12} {'experiment':17} {'paths':14} {'sim_s':>7} {'opensim_s':>9} {'ratio':>6} "
        f"{'like_for_like':>13} {'as_is':>7}  (worst RMSE, deg)"
    )
    start = sample()
    _measure(args, names, rows)
    load = MachineLoad.between(start, sample())
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
    if args.readme:
        replace_block(args.readme, "status", "benchmark", status_table(rows) + "\n\n" + measured_on(load.describe()))


def _measure(args: argparse.Namespace, names: list[str], rows: list[dict]) -> None:
    for family_name in args.family or ["ms41", "schutte2014"]:
        family = load_family(family_name)
        for name in names:
            if (failure := recorded_failure(family_name, name)) is not None:
                print(f"{family_name:12} {name:17} {failure}")
                rows.append({"family": family_name, "experiment": name, "paths": "-", "error": failure})
                continue
            opensim_s = reference_wall_s(family_name, name)
            for mode in args.mode or list(MODES):
                paths, evaluation = MODES[mode]
                request = Request(
                    experiment=load_experiment(name), family=family, paths=paths, path_evaluation=evaluation
                )
                try:
                    metrics = run(request).metrics
                except Exception as error:
                    print(f"{family_name:12} {name:17} {mode:14} failed: {error}", flush=True)
                    rows.append({"family": family_name, "experiment": name, "paths": mode, "error": str(error)})
                    continue
                sim_s = metrics["wall_s"]
                like, as_is = _worst(metrics, "opensim"), _worst(metrics, "opensim_as_is")
                goal = SPEED_GOAL_S.get(name)
                flag = f"  over {goal:g} s" if goal is not None and sim_s > goal else ""
                ratio = f"{opensim_s / sim_s:6.0f}" if opensim_s else f"{'-':>6}"
                print(
                    f"{family_name:12} {name:17} {mode:14} {sim_s:7.2f} {opensim_s or float('nan'):9.1f} {ratio} "
                    f"{like if like is not None else float('nan'):13.4f} "
                    f"{as_is if as_is is not None else float('nan'):7.4f}{flag}",
                    flush=True,
                )
                rows.append(
                    {
                        "family": family_name,
                        "experiment": name,
                        "paths": mode,
                        "sim_s": sim_s,
                        "opensim_s": opensim_s,
                        "rmse_like_for_like_deg": like,
                        "rmse_as_is_deg": as_is,
                        "scores": metrics["scores"],
                    }
                )


def _times(ratio: float) -> str:
    """A speed ratio to two significant figures below 10 (0.4x: MuJoCo the slower), whole above."""
    return f"{ratio:.2g}x" if ratio < 10 else f"{ratio:.0f}x"


def _cell(row: dict | None) -> str:
    """``wall s (ratio to OpenSim 4.6): like for like / as is deg`` of one run, or why there is none."""
    if row is None:
        return "-"
    if "error" in row:
        return "no run"
    rmse = " / ".join("-" if r is None else f"{r:.3g}" for r in (row["rmse_like_for_like_deg"], row["rmse_as_is_deg"]))
    ratio = f", {_times(row['opensim_s'] / row['sim_s'])}" if row["opensim_s"] else ""
    return f"{row['sim_s']:.2f} s{ratio}: {rmse}"


def status_table(rows: list[dict]) -> str:
    """The README's Status table: per family and experiment, each kind of path's run against OpenSim 4.6."""
    by_key = {(r["family"], r["experiment"], r["paths"]): r for r in rows}
    runs = sorted({(r["family"], r["experiment"]) for r in rows}, key=lambda k: (k[0] != "ms41", k))
    lines = [
        "| family | experiment | OpenSim 4.6 recorded [s] | " + " | ".join(f"`{m}` paths" for m in MODES) + " |",
        "|---|---|---|" + "---|" * len(MODES),
    ]
    for family, experiment in runs:
        failed = by_key.get((family, experiment, "-"))
        if failed is not None:
            lines.append(f"| {family} | {experiment} | {failed['error']} |" + " |" * len(MODES))
            continue
        opensim_s = reference_wall_s(family, experiment)
        cells = [_cell(by_key.get((family, experiment, mode))) for mode in MODES]
        lines.append(
            f"| {family} | {experiment} | {f'{opensim_s:.0f}' if opensim_s else '-'} | " + " | ".join(cells) + " |"
        )
    return "\n".join(lines) + (
        "\n\nEach cell: MuJoCo's simulation wall time, its ratio to OpenSim 4.6's recorded "
        "time for the same run, and the worst coordinate's RMSE against OpenSim 4.6 like for "
        "like / as is [deg]."
    )


if __name__ == "__main__":
    main()
