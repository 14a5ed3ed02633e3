"""The marked blocks of the documentation: find them, compare them with what the code computes, rewrite them.

A block is ``<!-- figures:NAME -->TEXT<!-- /figures -->`` in a Markdown file, on lines of its own (TEXT
then starts and ends with a newline) or inside a sentence. HTML comments show in no rendered Markdown,
so a reader sees only TEXT; ``python -m tests.figures --write`` replaces TEXT with what the code computes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

BLOCK = re.compile(r"<!-- figures:(?P<name>[a-z0-9-]+) -->(?P<body>.*?)<!-- /figures -->", re.DOTALL)
NUMBER = re.compile(r"[−-]?\d+(?:\.\d+)?(?:e[−-]?\d+)?")


@dataclass(frozen=True)
class Difference:
    """Where a block's text differs from what the code computes, in words that name the figure."""

    path: str
    name: str
    message: str

    def __str__(self) -> str:
        return f"{self.path}, figure '{self.name}': {self.message}"


def blocks_of(text: str) -> dict[str, str]:
    """Each block's name and body; a name used twice is an error (one figure, one place)."""
    found: dict[str, str] = {}
    for m in BLOCK.finditer(text):
        if m["name"] in found:
            raise ValueError(f"the figure block '{m['name']}' appears twice")
        found[m["name"]] = m["body"]
    return found


def _framed(body: str, computed: str) -> str:
    """The computed text framed as the block is (on lines of its own, or inline)."""
    return f"\n{computed.strip(chr(10))}\n" if body.startswith("\n") else computed.strip("\n")


def first_difference(shown: str, computed: str) -> str:
    """The first line that differs and, in it, the first figure that differs (at its shown precision)."""
    a, b = shown.strip("\n").splitlines(), computed.strip("\n").splitlines()
    for i, (x, y) in enumerate(zip(a, b, strict=False)):
        if x == y:
            continue
        for u, v in zip(NUMBER.findall(x), NUMBER.findall(y), strict=False):
            if u != v:
                return f"line {i + 1} of the block shows {u} where the code computes {v}: {x.strip()!r}"
        return f"line {i + 1} of the block reads {x.strip()!r}, the code writes {y.strip()!r}"
    return f"the block has {len(a)} lines, the code writes {len(b)}"


def compare(path: Path, label: str, name: str, computed: str) -> Difference | None:
    """None when block ``name`` of ``path`` shows ``computed``; otherwise what differs."""
    blocks = blocks_of(path.read_text(encoding="utf-8"))
    if name not in blocks:
        return Difference(label, name, "the block is missing (<!-- figures:NAME --> ... <!-- /figures -->)")
    body = blocks[name]
    if body == _framed(body, computed):
        return None
    return Difference(label, name, first_difference(body, computed))


def write(path: Path, name: str, computed: str) -> bool:
    """Replace block ``name``'s text with ``computed``; True when the file changed."""
    text = path.read_text(encoding="utf-8")
    blocks_of(text)  # refuses a name used twice

    def replace(m: re.Match[str]) -> str:
        if m["name"] != name:
            return m[0]
        return f"<!-- figures:{name} -->{_framed(m['body'], computed)}<!-- /figures -->"

    new = BLOCK.sub(replace, text)
    if name not in blocks_of(text):
        raise ValueError(f"{path.name} has no block '{name}' to write: add the markers first")
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text
