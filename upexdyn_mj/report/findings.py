"""The report's findings, each with the numbers the runs (or the conversion's checks) measured.

Three kinds: forces OpenSim 4.6 is run without (the EDCM torus detour), the wrists of the files whose
wrist coordinates are coupled, and every approximation of the conversion with its measured error
(:func:`approximations`, also written as ``approximations.json`` beside the report).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from upexdyn_mj.report.suite import Entry

__all__ = ["findings", "wrist_findings", "approximations", "Approximations", "APPROXIMATIONS_FILE"]

APPROXIMATIONS_FILE = "approximations.json"


def findings(entries: list[Entry], approximations: list[Approximations] | None = None) -> list[str]:
    """The findings the runs support, each with its numbers (only those the runs measured).

    Forces OpenSim 4.6 is run without (the experiment files' ``[opensim_reference]``): where its run
    with them (as is) misses the published one by more than 0.5 deg, the figures both ways and the
    files' reason, once per reason. Then the coupled wrists, the conversion's approximations, and
    every run without a MuJoCo figure, and why.
    """
    by_reason: dict[str, list[str]] = {}
    for entry in entries:
        own = entry.metrics.get("opensim_scores", {})
        for coordinate, scores in entry.metrics.get("scores", {}).items():
            as_is = own.get(coordinate, {}).get("opensim_as_is_vs_published")
            without = own.get(coordinate, {}).get("opensim_vs_published")
            if not (as_is and without and as_is["rmse_deg"] > 0.5):
                continue
            mine = scores.get("opensim_as_is")
            by_reason.setdefault(entry.experiment.opensim_without_why, []).append(
                f"{entry.experiment.name} ({entry.family}) {coordinate}: OpenSim 4.6 as is "
                f"{as_is['rmse_deg']:.3g} deg RMSE off the published run, without "
                f"{', '.join(entry.experiment.opensim_without)} {without['rmse_deg']:.3g} deg"
                + (f"; MuJoCo against OpenSim 4.6 as is {mine['rmse_deg']:.3g} deg" if mine else "")
            )
    out = [f"{why} Measured: {'; '.join(cases)}." for why, cases in by_reason.items()]
    out += wrist_findings(entries)
    out += [a.finding() for a in approximations or []]
    out += [f"{e.experiment.name} ({e.family}) has no MuJoCo figure: {e.error}" for e in entries if e.outcome is None]
    return out


def wrist_findings(entries: list[Entry]) -> list[str]:
    """Per family with wrist runs: how its wrist coordinates are coupled, and what each wrist run gave."""
    out = []
    for family in dict.fromkeys(e.family for e in entries):
        runs = [e for e in entries if e.family == family and e.experiment.name.endswith("_wrist")]
        if not runs or not runs[0].metrics.get("model"):
            continue
        coupling = _wrist_coupling(runs)
        cases = []
        for e in runs:
            if e.outcome is None:
                cases.append(f"{e.experiment.name}: no MuJoCo run ({e.summary or e.error})")
                continue
            figures = []
            for coordinate, scores in e.metrics.get("scores", {}).items():
                like = scores.get("opensim")
                as_is = scores.get("opensim_as_is")
                figure = (
                    f"{coordinate} {like['rmse_deg']:.3g} deg RMSE vs OpenSim 4.6"
                    if like
                    else (f"{coordinate}: no OpenSim 4.6 run to compare ({e.metrics.get('opensim_reference', '')})")
                )
                if as_is:
                    figure += f" ({as_is['rmse_deg']:.3g} as is)"
                figures.append(figure)
            notes = "; ".join(e.metrics.get("engine_notes", []))
            cases.append(f"{e.experiment.name}: {', '.join(figures)}" + (f" [{notes}]" if notes else ""))
        if coupling:
            out.append(f"The {family} wrist: {coupling} Measured: {'; '.join(cases)}.")
    return out


def _wrist_coupling(runs: list[Entry]) -> str:
    """What the family's model file says of its wrist: coupled coordinates, what follows them and how exactly
    MuJoCo's joint equalities reproduce that (the writer's own fit, measured over the coordinate's range)."""
    from converters.mjcf.coupling import plan_joints
    from converters.osim import read_osim

    model = read_osim(runs[0].metrics["model"])
    free = {c for e in runs for c in e.experiment.free}
    names = [c.name for c in model.coordinates if c.name in free]
    coupled = [c for c in names if model.coordinate(c).motion_type.value == "coupled"]
    followers = [f"{k.dependent} = f({k.independent})" for k in model.couplers if k.independent in names]
    if not coupled and not followers:
        return ""
    text = (
        f"{' and '.join(coupled)} are coupled coordinates (values in rad, as its published files give them)"
        if coupled
        else f"{' and '.join(names)}"
    )
    if followers:
        _, _, couplings = plan_joints(model)
        worst = max((c.max_error for c in couplings if c.root_coordinate in names), default=0.0)
        fit = (
            "exactly (the coupler functions are polynomials of degree 4 or less)"
            if worst == 0.0
            else f"within {worst:.2g} rad (a quartic fit)"
        )
        text += (
            f"; the hand follows through CoordinateCouplerConstraints {', '.join(followers)}, which MuJoCo's "
            f"polynomial joint equalities reproduce {fit}"
        )
    return text + "."


@dataclass
class Approximations:
    """What the conversion of one model file approximates, each with its measured error."""

    model: str
    family: str
    writer: list[dict]
    """the writer's approximations (coupler splines as polynomials, inertia bounds)"""
    omitted: list[dict]
    muscles: dict | None
    """the muscle check against the committed OpenSim 4.6 answers, or None where none match the file"""
    relaxed: list[str]

    def finding(self) -> str:
        worst = max(self.writer, key=lambda a: a["max_error"], default=None)
        text = f"Conversion of {Path(self.model).name} ({self.family}): {len(self.writer)} writer approximations" + (
            f", the largest {worst['what']} ({worst['max_error']:.2g} {worst['unit']})" if worst else ""
        )
        if self.muscles:
            s = self.muscles["summary"]
            text += (
                f"; muscles against OpenSim 4.6's answers: equilibrium force within {s['static_max_pct']:.2g} %, "
                f"trajectory RMS worst {s['dynamic_rms_worst_pct']:.2g} %, with {len(self.relaxed)} stiff "
                "fibres relaxed"
            )
        elif self.relaxed:
            text += f"; {len(self.relaxed)} stiff fibres relaxed, not measured (no committed OpenSim answers)"
        text += f"; {len(self.omitted)} components not converted" if self.omitted else ""
        if self.muscles or self.relaxed:
            text += "; muscle paths: OpenSim's own (the path engine)"
        return text + f". Every item: {APPROXIMATIONS_FILE}."

    def as_dict(self) -> dict:
        return {
            "model": self.model,
            "family": self.family,
            "writer": self.writer,
            "omitted": self.omitted,
            "muscle_check": self.muscles,
            "relaxed_fibers": self.relaxed,
            "paths": "OpenSim's own paths, computed by the path engine (no approximation); checked against "
            "OpenSim 4.6 in CI (tests/test_path_engine_models.py) and by upexdyn-run paths",
        }


def approximations(entries: list[Entry]) -> list[Approximations]:
    """The approximations of every model file the muscle runs used, measured (muscles: against the committed
    OpenSim 4.6 answers, reference_results/opensim46/*/muscle_check.json, where one was made from the file)."""
    from converters.mjcf import compile_spec, write_mjcf
    from converters.osim import read_osim
    from upexdyn_mj.checks.conversion import measure_muscles
    from upexdyn_mj.harness.run import MUSCLE_TIMESTEP_S

    out = []
    files = dict.fromkeys((e.metrics["model"], e.family) for e in entries if e.outcome is not None)
    for model_path, family in files:
        model = read_osim(model_path)
        conversion = write_mjcf(model)
        writer = [
            {"what": a.what, "source": a.source, "max_error": a.max_error, "unit": a.unit}
            for a in conversion.approximations
            if math.isfinite(a.max_error)
        ]
        omitted = [{"kind": k, "name": n, "source": s} for k, n, s in conversion.omitted]
        relaxed, muscles = [], None
        measured = (
            measure_muscles(compile_spec(conversion.spec), Path(model_path), model, None, MUSCLE_TIMESTEP_S)
            if model.muscles
            else None
        )
        if measured is not None:
            relaxed, report = measured
            if report is not None:
                muscles = {
                    "summary": report["summary"],
                    "per_muscle": {
                        n: {k: m[k] for k in ("static_max_pct", "dynamic_rms_pct", "dynamic_max_pct")}
                        for n, m in report["muscles"].items()
                    },
                }
        out.append(Approximations(str(model_path), family, writer, omitted, muscles, relaxed))
    return out
