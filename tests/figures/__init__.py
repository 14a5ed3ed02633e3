"""Every figure the documentation quotes from a computation, written by the code that computes it.

Each figure is a marked block of a Markdown file (``blocks``) and a function that returns its text from
the code (``control``, ``identification``, ``course``). ``python -m tests.figures --check`` recomputes
them all and names each figure whose text differs; ``--write`` rewrites the blocks;
``tests/test_figures.py`` runs the check (the closed-loop and lab runs as ``slow`` tests).

It lives under tests/: it is a developer's tool that imports the whole lab, is run from a checkout
(the files it writes are the repository's), and is no part of the installed package.
Nothing is kept between runs: every figure is computed afresh, so none can go stale.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


class Sources:
    """The expensive runs, shared by the figures of one process (the control runs, the closed loop)."""

    @cached_property
    def control(self):
        from .control import ControlRuns

        return ControlRuns()

    def seed_runs(self, criterion: str = "precision", harmonics: int = 8):
        """``python -m tests.benchmarks.accuracy --criterion C --harmonics H``'s 200 runs, once each."""
        from tests.benchmarks.accuracy import seed_runs

        cache = self.__dict__.setdefault("_seed_runs", {})
        if (criterion, harmonics) not in cache:
            cache[criterion, harmonics] = seed_runs(200, criterion, harmonics)
        return cache[criterion, harmonics]

    @cached_property
    def armature(self):
        """What MuJoCo's armature misses on lesson 17's two arms: one MuJoCo run for the three editions."""
        from .export import armature_rows

        return armature_rows()

    @cached_property
    def closed_loop(self):
        from .identification import ClosedLoopRuns

        return ClosedLoopRuns()


@dataclass(frozen=True)
class Figure:
    """One block: where it is, and how its text is computed."""

    name: str
    path: str  # relative to the repository's root
    compute: Callable[[Sources], str]
    slow: bool = False  # seconds to minutes of simulation: a ``slow`` test

    @property
    def file(self) -> Path:
        return ROOT / self.path


def by(module: str, function: str, takes: str = "") -> Callable[[Sources], str]:
    """The figure ``tests.figures.<module>.<function>`` computes, imported when it is first asked for (the
    lab is heavy). ``takes``: what of the shared runs it is given ("sources": all of them, or one of
    their names), nothing when empty."""

    def compute(s: Sources) -> str:
        f = getattr(importlib.import_module(f"{__name__}.{module}"), function)
        if not takes:
            return f()
        return f(s if takes == "sources" else getattr(s, takes))

    return compute


README = "README.md"
IDENTIFICATION = "dynamics/identification/README.md"
ROTORS = "lessons/content/17-appendix-rotors.md"
ROTORS_FR, ROTORS_DE = "lessons/content/fr/17-appendix-rotors.md", "lessons/content/de/17-appendix-rotors.md"

FIGURES: tuple[Figure, ...] = (
    Figure("control-table", README, by("control", "control_table", "control"), slow=True),
    Figure("course-counts", README, by("course", "course_counts")),
    Figure("concepts", README, by("concepts", "concept_counts")),
    Figure("describe-ja", README, by("course", "describe_ja")),
    Figure("describe-ja", IDENTIFICATION, by("course", "describe_ja")),
    Figure("harmonics", IDENTIFICATION, by("identification", "harmonics_shares", "sources"), slow=True),
    Figure("accuracy", IDENTIFICATION, by("identification", "accuracy_table", "sources"), slow=True),
    Figure("other-criteria", IDENTIFICATION, by("identification", "other_criteria", "sources"), slow=True),
    Figure("accuracy-lessons", IDENTIFICATION, by("identification", "accuracy_lessons"), slow=True),
    Figure("energy", IDENTIFICATION, by("identification", "energy_block"), slow=True),
    Figure(
        "closed-loop-table",
        IDENTIFICATION,
        by("identification", "closed_loop_table", "closed_loop"),
        slow=True,
    ),
    Figure("torque-limits", IDENTIFICATION, by("identification", "torque_limits_block"), slow=True),
    Figure("monte-carlo", IDENTIFICATION, by("identification", "monte_carlo_table"), slow=True),
    Figure("essential", IDENTIFICATION, by("identification", "essential")),
    Figure("recordings", IDENTIFICATION, by("identification", "recordings_table")),
    Figure("recordings-conclusions", IDENTIFICATION, by("identification", "recordings_conclusions")),
    Figure("joint1-torque-03", IDENTIFICATION, by("identification", "joint1_torque_03")),
    Figure("dfki", IDENTIFICATION, by("identification", "dfki")),
    Figure("armature", ROTORS, by("export", "armature_block", "armature")),
    Figure("armature", ROTORS_FR, by("export", "armature_block_fr", "armature")),
    Figure("armature", ROTORS_DE, by("export", "armature_block_de", "armature")),
)
