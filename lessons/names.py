"""The names a student may type, their aliases and how they read in the note.

The names themselves are ``dynamics``': every entry of its glossary that is a symbol of the derivation
(``q1``, ``qd1``, ``zz1``, ``Fs1``, ``Ja``, ``mr2``...), with the glossary's meaning; how the note writes
each one (``θ̇1``, ``zz1``, ``zz′1``) is read off the glossary's LaTeX. What this module adds is the way a
student types the joint variables: ``theta1``, ``th1``, ``thd1``, ``θ̇1``... all map to the canonical
name. Lookups ignore case (``ia1`` is ``Ia1``). Nothing here imports sympy: the parser refuses hostile
text before any of the maths is loaded.

>>> describe("qd1").label()
'thd1 (θ̇1)'
>>> unicode_of("zz1p"), unicode_of("Fs1")
('zz′1', 'Fs1')
>>> GROUPS["friction"]
('Fs1', 'o1', 'Fv1', 'Fs2', 'o2', 'Fv2')
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from dynamics.model.glossary import GLOSSARY
from dynamics.model.params import CHI_NAMES, FRICTION_NAMES
from dynamics.model.text import N_, Text

# The glossary's kinds whose names a student may type besides the joint variables.
_TYPED_KINDS = ("constant", "parameter", "regrouped", "appendix", "newton_euler", "control")

# How a student types each joint variable: the form shown first, then the other aliases accepted.
_STATE_TYPING: dict[str, tuple[str, tuple[str, ...]]] = {
    "q1": ("theta1", ("th1", "q1", "t1")),
    "q2": ("theta2", ("th2", "q2", "t2")),
    "qd1": (
        "thd1",
        ("thetad1", "theta1d", "thetadot1", "theta1dot", "dtheta1", "dth1", "th1d", "qd1", "dq1", "q1d"),
    ),
    "qd2": (
        "thd2",
        ("thetad2", "theta2d", "thetadot2", "theta2dot", "dtheta2", "dth2", "th2d", "qd2", "dq2", "q2d"),
    ),
    "qdd1": (
        "thdd1",
        ("thetadd1", "theta1dd", "thetaddot1", "theta1ddot", "ddtheta1", "ddth1", "th1dd", "qdd1", "ddq1"),
    ),
    "qdd2": (
        "thdd2",
        ("thetadd2", "theta2dd", "thetaddot2", "theta2ddot", "ddtheta2", "ddth2", "th2dd", "qdd2", "ddq2"),
    ),
}

# How a student types the control lab's names, where the name alone is not the only way (ė1, ë1, ω).
_CONTROL_TYPING: dict[str, tuple[str, tuple[str, ...]]] = {
    **{f"ed{j}": (f"ed{j}", (f"edot{j}", f"de{j}", f"e{j}d")) for j in (1, 2)},
    **{f"edd{j}": (f"edd{j}", (f"eddot{j}", f"dde{j}", f"e{j}dd")) for j in (1, 2)},
    **{f"qddr{j}": (f"thddr{j}", (f"qddr{j}", f"thetaddr{j}")) for j in (1, 2)},
    **{f"Kv{j}": (f"Kv{j}", (f"Kd{j}",)) for j in (1, 2)},
    "omega": ("omega", ("w",)),
}
_TYPING = {**_STATE_TYPING, **_CONTROL_TYPING}

STATE_NAMES: tuple[str, ...] = tuple(n for n, e in GLOSSARY.items() if e.kind == "state")
PARAM_NAMES: tuple[str, ...] = tuple(n for n, e in GLOSSARY.items() if e.kind in _TYPED_KINDS)
SYMBOL_NAMES: tuple[str, ...] = STATE_NAMES + PARAM_NAMES
if set(STATE_NAMES) != set(_STATE_TYPING):  # a joint variable added to the glossary needs its typing
    raise RuntimeError(f"lessons.names types {sorted(_STATE_TYPING)}; the glossary has {sorted(STATE_NAMES)}")

# Functions of one argument: typed name -> canonical function.
FUNCTIONS: dict[str, str] = {
    "sin": "sin",
    "cos": "cos",
    "tan": "tan",
    "sqrt": "sqrt",
    "abs": "abs",
    "sgn": "sign",
    "sign": "sign",
}
CONSTANTS: dict[str, str] = {"pi": "pi"}

# Shorthands a teacher may use in an exercise's ``accept`` list.
GROUPS: dict[str, tuple[str, ...]] = {
    **{
        group: tuple(n for n in STATE_NAMES if n.rstrip("0123456789") == group)
        for group in ("q", "qd", "qdd")
    },
    "state": STATE_NAMES,
    "chi": CHI_NAMES,
    "friction": FRICTION_NAMES,
    "e": ("e1", "e2"),
    "ed": ("ed1", "ed2"),
    "v": ("v1", "v2"),
    "gains": ("Kp1", "Kp2", "Kv1", "Kv2"),
}

_LATEX_TO_UNICODE = (
    (re.compile(r"\\mathit\{([^{}]*)\}"), r"\1"),
    (re.compile(r"\\ddot\{\\theta\}"), "θ\u0308"),
    (re.compile(r"\\dot\{\\theta\}"), "θ\u0307"),
    (re.compile(r"\\ddot\{([a-z])\}"), "\\1\u0308"),
    (re.compile(r"\\dot\{([a-z])\}"), "\\1\u0307"),
    (re.compile(r"\\theta"), "θ"),
    (re.compile(r"\\omega"), "ω"),
    (re.compile(r"\\zeta"), "ζ"),
    (re.compile(r"_\{([^{}]*)\}"), r"\1"),
    (re.compile(r"'"), "′"),
)


def _unicode(latex: str) -> str:
    """The glossary's LaTeX of a symbol in plain Unicode: ``\\dot{\\theta}_{1}`` -> ``θ̇1``."""
    for pattern, repl in _LATEX_TO_UNICODE:
        latex = pattern.sub(repl, latex)
    if any(ch in latex for ch in "\\{}^"):
        raise ValueError(f"no plain Unicode for the LaTeX {latex!r}")
    return latex


_UNICODE: dict[str, str] = {name: _unicode(GLOSSARY[name].latex) for name in SYMBOL_NAMES}


def _alias_table() -> dict[str, str]:
    table = {name.lower(): name for name in SYMBOL_NAMES}
    for canonical, (typed, aliases) in _TYPING.items():
        for alias in (typed, *aliases):
            table[alias.lower()] = canonical
    return table


ALIASES: dict[str, str] = _alias_table()


@dataclass(frozen=True)
class Name:
    """One name an exercise accepts: what to type, how the note writes it, what it means."""

    canonical: str
    typed: str
    unicode: str
    aliases: tuple[str, ...]
    meaning: str

    def label(self) -> str:
        """``'thd1 (θ̇1)'``, or just ``'zz1'`` when the two read the same."""
        return self.typed if self.typed == self.unicode else f"{self.typed} ({self.unicode})"


def describe(canonical: str) -> Name:
    """The :class:`Name` record of a canonical name (``'qd1'`` -> typed ``thd1``, shown θ̇1)."""
    if canonical not in _UNICODE:
        raise KeyError(f"unknown name {canonical!r}")
    aliases = _TYPING[canonical][1] if canonical in _TYPING else ()
    return Name(canonical, typed_of(canonical), _UNICODE[canonical], aliases, GLOSSARY[canonical].meaning)


def expand_accept(items: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """Canonical names of an ``accept`` list (groups such as ``"q"`` expanded), in a stable order."""
    out: list[str] = []
    for item in items:
        for name in GROUPS.get(item, (item,)):
            canonical = ALIASES.get(name.lower())
            if canonical is None:
                raise ValueError(f"unknown name {name!r} in accept list; known: {', '.join(SYMBOL_NAMES)}")
            if canonical not in out:
                out.append(canonical)
    order = {n: i for i, n in enumerate(SYMBOL_NAMES)}
    return tuple(sorted(out, key=order.__getitem__))


def unicode_of(canonical: str) -> str:
    """How the note writes a canonical name, in plain Unicode (``'qd1'`` -> ``'θ̇1'``)."""
    return _UNICODE.get(canonical, canonical)


def typed_of(canonical: str) -> str:
    """What a student types for a canonical name (``'qd1'`` -> ``'thd1'``)."""
    return _TYPING[canonical][0] if canonical in _TYPING else canonical


def listed(items: list[str]) -> str:
    """Names as a list in a sentence, its last "and" in the page's language (``Translator.text``).

    >>> listed(["θ1"]), str(listed(["θ1", "θ̇1", "l1"]))
    ('θ1', 'θ1, θ̇1 and l1')
    """
    if len(items) == 1:
        return items[0]
    return Text(N_("{names} and {last}"), names=", ".join(items[:-1]), last=items[-1])
