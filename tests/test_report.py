"""``upexdyn-run report``: the suite run, scored and written as Markdown and an offline HTML page."""

from __future__ import annotations

import re

from upexdyn_mj.cli import main
from upexdyn_mj.report.tables import paper_figure


def test_the_demo_report_has_its_headline_first_and_every_figure_it_references(tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["report", "--family", "demo", "--out", str(out)]) == 0
    page = (out / "index.html").read_text()
    images = re.findall(r'<img src="([^"]+)"', page)
    # per run its plot and the model at its start and end pose
    assert len(images) == 9 and all((out / image).is_file() for image in images)
    # the headline table sits before the first section, as a reviewer opens the page
    assert page.index("<table>") < page.index("<h2>")
    markdown = (out / "index.md").read_text()
    assert "| demo | 1 | 3 |" in markdown
    row = next(line for line in markdown.splitlines() if line.startswith("| module1_elbow | elbow_flexion"))
    rmse = float(row.split("|")[3].split()[0])
    assert 0.0 < rmse < 0.01  # MuJoCo against the committed OpenSim 4.6 run of the demo arm
    assert "RMSE 0.14" not in row  # the paper's MoBL-ARMS figures are not set beside the demo arm
    assert main(["report", "--family", "demo", "--out", str(out)]) == 2  # kept unless --overwrite
    assert "--overwrite" in capsys.readouterr().err


def test_the_papers_figures_are_the_quoted_ones():
    assert paper_figure(1, "elbow_flexion") == "RMSE 0.14"
    assert paper_figure(2, "elbow_flexion") == "final 11.7 vs 7.5"
    assert paper_figure(4, "flexion") == "RMSE 15.8, max 27.2"
    assert paper_figure(7, "elbow_flexion") == "RMSE 36.74"
    assert paper_figure(3, "elbow_flexion") == "-"


def test_findings_give_the_forces_left_out_once_with_every_run_they_move():
    from pathlib import Path

    import numpy as np

    from upexdyn_mj.harness.experiments import load_experiment
    from upexdyn_mj.harness.outcome import Outcome
    from upexdyn_mj.report.findings import findings
    from upexdyn_mj.report.suite import Entry

    def entry(name: str, as_is_deg: float) -> Entry:
        score = {"rmse_deg": 0.01, "max_abs_deg": 0.02, "final_mean_deg": 1.0, "reference_final_mean_deg": 1.0}
        metrics = {
            "scores": {"elbow_flexion": {"opensim_as_is": score}},
            "opensim_scores": {
                "elbow_flexion": {
                    "opensim_as_is_vs_published": {**score, "rmse_deg": as_is_deg},
                    "opensim_vs_published": {**score, "rmse_deg": 0.05},
                }
            },
        }
        return Entry("ms41", load_experiment(name), Outcome(metrics, np.zeros(1), {}, {}), Path("."))

    found = findings([entry("module2_elbow", 11.1), entry("module4_elbow", 57.8), entry("module2_shoulder", 0.1)])
    assert len(found) == 1  # one reason (EDCM), the shoulder unmoved by it
    assert "module2_elbow (ms41) elbow_flexion: OpenSim 4.6 as is 11.1 deg" in found[0]
    assert "module4_elbow" in found[0] and "module2_shoulder" not in found[0] and "EDCM" in found[0]


def test_the_readme_table_is_made_from_the_report_and_a_readme_without_markers_is_refused(tmp_path, capsys):
    from upexdyn_mj.report.write import README_END, README_START

    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n## Results\n\n{README_START}\nold\n{README_END}\n\n## Status\n")
    out = tmp_path / "report"
    assert main(["report", "--family", "demo", "--out", str(out), "--readme", str(readme)]) == 0
    text = readme.read_text()
    assert "old" not in text and "| demo | 1 | 3 |" in text and text.endswith(f"{README_END}\n\n## Status\n")
    readme.write_text("# no markers\n")
    assert main(["report", "--family", "demo", "--out", str(out), "--overwrite", "--readme", str(readme)]) == 2
    assert "README.md: no '<!-- results" in capsys.readouterr().err


def test_the_report_links_its_approximations_and_runs_in_processes_as_alone(tmp_path):
    import json

    serial, parallel = tmp_path / "serial", tmp_path / "parallel"
    assert main(["report", "--family", "demo", "--out", str(serial), "--no-pictures"]) == 0
    assert main(["report", "--family", "demo", "--out", str(parallel), "--no-pictures", "--jobs", "2"]) == 0
    for name in ("module1_elbow_demo", "module1_wrist_demo"):
        scores = [
            json.loads((out / "runs" / name / "metrics.json").read_text())["scores"] for out in (serial, parallel)
        ]
        assert scores[0] == scores[1]  # each run is its own process's, to the bit
    page = (serial / "index.html").read_text()
    assert '<a href="approximations.json">' in page
    approximated = json.loads((serial / "approximations.json").read_text())
    assert [a["family"] for a in approximated] == ["demo"]
    assert approximated[0]["paths"].startswith("OpenSim's own paths")
    assert "Approximations of the conversion" in (serial / "index.md").read_text()


def test_wrist_findings_name_the_coupled_coordinates_and_each_runs_figure(release_dir):
    from pathlib import Path

    import numpy as np

    from upexdyn_mj.harness.experiments import load_experiment, load_family
    from upexdyn_mj.harness.outcome import Outcome
    from upexdyn_mj.report.findings import wrist_findings
    from upexdyn_mj.report.suite import Entry

    family = load_family("ms41")
    model = str(family.model_path("module2_4"))
    score = {"rmse_deg": 0.0123, "max_abs_deg": 0.02, "final_mean_deg": 1.0, "reference_final_mean_deg": 1.0}
    metrics = {
        "model": model,
        "scores": {"flexion": {"opensim": score}},
        "engine_notes": ["with the path engine once per step: unstable; run again computing every stage"],
    }
    entries = [
        Entry(
            "ms41",
            load_experiment("module2_wrist").for_family(family),
            Outcome(metrics, np.zeros(1), {}, {}),
            Path("."),
        ),
        Entry("ms41", load_experiment("module4_wrist").for_family(family), None, None, "OpenSim 4.6 stops"),
    ]
    found = wrist_findings(entries)
    assert len(found) == 1
    assert "flexion are coupled coordinates" in found[0] and "wrist_hand_r3 = f(flexion)" in found[0]
    assert "reproduce exactly" in found[0]
    assert "module2_wrist: flexion 0.0123 deg RMSE vs OpenSim 4.6 [with the path engine" in found[0]
    assert "module4_wrist: no MuJoCo run (OpenSim 4.6 stops)" in found[0]
