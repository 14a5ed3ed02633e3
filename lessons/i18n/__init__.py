"""The page's languages: English, French and German, one translator per page.

Every text the page shows is written in English in the code or the content files and looked up, where
it is shown, in the gettext catalogues of the page's language (``<package>/locale/<lang>/LC_MESSAGES/
<domain>.po``, written with babel by ``python -m lessons.i18n update`` and filled by translators). A
page's language is its own: the server builds each page with a :class:`Translator` (``tr``), and code
that shows a text calls ``tr._("English text {name}", name=value)``. A text defined before a page has a
language (a module-level label) is marked with :func:`N_` so that extraction finds it, and translated
where it is shown: ``tr._(LABEL)``.

Symbols (Γ, H, W, K, zz1, mx2, Ia1, Fs1, Fv1, o1, Ja, MXa), numbers and the checker's syntax are the
same in every language; numbers keep the decimal point the checker reads.

>>> tr = translator("fr")
>>> tr.language
'fr'
>>> translator("en")._("Joint {j}", j=2)
'Joint 2'
>>> translator(PSEUDO)._("Joint {j}", j=2)
'⟦Joint 2⟧'
>>> negotiate("de-CH,de;q=0.9,en;q=0.8")
'de'
>>> negotiate("es-ES,es;q=0.9") is None
True
"""

from __future__ import annotations

import re
import threading
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Literal, cast

Language = Literal["en", "fr", "de"]
LANGUAGES: tuple[Language, ...] = ("en", "fr", "de")
DEFAULT: Language = "en"
# Each language's name in itself, for the selector.
NAMES: dict[str, str] = {"en": "English", "fr": "Français", "de": "Deutsch"}
# A pseudo-language for tests: every text that went through a translator is shown as ⟦text⟧, so a test
# that builds the page in it finds each shown text that did not (tests/support/shown_text.py).
PSEUDO = "qps"
OPEN, CLOSE = "⟦", "⟧"

_HERE = Path(__file__).resolve().parent.parent  # the lessons package
_catalogue_dirs: list[Path] = [_HERE / "locale"]
_lock = threading.Lock()


def N_(msgid: str) -> str:
    """Mark ``msgid`` for extraction without translating it (it is translated where it is shown)."""
    return msgid


def add_catalogues(directory: Path) -> None:
    """Look up texts in the catalogues under ``directory`` too (the app adds its own, ``app/locale``)."""
    with _lock:
        if directory not in _catalogue_dirs:
            _catalogue_dirs.append(directory)
            translator.cache_clear()


def catalogue_dirs() -> tuple[Path, ...]:
    return tuple(_catalogue_dirs)


def is_language(value: object) -> bool:
    return isinstance(value, str) and value in LANGUAGES


def negotiate(accept_language: str | None) -> Language | None:
    """The page's language from a browser's ``Accept-Language`` header (None: none of ours is asked).

    >>> negotiate("fr-FR,fr;q=0.9,en-US;q=0.8,en;q=0.7")
    'fr'
    >>> negotiate("en;q=0.5, de")
    'de'
    >>> negotiate("*") is None
    True
    """
    if not accept_language:
        return None
    best: tuple[float, int, Language] | None = None
    for order, item in enumerate(accept_language[:1000].split(",")[:50]):
        tag, _, params = item.strip().partition(";")
        primary = tag.strip().split("-")[0].lower()
        q = 1.0
        m = re.search(r"q\s*=\s*([0-9.]+)", params)
        if m:
            try:
                q = float(m.group(1))
            except ValueError:
                q = 0.0
        if primary in LANGUAGES and q > 0 and (best is None or (q, -order) > (best[0], -best[1])):
            best = (q, order, cast(Language, primary))
    return best[2] if best else None


@dataclass(frozen=True)
class Catalogue:
    """The translations of one language, merged from every domain: (context, msgid) -> msgstr."""

    language: str
    singular: Mapping[tuple[str | None, str], str] = field(default_factory=dict)
    plural: Mapping[tuple[str | None, str], tuple[str, ...]] = field(default_factory=dict)


def _plural_index(language: str, n: int) -> int:
    return {"fr": int(n > 1), "de": int(n != 1)}.get(language, int(n != 1))


def read_catalogue(language: str, directories: Iterable[Path]) -> Catalogue:
    """Every non-fuzzy, non-empty translation of ``language`` under ``directories`` (babel's reader)."""
    from babel.messages.pofile import read_po

    singular: dict[tuple[str | None, str], str] = {}
    plural: dict[tuple[str | None, str], tuple[str, ...]] = {}
    for directory in directories:
        for po in sorted((directory / language / "LC_MESSAGES").glob("*.po")):
            with po.open("rb") as f:
                catalog = read_po(f, locale=language)
            for message in catalog:
                if not message.id or message.fuzzy:
                    continue
                if isinstance(message.id, (tuple, list)):
                    strings = tuple(message.string or ())
                    if strings and all(strings):
                        plural.setdefault((message.context, message.id[0]), strings)
                elif message.string:
                    singular.setdefault((message.context, str(message.id)), str(message.string))
    return Catalogue(language, singular, plural)


class Translator:
    """The texts of one page in its language: ``tr._(msgid, **fields)``, ``tr.p_(context, msgid)``,
    ``tr.n_(singular, plural, n)``; a text missing from the catalogue is shown in English."""

    def __init__(self, language: str, catalogue: Catalogue | None = None) -> None:
        self.language = language
        self._catalogue = catalogue or Catalogue(language)

    def _lookup(self, context: str | None, msgid: str) -> str:
        if self.language == PSEUDO:
            return OPEN + msgid + CLOSE
        return self._catalogue.singular.get((context, msgid), msgid)

    @staticmethod
    def _format(text: str, fields: Mapping[str, object]) -> str:
        return text.format(**fields) if fields else text

    def _(self, msgid: str, /, **fields: object) -> str:
        """``msgid`` in this page's language, its ``{placeholders}`` filled from ``fields``."""
        return self._format(self._lookup(None, msgid), fields)

    def p_(self, context: str, msgid: str, /, **fields: object) -> str:
        """As :meth:`_`, for a short text whose translation depends on where it is shown."""
        return self._format(self._lookup(context, msgid), fields)

    def n_(self, singular: str, plural: str, n: int, /, **fields: object) -> str:
        """The singular or plural form for ``n`` (``{n}`` is filled with it)."""
        fields = {"n": n, **fields}
        if self.language == PSEUDO:
            return OPEN + self._format(singular if n == 1 else plural, fields) + CLOSE
        forms = self._catalogue.plural.get((None, singular))
        if forms:
            text = forms[min(_plural_index(self.language, n), len(forms) - 1)]
        else:
            text = singular if n == 1 else plural
        return self._format(text, fields)

    def text(self, message: object) -> str:
        """A message built before its page was known (``dynamics.model.text.Text``, or a plain string
        marked with ``N_``) in this page's language; its fields are translated in turn."""
        template = getattr(message, "template", None)
        if template is None:
            return self._(str(message))
        raw = getattr(message, "fields", {}) or {}
        fields = {k: (self.text(v) if hasattr(v, "template") else v) for k, v in raw.items()}
        return self._(str(template), **fields)

    def __repr__(self) -> str:
        return f"Translator({self.language!r})"


@cache
def translator(language: str) -> Translator:
    """The translator of ``language`` (one of :data:`LANGUAGES`, or :data:`PSEUDO` for tests)."""
    if language not in LANGUAGES and language != PSEUDO:
        raise ValueError(f"unknown language {language!r}; known: {', '.join(LANGUAGES)}")
    if language in (DEFAULT, PSEUDO):
        return Translator(language)
    return Translator(language, read_catalogue(language, catalogue_dirs()))


ENGLISH = Translator(DEFAULT)

__all__ = [
    "DEFAULT",
    "ENGLISH",
    "LANGUAGES",
    "NAMES",
    "N_",
    "PSEUDO",
    "Catalogue",
    "Language",
    "Translator",
    "add_catalogues",
    "is_language",
    "negotiate",
    "translator",
]
