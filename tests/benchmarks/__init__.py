"""Measurement programs (``python -m tests.benchmarks.<name>``): each prints its figures, ``--json`` too."""
