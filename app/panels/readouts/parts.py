"""The torque parts' names as the page shows them: in the breakdown table, in the charts' legends and in
the spoken description of the torques (``app.panels.readouts.live``), each translated where shown."""

from __future__ import annotations

from lessons.i18n import N_, Translator

from ...readout import PARTS

# The breakdown table's row labels (the same English as app.theme.PART_LABELS, which the lessons show).
TABLE_LABELS: dict[str, str] = dict(
    zip(
        PARTS,
        (N_("inertial H q̈"), N_("Coriolis, centrif."), N_("gravity ∂U/∂q"), N_("friction")),
        strict=True,
    )
)
# A chart's legend: one word a part.
SERIES_LABELS: dict[str, str] = dict(
    zip(PARTS, (N_("inertial"), N_("Coriolis"), N_("gravity"), N_("friction")), strict=True)
)


def series_labels(tr: Translator) -> list[str]:
    """The charts' legend of the four parts, in PARTS order, in the page's language."""
    return [tr._(SERIES_LABELS[p]) for p in PARTS]


def spoken(tr: Translator, part: str) -> str:
    """A part's name inside the live region's sentence ("joint 1: {part} 3.1 N·m dominates")."""
    names = {
        "inertial": tr.p_("dominant part", "inertial"),
        "coriolis": tr.p_("dominant part", "Coriolis and centrifugal"),
        "gravity": tr.p_("dominant part", "gravity"),
        "friction": tr.p_("dominant part", "friction"),
    }
    return names[part]
