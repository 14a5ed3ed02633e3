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
    """What the lecture uses of the running server (the server's ``App``): its viser server and gate."""

    @property
    def server(self) -> viser.ViserServer: ...
    @property
    def gate(self) -> Gate: ...


View = TypeVar("View", bound=HallView)
