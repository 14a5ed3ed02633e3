"""The page in French and German: the translators, the catalogues' completeness, no text left untranslated.

The catalogue tests fail naming the domain, the language and the text that has no translation (or whose
translation drops or changes a ``{placeholder}`` or a markup tag). The page test builds the whole page
in the pseudo-language (every translated text shown as ⟦text⟧) over a real websocket and names every
shown text that did not go through a translator."""

from __future__ import annotations

import asyncio

import pytest

from app.server import start
from lessons.i18n import PSEUDO, Catalogue, Translator, negotiate, translator
from lessons.i18n.catalogues import DOMAINS, placeholders, problems, tags
from tests.conftest import free_port
from tests.support.aio import run_async
from tests.support.shown_text import leftover, untranslated
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually


@pytest.mark.parametrize("language", ["fr", "de"])
@pytest.mark.parametrize("domain", DOMAINS, ids=[d.name for d in DOMAINS])
def test_every_text_of_the_domain_has_a_translation_with_the_same_placeholders(domain, language):
    found = problems(domain, language)
    assert not found, f"{len(found)} problem(s):\n" + "\n".join(found[:40])


def test_placeholders_and_markup_are_read_as_a_translator_must_keep_them():
    assert placeholders("joint {j}: {value:.2f} N·m, {{literal}}") == ["j:", "value:.2f"]
    assert placeholders("{a") == ["<unbalanced braces>"]
    assert tags("<b>Γ1</b> <span class='x'>") == ["b", "b", "span"]


def test_a_translator_fills_placeholders_chooses_plurals_and_falls_back_to_english():
    fr = Translator(
        "fr",
        Catalogue(
            "fr",
            {(None, "{n} point"): "{n} point"},
            {(None, "{n} sample"): ("{n} échantillon", "{n} échantillons")},
        ),
    )
    assert fr._("Joint {j}", j=2) == "Joint 2"  # no entry: English
    assert fr.n_("{n} sample", "{n} samples", 1) == "1 échantillon"
    assert fr.n_("{n} sample", "{n} samples", 2) == "2 échantillons"
    assert fr.n_("{n} sample", "{n} samples", 0) == "0 échantillon"  # French: 0 is singular
    de = Translator("de", Catalogue("de", {}, {(None, "{n} sample"): ("{n} Probe", "{n} Proben")}))
    assert de.n_("{n} sample", "{n} samples", 0) == "0 Proben"


def test_a_dynamics_message_is_translated_by_its_template_with_its_fields():
    from dynamics.model.text import Text

    fr = Translator("fr", Catalogue("fr", {(None, "rank {rank} of {n}"): "rang {rank} sur {n}"}))
    assert fr.text(Text("rank {rank} of {n}", rank=7, n=9)) == "rang 7 sur 9"
    assert str(Text("rank {rank} of {n}", rank=7, n=9)) == "rank 7 of 9"


def test_the_browser_language_is_the_first_of_ours_it_asks_for():
    assert negotiate("fr-CH, fr;q=0.9, en;q=0.8, de;q=0.7, *;q=0.5") == "fr"
    assert negotiate("es, de;q=0.3, en;q=0.2") == "de"
    assert negotiate("en;q=0, fr;q=0.1") == "fr"
    assert negotiate("x" * 5000) is None
    assert negotiate(None) is None
    with pytest.raises(ValueError, match="unknown language"):
        translator("es")


def test_the_pseudo_language_check_finds_english_left_in_a_text():
    assert leftover("⟦Joint state⟧") == ""
    assert leftover("<b>⟦Joint⟧ 2</b> <math><mi>θ</mi></math> 3.1 N·m") == ""
    assert leftover("⟦Joint⟧ speed") == "speed"
    assert leftover('<button title="Close">⟦x⟧</button>') == "Close"


@pytest.fixture(scope="module")
def pseudo_page():
    """The default page built in the pseudo-language, as one tab received it."""
    app = start(port=free_port(), language=PSEUDO, workers=1, job_processes=False)

    async def received() -> dict:
        client = ViserClient(f"ws://127.0.0.1:{app.server.get_port()}")
        await client.connect()
        await eventually(lambda: len(app.views) == 1 and app.views.pending() == 0, timeout=120)
        await asyncio.sleep(1.0)  # pause: the view's last messages (sent after its build) arrive
        await client.close()
        return {uuid: dict(el.props) for uuid, el in client.elements.items()}

    try:
        yield run_async(received())
    finally:
        app.stop()


def test_the_page_shows_no_text_that_did_not_go_through_a_translator(pseudo_page):
    found = untranslated(pseudo_page.values())
    assert len(pseudo_page) > 100
    assert not found, f"{len(found)} text(s) shown in English whatever the page's language:\n" + "\n".join(
        found
    )
