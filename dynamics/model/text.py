"""Messages that a page may show in its own language, written where they arise (dynamics knows no page).

dynamics writes its messages in English. A message a student may read (a remark on the note, a
diagnosis of the lab) is built as ``Text("… {name} …", name=value)`` or marked with ``N_("…")``: it
reads as plain English (``str(text)``) for a script or a notebook, and the app shows it in the page's
language by looking its template up in the catalogues (``lessons.i18n.Translator.text``), which is why
the template, not the filled string, is what gets translated.

>>> t = Text("rank {rank} of {n} columns", rank=7, n=9)
>>> str(t)
'rank 7 of 9 columns'
>>> t.template
'rank {rank} of {n} columns'
"""

from __future__ import annotations

from typing import Any


def N_(msgid: str) -> str:
    """Mark ``msgid`` for the catalogues' extraction; it stays English here."""
    return msgid


class Text(str):
    """An English message that remembers its template and fields, so a page can translate it.

    A ``str`` (the English text): every caller that formats, compares or logs it keeps working."""

    template: str
    fields: dict[str, Any]

    def __new__(cls, template: str, /, **fields: Any) -> Text:
        self = super().__new__(cls, template.format(**fields) if fields else template)
        self.template = template
        self.fields = fields
        return self

    def __reduce__(self) -> tuple[Any, ...]:  # pickled to and from the job workers
        return (_rebuild, (self.template, self.fields))


def _rebuild(template: str, fields: dict[str, Any]) -> Text:
    return Text(template, **fields)
