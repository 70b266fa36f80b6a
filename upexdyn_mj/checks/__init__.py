"""Fidelity checks and reports: paths, muscles, conversion."""
