"""The page's language: from its address (``/fr/``, ``?lang=fr``), else its browser's, else the server's;
and the selector, which rebuilds one page in another language with its arm and its lesson kept.

Real HTTP requests and real websockets (tests/support/viser_client.py) against a running server."""

from __future__ import annotations

import http.client

import numpy as np
import pytest

from app.server import start
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually


@pytest.fixture(scope="module")
def served():
    app = start(port=free_port(), workers=1, job_processes=False, language="en")
    yield app
    app.stop()


def get(app, path: str) -> http.client.HTTPResponse:
    conn = http.client.HTTPConnection("127.0.0.1", app.server.get_port(), timeout=30)
    conn.request("GET", path)
    return conn.getresponse()


@pytest.mark.parametrize(
    ("path", "location"),
    [
        ("/?lang=fr", "/fr/"),
        ("/?lang=DE", "/de/"),
        ("/fr/?lang=de", "/de/"),
        ("/teach/abcdefghijklmnop?lang=de", "/de/teach/abcdefghijklmnop"),
        ("/homework/ab12cd/s-17?lang=fr", "/fr/homework/ab12cd/s-17"),
    ],
)
def test_lang_in_the_address_sends_the_page_to_its_language_path(served, path, location):
    response = get(served, path)
    assert response.status == 303
    assert response.getheader("Location") == location
    assert response.getheader("Content-Security-Policy")  # every response keeps the policy


def test_an_unknown_language_is_told_in_words_which_there_are(served):
    response = get(served, "/?lang=klingon")
    body = response.read().decode()
    assert response.status == 400
    assert "?lang=fr (Français)" in body and "Cette page existe" in body and "Diese Seite" in body
    assert "klingon" not in body  # what the address said is not written back


@pytest.mark.parametrize("path", ["/fr/", "/de", "/de/teach/abcdefghijklmnop", "/fr/homework/ab12cd/s-17"])
def test_a_language_path_is_the_page_itself(served, path):
    response = get(served, path)
    assert response.status == 200
    assert b"<html" in response.read()[:2000].lower()


def _view_of(app, before: set[int]):
    new = [cid for cid in app.views if cid not in before and cid >= 0]
    return app.views[new[0]] if new else None


async def _open(app, path: str = "/", headers: dict[str, str] | None = None) -> tuple[ViserClient, object]:
    before = set(app.views)
    client = ViserClient(f"ws://127.0.0.1:{app.server.get_port()}{path}", headers=headers)
    await client.connect()
    await eventually(lambda: _view_of(app, before) is not None and app.views.pending() == 0, timeout=120)
    return client, _view_of(app, before)


@pytest.mark.parametrize(
    ("path", "headers", "language"),
    [
        ("/fr/", None, "fr"),
        ("/", {"Accept-Language": "de-AT,de;q=0.9,en;q=0.5"}, "de"),
        ("/", {"Accept-Language": "es-ES,es;q=0.9"}, "en"),  # none of ours: the server's
        ("/de/", {"Accept-Language": "fr"}, "de"),  # the address wins over the browser
    ],
)
def test_each_page_is_built_in_the_language_it_asked_for(served, path, headers, language):
    async def run() -> None:
        client, view = await _open(served, path, headers)
        try:
            assert view.tr.language == language
            labels = {el.props.get("label") for el in client.elements.values()}
            expected = {
                "en": "Reset to defaults",
                "fr": "Revenir aux valeurs par défaut",
                "de": "Auf Standardwerte zurücksetzen",
            }
            assert expected[language] in labels
        finally:
            await client.close()

    run_async(run())


def test_the_selector_rebuilds_the_page_in_its_language_with_the_arm_and_the_lesson_kept(served):
    async def run() -> None:
        client, view = await _open(served, "/")
        try:
            cid = next(c for c, v in served.views.all().items() if v is view)
            slider = client.find("GuiSliderMessage", label="θ1 [deg]")
            await client.send(slider, 42.0)
            await eventually(lambda: abs(view.session.state.q[0] - np.deg2rad(42.0)) < 1e-9, timeout=30)
            view.lessons.open(3)
            await eventually(lambda: view.lessons.current == 3, timeout=30)
            picker = client.find("GuiDropdownMessage", label="Language")
            await client.send(picker, "Klingon")  # not an option: the gate refuses it
            await client.send(picker, "Deutsch")
            await eventually(lambda: cid in served.views and served.views[cid] is not view, timeout=120)
            await eventually(lambda: served.views.pending() == 0, timeout=120)
            rebuilt = served.views[cid]
            assert rebuilt.tr.language == "de"
            assert abs(rebuilt.session.state.q[0] - np.deg2rad(42.0)) < 1e-9
            assert rebuilt.lessons.current == 3
            await eventually(
                lambda: any(el.props.get("label") == "Sprache" for el in client.elements.values()), timeout=30
            )
            assert not any(el.props.get("label") == "Language" for el in client.elements.values())
            marker = [el.text for el in client.elements.values() if "data-page-lang" in el.text]
            assert (
                len(marker) == 1
                and 'data-page-lang="de"' in marker[0]
                and 'data-close="Schließen"' in marker[0]
            )
        finally:
            await client.close()

    run_async(run())
