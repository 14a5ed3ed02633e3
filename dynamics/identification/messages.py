"""The message an exception carries, kept translatable: the ``Text`` it was raised with, else its words.

``str(exc)`` of a ``ValueError(Text(...))`` is a plain ``str`` (the template is lost), so a message that
quotes another one ("the identification part is too short: <reason>") and a page that shows a failure
take the exception's first argument instead when it is a ``Text``.

>>> message_of(ValueError(Text("rank {r}", r=3))).template
'rank {r}'
>>> message_of(ZeroDivisionError("division by zero"))
'division by zero'
"""

from __future__ import annotations

from ..model.text import Text


def message_of(exc: BaseException) -> str:
    """``exc``'s message: its ``Text`` when it was raised with one (then translatable), else ``str(exc)``."""
    first = exc.args[0] if len(exc.args) == 1 else None
    return first if isinstance(first, Text) else str(exc)
