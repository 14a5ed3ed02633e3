"""A dropdown shown in the page's language: its options translated, the value each stands for kept.

A dropdown's options are also what a client sends back, what the server's gate checks and what the
code compares: so the code keeps its own value (``"random"``, ``"wls"``) and each page shows the
option in its language, read back by position. A value the page never offered is a ValueError in
words (``one_of``), whichever language it came in.

>>> from lessons.i18n import PSEUDO, translator
>>> kinds = Options(translator(PSEUDO), {"random": "random Fourier series", "single_sine": "a single sine"})
>>> kinds.options
('⟦random Fourier series⟧', '⟦a single sine⟧')
>>> kinds.value("trajectory", "⟦a single sine⟧")
'single_sine'
>>> kinds.label("random")
'⟦random Fourier series⟧'
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Generic, TypeVar

from dynamics.model.choices import one_of
from lessons.i18n import Translator

V = TypeVar("V")


class Options(Generic[V]):
    """The options of one dropdown on one page: ``labels`` maps each value to its English text."""

    def __init__(self, tr: Translator, labels: Mapping[V, str]) -> None:
        self.values: tuple[V, ...] = tuple(labels)
        self.options: tuple[str, ...] = tuple(tr._(labels[v]) for v in self.values)

    def label(self, value: V) -> str:
        """The option shown for ``value``."""
        return self.options[self.values.index(value)]

    def value(self, name: str, shown: object) -> V:
        """The value behind the option ``shown`` (a ValueError, in words, for one never offered)."""
        return self.values[self.options.index(one_of(name, shown, self.options))]
