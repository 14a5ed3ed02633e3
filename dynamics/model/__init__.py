"""The model of the 2R arm: its parameters, the symbolic derivation (Lagrange, Newton–Euler), the numeric
kernels generated from it (``python -m dynamics.model.codegen``), the regressor, the base parameters and
their rank and consistency tests. Everything above (simulation, control, identification, the labs)
builds on it; ``dynamics`` re-exports its public API by name.
"""
