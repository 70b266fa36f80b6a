"""Where the project stands: every muscle experiment in MuJoCo, with OpenSim's paths and with the fitted
tendons, beside OpenSim 4.6 on this machine; and the ms41 module 6/7 model's rate against MyoSuite's myoArm.

OpenSim 4.6's times come from the references' provenance, recorded on another machine, and machines of
one kind differ by 2x. So one OpenSim run per family is timed again here, in this run (the family's
cheapest muscle run, :data:`RETIMED`), and every recorded time of that family is scaled by here /
recorded: each ratio then compares this machine with itself. Each MuJoCo cell is the simulation's wall
time, its ratio to OpenSim 4.6 here, and the worst coordinate's RMSE against OpenSim 4.6 like for like
and as is.

Writes ``results/benchmark/benchmark.json`` and ``benchmark.md`` (the set whole or not at all);
``--readme README.md`` pastes the table into the README's ``status`` block, with the date and machine.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import peer_rate

from upexdyn_mj.harness.experiments import load_experiment, load_family, stock_experiments
from upexdyn_mj.harness.machine_load import MachineLoad, sample
from upexdyn_mj.harness.reference_runs import recorded_failure, reference_wall_s
from upexdyn_mj.harness.run import Request, run
from upexdyn_mj.report.readme import measured_on, replace_block
from upexdyn_mj.staging import staged_folder

FAMILIES = ("ms41", "schutte2014")
PATHS = ("opensim", "mujoco")
RETIMED = {"ms41": "module3_elbow", "schutte2014": "module3_shoulder"}
"""the OpenSim run timed again per family: its cheapest muscle run with a recorded time (31 s and 7 s)"""
OUTPUTS = ("benchmark.json", "benchmark.md")


@dataclass(frozen=True)
class Scale:
    """OpenSim 4.6 here against the references' machine, from one run timed on both."""

    family: str
    experiment: str
    recorded_s: float
    here_s: float

    @property
    def factor(self) -> float:
        return self.here_s / self.recorded_s


@dataclass(frozen=True)
class Row:
    """One MuJoCo run of one experiment with one kind of muscle path."""

    family: str
    experiment: str
    paths: str
    wall_s: float | None = None
    """simulation wall time [s]"""
    opensim_here_s: float | None = None
    """OpenSim 4.6's recorded time for the run, scaled to this machine [s]"""
    like_for_like_deg: float | None = None
    as_is_deg: float | None = None
    error: str | None = None

    @property
    def ratio(self) -> float | None:
        return self.opensim_here_s / self.wall_s if self.opensim_here_s and self.wall_s else None


def retime(family: str) -> Scale:
    """OpenSim 4.6's time for the family's :data:`RETIMED` run on this machine, beside its recorded time."""
    name = RETIMED[family]
    recorded = reference_wall_s(family, name)
    if recorded is None:
        raise SystemExit(f"reference_results/opensim46/{family}: no recorded wall time for {name}")
    outcome = run(
        Request(experiment=load_experiment(name), family=load_family(family), engine="opensim", compare=False)
    )
    return Scale(family, name, recorded, outcome.metrics["wall_s"])


def _worst(scores: dict, reference: str) -> float | None:
    values = [s[reference]["rmse_deg"] for s in scores.values() if s.get(reference)]
    return max(values) if values else None


def measure(family: str, name: str, scale: Scale) -> list[Row]:
    """The experiment's MuJoCo run with each of :data:`PATHS`, or one row saying why OpenSim has none."""
    if (failure := recorded_failure(family, name)) is not None:
        return [Row(family, name, "-", error=failure)]
    recorded = reference_wall_s(family, name)
    here = recorded * scale.factor if recorded else None
    rows = []
    for paths in PATHS:
        request = Request(experiment=load_experiment(name), family=load_family(family), paths=paths)
        try:
            metrics = run(request).metrics
        except Exception as error:
            rows.append(Row(family, name, paths, error=" ".join(str(error).split())))
            continue
        rows.append(
            Row(
                family,
                name,
                paths,
                metrics["wall_s"],
                here,
                _worst(metrics["scores"], "opensim"),
                _worst(metrics["scores"], "opensim_as_is"),
            )
        )
    return rows


def _times(ratio: float) -> str:
    """A speed ratio to two significant figures below 10 (0.4x: MuJoCo the slower), whole above."""
    return f"{ratio:.2g}x" if ratio < 10 else f"{ratio:.0f}x"


def _cell(row: Row | None) -> str:
    if row is None:
        return "-"
    if row.error is not None:
        return "failed"
    rmse = " / ".join("-" if r is None else f"{r:.3g}" for r in (row.like_for_like_deg, row.as_is_deg))
    ratio = f", {_times(row.ratio)}" if row.ratio else ""
    return f"{row.wall_s:.2f} s{ratio}: {rmse}"


def table(rows: list[Row], scales: list[Scale]) -> str:
    """Per family and experiment: OpenSim 4.6 here, and MuJoCo with each kind of path against it."""
    by_key = {(r.family, r.experiment, r.paths): r for r in rows}
    lines = [
        "| family | experiment | OpenSim 4.6 here [s] | `opensim` paths | `mujoco` paths (fitted) |",
        "|---|---|---|---|---|",
    ]
    for family, name in dict.fromkeys((r.family, r.experiment) for r in rows):
        if (failed := by_key.get((family, name, "-"))) is not None:
            lines.append(f"| {family} | {name} | {failed.error} | | |")
            continue
        here = next((r.opensim_here_s for r in rows if (r.family, r.experiment) == (family, name)), None)
        cells = " | ".join(_cell(by_key.get((family, name, paths))) for paths in PATHS)
        lines.append(f"| {family} | {name} | {f'{here:.0f}' if here else '-'} | {cells} |")
    scaled = "; ".join(
        f"{s.family} {s.experiment} {s.here_s:.1f} s here against {s.recorded_s:.1f} s recorded (x{s.factor:.2f})"
        for s in scales
    )
    return "\n".join(lines) + (
        "\n\nEach cell: MuJoCo's simulation wall time, its ratio to OpenSim 4.6 on this machine, and the worst "
        "coordinate's RMSE against OpenSim 4.6 like for like / as is [deg]. OpenSim 4.6's recorded times are "
        f"scaled to this machine by one run per family timed again here: {scaled}."
    )


def peer_lines(ours: peer_rate.Rate, alone: peer_rate.Rate, peer: peer_rate.Rate | str) -> str:
    lines = [
        f"- {peer_rate.describe(ours)}",
        f"- {peer_rate.describe(alone)}",
        f"- {peer if isinstance(peer, str) else peer_rate.describe(peer)}",
    ]
    if not isinstance(peer, str):
        lines.append(
            f"- ms41 module 6/7 at {ours.per_wall_s / peer.per_wall_s:.2g}x myoArm's rate: "
            f"{peer_rate.limits(ours, alone, peer)}"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--family", action="append", choices=FAMILIES, help="default: both")
    parser.add_argument("--experiment", action="append", help="default: every muscle experiment")
    parser.add_argument("--out", type=Path, default=Path("results/benchmark"))
    parser.add_argument("--readme", type=Path, help="paste the table into this README's status block")
    args = parser.parse_args()
    names = args.experiment or [n for n in stock_experiments() if load_experiment(n).muscles != "none"]
    scales = [retime(family) for family in args.family or FAMILIES]
    start = sample()  # after OpenSim's runs: their child processes would count as other load
    rows = [row for scale in scales for name in names for row in measure(scale.family, name, scale)]
    (ours, alone), peer = peer_rate.ms41_module6_7(1.0), peer_rate.myoarm(10.0)
    load = MachineLoad.between(start, sample())
    text = table(rows, scales) + "\n\nAgainst the peer, in plain MuJoCo steps:\n\n" + peer_lines(ours, alone, peer)
    text += "\n\n" + measured_on(load.describe())
    print(text)
    record = {
        "rows": [asdict(r) for r in rows],
        "scales": [asdict(s) for s in scales],
        "ms41_rate": asdict(ours),
        "ms41_alone_rate": asdict(alone),
        "myoarm_rate": peer if isinstance(peer, str) else asdict(peer),
        "machine_load": load.as_dict(),
    }
    with staged_folder(args.out, OUTPUTS, overwrite=True) as work:
        (work / "benchmark.json").write_text(json.dumps(record, indent=1) + "\n")
        (work / "benchmark.md").write_text("# Where upexdyn-mj stands\n\n" + text + "\n")
    if args.readme:
        replace_block(args.readme, "status", "benchmark", text)


if __name__ == "__main__":
    main()
