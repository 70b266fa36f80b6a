"""upexdyn-mj: OpenSim's MoBL-ARMS benchmark models in MuJoCo, with OpenSim's restraints and muscles.

Convert an OpenSim model, then step it in your own MuJoCo code::

    import mujoco
    import upexdyn_mj

    upexdyn_mj.convert("arm.osim", "arm.xml")              # seconds; fit=True also fits plain-MuJoCo tendons
    model = upexdyn_mj.load("assets/mjcf/demo_arm.xml")   # exact inertias
    data = mujoco.MjData(model)
    with upexdyn_mj.installed(model, data):               # restraint and muscle callbacks, for this data
        upexdyn_mj.equilibrate(model, data)               # fibres at equilibrium, as OpenSim's equilibrateMuscles
        for _ in range(1000):
            mujoco.mj_step(model, data)

``mujoco.rollout`` and ``mujoco.viewer`` work inside the block too. MuJoCo's
callbacks are process-wide: see :func:`installed` for what that means for code
with callbacks of its own. MuJoCo's warnings are left to MuJoCo here (importing
this package installs nothing); the harness's runs record them instead of
printing them (:mod:`upexdyn_mj.runtime.mujoco_warnings`, which also gives
MuJoCo's handler back on request).

Subpackages: :mod:`upexdyn_mj.runtime` (what the step loop calls, no file I/O,
no OpenSim), :mod:`upexdyn_mj.opensim_engine` (the OpenSim 4.6 reference),
:mod:`upexdyn_mj.fitting` (muscle paths fitted against OpenSim),
:mod:`upexdyn_mj.checks` (fidelity reports), :mod:`upexdyn_mj.harness` (the
benchmark's experiments), :mod:`upexdyn_mj.cli` (``upexdyn-run``). Every error a
user can cause is an :class:`UpexdynError`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from upexdyn_mj.pictures.gl import prefer_headless

prefer_headless()  # before anything imports mujoco: it picks its OpenGL once

from upexdyn_mj.errors import ConversionError, UpexdynError  # noqa: E402

if TYPE_CHECKING:
    from upexdyn_mj.converting import convert
    from upexdyn_mj.loading import load, load_spec
    from upexdyn_mj.runtime.install import equilibrate, installed
    from upexdyn_mj.runtime.model_info import describe

__all__ = ["convert", "load", "load_spec", "installed", "equilibrate", "describe", "UpexdynError", "ConversionError"]
__version__ = "0.1.0"

# Imported on first use, so that `upexdyn-run --help` or an input error does not pay for MuJoCo and numba.
_LAZY = {
    "convert": "upexdyn_mj.converting",
    "load": "upexdyn_mj.loading",
    "load_spec": "upexdyn_mj.loading",
    "installed": "upexdyn_mj.runtime.install",
    "equilibrate": "upexdyn_mj.runtime.install",
    "describe": "upexdyn_mj.runtime.model_info",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'upexdyn_mj' has no attribute {name!r}")
