"""Regenerate the committed OpenSim 4.6 reference runs (``make references``).

For every stock experiment and family, run OpenSim 4.6 and write
``reference_results/opensim46/<family>/<experiment>.sto`` (degrees for every
angle). These are simulation outputs of ours, not copies of release files.
"""

from __future__ import annotations

import argparse
import sys

from upexdyn_mj.harness.experiments import JOINT_EXPERIMENTS, load_experiment, load_family
from upexdyn_mj.harness.reference_runs import write_reference
from upexdyn_mj.harness.run import Request, run

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--family", action="append", default=[])
    parser.add_argument("--experiment", action="append", default=[])
    parser.add_argument("--overwrite", action="store_true")
    parser.add_argument("--as-is", action="store_true",
                        help="also (or, with --only-as-is, only) the as-is runs of experiments that leave forces out")
    parser.add_argument("--only-as-is", action="store_true")
    args = parser.parse_args(argv)
    families = args.family or ["ms41", "schutte2014", "demo"]
    experiments = args.experiment or list(JOINT_EXPERIMENTS.values())
    for family_name in families:
        family = load_family(family_name)
        for name in experiments:
            experiment = load_experiment(name).for_family(family)
            variants = [] if args.only_as_is else [False]
            if (args.as_is or args.only_as_is) and experiment.opensim_without:
                variants.append(True)
            for as_is in variants:
                outcome = run(Request(experiment=experiment, family=family, engine="opensim", as_is=as_is))
                path = write_reference(outcome.time_s, outcome.trajectory_deg, family_name, name,
                                       overwrite=args.overwrite, as_is=as_is)
                print(f"{path}: {outcome.metrics['wall_s']:.2f} s wall", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
