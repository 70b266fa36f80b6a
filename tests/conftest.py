"""Shared fixtures: data locations (read in place, never copied) and model paths."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from upexdyn_mj.pictures.gl import prefer_headless

prefer_headless()  # before any test module imports mujoco (converters does): rendering tests need EGL here

REPO = Path(__file__).resolve().parent.parent
UPSTREAM = REPO.parent / "shared" / "upstream"

os.environ.setdefault("UPEXDYN_RELEASE", str(UPSTREAM / "MoBL-ARMS Upper Extremity Model"))
os.environ.setdefault("UPEXDYN_TUTORIAL33", str(UPSTREAM / "MoBL_ARMS_OpenSim_tutorial_33"))
os.environ.setdefault("UPEXDYN_SIMM", str(UPSTREAM / "simm"))

RELEASE = Path(os.environ["UPEXDYN_RELEASE"])
TUTORIAL33 = Path(os.environ["UPEXDYN_TUTORIAL33"])
SIMM = Path(os.environ["UPEXDYN_SIMM"])
MS41 = RELEASE / "Benchmarking Simulations" / "4.1 Model with Millard-Schutte Matched Curves"
DEMO_OSIM = REPO / "assets" / "osim" / "demo_arm.osim"
DEMO_OSIM_30000 = REPO / "assets" / "osim" / "demo_arm_30000.osim"
BROKEN = REPO / "tests" / "fixtures" / "broken"

try:  # keep OpenSim from writing opensim.log into the working directory
    import opensim as _opensim

    _opensim.Logger.removeFileSink()
except ImportError:  # pragma: no cover - OpenSim is optional
    _opensim = None


def release_osim_files() -> list[Path]:
    """Every .osim of the release and of the 3.3 tutorial (empty when the data are absent)."""
    files: list[Path] = []
    if RELEASE.is_dir():
        files += sorted(RELEASE.glob("Benchmarking Simulations/*/*.osim"))
        files += sorted(RELEASE.glob("Model/3.3/*.osim"))
        files += sorted(RELEASE.glob("Model/4.1/*.osim"))
    if TUTORIAL33.is_dir():
        files += sorted(TUTORIAL33.glob("ModelFiles/*.osim"))
    return files


def osim_id(path: Path) -> str:
    for base in (RELEASE, TUTORIAL33):
        try:
            return str(path.relative_to(base))
        except ValueError:
            pass
    return path.name


@pytest.fixture(scope="session")
def release_dir() -> Path:
    if not (RELEASE / "Benchmarking Simulations").is_dir():
        pytest.skip(f"MoBL-ARMS release not found at {RELEASE} (set UPEXDYN_RELEASE)")
    return RELEASE


@pytest.fixture(scope="session")
def tutorial33_dir() -> Path:
    if not (TUTORIAL33 / "ModelFiles").is_dir():
        pytest.skip(f"MoBL-ARMS 3.3 tutorial not found at {TUTORIAL33} (set UPEXDYN_TUTORIAL33)")
    return TUTORIAL33


@pytest.fixture(scope="session")
def simm_dir() -> Path:
    """The legacy SIMM models (read in place; tests copy to tmp_path before editing)."""
    if not (SIMM / "opensim-core_simmToOpenSim_test").is_dir():
        pytest.skip(f"SIMM models not found at {SIMM} (set UPEXDYN_SIMM)")
    return SIMM


@pytest.fixture(scope="session")
def ms41_dir(release_dir: Path) -> Path:
    path = release_dir / "Benchmarking Simulations" / "4.1 Model with Millard-Schutte Matched Curves"
    if not path.is_dir():
        pytest.skip(f"{path} not found")
    return path


@pytest.fixture(scope="session")
def demo_osim() -> Path:
    assert DEMO_OSIM.is_file(), f"the demo arm is committed at {DEMO_OSIM}"
    return DEMO_OSIM


@pytest.fixture(scope="session")
def demo_osim_30000() -> Path:
    assert DEMO_OSIM_30000.is_file(), f"the 3.x demo arm is committed at {DEMO_OSIM_30000}"
    return DEMO_OSIM_30000


@pytest.fixture(scope="session")
def osim():
    """The opensim module (skips when OpenSim 4.6 is not installed)."""
    if _opensim is None:
        pytest.skip("opensim is not installed")
    return _opensim


def realize_muscle_state(osim, model, state, muscle, activation: float, fiber: float | None, excitation: float) -> None:
    """Put one OpenSim muscle in a state and realize the model to Acceleration.

    A muscle's length, velocity and dynamics infos are Position- and Velocity-stage cache entries
    that changing only its states does not invalidate (setActivation/setFiberLength would, but they
    clamp), so the stages are invalidated by hand; in an integration q and u change too.
    """
    muscle.setStateVariableValue(state, "activation", float(activation))
    if fiber is not None:
        muscle.setStateVariableValue(state, "fiber_length", float(fiber))
    state.invalidateAll(osim.Stage(osim.Stage.Position))
    model.realizeVelocity(state)
    controls = model.updControls(state)
    muscle.setControls(osim.Vector(1, float(excitation)), controls)
    model.setControls(state, controls)
    model.realizeAcceleration(state)
