"""The app's texts in the page's language: its own catalogues (``app/locale``) beside the lessons'.

Each page is built with the translator of its language (``ArmView(tr=...)``): the language its address
names (``/fr/``, ``?lang=fr``), else the first of ours its browser asks for (``Accept-Language``), else
the server's ``--lang`` (English by default). ``--shared`` and the hall's view of ``--lecture`` are one
GUI for every tab: they show the server's language; each student's own elements (the banner, their
answers, their votes, their view when they explore) show the student's.
"""

from __future__ import annotations

from pathlib import Path

from lessons.i18n import DEFAULT, ENGLISH, LANGUAGES, NAMES, PSEUDO, Translator, add_catalogues, translator

add_catalogues(Path(__file__).resolve().parent / "locale")

__all__ = ["DEFAULT", "ENGLISH", "LANGUAGES", "NAMES", "PSEUDO", "Translator", "translator"]
