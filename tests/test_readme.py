"""The README's examples run as written: its Python block verbatim, and each of its ``upexdyn-run`` commands.

They run from a folder of their own that holds the repository's ``assets/``, so that ``results/`` is written
there and a second run finds no earlier results in its way. ``make setup`` and ``make test``, the README's two
commands, are what ``.ci/run`` runs on a fresh clone.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import REPO

README = REPO / "README.md"
CLI = Path(sys.executable).with_name("upexdyn-run")


def _blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README.read_text(), flags=re.S)


def _commands() -> list[str]:
    """Every ``upexdyn-run`` line of the README's shell blocks, its comment left out."""
    lines = [line.split("  #")[0].strip() for block in _blocks("sh") for line in block.splitlines()]
    return [line for line in lines if line.startswith("upexdyn-run ")]


@pytest.fixture
def beside_assets(tmp_path: Path) -> Path:
    (tmp_path / "assets").symlink_to(REPO / "assets")
    return tmp_path


def test_the_python_example_steps_the_demo_arm_with_its_muscles(beside_assets: Path):
    (example,) = _blocks("python")
    done = subprocess.run(
        [sys.executable, "-c", example],
        cwd=beside_assets,
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "UPEXDYN_PROJECT": str(REPO)},
    )
    # the flexors at half excitation lift the forearm from the demo's 0 rad against gravity
    match = re.fullmatch(r"elbow flexion after 1\.0 s: (\S+) rad\n", done.stdout)
    assert match and 1.0 < float(match[1]) < 3.0, done.stdout


def test_the_readme_names_three_kinds_of_example():
    assert len(_blocks("python")) == 1
    commands = _commands()
    assert any(c.startswith("upexdyn-run gravity") for c in commands)
    assert any(c.startswith("upexdyn-run convert") for c in commands)
    assert any(c.startswith("upexdyn-run report") for c in commands)


def _run(command: str, cwd: Path) -> None:
    argv = shlex.split(command)
    done = subprocess.run(
        [str(CLI), *argv[1:]], cwd=cwd, capture_output=True, text=True, env={**os.environ, "UPEXDYN_PROJECT": str(REPO)}
    )
    assert done.returncode == 0, f"{command}: {done.stderr}"


@pytest.mark.parametrize("command", [c for c in _commands() if not c.startswith("upexdyn-run report")])
def test_each_cli_example_runs(beside_assets: Path, command: str, request: pytest.FixtureRequest):
    if "--model demo" not in command and "assets/" not in command:
        request.getfixturevalue("release_dir")  # the release's models: skipped where the data are absent
    _run(command, beside_assets)


@pytest.mark.slow
def test_the_report_example_runs(beside_assets: Path, release_dir: Path, tutorial33_dir: Path):
    (command,) = [c for c in _commands() if c.startswith("upexdyn-run report")]
    _run(command, beside_assets)
    assert (beside_assets / "results" / "report" / "index.html").is_file()
