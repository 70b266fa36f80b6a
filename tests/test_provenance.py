"""Provenance and honest timing: every run records its code, software, machine and the machine's load, and the
report marks each timing taken while other processes took CPU."""

from __future__ import annotations

import datetime
import json
import os
import platform
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

import pytest
from conftest import REPO

from upexdyn_mj.cli import main
from upexdyn_mj.harness import machine_load
from upexdyn_mj.harness.machine_load import LOADED_OTHERS_CORES, MachineLoad, sample
from upexdyn_mj.harness.provenance import GENERATED


def _installed(distribution: str) -> str:
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return "not installed"


def _git(*args: str, cwd: Path) -> str:
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, check=True).stdout


def test_a_demo_runs_metrics_hold_its_commit_versions_date_machine_and_load(tmp_path, capsys):
    import mujoco
    import numpy

    before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
    assert main(["gravity", "--joint", "elbow", "--model", "demo", "--out", str(tmp_path)]) == 0
    after = datetime.datetime.now(datetime.timezone.utc)
    metrics = json.loads((tmp_path / "module1_elbow_demo" / "metrics.json").read_text())
    made = metrics["provenance"]
    if (REPO / ".git").exists():
        assert made["commit"] == _git("rev-parse", "HEAD", cwd=REPO).strip()
        changed = [line for line in _git("status", "--porcelain", cwd=REPO).splitlines() if line[3:] not in GENERATED]
        assert made["tree"] == ("modified" if changed else "clean")
    else:
        assert made["commit"] == made["tree"] == "unknown"
    assert made["python"] == platform.python_version()
    assert (made["mujoco"], made["numpy"]) == (mujoco.__version__, numpy.__version__)
    assert (made["numba"], made["opensim"]) == (_installed("numba"), _installed("opensim"))
    date = datetime.datetime.fromisoformat(made["date_utc"])
    assert date.utcoffset() == datetime.timedelta(0) and before <= date <= after
    assert made["cores"] == os.cpu_count() and made["cpu_model"] not in ("", "unknown")
    if Path("/proc/cpuinfo").exists() and platform.machine() in ("x86_64", "AMD64"):
        assert f"model name\t: {made['cpu_model']}" in Path("/proc/cpuinfo").read_text()

    load = metrics["machine_load"]
    # sampled around the same rollout as wall_s: a sample takes 0.1 ms, but on a loaded machine the thread can
    # wait a scheduling period or two (tens of ms) between a sample and the clock read beside it
    assert metrics["wall_s"] <= load["interval_s"] < metrics["wall_s"] + 0.2
    assert load["cores"] == os.cpu_count() and load["source"] == "/proc/stat"
    assert 0.0 <= load["others_cores"] <= load["cores"]
    # our own use is at most every core, give or take the counters' ticks
    assert 0.0 <= load["own_cores"] <= load["cores"] + load["resolution_cores"]
    assert len(load["load_average_start"]) == len(load["load_average_end"]) == 3
    assert min(load["load_average_start"] + load["load_average_end"]) >= 0.0
    assert load["loaded"] == (load["others_cores"] - load["resolution_cores"] > LOADED_OTHERS_CORES)
    assert load["loaded_above_cores"] == LOADED_OTHERS_CORES
    # and the summary says so where it was
    assert ("timed on a loaded machine: other processes used" in capsys.readouterr().out) == load["loaded"]


def test_a_busy_process_beside_a_timed_interval_makes_it_loaded():
    spinner = subprocess.Popen(
        [sys.executable, "-c", "print('spinning', flush=True)\nwhile True: pass"], stdout=subprocess.PIPE, text=True
    )
    try:
        assert spinner.stdout is not None and spinner.stdout.readline().strip() == "spinning"
        began = sample()
        time.sleep(0.5)  # we take no CPU: whatever was busy was someone else
        load = MachineLoad.between(began, sample())
    finally:
        spinner.kill()
        spinner.wait()
    # the spinner alone keeps one core busy whenever it can run; under contention others take what it cannot
    assert load.own_cores < 0.1
    assert load.others_cores is not None and load.others_cores > 0.8
    assert load.loaded is True and "(loaded)" in load.describe()


def test_our_own_cpu_is_no_load_however_busy_we_are(monkeypatch):
    # another engineer's run may share this machine now, so the machine is made idle at the /proc/stat reader:
    # its busy time is exactly this process's own, in ticks as the kernel counts it
    ticks = os.sysconf("SC_CLK_TCK")
    idle_ticks = [0]

    def only_us() -> str:
        own = os.times()
        idle_ticks[0] += 7
        return f"cpu  {int(own.user * ticks)} 0 {int(own.system * ticks)} {idle_ticks[0]} 0 0 0 0 0 0\n"

    monkeypatch.setattr(machine_load, "read_proc_stat", only_us)
    began = sample()
    # busy ourselves, as a run with its twin is, for 0.2 s of CPU however long the real machine's load makes it
    until = time.perf_counter() + 10.0
    while began.own_cpu_s + 0.2 > sum(os.times()[:4]) and time.perf_counter() < until:
        pass
    load = MachineLoad.between(began, sample())
    assert load.own_cores * load.interval_s > 0.2 - 1e-6  # the 0.2 s spun, to rounding
    assert load.others_cores is not None and load.others_cores <= load.resolution_cores
    assert load.loaded is False and "(quiet)" in load.describe()


def test_without_proc_stat_the_load_average_less_our_own_stands_in(monkeypatch):
    monkeypatch.setattr(machine_load, "read_proc_stat", lambda: None)
    for load_average, loaded in (((1.5, 1.0, 0.5), True), ((0.1, 0.2, 0.3), False)):
        monkeypatch.setattr(os, "getloadavg", lambda la=load_average: la)
        began = sample()
        time.sleep(0.05)
        load = MachineLoad.between(began, sample())
        assert load.source == "load average" and load.loaded is loaded
        assert load.others_cores == pytest.approx(max(load_average[0] - load.own_cores, 0.0))
        assert MachineLoad.from_dict(load.as_dict()) == load


def test_the_commit_is_unknown_outside_a_checkout_and_the_tree_modified_by_a_new_file(tmp_path):
    from upexdyn_mj.harness.provenance import _git_state

    assert _git_state(tmp_path) == ("unknown", "unknown")
    _git("init", "-q", cwd=tmp_path)
    assert _git_state(tmp_path) == ("unknown", "unknown")  # no commit yet
    (tmp_path / "a.txt").write_text("a\n")
    _git("add", "a.txt", cwd=tmp_path)
    _git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "a", cwd=tmp_path)
    head = _git("rev-parse", "HEAD", cwd=tmp_path).strip()
    assert _git_state(tmp_path) == (head, "clean")
    (tmp_path / "README.md").write_text("a figure a make target wrote\n")
    _git("add", "README.md", cwd=tmp_path)
    assert _git_state(tmp_path) == (head, "clean"), "README.md's generated blocks are no change of the code"
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "results.md").write_text("a figure make startup wrote\n")
    _git("add", "docs/results.md", cwd=tmp_path)
    assert _git_state(tmp_path) == (head, "clean"), "nor are docs/results.md's"
    (tmp_path / "b.txt").write_text("b\n")  # untracked: the code that ran is not the commit's
    assert _git_state(tmp_path) == (head, "modified")
    sub = tmp_path / "sub"
    sub.mkdir()
    assert _git_state(sub) == ("unknown", "unknown")  # a package installed inside another repository


def _demo_entries(loaded_experiment: str) -> list:
    from upexdyn_mj.harness.experiments import load_experiment, load_family
    from upexdyn_mj.harness.run import Request, run
    from upexdyn_mj.report.suite import Entry

    family = load_family("demo")
    entries = []
    for name in ("module1_elbow", "module1_wrist"):
        experiment = load_experiment(name).for_family(family)
        outcome = run(Request(experiment=experiment, family=family))
        others = 1.2 if name == loaded_experiment else 0.01  # this machine's load now would decide neither
        measured = MachineLoad.from_dict(outcome.metrics["machine_load"])
        outcome.metrics["machine_load"] = MachineLoad(
            measured.interval_s, 2, 1.0, others, 0.01, (1.0, 1.0, 1.0), (1.0, 1.0, 1.0), "/proc/stat"
        ).as_dict()
        entries.append(Entry("demo", experiment, outcome, None, process_s=1.0))
    return entries


def test_the_report_shows_its_provenance_and_marks_each_timing_taken_under_load(tmp_path, monkeypatch):
    import mujoco

    from upexdyn_mj.harness import reference_runs
    from upexdyn_mj.harness.provenance import provenance
    from upexdyn_mj.report.write import write_report

    entries = _demo_entries(loaded_experiment="module1_wrist")
    # OpenSim's times as a committed provenance.json records them, one made under load
    references = tmp_path / "references"
    (references / "demo").mkdir(parents=True)
    loaded = MachineLoad(1.0, 2, 1.0, 0.9, 0.01, None, None, "/proc/stat").as_dict()
    made = provenance().as_dict()
    book = {
        "module1_elbow.sto": {"wall_s": 0.5, "date": "2026-12-19"},
        "module1_wrist.sto": {"wall_s": 0.6, "date": "2026-12-20", "provenance": made, "machine_load": loaded},
    }
    (references / "demo" / "provenance.json").write_text(json.dumps(book))
    monkeypatch.setattr(reference_runs, "references_dir", lambda: references)
    markdown, page = write_report(entries, tmp_path / "report")
    text = markdown.read_text()

    block = text[text.index("## Provenance") : text.index("## Family demo")]
    assert f"commit {made['commit'][:12]}" in block if made["commit"] != "unknown" else "commit unknown" in block
    assert f"MuJoCo {mujoco.__version__}" in block and f"{made['cpu_model']}, {made['cores']} cores" in block
    assert "1 of 2 timings were taken on a loaded machine" in block and "module1_wrist (demo)" in block
    assert "made 2026-12-19, 2026-12-20" in block
    rows = {line.split("|")[1].strip(): line for line in text.splitlines() if line.startswith("| module1_")}
    wrist, elbow = rows["module1_wrist (demo)"], rows["module1_elbow (demo)"]
    assert wrist.count("(loaded)") == 5  # MuJoCo's three timings, the load itself and OpenSim's time
    assert "(loaded)" not in elbow and "| 0.01 of 2 |" in elbow
    headline = next(line for line in text.splitlines() if line.startswith("| demo | 1 | 2 |"))
    assert headline.count("(loaded)") == 2  # MuJoCo's and OpenSim's sums each hold a loaded time
    assert "x (loaded))." in text.splitlines()[2]  # the ratio of the two
    assert "<h2>Provenance</h2>" in page.read_text() and "(loaded)" in page.read_text()


def test_an_opensim_run_records_its_load_and_a_reference_made_from_it_keeps_both(tmp_path, osim):
    from upexdyn_mj.harness.experiments import load_experiment, load_family
    from upexdyn_mj.harness.references import record_provenance
    from upexdyn_mj.harness.run import Request, run

    family = load_family("demo")
    request = Request(experiment=load_experiment("module1_elbow").for_family(family), family=family, engine="opensim")
    outcome = run(request)
    load = MachineLoad.from_dict(outcome.metrics["machine_load"])
    # the interval holds OpenSim's model building too, and its integration, which alone is wall_s
    assert load.interval_s > outcome.metrics["wall_s"] and load.source == "/proc/stat"
    assert outcome.metrics["provenance"]["opensim"] == metadata.version("opensim")
    reference = tmp_path / "module1_elbow.sto"
    record_provenance(reference, outcome, request.model_path())
    book = json.loads((tmp_path / "provenance.json").read_text())["module1_elbow.sto"]
    assert book["machine_load"] == outcome.metrics["machine_load"]
    assert book["provenance"] == outcome.metrics["provenance"]
