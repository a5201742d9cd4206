"""Benchmarks: `python -m benchmarks.compile`, `python -m benchmarks.plan`; tables in results/."""
