"""Messages written before their page's language was known, shown in it: ``dynamics``' own messages
(a ``dynamics.model.text.Text``, which remembers its template and fields) and the words of an error.

A message of ours is looked up by its template in the catalogues (``Translator.text``); a library's
own words are never shown (``app.panels.failures``), only the plain sentence that replaces them.
"""

from __future__ import annotations

from dynamics.model.text import Text
from lessons.i18n import Translator

from ..failures import failure_message


def error_words(tr: Translator, exc: BaseException) -> str:
    """What ``exc`` says, in the page's language (its English words when no catalogue has them)."""
    message = exc.args[0] if len(exc.args) == 1 else str(exc)
    return tr.text(message)


def failure_words(tr: Translator, exc: BaseException) -> str:
    """``failure_message(exc)`` in the page's language: our own message by its template, the plain
    sentence said for anything else by its text."""
    words = failure_message(exc)
    message = exc.args[0] if len(exc.args) == 1 else None
    if isinstance(message, Text) and words == str(message):
        return tr.text(message)
    return tr._(words)
