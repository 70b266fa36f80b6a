"""Read and write OpenSim Storage files (``.sto`` / ``.mot``).

An OpenSim Storage file is a text header terminated by a line ``endheader``,
followed by one line of column labels (the first is ``time``) and one line of
numbers per row.  Two header dialects exist and both are read here:

* old style (OpenSim <= 3.3 ``Storage``): an optional first line holding the
  table name (``Coordinates``, ``controls``, ...), then ``version=1``,
  ``nRows=``, ``nColumns=``, ``inDegrees=yes|no``; SIMM ``.mot`` exports put
  free text (``# SIMM Motion File Header:``, ``name ...``, ``range ...``) in the
  header as well;
* new style (OpenSim >= 4 ``STOFileAdapter``): ``DataType=double``,
  ``version=3``, ``OpenSimVersion=4.x``, ``inDegrees=no`` (optional), column
  labels that are state paths such as ``/jointset/radiocarpal/flexion/value``.

Units: ``time_s`` is in seconds.  Column values are returned exactly as stored;
``Table.in_degrees`` reports the file's ``inDegrees`` flag (``None`` when the
header has none).  The flag applies to *rotational* coordinates only: OpenSim
writes coupled coordinates (e.g. the 4.1 MoBL-ARMS wrist ``flexion`` and
``deviation``, whose joint axes use SimmSplines) in radians even in a file
flagged ``inDegrees=yes``, and translations are always in metres.  Converting
is therefore the caller's job (see the benchmark spec).

Parsing rules: lines may end in LF or CRLF; header lines are stripped of
surrounding whitespace (the release's files carry trailing tabs); the label
line is split on tabs when it contains one, otherwise on any whitespace; data
lines are split on any whitespace.  ``nRows``/``nColumns`` are kept in
``Table.header`` but not enforced (SIMM exports count differently).  Errors in
the file (no ``endheader``, no label line, a ragged or non-numeric row, a first
label other than ``time``, duplicate labels) raise ``ValueError`` naming the
file and the 1-based line number.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from upexdyn_mj.errors import InputError

__all__ = ["Table", "read_storage", "write_storage", "refuse_non_finite"]

PathLike = str | os.PathLike[str]


@dataclass(frozen=True)
class Table:
    """A time series read from an OpenSim Storage file.

    Attributes:
        time_s: sample times in seconds, shape (n,).
        columns: column label -> values, each shape (n,), in the file's units.
        in_degrees: the header's ``inDegrees`` flag (None if absent).
        header: ``key=value`` header entries (key -> value, both stripped);
            the old-style name line is stored under ``"name"``.
    """

    time_s: np.ndarray
    columns: dict[str, np.ndarray]
    in_degrees: bool | None
    header: dict[str, str] = field(default_factory=dict)

    @property
    def labels(self) -> list[str]:
        """Column labels in file order (without ``time``)."""
        return list(self.columns)

    def coordinate(self, name: str) -> np.ndarray:
        """Values of coordinate ``name`` (file units), shape (n,).

        Matches a column labelled exactly ``name`` first, otherwise a state
        path ending in ``/<name>/value`` (e.g. ``/jointset/radiocarpal/
        flexion/value`` for ``flexion``).

        Raises:
            KeyError: no column, or several path columns, match ``name``.
        """
        if name in self.columns:
            return self.columns[name]
        suffix = f"/{name}/value"
        hits = [lab for lab in self.columns if lab.endswith(suffix)]
        if len(hits) == 1:
            return self.columns[hits[0]]
        if len(hits) > 1:
            raise KeyError(f"coordinate {name!r} is ambiguous: {hits}")
        raise KeyError(f"no column for coordinate {name!r}; available: {self.labels}")


def _fail(path: PathLike, line_no: int, message: str) -> InputError:
    """The error of every malformed-file condition: a user's file, so an :class:`InputError` (a ValueError)."""
    return InputError(f"{os.fspath(path)}:{line_no}: {message}")


def _parse_header(path: PathLike, lines: list[str]) -> tuple[dict[str, str], int]:
    """Parse header lines up to ``endheader``.

    Returns:
        (header dict, index of the first line after ``endheader``).
    """
    header: dict[str, str] = {}
    for i, raw in enumerate(lines):
        line = raw.strip()
        if line.lower() == "endheader":
            return header, i + 1
        if "=" in line:
            key, _, value = line.partition("=")
            header[key.strip()] = value.strip()
        elif i == 0 and line:
            header["name"] = line
    raise _fail(path, len(lines), "no 'endheader' line found")


def _parse_in_degrees(header: Mapping[str, str]) -> bool | None:
    """Interpret the ``inDegrees`` header entry (None when absent)."""
    value = header.get("inDegrees")
    if value is None:
        return None
    return value.strip().lower() in ("yes", "true", "1")


def _split_labels(line: str) -> list[str]:
    """Split the column-label line: on tabs if present, else on whitespace."""
    text = line.strip("\r\n")
    if "\t" in text:
        return [lab.strip() for lab in text.split("\t") if lab.strip()]
    return text.split()


def _find_labels(path: PathLike, lines: list[str], start: int) -> tuple[list[str], int]:
    """Locate the label line (first non-blank line at or after ``start``).

    Returns:
        (labels, index of the first data line).
    """
    for i in range(start, len(lines)):
        if lines[i].strip():
            labels = _split_labels(lines[i])
            if labels[0].lower() != "time":
                raise _fail(path, i + 1, f"first column label is {labels[0]!r}, expected 'time'")
            if len(set(labels)) != len(labels):
                dups = sorted({x for x in labels if labels.count(x) > 1})
                raise _fail(path, i + 1, f"duplicate column labels {dups}")
            return labels, i + 1
    raise _fail(path, len(lines), "no column-label line after 'endheader'")


def _parse_rows(path: PathLike, lines: list[str], start: int, n_cols: int) -> np.ndarray:
    """Parse the numeric rows; returns an array of shape (n_rows, n_cols)."""
    rows: list[list[float]] = []
    for i in range(start, len(lines)):
        fields = lines[i].split()
        if not fields:
            continue
        if len(fields) != n_cols:
            raise _fail(path, i + 1, f"row has {len(fields)} values, expected {n_cols}")
        try:
            rows.append([float(x) for x in fields])
        except ValueError as exc:
            raise _fail(path, i + 1, f"non-numeric value ({exc})") from None
    return np.asarray(rows, dtype=float).reshape(len(rows), n_cols)


def read_storage(path: PathLike) -> Table:
    """Read an OpenSim ``.sto``/``.mot`` file (old or new header style).

    Args:
        path: file to read.

    Returns:
        A :class:`Table`; ``time_s`` in seconds, columns in file units.

    Raises:
        ValueError: malformed file (message names file and line number).
        OSError: the file cannot be read.
    """
    with open(path, encoding="utf-8", errors="replace", newline=None) as fh:
        lines = fh.read().splitlines()
    header, after_header = _parse_header(path, lines)
    labels, first_data = _find_labels(path, lines, after_header)
    data = _parse_rows(path, lines, first_data, len(labels))
    columns = {lab: data[:, j].copy() for j, lab in enumerate(labels) if j}
    return Table(
        time_s=data[:, 0].copy(),
        columns=columns,
        in_degrees=_parse_in_degrees(header),
        header=header,
    )


def refuse_non_finite(path: PathLike, time_s: np.ndarray, columns: Mapping[str, np.ndarray]) -> None:
    """:class:`InputError` naming the file, column, data row and time of the first NaN or infinity in
    ``columns`` (each shaped like ``time_s``, the file's rows in order): an input a run would carry into
    MuJoCo, where it ends as an unstable run far from its cause."""
    for label, values in columns.items():
        bad = ~np.isfinite(np.asarray(values, dtype=float))
        if bad.any():
            row = int(np.argmax(bad))
            at = f" (t = {time_s[row]:g} s)" if label != "time" and np.isfinite(time_s[row]) else ""
            raise InputError(
                f"{os.fspath(path)}: column {label!r}, data row {row + 1}{at}: {values[row]} is not a finite number"
            )


def _check_write_args(time_s: np.ndarray, columns: Mapping[str, np.ndarray], name: str) -> dict[str, np.ndarray]:
    """Validate shapes and labels for :func:`write_storage`."""
    if time_s.ndim != 1:
        raise ValueError(f"time_s must be 1-D, got shape {time_s.shape}")
    if "\n" in name or "\r" in name or "=" in name or not name.strip():
        raise ValueError(f"invalid table name {name!r}")
    out: dict[str, np.ndarray] = {}
    for label, values in columns.items():
        arr = np.asarray(values, dtype=float)
        if arr.shape != time_s.shape:
            raise ValueError(f"column {label!r} has shape {arr.shape}, expected {time_s.shape}")
        if not label or label.lower() == "time" or any(c.isspace() for c in label):
            raise ValueError(f"invalid column label {label!r}")
        out[label] = arr
    return out


def write_storage(
    path: PathLike,
    time_s: np.ndarray,
    columns: Mapping[str, np.ndarray],
    *,
    in_degrees: bool,
    name: str,
    overwrite: bool = False,
) -> Path:
    """Write an old-style (``version=1``) OpenSim Storage file.

    Args:
        path: destination file.
        time_s: sample times in seconds, shape (n,).
        columns: label -> values, each shape (n,); labels must not contain
            whitespace and must not be ``time``.
        in_degrees: value of the ``inDegrees`` header flag; the values are
            written as given (no conversion).
        name: table name written on the first header line.
        overwrite: replace an existing file (default: refuse).

    Returns:
        The path written.

    Raises:
        FileExistsError: ``path`` exists and ``overwrite`` is False.
        ValueError: bad shapes, labels or name.
    """
    t = np.asarray(time_s, dtype=float)
    cols = _check_write_args(t, columns, name)
    head = [
        name.strip(),
        "version=1",
        f"nRows={t.size}",
        f"nColumns={len(cols) + 1}",
        f"inDegrees={'yes' if in_degrees else 'no'}",
        "endheader",
        "\t".join(["time", *cols]),
    ]
    data = np.column_stack([t, *cols.values()]) if cols else t[:, None]
    # tolist: Python floats, whose repr is the shortest that reads back exactly, without one float() per numpy
    # scalar (a module 2 run's 5,001 rows of 47 states: 0.38 s before, 0.36 s; repr itself is the rest)
    body = ["\t".join(map(repr, row)) for row in data.tolist()]
    if not overwrite and os.path.lexists(path):
        raise FileExistsError(f"{os.fspath(path)} exists; pass overwrite=True to replace it")
    with open(path, "w" if overwrite else "x", encoding="utf-8", newline="\n") as fh:
        fh.write("\n".join(head + body) + "\n")
    return Path(path)
