"""The muscle check: every muscle's tendon force, MuJoCo vs OpenSim 4.6 (``upexdyn-run muscles``).

Both engines get the inputs of :mod:`upexdyn_mj.checks.muscle_bench` (an equilibrium
grid and a 1 s trajectory of muscle-tendon length and excitation); errors are in
percent of the muscle's max isometric force. OpenSim's answers are kept as JSON
keyed by the model file's SHA-256 and the bench, so a stored answer (a cache
directory, or the committed ``reference_results/opensim46/<family>/muscle_check.json``)
is used only for the file and bench it was made from.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from converters.model import Model
from converters.stamps import code_stamp, library_stamp
from upexdyn_mj.bench_inputs import BENCH, Bench
from upexdyn_mj.checks import muscle_bench
from upexdyn_mj.staging import write_text_whole

__all__ = [
    "OpenSimAnswers",
    "opensim_answers",
    "load_answers",
    "save_answers",
    "cached_answers_path",
    "muscle_check",
    "write_muscle_check",
    "MUSCLE_CHECK_FILES",
    "STATIC_GOAL_PCT",
    "DYNAMIC_RMS_GOAL_PCT",
]

STATIC_GOAL_PCT = 0.5
DYNAMIC_RMS_GOAL_PCT = 1.0


@dataclass
class OpenSimAnswers:
    model_sha256: str
    bench: dict
    muscles: list[str]
    equilibrium_N: np.ndarray
    """(norm fibre lengths, activations, muscles)"""
    trajectory_N: np.ndarray
    """(times, muscles)"""
    wall_s: float


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _bench_key(bench: Bench) -> dict:
    return json.loads(json.dumps(dataclasses.asdict(bench)))


def opensim_answers(osim_path: Path, model: Model, bench: Bench = BENCH) -> OpenSimAnswers:
    """Run the bench in OpenSim 4.6 (minutes for 50 compliant muscles: its integrator follows the fibres)."""
    from upexdyn_mj.opensim_engine.muscle_bench import opensim_equilibrium, opensim_trajectory

    muscles = muscle_bench.checked_muscles(model)
    start = time.perf_counter()
    equilibrium = opensim_equilibrium(osim_path, muscles, bench)
    trajectory = opensim_trajectory(osim_path, muscles, bench)
    return OpenSimAnswers(
        _sha256(osim_path),
        _bench_key(bench),
        [m.name for m in muscles],
        equilibrium,
        trajectory,
        time.perf_counter() - start,
    )


def cached_answers_path(cache_dir: Path, osim_path: Path) -> Path:
    """Where ``upexdyn-run muscles --cache`` keeps OpenSim's answers for this model file: keyed by the file,
    the code that runs OpenSim and OpenSim's version too (the stored answer itself names the file and bench)."""
    engine = Path(__file__).resolve().parent.parent / "opensim_engine" / "muscle_bench.py"
    stamp = hashlib.sha256((code_stamp(engine) + library_stamp("opensim")).encode()).hexdigest()[:16]
    return Path(cache_dir) / "muscle_check" / f"{_sha256(osim_path)}_{stamp}.json"


def save_answers(answers: OpenSimAnswers, path: Path, overwrite: bool = False) -> None:
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists (pass --overwrite to replace it)")
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "generated_by": "OpenSim 4.6 via upexdyn_mj.opensim_engine.muscle_bench",
        "model_sha256": answers.model_sha256,
        "bench": answers.bench,
        "muscles": answers.muscles,
        "wall_s": round(answers.wall_s, 2),
        "equilibrium_N": np.round(answers.equilibrium_N, 9).tolist(),
        "trajectory_N": np.round(answers.trajectory_N, 9).tolist(),
    }
    write_text_whole(path, json.dumps(payload, separators=(",", ":")) + "\n", result=False)  # never half a file


def load_answers(path: Path, osim_path: Path, bench: Bench = BENCH) -> OpenSimAnswers | None:
    """The stored answers in ``path`` if they were made from this model file and bench, else None."""
    if not path.is_file():
        return None
    payload = json.loads(path.read_text())
    if payload["model_sha256"] != _sha256(osim_path) or payload["bench"] != _bench_key(bench):
        return None
    return OpenSimAnswers(
        payload["model_sha256"],
        payload["bench"],
        payload["muscles"],
        np.array(payload["equilibrium_N"]),
        np.array(payload["trajectory_N"]),
        payload["wall_s"],
    )


def muscle_check(model: Model, answers: OpenSimAnswers, bench: Bench = BENCH) -> tuple[dict, dict]:
    """(report, arrays): per muscle the static and dynamic errors in % of max isometric force."""
    muscles = muscle_bench.checked_muscles(model)
    if [m.name for m in muscles] != answers.muscles:
        raise ValueError(
            f"OpenSim answers are for muscles {answers.muscles}, the model has {[m.name for m in muscles]}"
        )
    mj_model = muscle_bench.mujoco_bench(dataclasses.replace(model, muscles=muscles))
    start = time.perf_counter()
    equilibrium = muscle_bench.mujoco_equilibrium(mj_model, muscles, bench)
    trajectory = muscle_bench.mujoco_trajectory(mj_model, muscles, bench)
    mujoco_wall_s = time.perf_counter() - start
    from upexdyn_mj.runtime.muscles import muscle_table, relaxation_steps

    relaxed = relaxation_steps(muscle_table(mj_model), bench.timestep_s) > 0
    f_max = np.array([m.max_isometric_force for m in muscles])
    static = np.abs(equilibrium - answers.equilibrium_N) / f_max * 100
    dynamic = (trajectory - answers.trajectory_N) / f_max * 100
    rows = {}
    for k, muscle in enumerate(muscles):
        i, j = np.unravel_index(np.argmax(static[:, :, k]), static.shape[:2])
        rows[muscle.name] = {
            "kind": muscle.kind,
            "max_isometric_force_N": muscle.max_isometric_force,
            "tendon_slack_per_optimal_fiber_length": muscle.tendon_slack_length / muscle.optimal_fiber_length,
            "relaxed_fiber": bool(relaxed[k]),
            "static_max_pct": float(static[i, j, k]),
            "static_worst_at": {"norm_fiber_length": bench.norm_fiber_lengths[i], "activation": bench.activations[j]},
            "dynamic_rms_pct": float(np.sqrt(np.mean(dynamic[:, k] ** 2))),
            "dynamic_max_pct": float(np.max(np.abs(dynamic[:, k]))),
            "dynamic_worst_at_s": float(bench.times_s[np.argmax(np.abs(dynamic[:, k]))]),
        }
    summary = {
        "muscles": len(muscles),
        "static_max_pct": max(r["static_max_pct"] for r in rows.values()),
        "muscles_static_over_goal": sum(r["static_max_pct"] > STATIC_GOAL_PCT for r in rows.values()),
        "dynamic_rms_worst_pct": max(r["dynamic_rms_pct"] for r in rows.values()),
        "dynamic_rms_median_pct": float(np.median([r["dynamic_rms_pct"] for r in rows.values()])),
        "muscles_dynamic_rms_over_goal": sum(r["dynamic_rms_pct"] > DYNAMIC_RMS_GOAL_PCT for r in rows.values()),
        "dynamic_max_worst_pct": max(r["dynamic_max_pct"] for r in rows.values()),
        "relaxed_fibers": int(relaxed.sum()),
        "mujoco_wall_s": mujoco_wall_s,
        "opensim_wall_s": answers.wall_s,
        "goals": {"static_max_pct": STATIC_GOAL_PCT, "dynamic_rms_pct": DYNAMIC_RMS_GOAL_PCT},
    }
    report = {
        "bench": _bench_key(bench),
        "integrator": f"classical RK4, {bench.timestep_s * 1e3:g} ms",
        "summary": summary,
        "muscles": rows,
    }
    arrays = {
        "times_s": bench.times_s,
        "mujoco_N": trajectory,
        "opensim_N": answers.trajectory_N,
        "names": [m.name for m in muscles],
    }
    return report, arrays


def _markdown(report: dict) -> str:
    s = report["summary"]
    lines = [
        "# Muscle check: MuJoCo vs OpenSim 4.6",
        "",
        f"{s['muscles']} muscles; {report['integrator']} in MuJoCo; errors in % of max isometric force.",
        "",
        "| figure | value | goal |",
        "|---|---|---|",
        f"| static error, worst grid point of any muscle | {s['static_max_pct']:.4f} % | {STATIC_GOAL_PCT} % |",
        f"| dynamic force RMS, worst muscle | {s['dynamic_rms_worst_pct']:.3f} % | {DYNAMIC_RMS_GOAL_PCT} % |",
        f"| dynamic force RMS, median | {s['dynamic_rms_median_pct']:.4f} % | |",
        f"| dynamic maximum error, worst muscle | {s['dynamic_max_worst_pct']:.3f} % | |",
        f"| muscles with relaxed stiff fibres | {s['relaxed_fibers']} | |",
        f"| wall time, MuJoCo / OpenSim | {s['mujoco_wall_s']:.2f} s / {s['opensim_wall_s']:.1f} s | |",
        "",
        "| muscle | kind | slack/optimal | relaxed | static max % | dynamic RMS % | dynamic max % (at s) |",
        "|---|---|---|---|---|---|---|",
    ]
    worst = sorted(report["muscles"].items(), key=lambda kv: -kv[1]["dynamic_rms_pct"])
    for name, r in worst:
        lines.append(
            f"| {name} | {r['kind'].split('Muscle')[0]} | {r['tendon_slack_per_optimal_fiber_length']:.2f} "
            f"| {'yes' if r['relaxed_fiber'] else 'no'} | {r['static_max_pct']:.4f} | "
            f"{r['dynamic_rms_pct']:.4f} | {r['dynamic_max_pct']:.3f} ({r['dynamic_worst_at_s']:.3f}) |"
        )
    return "\n".join(lines) + "\n"


MUSCLE_CHECK_FILES = ("muscles.json", "muscles.md", "muscles_worst.png")
"""what :func:`write_muscle_check` writes"""


def write_muscle_check(
    report: dict, arrays: dict, out: Path, *, plots: bool = True, overwrite: bool = False
) -> list[Path]:
    targets = [out / "muscles.json", out / "muscles.md"]
    for target in targets:
        if target.exists() and not overwrite:
            raise FileExistsError(f"{target} exists (pass --overwrite to replace it)")
    out.mkdir(parents=True, exist_ok=True)
    targets[0].write_text(json.dumps(report, indent=1) + "\n")
    targets[1].write_text(_markdown(report))
    if plots:
        targets.append(_plot_worst(report, arrays, out / "muscles_worst.png"))
    return targets


def _plot_worst(report: dict, arrays: dict, path: Path, count: int = 6) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    worst = sorted(report["muscles"], key=lambda n: -report["muscles"][n]["dynamic_rms_pct"])[:count]
    fig, axes = plt.subplots(len(worst), 1, figsize=(8, 2.2 * len(worst)), sharex=True)
    for ax, name in zip(np.atleast_1d(axes), worst, strict=True):
        k = arrays["names"].index(name)
        ax.plot(arrays["times_s"], arrays["opensim_N"][:, k], label="OpenSim 4.6", lw=2, alpha=0.6)
        ax.plot(arrays["times_s"], arrays["mujoco_N"][:, k], label="MuJoCo", lw=1)
        ax.set_ylabel(f"{name} [N]")
    np.atleast_1d(axes)[0].legend(loc="upper right")
    np.atleast_1d(axes)[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
