"""Generated blocks of the README: a figure there is pasted by the make target that measured it, never typed.

A block lies between ``<!-- NAME: made by make TARGET -->`` and ``<!-- NAME end -->``; everything between is
replaced, so the README never drifts from what was last measured, and the block says when and where that was.
"""

from __future__ import annotations

from pathlib import Path

from upexdyn_mj.harness.provenance import UNKNOWN, provenance
from upexdyn_mj.staging import write_text_whole

__all__ = ["block_markers", "replace_block", "measured_on"]


def block_markers(name: str, target: str) -> tuple[str, str]:
    """The first and last line of block ``name``, which ``make target`` writes."""
    return f"<!-- {name}: made by make {target} -->", f"<!-- {name} end -->"


def replace_block(readme: Path, name: str, target: str, body: str) -> None:
    """Put ``body`` (markdown) between the two marker lines of block ``name`` in ``readme``.

    Raises:
        ValueError: ``readme`` lacks the two lines, or has them out of order (nothing is written).
    """
    start_line, end_line = block_markers(name, target)
    text = readme.read_text()
    start, end = text.find(start_line), text.find(end_line)
    if start < 0 or end < start:
        raise ValueError(f"{readme}: no '{start_line}' ... '{end_line}' lines to put the {name} between")
    # an interrupted write leaves the old README, never half a new one
    write_text_whole(readme, text[:start] + "\n".join([start_line, "", body.strip(), ""]) + "\n" + text[end:])


def measured_on(busy: str) -> str:
    """The sentence a block ends with: when, on what and from which commit it was measured, and ``busy``, how busy
    the machine was meanwhile (:meth:`~upexdyn_mj.harness.machine_load.MachineLoad.describe`)."""
    made = provenance()
    commit = "an unknown commit" if made.commit == UNKNOWN else f"commit {made.commit[:12]} ({made.tree} tree)"
    return f"Measured {made.date_utc[:10]} on {made.cpu_model} ({made.cores} cores), {commit}; {busy}."
