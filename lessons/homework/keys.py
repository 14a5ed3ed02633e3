"""The teacher's secret, a set's key, the code students type, and the HMAC draws of a variant.

The secret never leaves the teacher: a set's key is ``HMAC(secret, set name)``, and the code given to a
class carries the set's name and that key (``torques.K7QX...``), so a student's copy of the app draws the
same variant offline and learns nothing of the teacher's other sets. A value of a variant is
``HMAC(set key, student, draw, attempt, name)`` read as a number in [0, 1): the same inputs always give
the same value; anyone may recompute a variant from the code, so what protects a grade is that it is
recomputed from the answers against the submitter's own variant, not any secrecy of the numbers.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import re
from functools import lru_cache
from pathlib import Path

from dynamics.model.text import N_, Text

KEY_BYTES = 16
SET_NAME = re.compile(r"^[a-z0-9][a-z0-9_-]{0,39}$")
# A student id as a school's LMS writes it (an ID number, a login, an e-mail address).
STUDENT = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._@+-]{0,63}$")
_SEP = "\x1f"  # between the fields of an HMAC's message: no id may hold it


class HomeworkError(ValueError):
    """Input a teacher or a student gave that cannot be used; the message says why, in words.

    A message a student reads on the page (a code or an id they typed) is a ``Text``, so that the page
    shows it in its language (``message``); the teacher's command line reads it in English."""

    @property
    def message(self) -> str:
        """The message as raised (a ``Text`` the page translates, or plain English)."""
        return self.args[0] if self.args and isinstance(self.args[0], str) else str(self)


def read_secret(path: str | Path) -> bytes:
    """The teacher's secret from its file (surrounding blanks ignored); a clear error when unusable."""
    try:
        data = Path(path).read_bytes()
    except OSError as err:
        raise HomeworkError(f"cannot read the secret file {path}: {err.strerror or err}") from None
    secret = data.strip()
    if not secret:
        raise HomeworkError(f"the secret file {path} is empty: write a long random text into it once")
    return secret


def set_key(secret: bytes, set_name: str) -> bytes:
    """The key of one set, derived from the teacher's secret (the secret itself is never shown)."""
    return hmac.new(secret, f"idm2r-homework{_SEP}{set_name}".encode(), hashlib.sha256).digest()[:KEY_BYTES]


def check_student(student: object) -> str:
    """A student id, stripped; HomeworkError when it is not one."""
    if not isinstance(student, str) or not STUDENT.match(student.strip()):
        raise HomeworkError(
            Text(
                N_(
                    "a student id is 1 to 64 letters, digits and . _ @ + - "
                    "(starting with a letter or a digit)"
                )
            )
        )
    return student.strip()


def _checksum(name: str, key: bytes) -> str:
    return base64.b32encode(hashlib.sha256(name.encode() + key).digest())[:2].decode()


def make_code(set_name: str, key: bytes) -> str:
    """The code a teacher gives the class: the set's name, its key and a two-letter check."""
    body = base64.b32encode(key).decode().rstrip("=")
    return f"{set_name}.{body}{_checksum(set_name, key)}"


def read_code(code: object) -> tuple[str, bytes]:
    """(set name, set key) of a code; HomeworkError naming what is wrong (a typo, a cut code)."""
    if not isinstance(code, str) or len(code) > 80:
        raise HomeworkError(
            Text(N_("a homework code is a short text such as torques.ABCD…, as your teacher gave it"))
        )
    name, dot, rest = code.strip().partition(".")
    rest = rest.upper().replace(" ", "")
    if not dot or not SET_NAME.match(name) or not re.fullmatch(r"[A-Z2-7]{28}", rest):
        raise HomeworkError(
            Text(
                N_(
                    "this is not a homework code: it is the set's name, a dot and 28 letters and digits "
                    "(copy it as your teacher gave it)"
                )
            )
        )
    try:
        key = base64.b32decode(rest[:26] + "======")
    except ValueError:
        raise HomeworkError(
            Text(N_("this homework code does not decode: check it letter by letter"))
        ) from None
    if len(key) != KEY_BYTES or not hmac.compare_digest(_checksum(name, key), rest[26:]):
        raise HomeworkError(
            Text(N_("this homework code has a typo (its check letters do not match): check it"))
        )
    return name, key


def uniform(key: bytes, student: str, draw: str, attempt: int, name: str) -> float:
    """A number in [0, 1), the same for the same inputs: one value of one variant (the HMAC-SHA256 of
    the fields, its first 8 bytes read as a fraction)."""
    h = _keyed(key).copy()  # the key's padding hashed once, not once per value
    h.update(_SEP.join((student, draw, str(attempt), name)).encode())
    return int.from_bytes(h.digest()[:8], "big") / 2.0**64


@lru_cache(maxsize=64)
def _keyed(key: bytes) -> hmac.HMAC:
    return hmac.new(key, digestmod=hashlib.sha256)
