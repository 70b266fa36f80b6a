"""The report's tables: fidelity per family, beside the paper's SIMM-vs-OpenSim figures, and timing.

Each table is a header and rows of strings, written as Markdown and HTML by :mod:`.write`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from upexdyn_mj.config import project_root, read_toml
from upexdyn_mj.harness.reference_runs import reference_wall_s
from upexdyn_mj.report.conditions import mark_loaded, reference_loaded, run_load, run_loaded
from upexdyn_mj.report.suite import Entry

__all__ = ["Table", "fidelity_table", "headline_table", "timing_table", "approximation_table", "paper_figure"]

_JOINT_OF = {"shoulder_elv": "shoulder", "elbow_flexion": "elbow", "flexion": "wrist", "deviation": "wrist"}


@dataclass
class Table:
    header: list[str]
    rows: list[list[str]]


@functools.cache
def _paper() -> dict:
    """``reference_results/paper.toml``: committed quotations, read once per process."""
    return read_toml(project_root() / "reference_results" / "paper.toml")


def paper_figure(module: int, coordinate: str) -> str:
    """The paper's SIMM-SD/Fast vs OpenSim figure for a module and coordinate, as printed (or '-')."""
    paper = _paper()
    joint = _JOINT_OF.get(coordinate)
    if module == 1 and joint:
        return f"RMSE {paper['module1'][f'{joint}_rmse_deg']:g}"
    if module == 2 and joint:
        entry = paper["module2"][joint]
        if "simm_more_extended_deg" in entry:
            return f"final {entry['simm_more_extended_deg']:g} more extended"
        return f"final {entry['final_1s_mean_simm_deg']:g} vs {entry['final_1s_mean_opensim_deg']:g}"
    if module == 4 and joint:
        entry = paper["module4"][joint]
        peak = f", max {entry['max_difference_deg']:g}" if "max_difference_deg" in entry else ""
        return f"RMSE {entry['rmse_deg']:g}{peak}"
    if module == 7 and f"{coordinate}_rmse_deg" in paper["module7"]:
        return f"RMSE {paper['module7'][f'{coordinate}_rmse_deg']:g}"
    return "-"


def _score(scores: dict | None) -> str:
    if not scores:
        return "-"
    final = scores["final_mean_deg"] - scores["reference_final_mean_deg"]
    return f"{scores['rmse_deg']:.3g} ({final:+.2g})"


def fidelity_table(entries: list[Entry], family: str, *, paper: bool = True) -> Table:
    """RMSE (final-posture difference) [deg] per experiment and free coordinate of one family; ``paper``:
    the paper's SIMM-vs-OpenSim figure beside each."""
    header = [
        "experiment",
        "coordinate",
        "MuJoCo vs OpenSim 4.6",
        "MuJoCo vs OpenSim 4.6 as is",
        "MuJoCo vs published",
        "OpenSim 4.6 vs published",
        "SIMM vs OpenSim (paper)",
    ]
    rows = []
    for entry in (e for e in entries if e.family == family):
        if entry.outcome is None:
            rows.append([entry.experiment.name, "-", f"failed: {entry.summary or entry.error}", "", "", "", ""])
            continue
        metrics = entry.metrics
        for coordinate, scores in metrics["scores"].items():
            own = metrics.get("opensim_scores", {}).get(coordinate, {})
            rows.append(
                [
                    entry.experiment.name,
                    coordinate,
                    _score(scores.get("opensim")),
                    _score(scores.get("opensim_as_is")),
                    _score(scores.get("published")),
                    _score(own.get("opensim_vs_published")),
                    paper_figure(entry.experiment.module, coordinate) if paper else "-",
                ]
            )
    return Table(header, rows)


def headline_table(entries: list[Entry]) -> Table:
    """Per family and module: the worst RMSE of MuJoCo against OpenSim 4.6 (like for like) and the time."""
    header = ["family", "module", "runs", "worst RMSE vs OpenSim 4.6 [deg]", "MuJoCo wall [s]", "OpenSim 4.6 [s]"]
    rows = []
    for family in dict.fromkeys(e.family for e in entries):
        for module in sorted({e.experiment.module for e in entries if e.family == family}):
            mine = [e for e in entries if e.family == family and e.experiment.module == module]
            rmse = [
                s["opensim"]["rmse_deg"] for e in mine for s in e.metrics.get("scores", {}).values() if s.get("opensim")
            ]
            opensim = [t for e in mine if (t := opensim_wall_s(e)) is not None]
            failed = sum(e.outcome is None for e in mine)
            wall = mark_loaded(
                f"{sum(e.metrics.get('wall_s', 0.0) for e in mine):.1f}", any(run_loaded(e) for e in mine)
            )
            opensim_s = mark_loaded(f"{sum(opensim):.0f}", any(reference_loaded(e) for e in mine))
            rows.append(
                [
                    family,
                    str(module),
                    f"{len(mine)}" + (f" ({failed} failed)" if failed else ""),
                    f"{max(rmse):.3g}" if rmse else "-",
                    wall,
                    opensim_s if opensim and len(opensim) == len(mine) else "-",
                ]
            )
    return Table(header, rows)


def opensim_wall_s(entry: Entry) -> float | None:
    """OpenSim 4.6's wall time for the same run, from the committed reference's provenance."""
    return reference_wall_s(entry.family, entry.experiment.name)


def timing_table(entries: list[Entry]) -> tuple[Table, dict[str, float]]:
    """MuJoCo's and OpenSim 4.6's wall time and real-time factor per run, the paper's Table 5 beside
    them; and the totals."""
    times = _paper()["run_times"]
    header = [
        "run",
        "simulated [s]",
        "MuJoCo sim [s]",
        "MuJoCo process [s]",
        "MuJoCo x real time",
        "other processes [cores]",
        "OpenSim 4.6 [s]",
        "paper OpenSim 2.4 [s]",
        "paper SIMM [s]",
    ]
    rows = []
    totals = {"mujoco_s": 0.0, "process_s": 0.0, "opensim_s": 0.0, "opensim_runs": 0.0, "mujoco_s_same_runs": 0.0}
    for entry in entries:
        if entry.outcome is None:
            continue
        m, e = entry.metrics, entry.experiment
        joint = e.name.split("_", 1)[1]
        paper = times.get(f"module{e.module}", {}).get(joint, {})
        opensim = opensim_wall_s(entry)
        totals["mujoco_s"] += m["wall_s"]
        totals["process_s"] += entry.process_s
        if opensim is not None:
            totals["opensim_s"] += opensim
            totals["opensim_runs"] += 1
            totals["mujoco_s_same_runs"] += m["wall_s"]
        loaded, load = run_loaded(entry), run_load(entry)
        others = f"{load.others_cores:.2f} of {load.cores}" if load and load.others_cores is not None else "-"
        mujoco = [f"{m['wall_s']:.2f}", f"{entry.process_s:.1f}", f"{m['sim_time_s'] / m['wall_s']:.2f}", others]
        rows.append(
            [
                f"{e.name} ({entry.family})",
                f"{m['sim_time_s']:g}",
                *(mark_loaded(c, loaded) for c in mujoco),
                mark_loaded(f"{opensim:.0f}", reference_loaded(entry)) if opensim is not None else "-",
                f"{paper['opensim_s']}" if "opensim_s" in paper else "-",
                f"{paper['simm_s']}" if "simm_s" in paper else "-",
            ]
        )
    return Table(header, rows), totals


def approximation_table(approximated: list) -> Table:  # list[findings.Approximations]; findings imports us
    """One row per approximation of each model file's conversion, and its muscle check."""
    rows = []
    for a in approximated:
        name = f"{a.model.rsplit('/', 1)[-1]} ({a.family})"
        rows += [[name, w["what"], f"{w['max_error']:.3g} {w['unit']}"] for w in a.writer]
        if a.muscles:
            s = a.muscles["summary"]
            measured = (
                f"equilibrium max {s['static_max_pct']:.2g} %, trajectory RMS worst "
                f"{s['dynamic_rms_worst_pct']:.2g} %, max {s['dynamic_max_worst_pct']:.2g} %"
            )
            rows.append(
                [
                    name,
                    f"muscles: {len(a.relaxed)} stiff fibres relaxed at 0.5 ms (backward-Euler point); "
                    "force against OpenSim 4.6's answers",
                    measured,
                ]
            )
        elif a.relaxed:
            rows.append(
                [
                    name,
                    f"muscles: {len(a.relaxed)} stiff fibres relaxed at 0.5 ms",
                    "not measured: no committed OpenSim answers for this file (upexdyn-run muscles)",
                ]
            )
        rows += [[name, f"not converted: {o['kind']} {o['name']}", "-"] for o in a.omitted]
        if a.muscles or a.relaxed:
            rows.append([name, "muscle paths: OpenSim's own (path engine)", "none (exact)"])
    return Table(["model", "approximation", "measured error"], rows)
