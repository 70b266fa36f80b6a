"""Actuator controls over time, as OpenSim's ControlSetController applies them.

Two sources, one meaning:

- a controls storage (``.sto``/``.mot``, a ``time`` column and one column per
  actuator): OpenSim's ``ControlSet(Storage)`` makes each column a ControlLinear
  with a node per row, linear between nodes and extrapolated linearly beyond them;
- a ControlSet XML (``ControlLinear`` with ``x_nodes``, ``use_steps``,
  ``extrapolate``, ``default_min``/``default_max``; ``ControlConstant``), such as
  the module 6 CMC controls.

``ControlLinear::getControlValue`` of OpenSim 4.6, checked against the live
``opensim`` package (``tests/test_controls.py``): linear curves interpolate and,
with ``extrapolate``, continue the first or last segment, else hold the end
values; step curves (``use_steps``) take on ``(t[i-1], t[i]]`` the value of node
``i`` and hold the end values whatever ``extrapolate`` says. The controller reads
the control named like the actuator, else ``<actuator>.excitation``, and applies
the value as it is: ``default_min``/``default_max`` are kept here for what reads
them (CMC), not applied. A storage's ``inDegrees`` flag does not apply to controls:
neither ``ControlSet(Storage)`` nor the PrescribedController converts them
(opensim-core 4.6 source), and neither does this module.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.storage import read_storage, refuse_non_finite

__all__ = ["ControlCurve", "Controls", "read_controls", "EXCITATION_SUFFIX"]

EXCITATION_SUFFIX = ".excitation"


@dataclass(frozen=True)
class ControlCurve:
    """One ControlLinear: nodes ``(time_s, value)`` in increasing time."""

    name: str
    time_s: np.ndarray
    value: np.ndarray
    use_steps: bool = False
    extrapolate: bool = True
    default_min: float = 0.0
    default_max: float = 1.0
    bound_nodes: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    """``min_nodes``/``max_nodes`` of the XML where present, as "min"/"max" -> (time_s, value); like the
    defaults, bounds for CMC to read, not applied to the control"""

    def at(self, t_s: float | np.ndarray) -> np.ndarray:
        """The control at times ``t_s`` [s], in the shape of ``t_s``."""
        shape = np.shape(t_s)
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        x, y = self.time_s, self.value
        if len(x) == 1:
            out = np.full(t.shape, y[0])
        elif self.use_steps:
            out = y[np.clip(np.searchsorted(x, t, side="left"), 0, len(x) - 1)]
        else:
            out = np.interp(t, x, y)
            if self.extrapolate:
                before, after = t < x[0], t > x[-1]
                out[before] = y[0] + (t[before] - x[0]) * (y[1] - y[0]) / (x[1] - x[0])
                out[after] = y[-1] + (t[after] - x[-1]) * (y[-1] - y[-2]) / (x[-1] - x[-2])
        return out.reshape(shape)


@dataclass(frozen=True)
class Controls:
    """The controls of a file, by the name of the actuator each drives."""

    source: Path
    curves: dict[str, ControlCurve]

    @property
    def span_s(self) -> tuple[float, float]:
        """The earliest and latest node time of any curve [s]."""
        return (
            min(float(c.time_s[0]) for c in self.curves.values()),
            max(float(c.time_s[-1]) for c in self.curves.values()),
        )

    def at(self, t_s: float | np.ndarray, actuators: Sequence[str]) -> np.ndarray:
        """Controls of ``actuators`` at times ``t_s``: shape ``(len(t_s), len(actuators))``; an actuator
        without a control gets 0, as OpenSim leaves its control at 0."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        out = np.zeros((len(t), len(actuators)))
        for k, name in enumerate(actuators):
            if name in self.curves:
                out[:, k] = self.curves[name].at(t)
        return out

    def check(self, actuators: Iterable[str], start_s: float, end_s: float, *, beyond_s: float = 0.02) -> None:
        """:class:`InputError` for a control that names no actuator, or a run outside the controls' span.

        OpenSim ignores a control that matches no actuator; here it is an error, since a
        misspelt muscle would otherwise run unexcited without a word. A run may go
        ``beyond_s`` past either end, where OpenSim extrapolates (the release's module 4
        runs to 6.52 s on controls that end at 6.505 s).
        """
        known = set(actuators)
        if unknown := sorted(set(self.curves) - known):
            raise InputError(
                f"{self.source}: control {unknown[0]!r} names no actuator of the model; "
                f"actuators: {', '.join(sorted(known))}"
            )
        first, last = self.span_s
        if start_s < first - beyond_s or end_s > last + beyond_s:
            raise InputError(
                f"{self.source}: the controls span {first:g}-{last:g} s, shorter than the run ({start_s:g}-{end_s:g} s)"
            )


_READ: dict[tuple[Path, int, int], Controls] = {}
"""controls read already, by (path, mtime [ns], size): a run checks its controls before any work and reads
them again to run (0.3 s for module 7's CMC controls)"""


def read_controls(path: str | Path) -> Controls:
    """Controls from a ControlSet XML or a controls storage (``.sto``/``.mot``); errors name the file."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such controls file")
    stat = path.stat()
    key = (path, stat.st_mtime_ns, stat.st_size)
    if key not in _READ:
        _READ[key] = _read_controls(path)
    return _READ[key]


def _read_controls(path: Path) -> Controls:
    head = path.read_bytes()[:512].lstrip()
    curves = _from_xml(path) if head.startswith(b"<") else _from_storage(path)
    if not curves:
        raise InputError(f"{path}: no controls in the file")
    return Controls(path, curves)


def _actuator(name: str) -> str:
    """The actuator a control label names: ``BIClong``, ``BIClong.excitation`` or a component path
    ``/forceset/BIClong``, as OpenSim 4.6's PrescribedController accepts it."""
    name = name.rsplit("/", 1)[-1]
    return name[: -len(EXCITATION_SUFFIX)] if name.endswith(EXCITATION_SUFFIX) else name


def _increasing(path: Path, where: str, time_s: np.ndarray) -> None:
    if len(time_s) == 0:
        raise InputError(f"{path}: {where}: no nodes")
    if np.any(np.diff(time_s) <= 0):
        k = int(np.argmax(np.diff(time_s) <= 0)) + 1
        raise InputError(
            f"{path}: {where}: time is not increasing at node {k} ({time_s[k - 1]:g} s then {time_s[k]:g} s)"
        )


def _from_storage(path: Path) -> dict[str, ControlCurve]:
    table = read_storage(path)
    # OpenSim's Storage reads the nRows the header states, not the rows that follow: the release's
    # module 4 shoulder file holds 1307 rows under nRows=1303, and OpenSim ends its controls at row 1303
    rows = len(table.time_s)
    if "nRows" in table.header:
        try:
            rows = min(rows, int(table.header["nRows"]))
        except ValueError as exc:
            raise InputError(f"{path}: header nRows={table.header['nRows']!r} is not a whole number") from exc
    time_s = table.time_s[:rows]
    # OpenSim interpolates between every node, so a NaN anywhere in the rows it reads reaches the run
    refuse_non_finite(path, time_s, {"time": time_s, **{k: v[:rows] for k, v in table.columns.items()}})
    _increasing(path, "time column", time_s)
    # ControlSet(Storage): linear, extrapolated; inDegrees does not apply to controls
    return {_actuator(label): ControlCurve(label, time_s, values[:rows]) for label, values in table.columns.items()}


def _flag(element: etree._Element, tag: str, default: bool) -> bool:
    found = element.find(tag)
    if found is None or found.text is None:
        return default
    return found.text.strip().lower() == "true"


def _number(path: Path, element: etree._Element, tag: str, default: float) -> float:
    found = element.find(tag)
    if found is None or found.text is None:
        return default
    try:
        value = float(found.text)
    except ValueError as exc:
        raise InputError(f"{path}: {element.getroottree().getpath(found)}: not a number: {found.text!r}") from exc
    if not math.isfinite(value):
        raise InputError(
            f"{path}: {element.getroottree().getpath(found)}: {found.text.strip()!r} is not a finite number"
        )
    return value


def _nodes(path: Path, control: etree._Element, tag: str, where: str) -> tuple[np.ndarray, np.ndarray]:
    """(time_s, value) of the ControlLinearNodes under ``tag`` (empty arrays if none)."""
    nodes = control.findall(f"{tag}/ControlLinearNode")
    time_s = np.array([_number(path, n, "t", np.nan) for n in nodes])
    value = np.array([_number(path, n, "value", np.nan) for n in nodes])
    if np.isnan(time_s).any() or np.isnan(value).any():
        raise InputError(f"{path}: {where}/{tag}: a ControlLinearNode lacks <t> or <value>")
    if len(nodes):
        _increasing(path, f"{where}/{tag}", time_s)
    return time_s, value


def _from_xml(path: Path) -> dict[str, ControlCurve]:
    try:
        root = etree.parse(str(path)).getroot()
    except etree.XMLSyntaxError as exc:
        raise InputError(f"{path}: not well-formed XML: {exc}") from exc
    controls = [c for c in root.iterfind(".//ControlSet/objects/*") if isinstance(c.tag, str)]
    if not controls:
        raise InputError(f"{path}: no <ControlSet> with controls")
    curves = {}
    for control in controls:
        where = root.getroottree().getpath(control)
        name = control.get("name", "")
        if control.tag == "ControlConstant":
            curve = ControlCurve(name, np.zeros(1), np.array([_number(path, control, "value", 0.0)]))
        elif control.tag == "ControlLinear":
            time_s, value = _nodes(path, control, "x_nodes", where)
            if not len(time_s):
                raise InputError(f"{path}: {where}: no nodes")
            bounds = {}
            for kind in ("min", "max"):
                if len((bound := _nodes(path, control, f"{kind}_nodes", where))[0]):
                    bounds[kind] = bound
            curve = ControlCurve(
                name,
                time_s,
                value,
                _flag(control, "use_steps", False),
                _flag(control, "extrapolate", True),
                _number(path, control, "default_min", 0.0),
                _number(path, control, "default_max", 1.0),
                bounds,
            )
        else:
            raise InputError(f"{path}: {where}: <{control.tag}> is not supported (ControlLinear, ControlConstant)")
        curves[_actuator(name)] = curve
    return curves
