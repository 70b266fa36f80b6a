"""The fit of SIMM's restraint functions as CoordinateLimitForces: exact where the form allows, and the
same bits on any machine (issue 19: the fit had followed the BLAS kernel's rounding into the MJCF).
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys

import numpy as np
import pytest

from converters.simm import read_simm
from converters.simm.restraints import _limit_force, fit_limit_force

DYNAMIC = "opensim-core_simmToOpenSim_test/dynamic.jnt"
GAIT2D = "cblair_UofI_gait2d/joints.jnt"  # its muscle_file line names muscles_c.in
# The child prints every fitted number of the real model's 34 restraints, in full (repr).
_CHILD = (
    "import json, sys; from pathlib import Path; from converters.simm import read_simm; "
    "print(json.dumps([[repr(f.lower_stiffness), repr(f.upper_stiffness), repr(f.transition)] "
    "for f in read_simm(Path(sys.argv[1])).limit_forces]))"
)


def _fitted_numbers(jnt) -> list[list[str]]:  # type: ignore[no-untyped-def]
    return [[repr(f.lower_stiffness), repr(f.upper_stiffness), repr(f.transition)] for f in read_simm(jnt).limit_forces]


def _openblas_with_kernels() -> bool:
    """numpy's BLAS is an x86-64 OpenBLAS built for every CPU (DYNAMIC_ARCH), so OPENBLAS_CORETYPE picks one."""
    config = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
    return (
        platform.machine() in ("x86_64", "AMD64")
        and "openblas" in config.get("name", "")
        and "DYNAMIC_ARCH" in config.get("openblas configuration", "")
    )


def test_a_limit_force_is_fitted_back_to_its_own_stiffnesses_and_transition():
    """Samples of a CoordinateLimitForce (3 and 0.5 N m/deg, transition 2 deg) give it back.

    Brent's method stops at sqrt(machine eps) = 1.5e-8 relative to the transition (6.6e-9 measured);
    the stiffnesses then follow in closed form (3e-12 measured).
    """
    x = np.linspace(0.0, 20.0, 200)
    k_low, k_high, transition, error = fit_limit_force(x, _limit_force(x, 3.0, 2.0), x, _limit_force(x, 0.5, 2.0))
    assert transition == pytest.approx(2.0, rel=1e-7)
    assert (k_low, k_high) == pytest.approx((3.0, 0.5), rel=1e-9)
    assert error < 1e-6  # N m, of torques up to 60 N m


@pytest.mark.parametrize("jnt", [DYNAMIC, GAIT2D])
def test_the_same_function_on_both_sides_gives_the_same_stiffness_on_both(simm_dir, jnt):
    """Every restraint pair of these files is one function (f43) below and above the range; least
    squares had left gait2d's 1.7e-10 apart (24.434066681734954, 24.43406667757416), where its
    tolerance stopped it."""
    forces = read_simm(simm_dir / jnt).limit_forces
    assert forces and all(f.lower_stiffness == f.upper_stiffness for f in forces)


@pytest.mark.skipif(not _openblas_with_kernels(), reason="OPENBLAS_CORETYPE needs numpy's DYNAMIC_ARCH OpenBLAS")
def test_the_fit_writes_the_same_bits_with_another_blas_kernel(simm_dir):
    """The fit under OpenBLAS's Prescott kernels (SSE3, as on a CPU without AVX) equals this process's.

    scipy's least_squares wrote stiffness 2.2092733240477815 there and 2.209273324095427 with the
    Haswell/Zen kernels: enough for a run of the model on the edge of stability to end otherwise.
    """
    env = {**os.environ, "OPENBLAS_CORETYPE": "Prescott"}
    child = subprocess.run(
        [sys.executable, "-c", _CHILD, str(simm_dir / DYNAMIC)], env=env, capture_output=True, text=True, check=True
    )
    assert json.loads(child.stdout) == _fitted_numbers(simm_dir / DYNAMIC)
