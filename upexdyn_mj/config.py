"""Where things are: the project's own files, the MoBL-ARMS data and the caches.

Every location comes from, in this order, an option the caller passes, an
environment variable, then a default relative to the working directory:

- project files (``experiments/``, ``reference_results/``, ``assets/``):
  ``UPEXDYN_PROJECT``, else the working directory if it holds
  ``experiments/families.toml``, else the source checkout this package runs from;
- the ``MoBL-ARMS Upper Extremity Model`` folder: ``--release``,
  ``UPEXDYN_RELEASE``, else ``../shared/upstream/MoBL-ARMS Upper Extremity Model``;
- the folder holding ``ModelFiles/`` of the 3.3 tutorial: ``--tutorial33``,
  ``UPEXDYN_TUTORIAL33``, else ``../shared/upstream/MoBL_ARMS_OpenSim_tutorial_33``;
- the folder of legacy SIMM models (the SIMM reader's test data): ``UPEXDYN_SIMM``,
  else ``../shared/upstream/simm``;
- caches (fitted conversions, OpenSim samples, converted meshes): ``--cache``, ``UPEXDYN_CACHE``,
  else ``$XDG_CACHE_HOME/upexdyn-mj`` or ``~/.cache/upexdyn-mj``;
- bone meshes beyond the folders a model's own format searches: ``--geometry``,
  ``UPEXDYN_GEOMETRY`` (folders separated by ``os.pathsep``), then the release's
  ``Benchmarking Simulations/Geometry`` if the release is found.

The data defaults are tried relative to the working directory first, then to
the project folder, so ``upexdyn-run`` finds ``../shared/upstream`` from the
repository root as ``make`` and CI do. The source-checkout fallback is the one
use of ``__file__``: an editable install run from anywhere still finds its
experiments; a wheel installed elsewhere needs ``UPEXDYN_PROJECT`` or the
project as working directory.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

from upexdyn_mj.errors import DataNotFound, InputError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = [
    "DataNotFound",
    "data_root",
    "project_root",
    "experiments_dir",
    "references_dir",
    "demo_model",
    "cache_dir",
    "geometry_dirs",
    "read_toml",
    "DOWNLOAD_HELP",
]

_ROOTS = {
    "release": ("UPEXDYN_RELEASE", "--release", "MoBL-ARMS Upper Extremity Model", "Benchmarking Simulations"),
    "tutorial33": ("UPEXDYN_TUTORIAL33", "--tutorial33", "MoBL_ARMS_OpenSim_tutorial_33", "ModelFiles"),
    # Legacy SIMM models (joint and muscle files) for the SIMM reader's checks; no option takes it yet.
    "simm": ("UPEXDYN_SIMM", "--simm", "simm", "opensim-core_simmToOpenSim_test"),
}
_SHARED = Path("..") / "shared" / "upstream"
_MARKER = Path("experiments") / "families.toml"
DOWNLOAD_HELP = (
    "Download the MoBL-ARMS data from https://simtk.org/projects/upexdyn (free account, non-commercial "
    "terms; cite Saul et al. 2015 and McFarland et al. 2019), unpack it, and point {var} (or {option}) at "
    "the folder '{folder}'. Without the data, '--model demo' runs the demo arm shipped with this repository."
)


def project_root(override: str | Path | None = None) -> Path:
    """The folder holding ``experiments/``, ``reference_results/`` and ``assets/``.

    Raises:
        DataNotFound: if neither the option, ``UPEXDYN_PROJECT``, the working
            directory nor the source checkout holds ``experiments/families.toml``.
    """
    given = override or os.environ.get("UPEXDYN_PROJECT")
    if given:
        path = Path(given).expanduser()
        if not (path / _MARKER).is_file():
            raise DataNotFound(f"{path} (from UPEXDYN_PROJECT) has no {_MARKER}; point it at an upexdyn-mj checkout")
        return path.resolve()
    for candidate in (Path.cwd(), Path(__file__).resolve().parent.parent):
        if (candidate / _MARKER).is_file():
            return candidate
    raise DataNotFound(
        f"no {_MARKER} in the working directory {Path.cwd()}; run from an upexdyn-mj checkout "
        "or set UPEXDYN_PROJECT to one"
    )


def experiments_dir() -> Path:
    return project_root() / "experiments"


def references_dir() -> Path:
    """The committed OpenSim 4.6 runs and muscle-check answers (``reference_results/opensim46``)."""
    return project_root() / "reference_results" / "opensim46"


def demo_model() -> Path:
    """The demo arm committed with the project (``assets/osim/demo_arm.osim``)."""
    return project_root() / "assets" / "osim" / "demo_arm.osim"


def cache_dir(override: str | Path | None = None) -> Path:
    """Where fitted conversions and OpenSim samples are kept between runs (created on first write)."""
    given = override or os.environ.get("UPEXDYN_CACHE")
    if given:
        return Path(given).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "upexdyn-mj"


def geometry_dirs(override: str | Path | None = None) -> list[Path]:
    """Folders to look for bone meshes in after a model's own (:data:`converters.model.Model.mesh_dirs`).

    The release's ``Geometry`` folder comes last: the 2014 tutorial's files name the same 33 bones
    and ship without them. A folder given as ``override`` (``--geometry``) must exist.
    """
    if override and not Path(override).expanduser().is_dir():
        raise InputError(f"--geometry {override}: no such folder")
    folders = [Path(override).expanduser()] if override else []
    folders += [Path(p).expanduser() for p in os.environ.get("UPEXDYN_GEOMETRY", "").split(os.pathsep) if p]
    try:
        folders.append(data_root("release") / "Benchmarking Simulations" / "Geometry")
    except DataNotFound:
        pass
    return folders


def data_root(kind: str, override: str | Path | None = None) -> Path:
    """The folder of ``kind`` ("release", "tutorial33", or "repo": the project's own files).

    Raises:
        DataNotFound: with instructions on where to get the data.
    """
    if kind == "repo":
        return project_root()
    if kind not in _ROOTS:
        raise ValueError(f"unknown data root {kind!r}; expected one of {sorted(_ROOTS) + ['repo']}")
    var, option, folder, marker = _ROOTS[kind]
    help_text = DOWNLOAD_HELP.format(var=var, option=option, folder=folder)
    location = override or os.environ.get(var)
    if location:
        path = Path(location).expanduser()
        if not (path / marker).is_dir():
            raise DataNotFound(f"{path} (from {option} or {var}) has no '{marker}' folder. {help_text}")
        return path
    tried = [Path.cwd() / _SHARED / folder]
    try:
        tried.append(project_root() / _SHARED / folder)
    except DataNotFound:
        pass
    for path in tried:
        if (path / marker).is_dir():
            return path.resolve()
    where = " or ".join(str(p) for p in dict.fromkeys(tried))
    raise DataNotFound(f"{var} is not set, {option} was not given, and the default {where} does not exist. {help_text}")


def read_toml(path: Path) -> dict[str, Any]:
    """A TOML file of the project, or :class:`InputError` naming the file and what is wrong with it."""
    try:
        with path.open("rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError as exc:
        raise InputError(f"{path}: no such file") from exc
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML: {exc}") from exc
