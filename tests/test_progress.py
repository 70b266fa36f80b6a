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


def _terminal(monkeypatch) -> _Terminal:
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


def test_a_run_estimated_over_a_minute_shows_its_progress_and_time_left(monkeypatch):
    from upexdyn_mj.harness import run_progress

    terminal = _terminal(monkeypatch)
    clock = iter([0.0, 5.0, 20.0, 40.0])  # wall [s] at the start and after each of three chunks
    monkeypatch.setattr(run_progress.time, "perf_counter", lambda: next(clock))
    ticker = run_progress.RunProgress(10.0, "module1_elbow")
    ticker(1.0)  # 5 s wall for 1 s of 10: estimated 50 s, under a minute: no bar
    assert terminal.getvalue() == ""
    ticker(2.0)  # 20 s for 2 s: estimated 100 s: a bar from here on, with the time left
    ticker(3.0)
    ticker.close()
    shown = terminal.getvalue()
    assert "module1_elbow" in shown and "s simulated" in shown and "left]" in shown and "3.00/10.00" in shown


def test_a_short_run_shows_no_progress(monkeypatch):
    from upexdyn_mj.harness import run_progress

    terminal = _terminal(monkeypatch)
    clock = iter([0.0, 1.0, 2.0])
    monkeypatch.setattr(run_progress.time, "perf_counter", lambda: next(clock))
    ticker = run_progress.RunProgress(5.0)
    ticker(2.5)
    ticker(5.0)
    ticker.close()
    assert terminal.getvalue() == ""


def test_a_run_reports_its_simulated_time_after_each_chunk(demo_osim):
    from converters.osim import read_osim
    from upexdyn_mj.harness.chunks import CHUNK_S
    from upexdyn_mj.harness.models import writer_spec
    from upexdyn_mj.harness.mujoco_engine import prepare, simulate

    experiment = prepare(
        writer_spec(read_osim(demo_osim)), free=["elbow_flexion"], values={"elbow_flexion": 0.7}, timestep_s=1e-3
    )
    heard: list[float] = []
    simulate(experiment, duration_s=0.6, progress=heard.append)
    # 0.6 s in chunks of 0.25 s: 0.25, 0.5, then the 0.1 s left (steps of 1 ms, to round-off)
    assert heard == pytest.approx([CHUNK_S, 2 * CHUNK_S, 0.6], abs=1e-12)
