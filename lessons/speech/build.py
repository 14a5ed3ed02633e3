"""The speech data's build: every equation the page can show, spoken once per language by the Speech Rule
Engine (one node process for all), written to ``lessons/speech/{en,fr,de}.json``.

The equations: every lesson of the course in that language (its math blocks, the printed and derived
forms of its remarks), every exercise's solution, the lecture presets, and what other packages declare
through the entry point ``idm2r.equations`` (the app's panels: the lessons may not import the app). SRE
runs from ``package.json``/``package-lock.json`` here, installed by ``npm ci`` in a cache folder outside
the repository (``$IDM2R_SPEECH_CACHE``, else ``~/.cache/idm2r-speech``).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from ..i18n import LANGUAGES
from . import ENGINE, MATH, data, key, speak

HERE = Path(__file__).resolve().parent
GROUP = "idm2r.equations"  # entry points: (language) -> iterable of (where, MathML or HTML with MathML)


@dataclass(frozen=True)
class Equation:
    where: str  # what shows it, for a person fixing the data
    mathml: str

    @property
    def key(self) -> str:
        return key(self.mathml)


def providers() -> dict[str, Callable[[str], Iterable[tuple[str, str]]]]:
    """The other packages' lists of equations, by entry point name (the app's: ``app``)."""
    return {ep.name: ep.load() for ep in metadata.entry_points(group=GROUP)}


def _lesson_equations(language: str) -> Iterator[tuple[str, str]]:
    import lessons

    for lesson in lessons.catalog(language):
        for i, block in enumerate(lesson.blocks):
            where = f"lesson {lesson.number} ({lesson.id}), block {i}"
            if block.latex:
                yield where, block.mathml()
            if block.derived:
                yield f"{where}, derived", block.derived_mathml()
        for ex in lesson.exercises:
            from dynamics.model.printing import mathml

            yield f"exercise {ex.id}, solution", mathml(lessons.solution(ex.id).latex, display=False)
    for preset in lessons.presets():
        for i, block in enumerate(preset.blocks):
            if block.latex:
                yield f"preset {preset.id}, block {i}", block.mathml()


def equations(language: str) -> dict[str, Equation]:
    """Every equation the page can show in ``language``, by key (the first place that shows it)."""
    sources: list[Iterable[tuple[str, str]]] = [_lesson_equations(language)]
    sources += [provide(language) for provide in providers().values()]
    out: dict[str, Equation] = {}
    for source in sources:
        for where, text in source:
            for m in MATH.findall(text):
                eq = Equation(where, m)
                out.setdefault(eq.key, eq)
    return out


def problems(languages: Iterable[str] = LANGUAGES) -> list[str]:
    """Every equation without speech in the committed data, and every entry no equation uses any more
    (stale: its equation changed); empty when the data is up to date."""
    found: list[str] = []
    if "app" not in providers():
        found.append(f"no entry point {GROUP!r} 'app': reinstall the package (pip install -e .)")
    for language in languages:
        wanted, have = equations(language), data(language)
        for k, eq in wanted.items():
            if k not in have:
                found.append(f"{language}: no speech for {eq.where} ({k})")
        for k in sorted(set(have) - set(wanted)):
            found.append(f"{language}: stale speech {k} (no equation shows it): {have[k][:60]}")
    return found


def cache_dir() -> Path:
    return Path(os.environ.get("IDM2R_SPEECH_CACHE") or Path.home() / ".cache" / "idm2r-speech")


def install(where: Path) -> Path:
    """SRE at the pinned version in ``where`` (``npm ci`` when the lock file changed); its folder."""
    npm = shutil.which("npm")
    if npm is None or shutil.which("node") is None:
        raise RuntimeError("the speech build needs node and npm (node 20 or later)")
    where.mkdir(parents=True, exist_ok=True)
    lock = (HERE / "package-lock.json").read_text(encoding="utf-8")
    if not (where / "node_modules").is_dir() or (where / "package-lock.json").read_text("utf-8") != lock:
        for name in ("package.json", "package-lock.json"):
            shutil.copyfile(HERE / name, where / name)
        subprocess.run([npm, "ci", "--no-audit", "--no-fund", "--silent"], cwd=where, check=True)
    return where


_NS = "http://www.w3.org/1998/Math/MathML"
ET.register_namespace("", _NS)


def for_speech(mathml: str) -> str:
    """The MathML SRE is given: the same, but a table that only lays out lines (an equation broken
    between its terms, a stack of equations: cells aligned left or right) read as the lines it holds,
    continued lines joined and equations parted by a comma, not as "1st row 1st column ..."; a matrix
    (a table without alignment) stays a matrix. A name of the course written letter by letter
    (``\\mathit{zz}``: one ``<mi>`` a letter) is one name: "zz 1", not "z z subscript 1"."""
    root = ET.fromstring(mathml)
    mi = f"{{{_NS}}}mi"
    for row in root.iter(f"{{{_NS}}}mrow"):
        letters = list(row)
        if len(letters) > 1 and all(c.tag == mi and c.get("mathvariant") == "italic" for c in letters):
            word = "".join(c.text or "" for c in letters)
            for c in letters:
                row.remove(c)
            ET.SubElement(row, mi).text = word
    for parent in root.iter():
        for i, table in enumerate(list(parent)):
            if table.tag != f"{{{_NS}}}mtable":
                continue
            cells = [list(row) for row in table]
            if not cells or not all(c.get("columnalign") for row in cells for c in row):
                continue
            flat = ET.Element(f"{{{_NS}}}mrow")
            for r, row in enumerate(cells):
                continued = len(row) == 1 or not (len(row[0]) or (row[0].text or "").strip())
                if r and not continued:
                    ET.SubElement(flat, f"{{{_NS}}}mo").text = ","
                for cell in row:
                    flat.extend(list(cell))
            parent.remove(table)
            parent.insert(i, flat)
    return ET.tostring(root, encoding="unicode")


def generate(mathml: dict[str, list[str]]) -> dict[str, list[str]]:
    """SRE's speech of each MathML (as :func:`for_speech` gives it), per language, in one node process
    (``speak.js``)."""
    node = shutil.which("node")
    assert node is not None
    env = {**os.environ, "NODE_PATH": str(install(cache_dir()) / "node_modules")}
    run = subprocess.run(
        [node, str(HERE / "speak.js")],
        input=json.dumps({lang: [for_speech(m) for m in ms] for lang, ms in mathml.items()}),
        capture_output=True, text=True, env=env, check=False,
    )  # fmt: skip
    if run.returncode != 0:
        raise RuntimeError(f"speak.js failed: {run.stderr.strip()[-2000:]}")
    return json.loads(run.stdout)


def write(languages: Iterable[str] = LANGUAGES) -> dict[str, tuple[int, int]]:
    """Regenerate every language's data file; per language (equations, bytes written)."""
    wanted = {language: equations(language) for language in languages}
    speech = generate({lang: [eq.mathml for eq in eqs.values()] for lang, eqs in wanted.items()})
    out = {}
    for language, eqs in wanted.items():
        spoken = dict(sorted(zip(eqs, speech[language], strict=True)))
        text = json.dumps({"engine": ENGINE, "speech": spoken}, ensure_ascii=False, indent=0) + "\n"
        path = HERE / f"{language}.json"
        path.write_text(text, encoding="utf-8")
        out[language] = (len(spoken), path.stat().st_size)
    data.cache_clear()
    speak.cache_clear()
    return out
