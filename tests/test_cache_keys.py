"""Cache keys cover everything that changes what is cached: an edit of the writer converts again.

A cached conversion was once keyed by its model file and a hand-raised format number, and a change to the
capsules the writer draws kept old conversions alive on machines that had them (issue 19).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import mujoco
from conftest import DEMO_OSIM, REPO

from converters.stamps import CONVERTERS, code_stamp, library_stamp
from upexdyn_mj.harness import models


def _copy_of_converters(tmp_path: Path) -> Path:
    copy = tmp_path / "converters"
    shutil.copytree(CONVERTERS, copy, ignore=shutil.ignore_patterns("__pycache__"))
    return copy


def test_the_writer_is_part_of_what_keys_a_fitted_conversion():
    writer = REPO / "converters" / "mjcf" / "writer.py"
    assert any(writer.resolve().is_relative_to(root) for root in models.FITTING_CODE)


def test_an_edit_of_the_writer_changes_the_fitted_conversions_key(tmp_path, monkeypatch):
    copy = _copy_of_converters(tmp_path)
    others = models.FITTING_CODE[1:]
    monkeypatch.setattr(models, "FITTING_CODE", (copy, *others))
    before = models.fitted_spec_path(DEMO_OSIM, tmp_path / "cache")
    monkeypatch.setattr(models, "FITTING_CODE", (CONVERTERS, *others))
    # the same code in another folder is the same key: the stamp hashes names relative to their package
    assert models.fitted_spec_path(DEMO_OSIM, tmp_path / "cache") == before

    writer = copy / "mjcf" / "writer.py"
    writer.write_text(writer.read_text().replace("def write_mjcf(", "def write_mjcf(  ", 1))
    code_stamp.cache_clear()  # the stamp is taken once per process; this test changes the tree under it
    monkeypatch.setattr(models, "FITTING_CODE", (copy, *others))
    assert models.fitted_spec_path(DEMO_OSIM, tmp_path / "cache") != before


def test_a_new_library_version_changes_the_key():
    assert f"mujoco=={mujoco.__version__}" in library_stamp("mujoco")
    assert f"mujoco=={mujoco.__version__}" in models.conversion_stamp()
    assert library_stamp("no-such-distribution-upexdyn") == "no-such-distribution-upexdyn absent"


def test_a_code_stamp_is_of_the_bytes_not_the_file_times(tmp_path):
    copy = _copy_of_converters(tmp_path)
    assert code_stamp(copy) == code_stamp(CONVERTERS)
    (copy / "meshes.py").touch()
    assert code_stamp(copy / "meshes.py") == code_stamp(CONVERTERS / "meshes.py")
    extra = copy / "mjcf" / "new_module.py"
    extra.write_text("x = 1\n")
    code_stamp.cache_clear()  # the stamp is taken once per process; this test changes the tree under it
    assert code_stamp(copy) != code_stamp(CONVERTERS)
