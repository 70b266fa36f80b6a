"""The report's pages: ``index.md`` and an ``index.html`` that opens offline, from one list of blocks.

The headline table comes first; then per family the fidelity table and per experiment its figure
(the run's ``plot.png``: MuJoCo, OpenSim 4.6 like for like and as is, and the published curve, the
RMSE in the legend) and the model at its first and last pose; then the timing table and the
findings, each with its measured numbers.
"""

from __future__ import annotations

import html
import json
import os
from dataclasses import dataclass
from pathlib import Path

from upexdyn_mj.harness.outcome import PICTURE_FILES
from upexdyn_mj.report.conditions import mark_loaded, provenance_lines, ratio_loaded, run_loaded
from upexdyn_mj.report.findings import APPROXIMATIONS_FILE, Approximations, approximations, findings
from upexdyn_mj.report.readme import block_markers, measured_on, replace_block
from upexdyn_mj.report.suite import Entry
from upexdyn_mj.report.tables import Table, approximation_table, fidelity_table, headline_table, timing_table

__all__ = ["write_report", "update_readme", "README_START", "README_END", "REPORT_FILES"]

REPORT_FILES = ("index.md", "index.html", APPROXIMATIONS_FILE, "runs")
"""what a report folder holds: ``upexdyn-run report --overwrite`` replaces all of it"""

_POSES_CAPTION = (
    "The MuJoCo model at the run's first and last pose (bone meshes where the files were found, else "
    "capsules); muscles are drawn along MuJoCo's tendons, which the path engine's runs do not use."
)
README_BLOCK = "results"
README_START, README_END = block_markers(README_BLOCK, "readme-results")


@dataclass
class _Block:
    kind: str  # "h1", "h2", "h3", "p", "table", "image", "poses" (start and end pictures), "list", "link"
    content: object


def _blocks(entries: list[Entry], out: Path, approximated: list[Approximations]) -> list[_Block]:
    timing, totals = timing_table(entries)
    paths = sorted({e.metrics["paths"] for e in entries if e.metrics.get("paths") and e.experiment.muscles != "none"})
    summary = (
        f"{len(entries)} runs in MuJoCo: {totals['mujoco_s']:.1f} s of simulation, "
        f"{totals['process_s']:.1f} s in all" + (f"; muscle paths: {', '.join(paths)}." if paths else ".")
    )
    if totals["opensim_runs"]:
        ratio = totals["opensim_s"] / totals["mujoco_s_same_runs"]
        summary += (
            f" OpenSim 4.6 took {totals['opensim_s']:.0f} s for the {totals['opensim_runs']:.0f} runs whose "
            f"committed reference records its time, which MuJoCo simulated in "
            f"{totals['mujoco_s_same_runs']:.1f} s "
            f"({mark_loaded(f'{ratio:.0f}x', ratio_loaded(entries))})."
        )
    blocks = [
        _Block("h1", "MuJoCo on the MoBL-ARMS benchmark (Saul et al. 2015)"),
        _Block("p", summary),
        _Block("table", headline_table(entries)),
        _Block(
            "p",
            "RMSE and, in brackets, the final-posture difference (mean over the last second) in degrees. "
            "OpenSim 4.6 like for like leaves out what the experiment file's [opensim_reference] says, in "
            "both engines; as is keeps every force.",
        ),
        _Block("h2", "Provenance"),
        _Block("list", provenance_lines(entries)),
    ]
    for family in dict.fromkeys(e.family for e in entries):
        # the paper's figures are MoBL-ARMS's: beside the demo arm they would compare unlike models
        blocks += [
            _Block("h2", f"Family {family}"),
            _Block("table", fidelity_table(entries, family, paper=family != "demo")),
        ]
        for entry in (e for e in entries if e.family == family and e.folder is not None):
            blocks += [
                _Block("h3", f"{entry.experiment.name} ({family})"),
                _Block("image", os.path.relpath(entry.folder / "plot.png", out)),
            ]
            poses = [entry.folder / name for name in PICTURE_FILES]
            if all(p.is_file() for p in poses):
                blocks.append(_Block("poses", [os.path.relpath(p, out) for p in poses]))
    blocks += [
        _Block("h2", "Timing"),
        _Block("table", timing),
        _Block("h2", "Findings"),
        _Block("list", findings(entries, approximated) or ["none measured by these runs"]),
    ]
    if approximated:
        blocks += [
            _Block("h2", "Approximations of the conversion"),
            _Block("table", approximation_table(approximated)),
            _Block("link", (APPROXIMATIONS_FILE, "every item, with its source element and each muscle's figures")),
        ]
    return blocks


def _markdown(blocks: list[_Block]) -> str:
    lines = []
    for b in blocks:
        if b.kind in ("h1", "h2", "h3"):
            lines += ["#" * int(b.kind[1]) + f" {b.content}", ""]
        elif b.kind == "p":
            lines += [str(b.content), ""]
        elif b.kind == "table":
            t: Table = b.content  # type: ignore[assignment]
            lines += ["| " + " | ".join(t.header) + " |", "|" + "---|" * len(t.header)]
            lines += ["| " + " | ".join(c.replace("|", "/") for c in row) + " |" for row in t.rows]
            lines.append("")
        elif b.kind == "image":
            lines += [f"![{Path(str(b.content)).parent.name}]({b.content})", ""]
        elif b.kind == "poses":
            start, end = b.content  # type: ignore[misc]
            lines += [f"![start pose]({start}) ![end pose]({end})", "", _POSES_CAPTION, ""]
        elif b.kind == "list":
            lines += [f"- {item}" for item in b.content] + [""]  # type: ignore[attr-defined]
        elif b.kind == "link":
            target, text = b.content  # type: ignore[misc]
            lines += [f"[{target}]({target}): {text}", ""]
    return "\n".join(lines)


def _html(blocks: list[_Block]) -> str:
    body = []
    for b in blocks:
        if b.kind in ("h1", "h2", "h3"):
            body.append(f"<{b.kind}>{html.escape(str(b.content))}</{b.kind}>")
        elif b.kind == "p":
            body.append(f"<p>{html.escape(str(b.content))}</p>")
        elif b.kind == "table":
            t: Table = b.content  # type: ignore[assignment]
            head = "".join(f"<th>{html.escape(h)}</th>" for h in t.header)
            rows = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in t.rows)
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif b.kind == "image":
            body.append(f'<img src="{html.escape(str(b.content))}" alt="{html.escape(str(b.content))}">')
        elif b.kind == "poses":
            start, end = (html.escape(str(p)) for p in b.content)  # type: ignore[attr-defined]
            body.append(
                f'<div class="poses"><img src="{start}" alt="start pose"><img src="{end}" alt="end pose">'
                f"<p>{html.escape(_POSES_CAPTION)}</p></div>"
            )
        elif b.kind == "list":
            items = "".join(f"<li>{html.escape(i)}</li>" for i in b.content)  # type: ignore[attr-defined]
            body.append(f"<ul>{items}</ul>")
        elif b.kind == "link":
            target, text = (html.escape(str(x)) for x in b.content)  # type: ignore[attr-defined]
            body.append(f'<p><a href="{target}">{target}</a>: {text}</p>')
    style = (
        "body{font-family:sans-serif;max-width:70em;margin:2em auto}table{border-collapse:collapse;"
        "margin:1em 0}td,th{border:1px solid #ccc;padding:2px 6px;font-size:90%}img{max-width:100%}"
        ".poses img{width:32%;margin-right:1%}"
    )
    return (
        f'<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>upexdyn-mj benchmark report</title>'
        f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def write_report(entries: list[Entry], out: Path) -> tuple[Path, Path]:
    """``out/index.md``, ``out/index.html`` (figures referenced relative to ``out``) and
    ``out/approximations.json``."""
    out.mkdir(parents=True, exist_ok=True)
    approximated = approximations(entries)
    (out / APPROXIMATIONS_FILE).write_text(json.dumps([a.as_dict() for a in approximated], indent=2) + "\n")
    blocks = _blocks(entries, out, approximated)
    (out / "index.md").write_text(_markdown(blocks))
    (out / "index.html").write_text(_html(blocks))
    return out / "index.md", out / "index.html"


def update_readme(entries: list[Entry], readme: Path, report: Path) -> None:
    """Put the headline table into the README's results block (:func:`~upexdyn_mj.report.readme.replace_block`).

    Raises:
        ValueError: the README lacks the block's two lines, or has them out of order.
    """
    _, totals = timing_table(entries)
    section = _markdown([_Block("table", headline_table(entries))]).rstrip()
    loaded = sum(run_loaded(e) for e in entries)
    busy = f"{loaded or 'none'} of {len(entries)} runs timed on a loaded machine"
    summary = (
        f"{len(entries)} runs, {totals['mujoco_s']:.0f} s of MuJoCo simulation ({totals['process_s']:.0f} s in "
        f"all); RMSE against the committed OpenSim 4.6 runs, like for like. The full report: `{report}`. "
        + measured_on(busy)
    )
    replace_block(readme, README_BLOCK, "readme-results", section + "\n\n" + summary)
