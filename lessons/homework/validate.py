"""What a set must be beyond its file's format: each number's ``values`` name every value it uses."""

from __future__ import annotations

from .sets import HomeworkSet
from .variants import VALUE_NAMES, depends


def validate(hs: HomeworkSet) -> list[str]:
    """Every problem of a loaded set, in words (empty: it can be given to a class)."""
    problems = []
    for ex in hs.exercises:
        if not ex.numeric:
            continue
        unknown = [n for n in ex.values if n.replace("j", "1") not in VALUE_NAMES]
        if unknown:
            problems.append(f"{ex.id}: values {', '.join(unknown)} are not dynamics' names")
            continue
        for joint in (1, 2) if "j" in ex.quantity else (1,):
            listed = {n.replace("j", str(joint)) if n.endswith("j") else n for n in ex.values}
            missing = depends(hs, ex.quantity, joint) - listed
            if missing:
                problems.append(f"{ex.id}: uses {', '.join(sorted(missing))}, not listed in its values")
    return problems
