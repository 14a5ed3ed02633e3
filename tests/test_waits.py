"""The tests' own discipline: they wait on conditions (``tests/support/waiting.py``), never on a bare
pause, and draw random numbers from generators of their own, never from one shared by a module.

A pause that is the thing tested (an idle window, a stream of changes at a given pace, time for a wrong
message to arrive) says so on its line with ``pause:`` and why.
"""

from __future__ import annotations

import re
from pathlib import Path

TESTS = Path(__file__).resolve().parent
OWN = {
    TESTS / "support" / "waiting.py",
    Path(__file__).resolve(),
}  # the pollers themselves; this file's own patterns
SLEEP = re.compile(r"\bsleep\(")
# A generator made at a module's top level (a sample of fixed states drawn there is no generator).
SHARED_RNG = re.compile(r"^\w+ *= *[\w.]*\b(default_rng|Random|RandomState)\([^()]*\) *(#.*)?$")


def sources() -> list[Path]:
    return [p for p in TESTS.rglob("*.py") if p not in OWN and "benchmarks" not in p.parts]


def test_every_pause_in_the_tests_says_why_it_is_not_a_wait():
    bare = [
        f"{path.relative_to(TESTS)}:{n}: {line.strip()}"
        for path in sources()
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if SLEEP.search(line) and "pause:" not in line
    ]
    why = "wait on the condition (tests/support/waiting.py) or say '# pause: why':\n"
    assert not bare, why + "\n".join(bare)


def test_no_module_shares_a_random_generator_between_its_tests():
    shared = [
        f"{path.relative_to(TESTS)}:{n}: {line.strip()}"
        for path in sources()
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if SHARED_RNG.search(line)
    ]
    assert not shared, "take the rng fixture (tests/conftest.py) or make one in the test:\n" + "\n".join(
        shared
    )
