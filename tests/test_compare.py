"""``upexdyn-run compare``: two trajectory files scored against each other."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import REPO

from upexdyn_mj.cli import main
from upexdyn_mj.errors import InputError
from upexdyn_mj.harness.compare import compare, read_trajectory

REFERENCE = REPO / "reference_results" / "opensim46" / "ms41" / "module4_elbow.sto"  # ours, in degrees


def _write_sto(path, time_s, columns: dict, in_degrees: bool) -> None:
    lines = [
        "run",
        "version=1",
        f"nRows={len(time_s)}",
        f"nColumns={len(columns) + 1}",
        f"inDegrees={'yes' if in_degrees else 'no'}",
        "endheader",
        "\t".join(["time", *columns]),
    ]
    for i, t in enumerate(time_s):
        lines.append("\t".join(f"{v:.12g}" for v in [t, *(c[i] for c in columns.values())]))
    path.write_text("\n".join(lines) + "\n")


def test_a_file_against_itself_in_radians_with_state_paths_is_zero(tmp_path):
    reference = read_trajectory(REFERENCE)
    elbow = reference.coordinates["elbow_flexion"]
    _write_sto(
        tmp_path / "rad.sto",
        reference.time_s,
        {
            "/jointset/elbow/elbow_flexion/value": np.radians(elbow),
            "/jointset/elbow/elbow_flexion/speed": np.zeros_like(elbow),
        },
        in_degrees=False,
    )
    result = compare(read_trajectory(tmp_path / "rad.sto"), reference)
    assert list(result.scores) == ["elbow_flexion"]  # the speed is no coordinate
    assert result.scores["elbow_flexion"].rmse_deg < 1e-9
    assert result.span_s == pytest.approx((0.0, 6.52), abs=1e-6)


def test_an_offset_run_shows_its_offset_over_the_common_span(tmp_path):
    reference = read_trajectory(REFERENCE)
    t = np.linspace(1.0, 3.0, 4001)  # 0.5 ms: interpolating it back misses by (h^2/8) y'', under 1e-3 deg
    shifted = np.interp(t, reference.time_s, reference.coordinates["elbow_flexion"]) + 1.0
    (tmp_path / "trajectory.csv").write_text(
        "time_s,elbow_flexion_deg,elbow_flexion_deg_without_EDCM\n"
        + "".join(f"{a},{b},{b}\n" for a, b in zip(t, shifted, strict=True))
    )
    result = compare(read_trajectory(tmp_path / "trajectory.csv"), reference)
    s = result.scores["elbow_flexion"]
    assert result.span_s == pytest.approx((1.0, 3.0))
    # linear interpolation of the run onto the reference's samples: the offset, up to its curvature
    assert s.rmse_deg == pytest.approx(1.0, abs=1e-3) and s.max_abs_deg == pytest.approx(1.0, abs=1e-2)
    assert s.final_mean_deg - s.reference_final_mean_deg == pytest.approx(1.0, abs=1e-3)


def test_files_without_a_common_coordinate_or_span_are_refused_naming_them(tmp_path):
    _write_sto(tmp_path / "wrist.sto", [0.0, 1.0], {"flexion": [0.0, 1.0]}, in_degrees=True)
    _write_sto(tmp_path / "late.sto", [10.0, 11.0], {"elbow_flexion": [0.0, 1.0]}, in_degrees=True)
    reference = read_trajectory(REFERENCE)
    with pytest.raises(InputError, match="wrist.sto.*no coordinate in common"):
        compare(read_trajectory(tmp_path / "wrist.sto"), reference)
    with pytest.raises(InputError, match="late.sto.*share no time span"):
        compare(read_trajectory(tmp_path / "late.sto"), reference)
    (tmp_path / "bad.csv").write_text("t,elbow\n0,1\n")
    with pytest.raises(InputError, match="bad.csv: line 1"):
        read_trajectory(tmp_path / "bad.csv")


def test_cli_prints_the_scores_and_returns_2_on_a_bad_file(tmp_path, capsys):
    assert main(["compare", str(REFERENCE), str(REFERENCE), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scores"]["elbow_flexion"]["rmse_deg"] == 0.0
    assert main(["compare", str(tmp_path / "missing.sto"), str(REFERENCE)]) == 2
    assert "missing.sto: no such file" in capsys.readouterr().err
