"""What recording provenance and machine load costs a run: ``python benchmarks/provenance_cost.py``.

Each repeat is a fresh process, as a user's first command is, with numpy and MuJoCo imported (every run
has them by the time it records): the first :func:`~upexdyn_mj.harness.provenance.provenance` call (the
``git status`` child included, in CPU time too) and one :func:`~upexdyn_mj.harness.machine_load.sample`
(a run takes two). Wall times depend on how loaded the machine is; CPU times much less.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys

_PROBE = """
import json, resource, time
import mujoco, numpy
def cpu_s():
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime
from upexdyn_mj.harness.machine_load import sample
from upexdyn_mj.harness.provenance import provenance
wall, cpu = time.perf_counter(), cpu_s()
provenance()
wall1, cpu1 = time.perf_counter(), cpu_s()
for _ in range(1000):
    sample()
print(json.dumps({"provenance_wall_ms": (wall1 - wall) * 1e3, "provenance_cpu_ms": (cpu1 - cpu) * 1e3,
                  "sample_ms": time.perf_counter() - wall1}))  # s for 1000 samples: ms for one
"""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=10, help="fresh processes to measure")
    args = parser.parse_args()
    from upexdyn_mj.harness.machine_load import MachineLoad, sample

    began = sample()
    runs = [
        json.loads(subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True, check=True).stdout)
        for _ in range(args.repeats)
    ]
    load = MachineLoad.between(began, sample())
    for key, what in (
        ("provenance_wall_ms", "provenance(), wall [ms]"),
        ("provenance_cpu_ms", "provenance(), CPU [ms]"),
        ("sample_ms", "sample(), wall [ms]"),
    ):
        values = [r[key] for r in runs]
        print(f"{what}: median {statistics.median(values):.3g}, min {min(values):.3g}, max {max(values):.3g}")
    # the probes are our children: waited for, their CPU is ours, so "others" is everyone else
    print(f"while measured: {load.describe()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
