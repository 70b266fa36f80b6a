"""Where a result came from: the code's commit, the versions of what ran it, the date and the machine.

Recorded in every run's ``metrics.json`` and at the head of the report, so a figure can be traced
to the code and machine that made it. Cheap by design, since every command pays it: one ``git``
call (about 5 ms), the first lines of ``/proc/cpuinfo``, and versions from the installed packages'
metadata (never importing OpenSim, whose import takes seconds). The
parts that cannot change within a process are read once per process.
"""

from __future__ import annotations

import datetime
import functools
import os
import platform
import subprocess
import sys
from dataclasses import asdict, dataclass, replace
from importlib import metadata
from pathlib import Path

__all__ = ["Provenance", "provenance", "UNKNOWN", "NOT_INSTALLED"]

UNKNOWN = "unknown"
NOT_INSTALLED = "not installed"
_SOURCE = Path(__file__).resolve().parents[2]
"""the checkout this package runs from (``upexdyn_mj/harness/`` is two folders down)"""
_GIT_TIMEOUT_S = 5.0


@dataclass(frozen=True)
class Provenance:
    """The code, software and machine of a run or a report."""

    commit: str
    """``git rev-parse HEAD`` of the checkout this package runs from, or ``unknown`` (not a git checkout)"""
    tree: str
    """``clean``, ``modified`` (changed or untracked files beside the commit) or ``unknown``; README.md and
    docs/results.md are not counted, since the make targets that measure (``make benchmark``, ``make startup``)
    write their figures into them"""
    python: str
    mujoco: str
    opensim: str
    """the installed package's version, or ``not installed``"""
    numba: str
    numpy: str
    date_utc: str
    """when it was taken, ISO 8601 in UTC, to the second"""
    cpu_model: str
    cores: int
    """logical CPUs (:func:`os.cpu_count`)"""

    def as_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, values: dict) -> Provenance:
        return cls(**{k: values[k] for k in cls.__dataclass_fields__})

    def describe(self) -> list[str]:
        """One line each for the code, the software and the machine."""
        commit = self.commit if self.commit == UNKNOWN else f"{self.commit[:12]} ({self.tree} tree)"
        return [
            f"commit {commit}, {self.date_utc}",
            f"Python {self.python}, MuJoCo {self.mujoco}, OpenSim {self.opensim}, numba {self.numba}, "
            f"numpy {self.numpy}",
            f"{self.cpu_model}, {self.cores} cores",
        ]


def provenance() -> Provenance:
    """This process's provenance, dated now."""
    now = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    return replace(_fixed(), date_utc=now)


@functools.cache
def _fixed() -> Provenance:
    commit, tree = _git_state(_SOURCE)
    return Provenance(
        commit=commit,
        tree=tree,
        python=platform.python_version(),
        mujoco=_version("mujoco"),
        opensim=_version("opensim"),
        numba=_version("numba"),
        numpy=_version("numpy"),
        date_utc="",
        cpu_model=_cpu_model(),
        cores=os.cpu_count() or 1,
    )


GENERATED = ("README.md", "docs/results.md")
"""the tracked files the measuring make targets write (their generated blocks), so no change of the code"""


def _git_state(source: Path) -> tuple[str, str]:
    """(commit, tree) of ``source``, one ``git status`` call; unknown where ``source`` is no checkout's top,
    as for a package installed into another repository's folder."""
    if not (source / ".git").exists():  # a folder in a checkout, a file in a worktree
        return UNKNOWN, UNKNOWN
    try:
        # --no-optional-locks: reading the state must not write the index (another git may hold it)
        done = subprocess.run(
            ["git", "--no-optional-locks", "-C", str(source), "status", "--porcelain=v2", "--branch"],
            capture_output=True,
            text=True,
            timeout=_GIT_TIMEOUT_S,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):  # no git, or it hung
        return UNKNOWN, UNKNOWN
    lines = done.stdout.splitlines()
    heads = [line.split()[2] for line in lines if line.startswith("# branch.oid ")]
    if done.returncode != 0 or not heads or heads[0] == "(initial)":
        return UNKNOWN, UNKNOWN
    changed = any(not line.startswith("#") and line.split()[-1] not in GENERATED for line in lines)
    return heads[0], "modified" if changed else "clean"


def _version(distribution: str) -> str:
    """The imported module's ``__version__`` (what ran), else the installed package's metadata: reading
    it takes 0.5 ms, but 10-30 ms for MuJoCo's and numpy's long metadata, which are imported anyway."""
    module = sys.modules.get(distribution)
    if isinstance(getattr(module, "__version__", None), str):
        return module.__version__  # type: ignore[union-attr]
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return NOT_INSTALLED


def _cpu_model() -> str:
    """``/proc/cpuinfo``'s first model name (x86: ``model name``; ARM: ``Model`` or ``Hardware``), else
    what :mod:`platform` says."""
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                key, _, value = line.partition(":")
                if key.strip() in ("model name", "Model", "Hardware") and value.strip():
                    return value.strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or UNKNOWN
