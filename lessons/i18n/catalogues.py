"""The catalogues: which sources each domain's texts come from, and babel's extract / update / check.

One catalogue per domain and language (``<package>/locale/<lang>/LC_MESSAGES/<domain>.po``), so that the
texts of one part of the page are translated in one file. ``python -m lessons.i18n update`` extracts
every domain's texts with babel (``_``, ``p_``, ``n_`` and ``N_`` calls in Python; the named keys of the
content files) and merges them into each language's ``.po`` (new texts empty, changed ones fuzzy, gone
ones dropped); a translator fills the ``msgstr`` lines; ``check`` lists what is missing.
"""

from __future__ import annotations

import io
import re
import string
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from . import LANGUAGES

ROOT = Path(__file__).resolve().parents[2]  # the repository (the packages' parent)
# Text(...): dynamics.model.text.Text, a message of dynamics that a page shows in its language.
KEYWORDS = {"_": None, "N_": None, "p_": ((1, "c"), 2), "n_": (1, 2), "Text": None}
PYTHON = "python"
TOML = "lessons.i18n.extract:extract_toml"
FRONT_MATTER = "lessons.i18n.extract:extract_front_matter"


@dataclass(frozen=True)
class Source:
    pattern: str  # a glob from the repository's root
    method: str = PYTHON
    keys: str = ""  # for TOML / front matter: the keys whose values are texts


@dataclass(frozen=True)
class Domain:
    name: str
    package: str  # where its catalogues live: <package>/locale
    sources: tuple[Source, ...] = field(default_factory=tuple)

    def po(self, language: str) -> Path:
        return ROOT / self.package / "locale" / language / "LC_MESSAGES" / f"{self.name}.po"


DOMAINS: tuple[Domain, ...] = (
    Domain("app", "app", (Source("app/*.py"), Source("app/serving/*.py"), Source("app/panels/*.py"))),
    Domain("arm", "app", (Source("app/panels/arm/*.py"), Source("dynamics/export/**/*.py"))),
    Domain("readouts", "app", (Source("app/panels/readouts/*.py"),)),
    Domain("control", "app", (Source("app/panels/control/*.py"), Source("dynamics/control/**/*.py"))),
    Domain("course", "app", (Source("app/panels/course/*.py"),)),
    Domain(
        "identification",
        "app",
        (
            Source("app/panels/identification/*.py"),
            Source("dynamics/identification/**/*.py"),
            Source("dynamics/lab/**/*.py"),
            Source("dynamics/identify.py"),
        ),
    ),
    Domain("hall", "app", (Source("app/lecture/*.py"), Source("app/votes/*.py"))),
    Domain(
        "checker",
        "lessons",
        (
            Source("lessons/*.py"),
            Source("lessons/i18n/*.py"),
            Source("dynamics/model/**/*.py"),
            Source("dynamics/newton_euler/**/*.py"),
            Source("lessons/content/mistakes.toml", TOML, "hint,message,label"),
            # how the checker's messages name each exercise's answer ("the rank of W_all", "Γ1")
            Source("lessons/content/[0-9]*.md", FRONT_MATTER, "quantity"),
        ),
    ),
    Domain(
        "concepts",
        "lessons",
        (Source("lessons/concepts/*.py"), Source("lessons/content/misconceptions.toml", TOML, "holds")),
    ),
    Domain(
        "inventory",
        "lessons",
        (
            Source("lessons/inventory/*.py"),
            Source("lessons/content/inventory.toml", TOML, "topic,prompt,text"),
        ),
    ),
    Domain(
        "homework",
        "lessons",
        (
            Source("lessons/homework/**/*.py"),
            Source("lessons/homework/sets/*.toml", TOML, "title,prompt,hint"),
        ),
    ),
    Domain(
        "presets",
        "lessons",
        (Source("lessons/lecture_presets.py"), Source("lessons/content/presets.toml", TOML, "title,point")),
    ),
)


def domain(name: str) -> Domain:
    for d in DOMAINS:
        if d.name == name:
            return d
    raise KeyError(f"unknown domain {name!r}; known: {', '.join(d.name for d in DOMAINS)}")


def files(d: Domain) -> Iterator[tuple[Path, Source]]:
    seen: set[Path] = set()
    for source in d.sources:
        for path in sorted(ROOT.glob(source.pattern)):
            if path.is_file() and path not in seen and "__pycache__" not in path.parts:
                seen.add(path)
                yield path, source


def template(d: Domain):
    """The domain's texts as a babel ``Catalog`` (the ``.pot`` it would write)."""
    from babel.messages.catalog import Catalog
    from babel.messages.extract import extract_from_file

    catalog = Catalog(project="idm2r", domain=d.name, charset="utf-8")
    for path, source in files(d):
        options = {"keys": source.keys} if source.keys else {}
        for lineno, message, comments, context in extract_from_file(
            source.method, str(path), keywords=KEYWORDS, options=options, strip_comment_tags=True
        ):
            catalog.add(
                message,
                locations=[(str(path.relative_to(ROOT)), lineno)],
                auto_comments=comments,
                context=context,
            )
    return catalog


def read(d: Domain, language: str):
    from babel.messages.pofile import read_po

    path = d.po(language)
    if not path.exists():
        return None
    with path.open("rb") as f:
        return read_po(f, locale=language)


def update(d: Domain, language: str) -> Path:
    """Merge the domain's current texts into ``language``'s catalogue (made if missing)."""
    from babel.messages.catalog import Catalog
    from babel.messages.pofile import write_po

    tmpl = template(d)
    catalog = read(d, language) or Catalog(locale=language, domain=d.name, project="idm2r", charset="utf-8")
    catalog.update(tmpl, update_header_comment=False)
    catalog.obsolete.clear()
    path = d.po(language)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = io.BytesIO()
    write_po(out, catalog, width=110, omit_header=False, sort_by_file=True, include_previous=False)
    path.write_bytes(out.getvalue())
    return path


def placeholders(text: str) -> list[str]:
    """The ``{fields}`` of a text, in order (``{{`` escapes are not fields)."""
    try:
        return sorted(
            f"{name}:{spec}" for _, name, spec, _ in string.Formatter().parse(text) if name is not None
        )
    except ValueError:
        return ["<unbalanced braces>"]


_TAG = re.compile(r"</?([a-zA-Z][a-zA-Z0-9]*)\b[^>]*>")


def tags(text: str) -> list[str]:
    return sorted(_TAG.findall(text))


def problems(d: Domain, language: str) -> list[str]:
    """What keeps ``language``'s catalogue of ``d`` from being complete, one line each naming the text."""
    out: list[str] = []
    tmpl = template(d)
    catalog = read(d, language)
    where = f"{d.po(language).relative_to(ROOT)}"
    if catalog is None:
        return [f"{where}: missing (python -m lessons.i18n update)"]
    for message in tmpl:
        if not message.id:
            continue
        entry = catalog.get(message.id, context=message.context)
        ident = message.id[0] if isinstance(message.id, (tuple, list)) else message.id
        if entry is None:
            out.append(f"{where}: no entry for {ident!r} (python -m lessons.i18n update)")
            continue
        strings = [
            str(x or "")
            for x in (entry.string if isinstance(entry.string, (tuple, list)) else [entry.string])
        ]
        if entry.fuzzy or not all(strings):
            out.append(f"{where}: {'fuzzy' if entry.fuzzy else 'no translation'} for {ident!r}")
            continue
        ids = [str(x) for x in (message.id if isinstance(message.id, (tuple, list)) else [message.id])]
        for s in strings:
            if placeholders(s) != placeholders(ids[-1]) and placeholders(s) != placeholders(ids[0]):
                out.append(
                    f"{where}: {ident!r} has placeholders {placeholders(ids[0])}, "
                    f"its translation {s!r} has {placeholders(s)}"
                )
            if tags(s) != tags(ids[0]):
                out.append(
                    f"{where}: {ident!r} has the markup {tags(ids[0])}, its translation {s!r} has {tags(s)}"
                )
    known = {(m.id if not isinstance(m.id, list) else tuple(m.id), m.context) for m in tmpl if m.id}
    for message in catalog:
        if message.id and (message.id, message.context) not in known:
            out.append(f"{where}: {message.id!r} is no longer in the sources (python -m lessons.i18n update)")
    return out


def all_problems(languages: tuple[str, ...] = LANGUAGES[1:]) -> list[str]:
    return [p for d in DOMAINS for lang in languages for p in problems(d, lang)]
