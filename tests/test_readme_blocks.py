"""The README's generated blocks: each make target replaces its own block and nothing else, and says where it ran."""

from __future__ import annotations

import pytest

from upexdyn_mj.harness.provenance import provenance
from upexdyn_mj.report.readme import block_markers, measured_on, replace_block


def test_a_block_is_replaced_and_the_rest_of_the_readme_kept(tmp_path):
    start, end = block_markers("startup", "startup")
    other_start, other_end = block_markers("suite", "readme-suite")
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n{start}\n\nold figure\n\n{end}\n\ntext\n\n{other_start}\nkept\n{other_end}\n")
    replace_block(readme, "startup", "startup", "new figure")
    assert readme.read_text() == (
        f"# x\n\n{start}\n\nnew figure\n\n{end}\n\ntext\n\n{other_start}\nkept\n{other_end}\n"
    )


def test_a_readme_without_the_block_is_refused_and_left_as_it_was(tmp_path):
    readme = tmp_path / "README.md"
    start, end = block_markers("status", "benchmark")
    readme.write_text(f"# x\n{end}\n{start}\n")  # out of order
    with pytest.raises(ValueError, match="README.md: no '<!-- status: made by make benchmark -->'"):
        replace_block(readme, "status", "benchmark", "figures")
    assert readme.read_text() == f"# x\n{end}\n{start}\n"
    assert [p.name for p in tmp_path.iterdir()] == ["README.md"]


def test_a_block_says_when_on_what_and_from_which_commit_it_was_measured():
    made = provenance()
    line = measured_on("other processes used 0.01 of 2 cores on average (quiet)")
    assert line.startswith(f"Measured {made.date_utc[:10]} on {made.cpu_model} ({made.cores} cores)")
    assert (made.commit[:12] in line) or "an unknown commit" in line
    assert line.endswith("(quiet).")
