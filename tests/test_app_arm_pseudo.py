"""The Arm, Motion and Parameters tabs, the readouts and the Control tab in the pseudo-language: every text
they show, the live ones too (the torque table, the notices, the verdicts, a run's summary, the error
messages of dynamics), went through the page's translator; and in French and German they read as the
catalogues say, the dynamics' messages included."""

from __future__ import annotations

import asyncio
from dataclasses import replace

import pytest
import viser

from app.i18n import PSEUDO, translator
from app.panels.arm.camera import CameraButtons
from app.panels.arm.export import ExportFolder
from app.panels.arm.joints import JointControls
from app.panels.arm.motion import MotionPanel
from app.panels.arm.parameters import ParameterControls
from app.panels.arm.scene import ArmScene
from app.panels.arm.words import error_words, failure_words
from app.panels.control.lab import ControlPanel
from app.panels.readouts.equations import EquationPanel
from app.panels.readouts.newton_euler import NewtonEulerPanel
from app.panels.readouts.properties import PropertiesPanel
from app.panels.readouts.torques import TorquePanel
from app.readout import read
from app.server import frame_camera
from app.session import Session
from app.state import ArmState
from dynamics.control import Controller, Hardware
from dynamics.export import ExportError
from dynamics.export.from_urdf import read as read_urdf
from dynamics.model.text import Text
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.shown_text import OPEN, leftover, texts_of, untranslated
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually, until


@pytest.fixture(scope="module")
def page():
    """My panels built in the pseudo-language on one GUI, driven into their live texts, as a page got them."""
    server = viser.ViserServer(port=free_port(), verbose=False)
    tr = translator(PSEUDO)
    session = Session()
    gui, scene = server.gui, server.scene
    panels = {}
    try:
        panels["joints"] = JointControls(gui, session, tr=tr)
        panels["camera"] = CameraButtons(gui, frame_camera, tr=tr)
        panels["motion"] = MotionPanel(gui, session, tr=tr)
        panels["parameters"] = ParameterControls(gui, session, tr=tr)
        panels["export"] = ExportFolder(gui, session, panels["parameters"].show, lambda: None, tr=tr)
        panels["torques"] = TorquePanel(gui, tr=tr)
        panels["equations"] = EquationPanel(gui, tr=tr)
        panels["newton_euler"] = NewtonEulerPanel(gui, tr=tr)
        panels["properties"] = PropertiesPanel(gui, tr=tr)
        panels["control"] = ControlPanel(gui, scene, session, tr=tr)
        panels["scene"] = ArmScene(scene, tr=tr)
        # The live texts: a state in each plane, the words, a bad entry, a refused export, a bad knob.
        for state in (ArmState(q=(0.3, 0.9), qd=(1.0, -2.0)), ArmState(gravity=False, friction=True)):
            r = read(state)
            for name in ("torques", "equations", "newton_euler", "properties", "scene"):
                panels[name].render(r)
        panels["torques"].gui_speak.value = True
        panels["torques"].warn("the numbers overflow", ArmState())
        panels["parameters"].boxes["m2"].value = "heavy"
        panels["parameters"].boxes["m1"].value = "-1"
        panels["export"].gui_source.value = panels["export"].gui_source.options[1]
        panels["export"]._download(
            viser.GuiEvent(client=None, client_id=None, target=panels["export"].gui_download)
        )
        panels["control"].gui_omega.value = "-5"
        panels["control"].start()
        panels["motion"].play()
        panels["motion"].stop()

        async def received() -> dict:
            client = ViserClient(f"ws://127.0.0.1:{server.get_port()}")
            await client.connect()
            await eventually(lambda: len(client.elements) > 100, timeout=30)
            await asyncio.sleep(0.5)  # pause: the last of the state already built still arriving
            await client.close()
            return {uuid: dict(el.props) for uuid, el in client.elements.items()}

        yield panels, run_async(received())
    finally:
        panels.get("motion") and panels["motion"].close()
        panels.get("control") and panels["control"].close()
        panels.get("torques") and panels["torques"].close()
        server.stop()


def test_every_text_my_panels_show_went_through_the_translator(page):
    panels, props = page
    found = untranslated(props.values())
    assert len(props) > 100
    assert not found, "\n".join(found)
    shown = " ".join(text for p in props.values() for text in texts_of(p))
    for live in ("data-live-source", "⟦joint {j}: {part} {value} N·m dominates", "⟦(30), no gravity⟧"):
        assert live.split("{")[0] in shown, live  # the live texts were there to be checked
    lines = panels["parameters"].message.split("\n")  # m2 is not a number; m1 no arm can have
    assert len(lines) == 2 and all(line.startswith("⚠️ " + OPEN) for line in lines), lines
    assert panels["control"].message.text.startswith("⚠️ " + OPEN), panels["control"].message.text
    assert panels["export"].notice.text.startswith("⚠️ " + OPEN), panels["export"].notice.text
    assert leftover(panels["scene"].gravity_label.text) == ""  # the horizontal plane's label


def test_the_dynamics_messages_the_page_shows_are_translated_by_their_template():
    fr, de = translator("fr"), translator("de")
    with pytest.raises(ExportError) as caught:
        read_urdf("<robot name='x'><link name='a'/></robot>")
    assert isinstance(caught.value.args[0], Text)
    said = error_words(fr, caught.value)
    assert said != str(caught.value) and "articulation" in said, said
    with pytest.raises(ExportError) as caught:
        read_urdf("<urdf/>")
    assert error_words(de, caught.value) == "keine URDF-Datei: ihr Wurzelelement ist <urdf>, nicht <robot>"
    with pytest.raises(ValueError) as caught:
        Controller("computed_torque", omega=-5.0)
    assert failure_words(de, caught.value).startswith("ω muss eine Eigenkreisfrequenz")
    with pytest.raises(ValueError) as caught:
        Hardware(saturation=(0.0, 1.0))
    assert failure_words(fr, caught.value).startswith("la saturation doit être deux couples positifs")
    c = Controller("pd_gravity")
    assert (
        fr.text(c.describe()) == "PD + compensation de la gravité (ω = 100 rad/s, ζ = 1, frottement compensé)"
    )
    assert str(c.describe()) == "PD + gravity compensation (ω = 100 rad/s, ζ = 1, friction compensated)"


@pytest.mark.parametrize("language", ["fr", "de"])
def test_a_page_in_french_or_german_shows_its_panels_in_its_language(language):
    tr = translator(language)
    server = viser.ViserServer(port=free_port(), verbose=False)
    try:
        session = Session()
        torques = TorquePanel(server.gui, tr=tr)
        control = ControlPanel(server.gui, server.scene, session, tr=tr)
        motion = MotionPanel(server.gui, session, tr=tr)
        torques.render(read(replace(ArmState(), q=(0.4, 0.2))))
        words = {"fr": ("articulation 1", "commande", "une sinusoïde par articulation"),
                 "de": ("Gelenk 1", "Regler", "eine Sinusbewegung je Gelenk")}[language]  # fmt: skip
        assert words[0] in torques.gui_table.content
        assert control.gui_controller.label == words[1]
        assert motion.gui_kind.options[0] == words[2]
        # a knob is read back in the page's words: the run starts, nothing is refused
        control.gui_reference.value = control.gui_reference.options[1]
        control.gui_duration.value = 1.0
        control.start()
        assert until(lambda: not control.busy and not control.gui_run.disabled, 60)
        assert control.result is not None, control.message.text
        assert "⚠️" not in control.message.text
        control.close()
        motion.close()
        torques.close()
    finally:
        server.stop()
