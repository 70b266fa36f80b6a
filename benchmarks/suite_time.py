"""The default test suite's size and time, as CI runs it: a fresh cache folder, then (``--warm-too``) again on the
cache the first run filled, so the cost of CI's fresh cache is the difference.

Each run is ``python -m pytest -q -m "not slow"`` in a fresh process with ``UPEXDYN_CACHE`` and
``NUMBA_CACHE_DIR`` in a new folder (what ``.ci/run`` does); its JUnit XML gives the counts and the time of the
cross-platform regression checks (``tests/test_regression.py``). ``--readme README.md`` pastes the figures into
the README's ``suite`` block with the date and machine.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from upexdyn_mj.harness.machine_load import MachineLoad, sample
from upexdyn_mj.report.readme import measured_on, replace_block

REGRESSION_FILE = "test_regression"


@dataclass(frozen=True)
class SuiteRun:
    wall_s: float
    passed: int
    failed: int
    skipped: int
    regression_s: float
    """the regression checks' share of the wall time"""
    regression_tests: int
    load: MachineLoad
    """how busy the machine was besides the suite (its processes were waited for, so their CPU is ours)"""

    @property
    def counts(self) -> str:
        return f"{self.passed} passed, {self.failed} failed, {self.skipped} skipped"


def run_suite(cache: Path) -> SuiteRun:
    """The default suite once, with ``cache`` as its cache folder."""
    env = dict(os.environ, UPEXDYN_CACHE=str(cache), NUMBA_CACHE_DIR=str(cache / "numba"))
    junit = cache / "junit.xml"
    start = sample()
    subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-m", "not slow", f"--junitxml={junit}"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    load = MachineLoad.between(start, sample())
    cases = etree.parse(str(junit)).getroot().iter("testcase")
    passed = failed = skipped = regression = 0
    regression_s = 0.0
    for case in cases:
        if case.find("skipped") is not None:
            skipped += 1
        elif case.find("failure") is not None or case.find("error") is not None:
            failed += 1
        else:
            passed += 1
        if REGRESSION_FILE in (case.get("classname") or ""):
            regression += 1
            regression_s += float(case.get("time") or 0.0)
    return SuiteRun(load.interval_s, passed, failed, skipped, regression_s, regression, load)


def readme_block(fresh: SuiteRun, warm: SuiteRun | None) -> str:
    lines = [
        f"The default suite (`make test`), as CI runs it with a fresh cache: {fresh.counts} in "
        f"{fresh.wall_s / 60:.1f} min, of which the {fresh.regression_tests} regression checks "
        f"{fresh.regression_s / 60:.1f} min."
    ]
    if warm is not None:
        lines.append(
            f"Again on the cache that run filled: {warm.wall_s / 60:.1f} min, so CI's fresh cache costs "
            f"{(fresh.wall_s - warm.wall_s) / 60:.1f} min."
        )
    busiest = max((r for r in (fresh, warm) if r is not None), key=lambda r: r.load.others_cores or 0.0)
    lines.append(measured_on(busiest.load.describe()))
    return " ".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--warm-too", action="store_true", help="run the suite again on the cache it filled")
    parser.add_argument("--readme", type=Path, help="paste the figures into this README's suite block")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="suite-cache-") as tmp:
        fresh = run_suite(Path(tmp))
        print(
            f"fresh cache: {fresh.counts}, {fresh.wall_s:.0f} s (regression checks {fresh.regression_s:.0f} s)",
            flush=True,
        )
        warm = run_suite(Path(tmp)) if args.warm_too else None
        if warm is not None:
            print(f"warm cache: {warm.counts}, {warm.wall_s:.0f} s", flush=True)
    if args.readme:
        replace_block(args.readme, "suite", "readme-suite", readme_block(fresh, warm))


if __name__ == "__main__":
    main()
