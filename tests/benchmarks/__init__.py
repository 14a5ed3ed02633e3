"""Benchmarks that print their figures: ``python -m tests.benchmarks.<name>`` (none asserts a time)."""
