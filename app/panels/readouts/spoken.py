"""Every static equation of the readouts' tabs, for ``python -m lessons.speech`` (issue 26).

The lessons may not import the app (the layers of pyproject.toml), so the app declares its equations to
the speech build through the entry point ``idm2r.equations``: this function lists the MathML these
panels can show (the same cached functions they draw from), and the build generates its speech.
"""

from __future__ import annotations

from collections.abc import Iterator

from ...readout import PARTS
from .equations import gamma_mathml, inertia_mathml, note_comparison_html, part_mathml
from .newton_euler import step_mathml
from .properties import balance_mathml, coriolis_power_mathml, formula_mathml


def equations(language: str) -> Iterator[tuple[str, str]]:
    """(where, MathML or HTML holding MathML) of each equation the readouts show in ``language``."""
    for part in PARTS:
        for joint in (0, 1):
            yield f"Equations: {part} part of Γ{joint + 1}", part_mathml(part, joint)[1]
    for joint in (0, 1):
        yield f"Equations: Γ{joint + 1} =", gamma_mathml(joint)
    for name, m in inertia_mathml().items():
        yield f"Equations: {name}", m
    yield "Equations: the course note vs the derivation", note_comparison_html()
    for name, m in step_mathml().items():
        yield f"Newton–Euler: {name}", m
    for name, m in formula_mathml().items():
        yield f"Properties: {name}", m
    for name, m in coriolis_power_mathml().items():
        yield f"Properties: power {name}", m
    yield "Properties: power balance", balance_mathml()
