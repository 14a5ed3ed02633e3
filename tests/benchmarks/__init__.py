"""Measurement programs: they print figures and assert nothing (the tests do that).

Each is run from a checkout as ``python -m tests.benchmarks.NAME`` (its flags: ``--help``) and writes its
figures to ``tests/benchmarks/results.json`` through :func:`tests.benchmarks.results.record`. They live
under ``tests/``: no shipped module imports them and the wheel does not carry them.

- the app in a real browser (the ``test`` extra's Playwright and Debian's ``chromium``): ``page`` (the page
  against a bare viser page), ``elements``, ``frames``; the server under load: ``load``, ``attacks``,
  ``uploads``, ``render``; ``bare``, the bare viser page they compare with;
- the model and the labs: ``kernels`` (ns per sample of the numeric model), ``routes`` (Newton–Euler
  against Lagrange), ``identification`` (the pipeline's speed), ``accuracy`` (the lab's accuracy over many
  seeds), ``energy``, ``closed_loop``;
- the lessons' checker: ``lessons`` (hostile formulas, heavy ones, each exercise's solution).
"""
