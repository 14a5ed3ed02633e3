"""What the lecture uses of a view and of the running server: the server composes the lecture and hands
it both, so the lecture never imports the server (the import-linter contract ``lecture``)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, TypeVar

import viser

if TYPE_CHECKING:
    from ..panels.course.lessons import LessonPanel
    from ..serving.ingress import Gate
    from ..session import Session


class HallView(Protocol):
    """What the lecture uses of a view (the server's ``ArmView``)."""

    @property
    def lessons(self) -> LessonPanel: ...
    @property
    def tabs(self) -> viser.GuiTabGroupHandle: ...
    @property
    def readouts(self) -> viser.PanelHandle: ...
    @property
    def session(self) -> Session: ...
    def close(self) -> None: ...


class Hall(Protocol):
    """What the lecture uses of the running server (the server's ``App``): its viser server and gate,
    and the languages: the hall's shared view's (``language``), each client's own page's
    (``language_of``: its path's ``/fr/``, else its browser's)."""

    @property
    def server(self) -> viser.ViserServer: ...
    @property
    def gate(self) -> Gate: ...
    @property
    def language(self) -> str: ...
    def language_of(self, client_id: int) -> str: ...


View = TypeVar("View", bound=HallView)
