"""SIGINT and SIGTERM end ``upexdyn-run`` at once: one line, exit code 130, the earlier results as they were.

Each test makes a result set with a command, runs the same command again with ``--overwrite`` as a
process of its own, waits until it is in its work (its partial folder or file exists, or a marker
the test's hook writes), sends the signal and measures the time to the exit. The bound,
:data:`EXIT_BOUND_S`, is three times the 1 s the issue asks for: the handler does no more than
remove a folder and print a line (0.02-0.15 s measured on a 2-core machine under a load of 6), and
the slack is for a loaded CI machine's scheduler, not for work; the old exit, which waited for the
runs to finish, took 11-18 s (140 s for an OpenSim run) and fails it.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from conftest import DEMO_OSIM

from upexdyn_mj.cli import interrupted_line, main
from upexdyn_mj.harness.results import RUN_FILES

EXIT_BOUND_S = 3.0
WAIT_S = 300.0  # for the command to reach its work: imports, conversion, OpenSim's model loading

# The real console entry point, with a hook that tells the test where the command is: a marker file,
# written when a run has simulated its first chunk, or when OpenSim's forward run begins.
HOOKED = """
import os, sys
from pathlib import Path

from upexdyn_mj import interrupts, opensim_engine

marker = Path(os.environ["UPEXDYN_TEST_MARKER"])
reached, run_forward = interrupts.reached, opensim_engine.run_forward

def reached_and_marked(time_s):
    reached(time_s)
    if time_s is not None and time_s > 0.2:
        marker.touch()

def run_forward_marked(*args, **kwargs):
    marker.touch()
    return run_forward(*args, **kwargs)

interrupts.reached, opensim_engine.run_forward = reached_and_marked, run_forward_marked
from upexdyn_mj.cli import console

console()
"""


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _hidden(folder: Path) -> list[str]:
    """Partial (``.<name>.partial-<pid>``) or set-aside (``.old-``) entries anywhere under ``folder``."""
    return [str(p) for p in folder.rglob(".*")]


def _interrupt(
    argv: list[str], ready: Callable[[], bool], number: signal.Signals, cwd: Path, marker: Path | None = None
) -> tuple[int, float, str]:
    """Run ``upexdyn-run argv``, send ``number`` once ``ready()``; the exit code, the seconds from the signal
    to the exit, and stderr."""
    env = dict(os.environ)
    if marker is not None:
        env["UPEXDYN_TEST_MARKER"] = str(marker)
        command = [sys.executable, "-c", HOOKED, *argv]
    else:
        command = [sys.executable, "-m", "upexdyn_mj.cli", *argv]
    process = subprocess.Popen(command, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        began = time.monotonic()
        while not ready():
            if process.poll() is not None:
                pytest.fail(f"ended before it was interrupted: {process.communicate()}")
            if time.monotonic() - began > WAIT_S:
                pytest.fail(f"not in its work after {WAIT_S} s")
            time.sleep(0.005)
        sent = time.monotonic()
        process.send_signal(number)
        process.wait(timeout=60)
        elapsed = time.monotonic() - sent
        _, err = process.communicate()
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    return process.returncode, elapsed, err


def _partial_of(folder: Path, name: str) -> Callable[[], bool]:
    return lambda: any(p.name.startswith(f".{name}.partial-") for p in folder.iterdir())


def _assert_one_line(err: str, line: str) -> None:
    assert "Traceback" not in err
    assert err.splitlines() == [line]


def test_a_run_interrupted_in_its_simulation_ends_at_once_saying_where_and_keeps_the_earlier_results(tmp_path):
    """SIGINT (Ctrl-C) while MuJoCo simulates, in its thread: 0.03-0.12 s to the exit measured here
    (11-18 s before, waiting for the run to finish, with a KeyboardInterrupt traceback)."""
    out = tmp_path / "out"
    # at a 0.1 ms step the demo arm's 5 s take 2.4 s here, long enough to be caught in the middle
    argv = ["gravity", "--joint", "elbow", "--model", "demo", "--timestep", "1e-4", "--out", str(out)]
    assert main(argv) == 0
    earlier = _snapshot(out)
    marker = tmp_path / "simulating"
    code, elapsed, err = _interrupt(argv + ["--overwrite"], marker.exists, signal.SIGINT, tmp_path, marker)
    assert code == 130 and elapsed < EXIT_BOUND_S
    assert "Traceback" not in err
    (line,) = err.splitlines()
    reached_s = float(line.split("t = ")[1].split(" s")[0])
    assert 0.2 < reached_s < 5.0  # a chunk's end: past the first, short of the run's end
    assert line == interrupted_line(reached_s)
    assert _snapshot(out) == earlier and not _hidden(out)


def test_a_run_interrupted_while_it_writes_its_files_leaves_the_earlier_set_whole(tmp_path):
    """SIGTERM while the new set is being written (plot and pictures: the issue's case, which left new
    numbers beside the old pictures): 0.02-0.1 s to the exit measured here."""
    out = tmp_path / "out"
    argv = ["gravity", "--joint", "elbow", "--model", "demo", "--pictures", "--out", str(out)]
    assert main(argv) == 0
    earlier = _snapshot(out)
    assert {"start.png", "end.png", "metrics.json"} <= {Path(name).name for name in earlier}
    code, elapsed, err = _interrupt(
        argv + ["--overwrite"], _partial_of(out, "module1_elbow_demo"), signal.SIGTERM, tmp_path
    )
    assert code == 130 and elapsed < EXIT_BOUND_S
    _assert_one_line(err, interrupted_line(None))
    assert _snapshot(out) == earlier and not _hidden(out)


def test_an_overwrite_replaces_the_whole_set_and_a_killed_runs_partial_folder_is_cleared(tmp_path):
    out = tmp_path / "out"
    argv = ["gravity", "--joint", "elbow", "--model", "demo", "--out", str(out)]
    folder = out / "module1_elbow_demo"
    folder.mkdir(parents=True)
    (folder / "run.mp4").write_bytes(b"an earlier run's video")  # of the set, but not made by this run
    (folder / "metrics.json").write_text("{}")
    ended = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    killed = out / f".module1_elbow_demo.partial-{int(ended.stdout)}"  # as a run killed with SIGKILL leaves it
    killed.mkdir()
    (killed / "metrics.json").write_text("{}")
    assert main(argv) == 2  # the earlier set is kept unless --overwrite
    assert main(argv + ["--overwrite"]) == 0
    # the set of a run without --pictures or --video: the earlier set's video is gone with the rest
    assert sorted(p.name for p in folder.iterdir()) == sorted(set(RUN_FILES) - {"run.mp4", "start.png", "end.png"})
    assert (folder / "metrics.json").read_text() != "{}"
    assert not _hidden(out)


def test_a_report_interrupted_keeps_the_earlier_report(tmp_path):
    """SIGINT while the suite runs: 0.05-0.15 s to the exit measured here, with ``--jobs 2`` too (its
    workers are ended, and multiprocessing's resource tracker says nothing)."""
    out = tmp_path / "report"
    argv = [
        "report",
        "--family",
        "demo",
        "--experiment",
        "module1_elbow",
        "--experiment",
        "module1_wrist",
        "--no-pictures",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    earlier = _snapshot(out)
    assert {"index.md", "index.html"} <= set(earlier)
    for extra in ([], ["--jobs", "2"]):
        code, elapsed, err = _interrupt(
            argv + ["--overwrite"] + extra, _partial_of(tmp_path, "report"), signal.SIGINT, tmp_path
        )
        assert code == 130 and elapsed < EXIT_BOUND_S
        assert "Traceback" not in err and len(err.splitlines()) == 1 and "; nothing written" in err
        assert _snapshot(out) == earlier and not _hidden(tmp_path)


def test_a_conversion_interrupted_keeps_the_earlier_mjcf_and_report(tmp_path):
    """SIGINT between the MJCF and its report (both written aside, renamed together): 0.02-0.1 s to the
    exit measured here."""
    argv = [
        "convert",
        str(DEMO_OSIM),
        "-o",
        str(tmp_path / "demo.xml"),
        "--report",
        str(tmp_path / "demo.json"),
        "--no-fit",
        "--poses",
        "10",
    ]
    assert main(argv) == 0
    earlier = _snapshot(tmp_path)
    assert set(earlier) == {"demo.xml", "demo.json"}

    def mjcf_written() -> bool:
        return any(p.name.startswith(".demo.partial-") and p.suffix == ".xml" for p in tmp_path.iterdir())

    code, elapsed, err = _interrupt(argv + ["--overwrite"], mjcf_written, signal.SIGINT, tmp_path)
    assert code == 130 and elapsed < EXIT_BOUND_S
    _assert_one_line(err, interrupted_line(None))
    assert _snapshot(tmp_path) == earlier and not _hidden(tmp_path)


def test_a_path_report_interrupted_keeps_the_earlier_one(tmp_path):
    """SIGTERM while OpenSim samples the paths: 0.02-0.1 s to the exit measured here."""
    out = tmp_path / "paths"
    argv = [
        "paths",
        str(DEMO_OSIM),
        "--out",
        str(out),
        "--no-plots",
        "--no-fit",
        "--sweep-points",
        "3",
        "--random-poses",
        "5",
    ]
    assert main(argv) == 0
    earlier = _snapshot(out)
    assert set(earlier) == {"paths.json", "paths.md"}
    code, elapsed, err = _interrupt(argv + ["--overwrite"], _partial_of(tmp_path, "paths"), signal.SIGTERM, tmp_path)
    assert code == 130 and elapsed < EXIT_BOUND_S
    _assert_one_line(err, interrupted_line(None))
    assert _snapshot(out) == earlier and not _hidden(tmp_path)


def test_an_opensim_run_is_interrupted_though_opensim_keeps_the_gil(release_dir, tmp_path):
    """SIGINT during ``Manager.integrate`` of the ms41 module 2 elbow (minutes): 0.06 s to the exit
    measured here, in its child process; 140 s when it ran in this one."""
    argv = ["gravity", "--joint", "elbow", "--muscles", "passive", "--engine", "opensim", "--out", str(tmp_path)]
    marker = tmp_path / "integrating"
    code, elapsed, err = _interrupt(argv, marker.exists, signal.SIGINT, tmp_path, marker)
    assert code == 130 and elapsed < EXIT_BOUND_S
    _assert_one_line(err, interrupted_line(None))
    assert not any(tmp_path.glob("module2_elbow*"))


CHILD = """
import os
from converters.errors import ConversionError
from upexdyn_mj import interrupts
from upexdyn_mj.errors import UpexdynError

def fails(kind):
    raise ConversionError("m.osim", "/OpenSimDocument", "broken") if kind == "conversion" else ValueError("bad value")

interrupts.install(lambda reached_s, written: None)
assert interrupts.in_child(os.getpid) != os.getpid()  # it ran in a process of its own
try:
    interrupts.in_child(fails, "value")
except ValueError as error:
    print(error)
try:  # ConversionError does not unpickle (its class takes three arguments): it comes back a user error still
    interrupts.in_child(fails, "conversion")
except UpexdynError as error:
    print(error)
"""


def test_work_in_a_child_process_gives_back_its_result_and_its_exceptions(tmp_path):
    done = subprocess.run([sys.executable, "-c", CHILD], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["bad value", "m.osim: /OpenSimDocument: broken"]


def test_a_staged_set_replaces_every_member_of_the_earlier_one_and_leaves_other_files(tmp_path):
    from upexdyn_mj.checks.paths import PATH_REPORT_FILES
    from upexdyn_mj.errors import OutputExists
    from upexdyn_mj.staging import staged_folder

    out = tmp_path / "results"  # a folder the user keeps other things in too
    (out / "plots").mkdir(parents=True)
    (out / "plots" / "EDCM.png").write_bytes(b"an earlier report's plot")
    (out / "paths.json").write_text("earlier")
    (out / "notes.txt").write_text("the user's")
    with pytest.raises(OutputExists, match="paths.json exists"), staged_folder(out, PATH_REPORT_FILES):
        pass
    with staged_folder(out, PATH_REPORT_FILES, overwrite=True) as work:
        (work / "paths.json").write_text("new")
        (work / "paths.md").write_text("new")
        assert (out / "paths.json").read_text() == "earlier"  # nothing moves before the set is complete
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "paths.json", "paths.md"]  # no plots/ of before
    assert (out / "paths.json").read_text() == "new" and not _hidden(tmp_path)


def test_a_set_whose_writing_fails_leaves_the_destination_as_it_was(tmp_path):
    from upexdyn_mj.staging import staged_files

    mjcf, report = tmp_path / "arm.xml", tmp_path / "arm.json"
    mjcf.write_text("earlier")
    with (
        pytest.raises(RuntimeError, match="the report failed"),
        staged_files([mjcf, report], overwrite=True) as (new_mjcf, new_report),
    ):
        new_mjcf.write_text("new")
        raise RuntimeError("the report failed")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.xml"] and mjcf.read_text() == "earlier"
