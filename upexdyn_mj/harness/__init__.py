"""Benchmark experiments: loading, running in either engine, scoring, storage, plots."""
