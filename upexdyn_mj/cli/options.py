"""Options and checks shared by the subcommands."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from upexdyn_mj.errors import InputError

__all__ = ["data_options", "cache_option", "writable_folder", "HELP_FORMAT"]

HELP_FORMAT = argparse.ArgumentDefaultsHelpFormatter


def data_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--release",
        metavar="DIR",
        help="folder 'MoBL-ARMS Upper Extremity Model' (else $UPEXDYN_RELEASE, else "
        "../shared/upstream/MoBL-ARMS Upper Extremity Model)",
    )
    parser.add_argument(
        "--tutorial33",
        metavar="DIR",
        help="folder holding ModelFiles/ of the 2014 tutorial (else $UPEXDYN_TUTORIAL33, else "
        "../shared/upstream/MoBL_ARMS_OpenSim_tutorial_33)",
    )


def cache_option(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument(
        "--cache",
        metavar="DIR",
        help=f"folder to keep {what} in between runs (else $UPEXDYN_CACHE, else ~/.cache/upexdyn-mj)",
    )


def writable_folder(option: str, path: Path) -> Path:
    """``path`` if it is, or can be made, a folder this process may write to; else :class:`InputError`.

    Nothing is created: the nearest existing ancestor must be a writable folder.
    """
    if path.exists() and not path.is_dir():
        raise InputError(f"{option} {path}: is a file, not a folder")
    existing = path
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise InputError(f"{option} {path}: {existing} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"{option} {path}: {existing} is not writable")
    return path
