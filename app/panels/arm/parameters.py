"""Every parameter of ``dynamics.Params`` in a number box, grouped as the note groups them.

A box accepts a plain number in SI units (``0.26``, ``1.2e-6``). A bad entry -- not a number, or a
value no arm can have -- is explained under the boxes and the previous valid parameters stay in use;
the message names the field, the rule and the value kept.
"""

from __future__ import annotations

from dataclasses import replace

import viser

from dynamics import GLOSSARY, PARAM_GROUPS, Params, problems
from lessons.i18n import ENGLISH, N_, Translator

from ...inputs import parse_number
from ...safe_text import Notice
from ...session import Session
from .words import error_words

# The folders' titles, by dynamics.PARAM_GROUPS' keys (translated where shown).
GROUP_TITLES = {
    "geometry": N_("Geometry"),
    "link 1": N_("Link 1"),
    "link 2": N_("Link 2"),
    "motors and gears": N_("Motors and gears"),
    "friction": N_("Friction"),
}


def fmt(value: float) -> str:
    return f"{value:.6g}"


class ParameterControls:
    """The number boxes of one session, one folder a group, and the message line for bad entries."""

    def __init__(self, gui: viser.GuiApi, session: Session, *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        self.session = session
        self.boxes: dict[str, viser.GuiTextHandle] = {}
        self._errors: dict[str, str] = {}
        defaults = Params()
        gui.add_markdown(tr._("SI units. Hover a box for the parameter's place in the course note."))
        self.notice = Notice(gui)  # quotes what was typed: plain text, never Markdown
        for group, names in PARAM_GROUPS.items():
            title = tr._(GROUP_TITLES.get(group, group.capitalize()))
            with gui.add_folder(title, expand_by_default=group != "geometry"):
                for name in names:
                    entry = GLOSSARY[name]
                    meaning = tr._(entry.meaning)  # the glossary's words, in the checker's catalogue
                    gui.add_markdown(f"*{name}: {meaning}*")
                    box = gui.add_text(
                        f"{name} [{entry.unit}]", initial_value=fmt(getattr(defaults, name)),
                        hint=tr._("{meaning} (note: {note})", meaning=meaning, note=tr._(entry.note)),
                    )  # fmt: skip
                    box.on_update(self._callback(name, box))
                    self.boxes[name] = box

    def _callback(self, name: str, box: viser.GuiTextHandle):
        def _(_: viser.GuiEvent) -> None:
            try:
                value = parse_number(name, box.value, GLOSSARY[name].unit)
            except ValueError as exc:
                self._errors[name] = error_words(self.tr, exc)
                self._show_errors()
                return
            self._errors.pop(name, None)
            outcome: list[str] = []

            def change(state):
                values = {**state.params.as_dict(), name: value}
                found = problems(values)
                if found:
                    outcome.extend(found)
                    return state
                return replace(state, params=Params(**values))

            self.session.update(change)
            if outcome:
                kept = fmt(getattr(self.session.state.params, name))
                found = "; ".join(self.tr.text(m) for m in outcome)
                self._errors[name] = self.tr._(
                    "{problems} — keeping {name} = {kept}", problems=found, name=name, kept=kept
                )
            self._show_errors()

        return _

    def refuse(self, tried: Params, kept: Params, why: str) -> None:
        """Say why the parameters ``tried`` could not be used (the session went back to ``kept``)."""
        for name in self.boxes:
            value, previous = getattr(tried, name), getattr(kept, name)
            if value != previous:
                self._errors[name] = self.tr._(
                    "{name} = {value}: {why} — keeping {name} = {kept}",
                    name=name, value=fmt(value), why=self.tr.text(why), kept=fmt(previous),
                )  # fmt: skip
        self._show_errors()

    def _show_errors(self) -> None:
        self.notice.text = "\n".join(f"⚠️ {m}" for m in self._errors.values())

    @property
    def message(self) -> str:
        return self.notice.text

    def show(self, p: Params) -> None:
        """Put ``p`` in the boxes (reset, presets) and clear the messages."""
        self._errors.clear()
        for name, box in self.boxes.items():
            box.value = fmt(getattr(p, name))
        self._show_errors()
