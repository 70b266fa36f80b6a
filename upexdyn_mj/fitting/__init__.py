"""Muscle paths fitted against reference samples."""
