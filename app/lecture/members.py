"""The hall's membership: who is connected, who teaches, who follows and who explores."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any

import viser

from .answers import Answers
from .banner import Banner
from .protocols import HallView
from .teacher import TeacherPanel


@dataclass
class Member:
    """One connected client of the lecture."""

    client: viser.ClientHandle
    teacher: bool
    view: HallView | None = None  # an explorer's own view
    roots: list[Any] = field(default_factory=list)  # that view's top-level GUI elements
    busy: threading.Lock = field(default_factory=threading.Lock)  # held while its view is built or closed
    recalled: bool = False  # brought back by the teacher while its view was being built
    calm_until: float = 0.0  # time.monotonic() before which it may not explore again
    banner: Banner | None = None  # a follower's
    answers: Answers | None = None  # a follower's own answers to the lecture's lesson
    panel: TeacherPanel | None = None  # a teacher's

    @property
    def exploring(self) -> bool:
        """A student with a view of their own, or one being built (or closed)."""
        return not self.teacher and (self.view is not None or self.busy.locked())


class Members:
    """The connected clients, whatever order viser's pool runs their connect and disconnect in."""

    def __init__(self) -> None:
        self.lock = threading.RLock()
        self.by_id: dict[int, Member] = {}
        self.gone: set[int] = set()  # left before their connect callback ran
        self.taught = False  # a teacher has connected once

    def join(self, member: Member) -> bool:
        """Add ``member``; False if its client already left (its disconnect ran first)."""
        cid = member.client.client_id
        with self.lock:
            if cid in self.gone:
                self.gone.discard(cid)
                return False
            self.by_id[cid] = member
            self.taught = self.taught or member.teacher
            return True

    def leave(self, client_id: int) -> Member | None:
        """Remove this client's member (None if its connect has not run: it will not add it)."""
        with self.lock:
            member = self.by_id.pop(client_id, None)
            if member is None:
                self.gone.add(client_id)
            return member

    def get(self, client_id: int) -> Member | None:
        with self.lock:
            return self.by_id.get(client_id)

    def here(self, member: Member) -> bool:
        """Whether ``member`` is still the member of its client (its tab has not left)."""
        with self.lock:
            return self.by_id.get(member.client.client_id) is member

    def all(self) -> list[Member]:
        with self.lock:
            return list(self.by_id.values())

    def counts(self) -> tuple[int, int, int]:
        """(teachers, followers, explorers) connected."""
        members = self.all()
        teachers = sum(m.teacher for m in members)
        explorers = sum(m.exploring for m in members)
        return teachers, len(members) - teachers - explorers, explorers
