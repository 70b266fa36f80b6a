"""What needs no OpenSim runs without it: the runtime, the writer, `convert --no-fit` and MuJoCo runs.

Each case runs in a fresh interpreter whose import system refuses `opensim`, as on a machine without it.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from conftest import REPO

_BLOCK = textwrap.dedent("""
    import sys

    class _NoOpenSim:
        def find_spec(self, name, path=None, target=None):
            if name == "opensim" or name.startswith("opensim."):
                raise ModuleNotFoundError("No module named 'opensim' (blocked by the test)")
            return None

    sys.meta_path.insert(0, _NoOpenSim())
""")


def _run(code: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
    script = _BLOCK + textwrap.dedent(code) + "\nassert 'opensim' not in sys.modules, 'opensim was imported'\n"
    return subprocess.run([sys.executable, "-c", script], cwd=cwd, capture_output=True, text=True, timeout=300)


def _cli(*argv: str) -> str:
    return f"from upexdyn_mj.cli import main\nsys.exit(main({list(argv)!r}))"


def test_every_module_but_the_opensim_engine_imports_without_opensim():
    result = _run("""
        import importlib, pkgutil
        import converters, upexdyn_mj
        for package in (converters, upexdyn_mj):
            for module in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
                if not module.name.endswith("__main__"):  # running the CLI is not importing it
                    importlib.import_module(module.name)
    """)
    assert result.returncode == 0, result.stderr


def test_demo_run_and_no_fit_conversion_need_no_opensim(tmp_path):
    run = _run(_cli("gravity", "--joint", "elbow", "--model", "demo", "--out", str(tmp_path)))
    assert run.returncode == 0, run.stderr
    metrics = json.loads((tmp_path / "module1_elbow_demo" / "metrics.json").read_text())
    assert metrics["scores"]["elbow_flexion"]["opensim"]["rmse_deg"] < 0.01  # the committed OpenSim 4.6 run
    convert = _run(
        _cli("convert", str(REPO / "assets" / "osim" / "demo_arm.osim"), "--no-fit", "-o", str(tmp_path / "demo.xml"))
    )
    assert convert.returncode == 0, convert.stderr
    assert (tmp_path / "demo.xml").is_file()


def test_an_opensim_run_without_opensim_is_one_clear_line(tmp_path):
    result = _run(_cli("gravity", "--joint", "elbow", "--model", "demo", "--engine", "opensim", "--out", str(tmp_path)))
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "upexdyn-run: error: OpenSim 4.6 is not installed: pip install 'upexdyn-mj[opensim]' (or make setup)"
    ]
    assert not any(tmp_path.iterdir())


def test_a_muscle_run_of_an_already_converted_model_needs_no_opensim(ms41_dir, tmp_path):
    """With the conversion in the cache, a module 2 run is MuJoCo alone; the live reference says it was not run."""
    from converters.mjcf import write_mjcf
    from converters.mjcf.save import save_mjcf
    from converters.osim import read_osim
    from upexdyn_mj.harness.experiments import load_experiment, load_family
    from upexdyn_mj.harness.models import fitted_spec_path

    model_path = load_family("ms41").model_path(load_experiment("module2_elbow").model)
    save_mjcf(write_mjcf(read_osim(model_path)).spec, fitted_spec_path(model_path, tmp_path / "cache"))
    result = _run(
        _cli(
            "gravity",
            "--joint",
            "elbow",
            "--muscles",
            "passive",
            "--duration",
            "0.1",
            "--cache",
            str(tmp_path / "cache"),
            "--out",
            str(tmp_path / "out"),
        )
    )
    assert result.returncode == 0, result.stderr
    assert "vs opensim: not run: OpenSim 4.6 is not installed" in result.stdout
    metrics = json.loads((tmp_path / "out" / "module2_elbow_ms41" / "metrics.json").read_text())
    assert metrics["sim_time_s"] == pytest.approx(0.1) and metrics["scores"]["elbow_flexion"]["opensim"] is None
