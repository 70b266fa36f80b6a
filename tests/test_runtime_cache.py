"""numba's on-disk cache of the compiled callbacks: correct in every process that loads it.

The callbacks find their registry through a process symbol (runtime.registry), so code
compiled and cached by one process must work, unchanged, in another whose tables live
elsewhere; and several MjData registered at once must each get their own forces.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import llvmlite.binding as ll
import mujoco
import numpy as np
import pytest

from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.runtime import registry
from upexdyn_mj.runtime.install import installed

REPO = Path(__file__).resolve().parent.parent

# A child process: the tutorial's Schutte arm with restraints and muscles, two MjData at two states
# registered at once; prints the forces (exact, as float.hex) and whether each callback came from the cache.
_CHILD = r"""
import json, sys
import mujoco, numpy as np
from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.runtime import muscles, restraints
from upexdyn_mj.runtime.install import equilibrate, installed

model = compile_spec(write_mjcf(read_osim(sys.argv[1])).spec)
datas = [mujoco.MjData(model) for _ in range(2)]
out = {"hits": [restraints._passive.cache_hits, muscles._act_dyn.cache_hits, muscles._act_bias.cache_hits]}
for k, data in enumerate(datas):
    mujoco.mj_resetDataKeyframe(model, data, model.key("default").id)
    data.qpos[:] += 0.05 * (k + 1)
    data.qvel[:] = 0.3 * (k + 1)
with installed(model, datas[0]), installed(model, datas[1]):
    for k, data in enumerate(datas):
        equilibrate(model, data, 0.1 * (k + 1))
        data.ctrl[:] = 0.5
        mujoco.mj_forward(model, data)
    for _ in range(5):
        for data in datas:
            mujoco.mj_step(model, data)
out["data"] = [{name: [float(v).hex() for v in getattr(d, name)] for name in ("qfrc_passive", "act_dot",
               "actuator_force", "qpos")} for d in datas]
out["numba_refreshed"] = "numba.np.linalg" in sys.modules  # numba's typing and lowering registries, loaded
print(json.dumps(out))
"""

# A child that fills the cache with the restraint callback alone, as a run without muscles does.
_RESTRAINTS_ONLY = r"""
import sys
import mujoco
from converters.mjcf import compile_spec, write_mjcf
from converters.osim import read_osim
from upexdyn_mj.runtime import restraints
from upexdyn_mj.runtime.install import installed

model = compile_spec(write_mjcf(read_osim(sys.argv[1])).spec)
data = mujoco.MjData(model)
with installed(model, data, muscles=False):
    mujoco.mj_forward(model, data)
print(restraints._passive.cache_hits)
"""


def _child(osim: Path, cache: Path, program: str = _CHILD):  # type: ignore[no-untyped-def]
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    done = subprocess.run(
        [sys.executable, "-c", program, str(osim)], env=env, cwd=REPO, check=True, capture_output=True, text=True
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def schutte_osim(tutorial33_dir) -> Path:
    return tutorial33_dir / "ModelFiles" / "MoBL_ARMS_module6_7_CMC.osim"


def test_a_process_loading_the_cache_gets_the_same_forces_as_the_one_that_filled_it(schutte_osim, tmp_path):
    cache = tmp_path / "numba"
    assert _child(schutte_osim, cache, _RESTRAINTS_ONLY) == 0, "an empty cache: the first process compiles"
    assert list(cache.rglob("*.nbc")), "and fills the cache"
    # the restraints loaded without numba's refresh of its target, then the muscles compiled after it
    first = _child(schutte_osim, cache)
    assert first["hits"] == [1, 0, 0] and first["numba_refreshed"], "a partly filled cache: loaded, then compiled"
    second = _child(schutte_osim, cache)
    assert second["hits"] == [1, 1, 1], "the next process loads every callback from the cache"
    assert not second["numba_refreshed"], "loading compiled code needs none of numba's compiler registries"
    assert second["data"] == first["data"]  # bit for bit, both MjData
    assert first["data"][0] != first["data"][1], "the two MjData got their own states and forces"
    # two processes at once, both from the cache
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    both = [
        subprocess.Popen(
            [sys.executable, "-c", _CHILD, str(schutte_osim)], env=env, cwd=REPO, stdout=subprocess.PIPE, text=True
        )
        for _ in range(2)
    ]
    for process in both:
        stdout, _ = process.communicate()
        assert process.returncode == 0
        assert json.loads(stdout.strip().splitlines()[-1]) == second


def test_two_mjdata_registered_at_once_each_get_the_restraint_forces_of_their_own_state(demo_osim):
    model = compile_spec(write_mjcf(read_osim(demo_osim)).spec)
    datas = [mujoco.MjData(model) for _ in range(3)]
    rng = np.random.default_rng(3)
    for data in datas:
        data.qpos[:] = model.qpos0 + rng.uniform(-2.0, 2.0, model.nq)
        data.qvel[:] = rng.uniform(-3.0, 3.0, model.nv)
    alone = []
    for data in datas:
        with installed(model, data, muscles=False):
            mujoco.mj_forward(model, data)
            alone.append(data.qfrc_passive.copy())
    assert not np.array_equal(alone[0], alone[1])
    with (
        installed(model, datas[0], muscles=False),
        installed(model, datas[1], muscles=False),
        installed(model, datas[2], muscles=False),
    ):
        for data in reversed(datas):
            mujoco.mj_forward(model, data)
    for data, expected in zip(datas, alone, strict=True):
        np.testing.assert_array_equal(data.qfrc_passive, expected)


def test_the_compiled_code_reads_the_registry_tables_of_this_process():
    from upexdyn_mj.runtime import restraints

    table = restraints._REGISTRY
    assert ll.address_of_symbol("upexdyn_mj_restraints_registry") == table.address == table.table.ctypes.data
    assert registry.Registry(table.columns, "restraints").table is table.table, "one table per registry"
    with pytest.raises(AssertionError, match="columns"):  # no user can cause it: two runtimes in one process
        registry.Registry(table.columns + 1, "restraints")


def test_every_module_with_cached_numba_code_is_in_the_cache_stamp():
    """A compiled module left out of registry._COMPILED would be cached under numba's own per-file
    stamp: an edit of a module it calls into would leave its cached code stale."""
    runtime = REPO / "upexdyn_mj" / "runtime"
    cached = {p.resolve() for p in runtime.rglob("*.py") if re.search(r"\b(njit|cfunc)\(", p.read_text())}
    assert cached == set(registry._COMPILED)
    assert all(path.exists() for path in registry._SOURCES)
    assert all("cache=False" not in p.read_text() for p in cached)
