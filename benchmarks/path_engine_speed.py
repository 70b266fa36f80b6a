import numpy as np, mujoco, time
from numba import njit
from converters.osim import read_osim
from converters.mjcf import write_mjcf
from upexdyn_mj.runtime.model_info import describe
from upexdyn_mj.runtime.opensim_paths.tables import path_tables
from upexdyn_mj.runtime.opensim_paths.engine import compute_path, generalized_force, MAX_ENTRIES, ENTRY_COLUMNS
from upexdyn_mj.runtime.wraps.common import RESULT_SIZE, fresh_previous
path = '/work/shared/upstream/MoBL-ARMS Upper Extremity Model/Benchmarking Simulations/3.3 Model with Millard-Schutte Matched Curves/MOBL_ARMS_module2_4_allmuscles.osim'
im = read_osim(path); spec = write_mjcf(im).spec; info = describe(spec)
m = spec.compile(); d = mujoco.MjData(m); tables = path_tables(m)
values = {"shoulder_elv": 0.43, "elbow_flexion": 0.8, "pro_sup": 0.3}
for j, v in info.joint_values(values).items(): d.qpos[m.joint(j).qposadr[0]] = v
mujoco.mj_kinematics(m, d)
prev = np.zeros((len(tables.wraps), RESULT_SIZE)); [fresh_previous(r) for r in prev]
wl = np.zeros(len(tables.wraps)); entries = np.zeros((MAX_ENTRIES, ENTRY_COLUMNS)); cache = np.zeros((len(tables.wraps), 2, 4)); Q = np.zeros(m.nv)
@njit
def loop(k, reps, paths, points, functions, coordinates, wraps, objects, qpos, xpos, xmat, prev, wl, entries, cache, Q, bp, ja, jn, jt, jd, xa, xx):
    s = 0.0
    for _ in range(reps):
        n, L = compute_path(paths[k], points, functions, coordinates, wraps, objects, qpos, xpos, xmat, prev, wl, entries, cache)
        generalized_force(entries, n, points, functions, coordinates, qpos, xpos, xmat, bp, ja, jn, jt, jd, xa, xx, cache, Q)
        s += L
    return s
args = (tables.paths, tables.points, tables.functions, tables.coordinates, tables.wraps, tables.objects, d.qpos, d.xpos, d.xmat, prev, wl, entries, cache, Q, m.body_parentid, m.body_jntadr, m.body_jntnum, m.jnt_type, m.jnt_dofadr, d.xanchor, d.xaxis)
loop(0, 1, *args)
rows = []
for k, name in enumerate(tables.names):
    t = time.perf_counter(); loop(k, 2000, *args); dt = (time.perf_counter() - t) / 2000
    p = tables.paths[k]; kinds = [int(tables.objects[int(tables.wraps[w, 0]), 0]) for w in range(p[2], p[2] + p[3])]
    rows.append((dt * 1e6, name, kinds))
for r in sorted(rows, reverse=True)[:15]: print(f"{r[1]:9s} {r[0]:8.2f} us  wraps {r[2]}")
print("total us", sum(r[0] for r in rows))
