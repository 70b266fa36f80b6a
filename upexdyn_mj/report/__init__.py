"""The benchmark report: the whole suite in MuJoCo, scored, timed and written as Markdown and HTML."""
