"""What a failed lab job says on the page: words a student can act on, never a library's raw text.

A ``ValueError`` raised by this project's own code (a knob out of range, a recording's bad line) is
written for the student and shown as is. Anything else -- a library's own ``ValueError``, an overflow,
a fit that numpy could not solve, a bug -- says in plain words what kind of thing went wrong; its
type, text and traceback go to the server's log, where whoever runs the server can read them.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np

from dynamics.model.text import Text

from ..serving.jobs import JobRefused

log = logging.getLogger(__name__)
# The packages whose messages are written for students (app/, dynamics/, lessons/ of this project).
OURS = tuple(str(Path(__file__).resolve().parents[2] / name) for name in ("app", "dynamics", "lessons"))
_FILE = re.compile(r'File "([^"]+)"')


def raised_at(exc: BaseException) -> str | None:
    """The source file of the frame that raised ``exc``; for a job's error, in the worker process
    (concurrent.futures hands the worker's traceback over as text, in ``__cause__``)."""
    remote = getattr(exc.__cause__, "tb", None)
    if isinstance(remote, str):
        files = _FILE.findall(remote)
        return files[-1] if files else None
    tb, where = exc.__traceback__, None
    while tb is not None:
        where, tb = tb.tb_frame.f_code.co_filename, tb.tb_next
    return where


def ours(exc: BaseException) -> bool:
    """Whether ``exc`` was raised by this project's own code (its message then is in words)."""
    where = raised_at(exc)
    return where is not None and str(Path(where).resolve()).startswith(OURS)


def failure_message(exc: BaseException) -> str:
    """What went wrong, in words a student can act on (the details, when they are not, to the log)."""
    if isinstance(exc, MemoryError):
        return Text("not enough memory for this run: choose a shorter duration or a lower sampling rate")
    if isinstance(exc, JobRefused) or (isinstance(exc, ValueError) and ours(exc)):
        said = exc.args[0] if exc.args else ""
        return said if isinstance(said, Text) else str(exc)  # a Text: the page shows it in its language
    log.error("a lab job failed: %s: %s", type(exc).__name__, exc, exc_info=exc)
    if isinstance(exc, OverflowError | FloatingPointError | ZeroDivisionError):
        return Text(
            "the numbers of this computation grew beyond what the computer can hold (an overflow): a "
            "setting or the data is far outside what the lab is made for; change a knob and try again"
        )
    if isinstance(exc, np.linalg.LinAlgError):
        return Text(
            "the least-squares fit could not be solved with these data (the numbers are too large, too "
            "small or too alike); change a knob and try again"
        )
    return Text(
        "the computation failed unexpectedly (the server's log has the details); change a knob and try again"
    )
