"""Benchmarks: each prints its figures and records them in ``results.json`` (``tests.benchmarks.results``).

Run from a checkout, e.g. ``python -m tests.benchmarks.startup``; none is part of the installed package.
"""
