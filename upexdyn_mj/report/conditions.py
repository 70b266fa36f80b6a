"""What the report's figures were measured under: the code, software and machine, and how loaded it was.

The runs' ``metrics.json`` record both (:mod:`upexdyn_mj.harness.provenance`,
:mod:`upexdyn_mj.harness.machine_load`); this module reads them back for the report's provenance
block and marks every timing taken while other processes took more than
:data:`~upexdyn_mj.harness.machine_load.LOADED_OTHERS_CORES` of a core.
"""

from __future__ import annotations

import json

from upexdyn_mj.harness.machine_load import LOADED_OTHERS_CORES, MachineLoad
from upexdyn_mj.harness.provenance import Provenance, provenance
from upexdyn_mj.harness.reference_runs import reference_path
from upexdyn_mj.report.suite import Entry

__all__ = [
    "run_load",
    "run_loaded",
    "reference_record",
    "reference_loaded",
    "ratio_loaded",
    "mark_loaded",
    "provenance_lines",
    "LOADED_MARK",
]

LOADED_MARK = " (loaded)"
"""put after a timing taken on a loaded machine"""


def run_load(entry: Entry) -> MachineLoad | None:
    """The machine's load while the run was timed; None for a failed run or one recorded before it was kept."""
    recorded = entry.metrics.get("machine_load")
    return MachineLoad.from_dict(recorded) if recorded else None


def run_loaded(entry: Entry) -> bool:
    """The run was timed on a loaded machine (unmeasured or failed runs are not marked)."""
    load = run_load(entry)
    return load is not None and load.loaded is True


def reference_record(entry: Entry) -> dict | None:
    """The committed OpenSim 4.6 reference's entry in ``provenance.json``: how and when it was made."""
    path = reference_path(entry.family, entry.experiment.name)
    book = path.parent / "provenance.json"
    return json.loads(book.read_text()).get(path.name) if book.exists() else None


def reference_loaded(entry: Entry) -> bool:
    """The reference's OpenSim 4.6 time was taken on a loaded machine, as its record says (references made
    before the load was recorded say nothing, and are not marked)."""
    recorded = (reference_record(entry) or {}).get("machine_load")
    return recorded is not None and MachineLoad.from_dict(recorded).loaded is True


def ratio_loaded(entries: list[Entry]) -> bool:
    """Either side of the MuJoCo-to-OpenSim time ratio holds a timing taken on a loaded machine."""
    timed = [e for e in entries if e.outcome is not None and "wall_s" in (reference_record(e) or {})]
    return any(run_loaded(e) or reference_loaded(e) for e in timed)


def mark_loaded(text: str, loaded: bool) -> str:
    return text + LOADED_MARK if loaded else text


def provenance_lines(entries: list[Entry]) -> list[str]:
    """The report's provenance block: its code, software and machine, the runs' load, and where the OpenSim
    4.6 times come from."""
    made = provenance()
    code, software, machine = made.describe()
    lines = [f"Made at {code}", software, f"Machine: {machine}"]
    commits = {Provenance.from_dict(p).commit for e in entries if (p := e.metrics.get("provenance"))}
    if commits - {made.commit}:
        lines.append(f"Runs made at other commits: {', '.join(sorted(c[:12] for c in commits - {made.commit}))}")
    loads = [(e, load) for e in entries if (load := run_load(e)) is not None]
    loaded = [(e, load) for e, load in loads if load.loaded]
    if not loads:
        return lines + [
            "Machine load while MuJoCo was timed: not recorded by these runs",
            _reference_times(entries, machine),
        ]
    measured = " and ".join(sorted({load.source for _, load in loads}))
    share = LOADED_OTHERS_CORES / made.cores
    line = (
        f"Machine load while MuJoCo was timed (from {measured}): {len(loaded)} of {len(loads)} timings were "
        f"taken on a loaded machine and are marked{LOADED_MARK}: other processes used more than "
        f"{LOADED_OTHERS_CORES:g} core on average ({share:.0%} of this {made.cores}-core machine; this "
        "process's own threads, a run's like-for-like twin among them, do not count)"
    )
    if loaded:
        worst = max(loaded, key=lambda pair: pair[1].others_cores or 0.0)
        line += f"; the most: {worst[0].experiment.name} ({worst[0].family}), {worst[1].describe()}"
    lines.append(line)
    lines.append(_reference_times(entries, machine))
    return lines


def _reference_times(entries: list[Entry], machine: str) -> str:
    """Where OpenSim 4.6's times come from: the committed references' records, their dates and machines."""
    records = [r for e in entries if e.outcome is not None and (r := reference_record(e)) and "wall_s" in r]
    if not records:
        return "OpenSim 4.6 times: none recorded for these runs"
    dates = sorted({str(r.get("date", "undated")) for r in records})
    machines = sorted({Provenance.from_dict(p).describe()[2] for r in records if (p := r.get("provenance"))})
    text = (
        f"OpenSim 4.6 times: from the committed references' records (provenance.json) of {len(records)} runs, "
        f"made {', '.join(dates)}"
    )
    if not machines:
        return text + " on a machine the records do not name: MuJoCo's and OpenSim's times may be two machines'"
    text += f" on {'; '.join(machines)}"
    same = machines == [machine]
    return text + (
        " (the CPU model and cores of this one)" if same else ": MuJoCo's and OpenSim's times are two machines'"
    )
