"""Whether a change of the code leaves every run's results as they were: ``--save DIR`` before, ``--compare DIR`` after.

Each stock experiment of ms41 and schutte2014 (the report's 26 runs) is run in MuJoCo; its ``metrics.json``
without what a rerun always changes (``wall_s``, ``like_for_like_wall_s``, ``machine_load``, ``provenance``) and
its trajectory are kept as JSON. ``--compare`` runs them again and names every run whose numbers differ in any bit
(JSON keeps a float's shortest round-trip form, so equal text is equal bits).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from upexdyn_mj.errors import SimulationFailed
from upexdyn_mj.harness.experiments import load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.request import Request
from upexdyn_mj.harness.run import run

FAMILIES = ("ms41", "schutte2014")
TIMED = ("wall_s", "like_for_like_wall_s", "machine_load", "provenance")
"""what differs from run to run of the same code"""


def results(family: str, name: str) -> dict:
    try:
        outcome = run(Request(experiment=load_experiment(name), family=load_family(family)))
    except SimulationFailed as failure:  # the module 4 wrists: the failure's own account is the result
        return {"failed": str(failure)}
    metrics = {k: v for k, v in outcome.metrics.items() if k not in TIMED}
    return {
        "metrics": metrics,
        "time_s": _floats(outcome.time_s),
        "trajectory_deg": _columns(outcome.trajectory_deg),
        "without_deg": _columns(outcome.without_deg),
        "states": _columns(outcome.states_columns),
    }


def _floats(values) -> list[float]:  # type: ignore[no-untyped-def]
    return [float(v) for v in values]


def _columns(columns: dict) -> dict[str, list[float]]:
    return {name: _floats(values) for name, values in columns.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument("--save", type=Path, help="folder to keep every run's results in")
    action.add_argument("--compare", type=Path, help="folder --save wrote")
    args = parser.parse_args()
    differ = []
    for family in FAMILIES:
        for name in stock_experiments():
            text = json.dumps(results(family, name), indent=0, sort_keys=True)
            stored = (args.save or args.compare) / f"{family}_{name}.json"
            if args.save:
                stored.parent.mkdir(parents=True, exist_ok=True)
                stored.write_text(text)
            elif stored.read_text() != text:
                differ.append(stored.stem)
            print(f"{family} {name}: {'kept' if args.save else 'differs' if stored.stem in differ else 'same'}")
    if args.compare:
        print(f"{len(differ)} runs differ: {', '.join(differ)}" if differ else "every run is the same, bit for bit")


if __name__ == "__main__":
    main()
