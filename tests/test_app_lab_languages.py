"""The identification lab in French, German and the pseudo-language, each on a real viser server.

A French page picks each option of every dropdown and the lab reads the value behind it; a run in French
shows the English page's numbers in French words; a refused recording names its line in German after
crossing from the worker process (its message pickled as a ``Text``); built in the pseudo-language, the
lab's tab -- its results, its diagnoses and its status lines after a run included -- shows no text that
did not go through the page's translator (read from the viser websocket's own messages).
"""

from __future__ import annotations

import asyncio
import re

import pytest
import viser
from viser._gui_handles import UploadedFile

from app.i18n import PSEUDO, translator
from app.panels.identification.lab import MODEL_LABELS, IdentificationPanel
from app.serving.jobs import JobRunner
from dynamics import MODELS
from dynamics.identification import CRITERIA, ESTIMATORS
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.shown_text import untranslated
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually, until

LANGUAGES = ("en", "fr", "de", PSEUDO)
# A recording whose line 5 has text in a number column (line 1 is the header).
BAD_LINE_5 = b"t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm\n" + b"0.001,1,2,3,4\n" * 3 + b"0.004,1,2,3,x\n" * 300


def finish(lab: IdentificationPanel, timeout: float = 120.0) -> None:
    until(lambda: not lab.busy and not lab.gui_run.disabled, timeout)
    assert not lab.busy and not lab.gui_run.disabled, "the lab did not finish"


def quick(lab: IdentificationPanel) -> None:
    """Knobs for a run of seconds: a random trajectory (no optimiser) of 4 s."""
    lab.gui_kind.value = lab.kinds.label("random")
    lab.gui_duration.value = 4.0
    lab.gui_seed.value = "3"


@pytest.fixture(scope="module")
def pages():
    """One lab per language, each on a viser server of its own; their jobs run in a worker process."""
    runner = JobRunner(workers=1, per_owner=1)
    servers = {
        lang: viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False) for lang in LANGUAGES
    }
    labs = {
        lang: IdentificationPanel(server.gui, runner.owner(lang), tr=translator(lang))
        for lang, server in servers.items()
    }
    yield labs, servers
    runner.close()
    for server in servers.values():
        server.stop()


@pytest.fixture(scope="module")
def runs(pages):
    """The same quick run of the lab on the English and the French page (both submitted, then awaited)."""
    labs, _ = pages
    for lang in ("en", "fr"):
        quick(labs[lang])
        labs[lang]._start(design_only=False)
    for lang in ("en", "fr"):
        finish(labs[lang])
    return labs["en"], labs["fr"]


def estimates(html: str) -> dict[str, str]:
    return dict(re.findall(r'data-estimate="(\w+)">([-+0-9.e]+)<', html))


def test_the_models_are_named_as_the_derivation_titles_them():
    assert {name: MODELS[name].title for name in MODELS} == MODEL_LABELS


def test_a_french_page_picks_every_option_and_the_lab_reads_the_value_behind_it(pages):
    lab = pages[0]["fr"]
    assert lab.gui_kind.value == "série de Fourier optimisée"  # the catalogue's words, by default
    assert "une boucle de suivi PD" in lab.gui_source.options
    cases = [
        (lab.gui_kind, lambda: lab.config().trajectory, ("optimised", "random", "single_sine")),
        (lab.gui_criterion, lambda: lab.config().optimiser.criterion, CRITERIA),
        (lab.gui_truth, lambda: lab.config().true_robot, ("perturbed", "defaults")),
        (lab.gui_true_model, lambda: lab.config().true_model, ("note", "appendix")),
        (lab.gui_source, lambda: lab.config().measurement.source, ("idm", "closed_loop")),
        (lab.gui_parallel, lambda: lab.filters().parallel, ("both", "torque", "none")),
        (lab.gui_model, lambda: lab.config().model, tuple(MODELS)),
    ]
    for handle, read, expected in cases:
        first, seen = handle.value, []
        for shown in handle.options:
            handle.value = shown
            seen.append(read())
        handle.value = first
        assert len(set(seen)) == len(handle.options) and set(expected) <= set(seen), (handle.label, seen)
    lab.gui_source.value = "une boucle de suivi PD"  # iv and didim need closed-loop data
    try:
        seen = []
        for shown in lab.gui_estimator.options:
            lab.gui_estimator.value = shown
            seen.append(lab.config().estimator)
        assert sorted(seen) == sorted(ESTIMATORS)
    finally:
        lab.gui_estimator.value = lab.estimators.label("wls")
        lab.gui_source.value = lab.sources.label("idm")
    lab.gui_kind._impl.value = "random Fourier series"  # the English page's option: never offered here
    try:
        with pytest.raises(ValueError, match="trajectoire"):
            lab.config()
    finally:
        lab.gui_kind.value = lab.kinds.label("optimised")


def test_a_run_in_french_shows_the_english_pages_numbers_in_french_words(runs):
    en, fr = runs
    assert en.config() == fr.config()  # the same knobs, read from options in two languages
    shown_en, shown_fr = estimates(en.gui_results.content), estimates(fr.gui_results.content)
    assert len(shown_fr) >= 10 and shown_fr == shown_en
    html = fr.gui_results.content
    assert "RMS de validation" in html and "Origine des données\u00a0: le modèle du polycopié" in html
    assert "validation RMS" not in html and "noise floor" not in html
    assert "**Paramètres de base du modèle standard sur ce mouvement** (rang 11 sur 14)." in (
        fr.gui_base_params.content
    )
    assert "<b>Paramètres essentiels</b> (Pham &amp; Gautier)\u00a0: " in fr.gui_essential.content
    assert fr.gui_excitation.content.startswith("rang 11/11, conditionnement normalisé")
    assert "Limites atteintes" in fr.gui_excitation.content
    assert fr.notice.text == "Terminé. Modifiez un réglage et relancez pour comparer."


def test_a_poor_trajectorys_diagnosis_is_in_french(pages):
    lab = pages[0]["fr"]
    finish(lab)
    quick(lab)
    lab.gui_kind.value = lab.kinds.label("one_joint_still")
    assert lab.gui_kind.value == "mauvaise\u00a0: une articulation immobile"
    lab._start(design_only=True)
    finish(lab)
    said = lab.gui_excitation.content
    assert "(rang perdu)" in said and "ne bouge jamais (q̇2 = 0)" in said, said
    assert "never moves" not in said and "rank lost" not in said
    assert lab.notice.text == "Trajectoire prête\u00a0: lancez l'identification."


def test_a_refused_recording_names_its_line_in_german_and_in_english(pages):
    labs, _ = pages
    said = {}
    for lang in ("en", "de"):
        rec = labs[lang].recording
        rec.gui_upload._impl.value = UploadedFile("bad.csv", BAD_LINE_5)
        rec.uploaded()
        finish(labs[lang])
        said[lang] = rec.upload_notice.text
    assert said["en"] == "⚠️ bad.csv was not used: line 5, column Gamma2_Nm: 'x' is not a number"
    assert said["de"] == "⚠️ bad.csv wurde nicht verwendet: Zeile 5, Spalte Gamma2_Nm: 'x' ist keine Zahl"
    rec = labs["de"].recording
    rec.gui_upload._impl.value = UploadedFile("short.csv", b"t_s,q1_rad\n0,1\n")
    rec.uploaded()
    finish(labs["de"])
    said = rec.upload_notice.text  # the columns, their units and θ1's convention, all in German
    assert said.startswith(
        "⚠️ short.csv wurde nicht verwendet: fehlende Spalte(n) q2_rad, Gamma1_Nm, Gamma2_Nm"
    )
    assert "die Gelenkwinkel in Radiant, θ1 von der Horizontalen" in said and "radians" not in said


def test_the_pseudo_page_shows_no_lab_text_without_a_translator(pages):
    """After a run, a Monte Carlo, a recording identified and one refused: every text on the wire."""
    labs, servers = pages
    lab = labs[PSEUDO]
    quick(lab)
    lab._start(design_only=False)
    finish(lab)
    lab.monte_carlo.gui_repetitions.value = "2"
    lab._start(job="monte_carlo")
    finish(lab)
    assert 'data-monte-carlo="2"' in lab.monte_carlo.gui_table.content
    lab.recording.load_example()
    finish(lab)
    assert "data-recording=" in lab.recording.gui_results.content
    lab.gui_torque1.value = "1"  # one limit without the other: refused in words
    lab._start(design_only=True)
    lab.gui_torque1.value = "⟦none⟧"
    assert "⟦torque limits" in lab.notice.text

    async def shown() -> list[dict]:
        client = ViserClient(f"ws://127.0.0.1:{servers[PSEUDO].get_port()}")
        await client.connect()
        await eventually(lambda: any("data-recording=" in str(e.props) for e in client.elements.values()))
        await asyncio.sleep(0.5)  # pause: the last of the state's messages arrive
        await client.close()
        return [dict(e.props) for e in client.elements.values()]

    elements = run_async(shown())
    assert len(elements) > 60
    name = lab.recording.recording.name  # a file's name is data, the same in every language
    found = untranslated(
        {k: v.replace(name, "") if isinstance(v, str) else v for k, v in e.items()} for e in elements
    )
    assert not found, f"{len(found)} text(s) of the lab shown in English whatever the page's language:\n" + (
        "\n".join(found)
    )
