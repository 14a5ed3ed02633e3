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
        """``python -m dynamics.bench.accuracy --criterion C --harmonics H``'s 200 runs, once each."""
        from dynamics.bench.accuracy import seed_runs

        cache = self.__dict__.setdefault("_seed_runs", {})
        if (criterion, harmonics) not in cache:
            cache[criterion, harmonics] = seed_runs(200, criterion, harmonics)
        return cache[criterion, harmonics]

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


def _control(s: Sources) -> str:
    from .control import control_table

    return control_table(s.control)


def _closed_loop(s: Sources) -> str:
    from .identification import closed_loop_table

    return closed_loop_table(s.closed_loop)


def _essential(_: Sources) -> str:
    from .identification import essential

    return essential()


def _dfki(_: Sources) -> str:
    from .identification import dfki

    return dfki()


def _monte_carlo(_: Sources) -> str:
    from .identification import monte_carlo_table

    return monte_carlo_table()


def _recordings(_: Sources) -> str:
    from .identification import recordings_table

    return recordings_table()


def _conclusions(_: Sources) -> str:
    from .identification import recordings_conclusions

    return recordings_conclusions()


def _joint1_03(_: Sources) -> str:
    from .identification import joint1_torque_03

    return joint1_torque_03()


def _accuracy(s: Sources) -> str:
    from .identification import accuracy_table

    return accuracy_table(s)


def _harmonics(s: Sources) -> str:
    from .identification import harmonics_shares

    return harmonics_shares(s)


def _criteria(s: Sources) -> str:
    from .identification import other_criteria

    return other_criteria(s)


def _accuracy_lessons(_: Sources) -> str:
    from .identification import accuracy_lessons

    return accuracy_lessons()


def _energy(_: Sources) -> str:
    from .identification import energy_block

    return energy_block()


def _torque_limits(_: Sources) -> str:
    from .identification import torque_limits_block

    return torque_limits_block()


def _course(_: Sources) -> str:
    from .course import course_counts

    return course_counts()


def _describe(_: Sources) -> str:
    from .course import describe_ja

    return describe_ja()


README = "README.md"
IDENTIFICATION = "dynamics/identification/README.md"

FIGURES: tuple[Figure, ...] = (
    Figure("control-table", README, _control, slow=True),
    Figure("course-counts", README, _course),
    Figure("describe-ja", README, _describe),
    Figure("describe-ja", IDENTIFICATION, _describe),
    Figure("harmonics", IDENTIFICATION, _harmonics, slow=True),
    Figure("accuracy", IDENTIFICATION, _accuracy, slow=True),
    Figure("other-criteria", IDENTIFICATION, _criteria, slow=True),
    Figure("accuracy-lessons", IDENTIFICATION, _accuracy_lessons, slow=True),
    Figure("energy", IDENTIFICATION, _energy, slow=True),
    Figure("closed-loop-table", IDENTIFICATION, _closed_loop, slow=True),
    Figure("torque-limits", IDENTIFICATION, _torque_limits, slow=True),
    Figure("monte-carlo", IDENTIFICATION, _monte_carlo, slow=True),
    Figure("essential", IDENTIFICATION, _essential),
    Figure("recordings", IDENTIFICATION, _recordings),
    Figure("recordings-conclusions", IDENTIFICATION, _conclusions),
    Figure("joint1-torque-03", IDENTIFICATION, _joint1_03),
    Figure("dfki", IDENTIFICATION, _dfki),
)
