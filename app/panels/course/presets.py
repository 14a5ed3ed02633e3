"""Lecture presets: one button each, and the point of the one pressed, with its equation.

The presets are content (``lessons.presets()``, from ``lessons/content/presets.toml``): this panel lays
them out and hands a pressed preset's scene to the view, which makes it the arm's state. Their titles
and points are in the page's language (``lessons.presets(tr.language)``).
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import viser

import lessons
from lessons.i18n import ENGLISH, Translator
from lessons.speech import speak

from ...state import ArmState


class PresetPanel:
    """The preset buttons of one session and the explanation of the last one pressed."""

    def __init__(
        self, gui: viser.GuiApi, apply: Callable[[ArmState], None], *, tr: Translator = ENGLISH
    ) -> None:
        self.gui, self._apply, self.tr = gui, apply, tr
        self._lock = threading.Lock()  # two quick presses must not refill the explanation at once
        self._handles: list = []
        self.presets = lessons.presets(tr.language)
        self.folder = gui.add_folder(tr._("What to look at"), expand_by_default=True)
        for preset in self.presets:
            button = gui.add_button(preset.title)
            button.on_click(lambda _, preset=preset: self.apply(preset))

    def apply(self, preset: lessons.Preset) -> None:
        """Set the preset's scene on the arm and say what it shows."""
        self._apply(ArmState(**preset.scene.as_si()))
        with self._lock:
            for handle in self._handles:
                handle.remove()
            self._handles.clear()
            with self.folder:
                self._handles.append(self.gui.add_markdown(f"**{preset.title}.**"))
                for block in preset.blocks:
                    if block.kind == "text":
                        self._handles.append(self.gui.add_markdown(block.text))
                    else:  # the narrow right panel: a smaller formula, no equation number beside it
                        formula = speak(block.mathml(), self.tr.language)
                        html = f'<div class="idm-eq" style="font-size:0.85em">{formula}</div>'
                        self._handles.append(self.gui.add_html(html))

    @property
    def text(self) -> str:
        """What the explanation shows now, as the page's Markdown and HTML (for tests)."""
        return "\n".join(h.content for h in self._handles)
