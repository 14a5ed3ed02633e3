"""One check for a value that must be one of a few options (a criterion, an estimator, a filter mode).

Configuration dataclasses type such fields as ``Literal``s; values arriving as text (a command line, a
dropdown of a page) are checked here, which also tells the type checker which option it is.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TypeVar

from .text import Text

T = TypeVar("T")


def one_of(name: str, value: object, options: Sequence[T]) -> T:
    """``value`` when it is one of ``options``, else a ValueError that lists them.

    >>> one_of("criterion", "cond", ("precision", "cond", "logdet"))
    'cond'
    >>> one_of("criterion", "best", ("precision", "cond"))
    Traceback (most recent call last):
    ...
    ValueError: criterion must be one of precision, cond, got 'best'
    """
    for option in options:
        if value == option:
            return option
    raise ValueError(
        Text(
            "{name} must be one of {options}, got {value!r}",
            name=name,
            options=", ".join(map(str, options)),
            value=value,
        )
    )
