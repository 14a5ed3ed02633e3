"""The labs that compose the others: above control and identification, so that neither imports the other.

The control lab (``control``) runs a controller on the identification lab's hidden robot along its
optimised trajectory, believing the true, a perturbed or the identified model: it needs both packages,
and so it sits above both (the layers: model, simulation, control, identification, labs; the contracts
are in pyproject.toml's ``[tool.importlinter]``, checked by tests/test_layers.py). ``cli`` is its
command line, ``python -m dynamics.control``.
"""

from .control import LabSettings, identified_model, lab_arm, run_lab, true_model

__all__ = ["LabSettings", "identified_model", "lab_arm", "run_lab", "true_model"]
