"""The benchmark report: the whole suite in MuJoCo, scored, timed and written as Markdown and HTML."""

__all__ = ["SUITE_FAMILIES"]

SUITE_FAMILIES = ("ms41", "schutte2014")
"""the families of BENCHMARK.md whose files serve every module (ms33 and millard41 repeat ms41's paths); here,
not in :mod:`.suite`, so that the command line's parser names them without importing the suite's machinery"""
