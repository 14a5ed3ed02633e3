"""Lecture mode: the teacher leads one arm that the whole hall sees; a student may step out to explore.

The lecture is one ``ArmView`` on ``server.gui`` / ``server.scene``: viser sends each of its changes to
every client, one render whatever the hall's size. The teacher is the client whose websocket path carries
the secret token (``/teach/<token>``: the page served there connects to its own path,
``app.serving.http_headers``); any other client follows.
A follower's controls are disabled for that client only (``GuiUpdateMessage`` with ``disabled`` sent to
it alone, after the broadcast that created them has reached it), and the gate refuses whatever a
non-teacher sends to a lecture handle: the page's look is a courtesy, the gate is the guard.

"Explore on my own" builds a private ``ArmView`` on ``client.gui`` / ``client.scene`` from a copy of the
lecture's state, with the lesson the lecture has open; the lecture's panels are hidden for that client,
and viser's per-client scene nodes shadow the broadcast ones of the same name. "Back to the lecture"
closes that view as a disconnect would and removes its elements: the lecture shows again.

What the teacher sees of the hall is anonymous counts kept in memory: how many follow and explore, and
per exercise of the lessons opened in the lecture, the attempts, the share correct and the commonest
typical mistake (the checker's own verdicts).

One job per module: ``tokens`` (who leads), ``members`` (who is here, following or exploring),
``relay`` (a follower's own messages after the broadcast, its controls kept disabled), ``tally`` (the
counts), ``teacher`` (the teacher's panel), ``banner`` (the followers'), ``hall`` (the lecture that
composes them); ``protocols`` says what the lecture uses of the server, which it never imports.
"""

from .hall import EXPLORE_AGAIN, NOT_STARTED, PAUSED, TAB_FALLBACK, Lecture
from .protocols import Hall, HallView
from .tally import Tally
from .tokens import MIN_TOKEN, TEACH_PATH, teacher_path, token_refusal

__all__ = [
    "EXPLORE_AGAIN",
    "MIN_TOKEN",
    "NOT_STARTED",
    "PAUSED",
    "TAB_FALLBACK",
    "TEACH_PATH",
    "Hall",
    "HallView",
    "Lecture",
    "Tally",
    "teacher_path",
    "token_refusal",
]
