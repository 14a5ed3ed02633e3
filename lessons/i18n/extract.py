"""babel extraction methods for the content files: the texts of a TOML file or of a lesson's front matter.

A content file mixes texts (a prompt, a hint, a caption) with data (ids, answers, numbers). Only the
values under the keys the domain names (``options["keys"]``, comma-separated; a key names a string, a
list of strings, or a table whose string values are all texts, like an exercise's ``hints``) are
extracted. Each message's comment says where it was (``exercise zG2: hint``) for the translator.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterator
from typing import IO, Any

Extracted = tuple[int, str, str, list[str]]  # (line, funcname, message, comments): babel's tuple


def _walk(node: Any, keys: set[str], where: str, inside: bool = False) -> Iterator[tuple[str, str]]:
    if isinstance(node, str):
        if inside and node.strip():
            yield node, where
    elif isinstance(node, dict):
        label = node.get("id") or node.get("name")
        here = f"{where} {label}".strip() if isinstance(label, str) else where
        for key, value in node.items():
            yield from _walk(
                value, keys, f"{here}: {key}" if inside or key in keys else here, inside or key in keys
            )
    elif isinstance(node, list):
        for item in node:
            yield from _walk(item, keys, where, inside)


def texts(data: dict[str, Any], keys: set[str]) -> Iterator[tuple[str, str]]:
    """(text, where) for every text of ``data`` under one of ``keys``, in the file's order."""
    for key, value in data.items():
        yield from _walk(value, keys, key if key not in keys else "", key in keys)


def _line_of(source: str, text: str) -> int:
    first = text.strip().splitlines()[0][:40] if text.strip() else text
    at = source.find(first)
    return source.count("\n", 0, at) + 1 if at >= 0 else 1


def _extract(source: str, data: dict[str, Any], options: dict[str, Any]) -> Iterator[Extracted]:
    keys = {k.strip() for k in str(options.get("keys", "")).split(",") if k.strip()}
    for text, where in texts(data, keys):
        yield _line_of(source, text), "_", text, [where] if where else []


def extract_toml(
    fileobj: IO[bytes], keywords: Any, comment_tags: Any, options: dict[str, Any]
) -> Iterator[Extracted]:
    """babel method: the texts of a TOML file."""
    source = fileobj.read().decode("utf-8")
    yield from _extract(source, tomllib.loads(source), options)


def extract_front_matter(
    fileobj: IO[bytes], keywords: Any, comment_tags: Any, options: dict[str, Any]
) -> Iterator[Extracted]:
    """babel method: the texts of a Markdown file's TOML front matter (between ``+++`` lines)."""
    source = fileobj.read().decode("utf-8")
    parts = re.split(r"^\+\+\+[ \t]*$", source, maxsplit=2, flags=re.M)
    if len(parts) == 3:
        yield from _extract(source, tomllib.loads(parts[1]), options)
