"""Regenerate the committed OpenSim 4.6 reference runs (``make references``).

For every stock experiment and family, run OpenSim 4.6 and write
``reference_results/opensim46/<family>/<experiment>.sto`` (degrees for every
angle), and its provenance (OpenSim version, integrator, accuracy, wall time,
date, the model file's SHA-256 and the inputs) in ``provenance.json`` beside it.
These are simulation outputs of ours, not copies of release files.
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import sys
from pathlib import Path

from upexdyn_mj.config import data_root
from upexdyn_mj.errors import OpenSimFailed
from upexdyn_mj.harness.experiments import load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.outcome import Outcome
from upexdyn_mj.harness.reference_runs import failure_path, write_reference
from upexdyn_mj.harness.run import Request, run
from upexdyn_mj.progress import bar
from upexdyn_mj.staging import write_text_whole

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--family", action="append", default=[])
    parser.add_argument("--experiment", action="append", default=[])
    parser.add_argument("--overwrite", action="store_true")
    parser.add_argument(
        "--as-is",
        action="store_true",
        help="also (or, with --only-as-is, only) the as-is runs of experiments that leave forces out",
    )
    parser.add_argument("--only-as-is", action="store_true")
    args = parser.parse_args(argv)
    families = args.family or ["ms41", "schutte2014", "demo"]
    experiments = args.experiment or stock_experiments()
    jobs = []
    for family_name in families:
        family = load_family(family_name)
        for name in experiments:
            experiment = load_experiment(name).for_family(family)
            if experiment.model not in family.models:
                continue  # the demo arm has the module 1 model only
            variants = [] if args.only_as_is else [False]
            if (args.as_is or args.only_as_is) and experiment.opensim_without:
                variants.append(True)
            jobs += [(family_name, family, name, experiment, as_is) for as_is in variants]
    # OpenSim takes from seconds (module 1) to minutes (modules 4 and 7) per run
    for family_name, family, name, experiment, as_is in bar(jobs, desc="OpenSim 4.6 references", unit="run"):
        request = Request(experiment=experiment, family=family, engine="opensim", as_is=as_is)
        try:
            outcome = run(request)
        except OpenSimFailed as exc:  # recorded, so that MuJoCo runs say why there is no reference
            failed = failure_path(family_name, name, as_is=as_is)
            message = " ".join(str(exc).split())  # OpenSim's message spans lines
            write_text_whole(failed, f"{datetime.date.today().isoformat()}: {_portable(message)}\n")
            print(f"{failed}: {exc}", flush=True)
            continue
        path = write_reference(
            outcome.time_s, outcome.trajectory_deg, family_name, name, overwrite=args.overwrite, as_is=as_is
        )
        record_provenance(path, outcome, request.model_path())
        print(f"{path}: {outcome.metrics['wall_s']:.2f} s wall", flush=True)
    return 0


def _portable(text: str) -> str:
    """``text`` with this machine's data folders written as the variables that name them."""
    for root, variable in (("release", "$UPEXDYN_RELEASE"), ("tutorial33", "$UPEXDYN_TUTORIAL33")):
        text = text.replace(str(data_root(root, None)), variable)
    return text


def record_provenance(path: Path, outcome: Outcome, model_path: Path) -> None:
    """How the reference ``path`` was made, under its file name in ``provenance.json`` beside it."""
    book = path.parent / "provenance.json"
    entries = json.loads(book.read_text()) if book.exists() else {}
    metrics = outcome.metrics
    entries[path.name] = {
        "opensim_version": metrics["opensim_version"],
        "integrator": metrics["integrator"],
        "accuracy": metrics["accuracy"],
        "wall_s": round(metrics["wall_s"], 2),
        "date": datetime.date.today().isoformat(),
        "model": Path(model_path).name,
        "model_sha256": hashlib.sha256(Path(model_path).read_bytes()).hexdigest(),
        "forces_off": metrics["forces_off"],
        "start_s": metrics["start_s"],
        "sim_time_s": metrics["sim_time_s"],
        "inputs": {k: _portable(str(v)) for k, v in metrics["inputs"].items()},
        # the machine and its load while OpenSim was timed: the report marks a time taken under load
        "provenance": metrics["provenance"],
        "machine_load": metrics["machine_load"],
    }
    write_text_whole(book, json.dumps(dict(sorted(entries.items())), indent=2) + "\n")


if __name__ == "__main__":
    sys.exit(main())
