"""A lecture server for the hall's tests: started on a free port with a known teacher's token."""

from __future__ import annotations

from collections.abc import Iterator

from app.server import App, start
from tests.support.chromium import free_port


def lecture(token: str) -> Iterator[App]:
    """A ``--lecture`` server whose teacher opens ``/teach/<token>``; stopped when the generator closes
    (use as the body of a module-scoped fixture)."""
    app = start(port=free_port(), lecture=True, token=token)
    yield app
    app.stop()


def base(app: App) -> str:
    """The websocket address of the students' page."""
    return f"ws://127.0.0.1:{app.server.get_port()}"
