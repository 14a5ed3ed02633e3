"""Who leads: the teacher is the client whose websocket path carries the lecture's secret token."""

from __future__ import annotations

import hmac

from ..serving.http_headers import TEACH_PATH

MIN_TOKEN = 16  # characters: secrets.token_urlsafe(24) gives 32


def token_refusal(token: str) -> str | None:
    """Why ``token`` cannot be a lecture token (None: it can). It goes in an address's path.

    >>> token_refusal("short"), token_refusal("a/b" * 8), token_refusal("k3Y_-" * 4)
    ('at least 16 characters (got 5)', 'only letters, digits, - and _', None)
    """
    if len(token) < MIN_TOKEN:
        return f"at least {MIN_TOKEN} characters (got {len(token)})"
    if len(token) > 200:
        return "at most 200 characters"
    if not all(c.isascii() and (c.isalnum() or c in "-_") for c in token):
        return "only letters, digits, - and _"
    return None


def teacher_path(path: str | None, token: str) -> bool:
    """Whether a websocket's request path presents ``token`` (compared in constant time)."""
    if not path:
        return False
    given = path.partition("?")[0]
    return hmac.compare_digest(given.encode(), (TEACH_PATH + token).encode())
