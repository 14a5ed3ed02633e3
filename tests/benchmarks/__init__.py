"""Benchmarks that print their figures: ``python -m tests.benchmarks.NAME``."""
