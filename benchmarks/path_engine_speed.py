"""The path engine's cost: microseconds per path (length and generalized force), per muscle and in all.

One pose of the ms33 module 2/4 model (all 50 muscles, every wrap kind); each path is computed
2000 times in compiled code, as the muscle callbacks compute it at every force evaluation (RK4: four
per step). ``--model FILE.osim`` takes another model.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import mujoco
import numpy as np
from numba import njit

from converters.mjcf import write_mjcf
from converters.osim import read_osim
from upexdyn_mj.config import data_root
from upexdyn_mj.runtime.model_info import describe
from upexdyn_mj.runtime.opensim_paths.engine import ENTRY_COLUMNS, MAX_ENTRIES, compute_path, generalized_force
from upexdyn_mj.runtime.opensim_paths.tables import path_tables
from upexdyn_mj.runtime.wraps.common import RESULT_SIZE, fresh_previous

MODULE2_4 = ("Benchmarking Simulations/3.3 Model with Millard-Schutte Matched Curves/"
             "MOBL_ARMS_module2_4_allmuscles.osim")
POSE = {"shoulder_elv": 0.43, "elbow_flexion": 0.8, "pro_sup": 0.3}


@njit
def _repeat(k, reps, paths, points, functions, coordinates, wraps, objects, qpos, xpos, xmat, previous,  # type: ignore[no-untyped-def]
            wrap_length, entries, cache, q, parent, jntadr, jntnum, jnttype, dofadr, xanchor, xaxis) -> float:
    total = 0.0
    for _ in range(reps):
        n, length = compute_path(paths[k], points, functions, coordinates, wraps, objects, qpos, xpos, xmat,
                                 previous, wrap_length, entries, cache)
        generalized_force(entries, n, points, functions, coordinates, qpos, xpos, xmat, parent, jntadr, jntnum,
                          jnttype, dofadr, xanchor, xaxis, cache, q)
        total += length
    return total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--model", type=Path, help="an .osim file (default: the ms33 module 2/4 model)")
    parser.add_argument("--reps", type=int, default=2000)
    args = parser.parse_args()
    path = args.model or data_root("release") / MODULE2_4
    spec = write_mjcf(read_osim(path)).spec
    info = describe(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    for joint, value in info.joint_values(POSE).items():
        data.qpos[model.joint(joint).qposadr[0]] = value
    mujoco.mj_kinematics(model, data)
    tables = path_tables(model)
    n = max(len(tables.wraps), 1)
    previous = np.zeros((n, RESULT_SIZE))
    for row in previous:
        fresh_previous(row)
    arrays = (tables.paths, tables.points, tables.functions, tables.coordinates, tables.wraps, tables.objects,
              data.qpos, data.xpos, data.xmat, previous, np.zeros(n), np.zeros((MAX_ENTRIES, ENTRY_COLUMNS)),
              np.zeros((n, 2, 4)), np.zeros(model.nv), model.body_parentid, model.body_jntadr, model.body_jntnum,
              model.jnt_type, model.jnt_dofadr, data.xanchor, data.xaxis)
    _repeat(0, 1, *arrays)  # compile
    rows = []
    for k, name in enumerate(tables.names):
        start = time.perf_counter()
        _repeat(k, args.reps, *arrays)
        p = tables.paths[k]
        kinds = [int(tables.objects[int(tables.wraps[w, 0]), 0]) for w in range(p[2], p[2] + p[3])]
        rows.append(((time.perf_counter() - start) / args.reps * 1e6, name, kinds))
    print(f"{path.name}: microseconds per path (wrap kinds: 0 sphere, 1 cylinder, 2 ellipsoid, 3 torus)")
    for us, name, kinds in sorted(rows, reverse=True):
        print(f"  {name:10s} {us:8.2f}  {kinds}")
    print(f"  all {len(rows)} paths: {sum(r[0] for r in rows):.1f} us")


if __name__ == "__main__":
    main()
