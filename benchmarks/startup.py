"""Start-up benchmark: the wall time of ``upexdyn-run gravity`` in fresh processes, and where it goes.

For the module 1 command (elbow, no muscles) and the module 2 command (elbow,
passive muscles) it prints the median wall time of 5 fresh processes after one
warm-up run:

- **warm**: numba's cache as it is (filled by the warm-up run), the normal case;
- **cold** (``--cold``): every run with an empty ``NUMBA_CACHE_DIR`` of its own, so
  every compiled callback is compiled again (the first run after an install or an edit).

``--readme README.md`` pastes the warm medians into the README's ``startup`` block, with the date and machine.

``--breakdown`` times the parts of one warm run inside a fresh process, each
imported on its own before the command runs: the interpreter, numpy and mujoco,
numba and its CPU target (LLVM), the restraint and muscle callbacks (compiled, or
loaded from the cache), and the rest of the command (of which the simulations,
``wall_s`` in metrics.json). The command runs as ``upexdyn-run`` does, with its
signal handler, so that its figure is drawn in a process of its own
(:mod:`upexdyn_mj.harness.plot_process`): matplotlib is not imported here.

Module 2 needs the fitted conversion in the cache (``UPEXDYN_CACHE``); without it
the first run fits the muscle paths against OpenSim 4.6 for a minute or two.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from upexdyn_mj.harness.machine_load import MachineLoad, sample
from upexdyn_mj.report.readme import measured_on, replace_block

COMMANDS = {
    "module 1": ["gravity", "--joint", "elbow"],
    "module 2": ["gravity", "--joint", "elbow", "--muscles", "passive"],
}
TARGETS_S = {"module 1": 1.0, "module 2": 1.5}  # issue 20 ("Whole process, warm caches, quiet machine")

# Runs in the child: each part imported on its own, then the command itself (which finds them imported).
_BREAKDOWN = r"""
import json, sys, time
parts = {}
t = time.perf_counter()
import numpy, mujoco
parts["numpy + mujoco"] = time.perf_counter() - t
t = time.perf_counter()
import numba
parts["numba"] = time.perf_counter() - t
t = time.perf_counter()
from numba.core.registry import cpu_target
cpu_target.target_context  # LLVM's JIT and numba's helpers: what loading from the cache needs first
parts["numba CPU target (LLVM)"] = time.perf_counter() - t
t = time.perf_counter()
import upexdyn_mj.runtime.restraints
parts["restraint callback"] = time.perf_counter() - t
if "--muscles" in sys.argv:
    t = time.perf_counter()
    import upexdyn_mj.runtime.muscles
    parts["muscle callbacks"] = time.perf_counter() - t
from upexdyn_mj import interrupts
from upexdyn_mj.cli import main
interrupts.install(lambda reached_s, written: None)  # as upexdyn-run: the figure in a process of its own
t = time.perf_counter()
main(sys.argv[1:])
parts["rest of the command"] = time.perf_counter() - t
print(json.dumps(parts), file=sys.stderr)
"""


def _cli() -> list[str]:
    return [sys.executable, "-m", "upexdyn_mj.cli"]


def _run(args: list[str], env: dict[str, str]) -> float:
    start = time.perf_counter()
    subprocess.run(args, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def _env(**extra: str) -> dict[str, str]:
    env = dict(os.environ)
    env.update(extra)
    return env


def measure(name: str, out: Path, runs: int, cold: bool) -> list[float]:
    """Wall times [s] of ``runs`` fresh processes after one warm-up."""
    args = _cli() + COMMANDS[name] + ["--out", str(out), "--overwrite"]
    _run(args, _env())  # warm-up: fills the conversion and numba caches, warms the OS file cache
    walls = []
    for _ in range(runs):
        if cold:
            with tempfile.TemporaryDirectory(prefix="numba-cold-") as empty:
                walls.append(_run(args, _env(NUMBA_CACHE_DIR=empty)))
        else:
            walls.append(_run(args, _env()))
    return walls


def breakdown(name: str, out: Path) -> dict[str, float]:
    """Seconds per part of one warm run of ``name`` in a fresh process."""
    args = COMMANDS[name] + ["--out", str(out), "--overwrite"]
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", _BREAKDOWN, *args],
        env=_env(),
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    total = time.perf_counter() - start
    parts = json.loads(done.stderr.strip().splitlines()[-1])
    interpreter = _run([sys.executable, "-c", "pass"], _env())
    metrics = json.loads(next(out.glob("*/metrics.json")).read_text())
    parts = {"interpreter": interpreter, **parts}
    parts["  of which simulation"] = metrics["wall_s"] + metrics.get("like_for_like_wall_s", 0.0)
    parts["total (wall)"] = total
    return parts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs per command (after one warm-up)")
    parser.add_argument("--cold", action="store_true", help="also time runs with an empty numba cache")
    parser.add_argument("--breakdown", action="store_true", help="also time the parts of one warm run")
    parser.add_argument("--only", choices=tuple(COMMANDS), help="one command only")
    parser.add_argument("--readme", type=Path, help="paste the warm medians into this README's startup block")
    args = parser.parse_args()
    names = [args.only] if args.only else list(COMMANDS)
    print(
        f"upexdyn-run start-up, median of {args.runs} fresh processes after one warm-up "
        f"(UPEXDYN_CACHE={os.environ.get('UPEXDYN_CACHE', '(default)')}, "
        f"NUMBA_CACHE_DIR={os.environ.get('NUMBA_CACHE_DIR', '(default: the cache folder)')})"
    )
    warm: dict[str, float] = {}
    start = sample()
    with tempfile.TemporaryDirectory(prefix="startup-") as tmp:
        for name in names:
            out = Path(tmp) / name.replace(" ", "")
            kinds = ["warm"] + (["cold"] if args.cold else [])
            for kind in kinds:
                walls = measure(name, out, args.runs, cold=kind == "cold")
                if kind == "warm":
                    warm[name] = statistics.median(walls)
                target = f" (target {TARGETS_S[name]:.1f} s)" if kind == "warm" else ""
                print(
                    f"{name} {kind:4}: median {statistics.median(walls):6.2f} s{target}; runs "
                    + " ".join(f"{w:.2f}" for w in walls),
                    flush=True,
                )
            if args.breakdown:
                for part, seconds in breakdown(name, out).items():
                    print(f"    {part:24} {seconds:6.3f} s", flush=True)
    if args.readme:
        load = MachineLoad.between(start, sample())  # the children's CPU is ours: they were waited for
        replace_block(args.readme, "startup", "startup", readme_block(warm, args.runs, load))


def readme_block(warm: dict[str, float], runs: int, load: MachineLoad) -> str:
    """The warm medians as the README's startup block."""
    rows = ["| command | wall time, whole process, warm caches [s] |", "|---|---|"]
    rows += [f"| `upexdyn-run {' '.join(COMMANDS[name])}` ({name}) | {seconds:.2f} |" for name, seconds in warm.items()]
    return "\n".join(rows) + f"\n\nMedian of {runs} fresh processes after one warm-up. " + measured_on(load.describe())


if __name__ == "__main__":
    main()
