"""Progress bars only where someone watches: a terminal, and not ``--quiet``."""

from __future__ import annotations

import io
import sys

import pytest

from upexdyn_mj import progress
from upexdyn_mj.cli import main


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.fixture(autouse=True)
def _loud():
    yield
    progress.set_quiet(False)


def _terminal(monkeypatch) -> _Terminal:  # noqa: ANN001
    # in the test's body: pytest puts its own capture back into sys.stderr after the fixtures ran
    screen = _Terminal()
    monkeypatch.setattr(sys, "stderr", screen)
    return screen


def test_a_bar_is_drawn_on_a_terminal_with_its_estimate_and_not_when_quiet(monkeypatch):
    terminal = _terminal(monkeypatch)
    assert list(progress.bar(range(3), desc="runs", unit="run", leave=True)) == [0, 1, 2]
    assert "runs" in terminal.getvalue() and "3/3" in terminal.getvalue()
    progress.set_quiet(True)
    assert not progress.shown()
    before = terminal.getvalue()
    assert list(progress.bar(range(3), desc="more", unit="run")) == [0, 1, 2]
    assert terminal.getvalue() == before


def test_no_bar_in_a_log():
    # pytest captures stderr into a file: what CI and a redirected run see
    assert not sys.stderr.isatty() and not progress.shown()


def test_quiet_is_a_global_option(demo_osim, tmp_path, monkeypatch):
    _terminal(monkeypatch)
    assert main(["--quiet", "convert", str(demo_osim), "-o", str(tmp_path / "demo.xml"), "--no-fit"]) == 0
    assert not progress.shown()
