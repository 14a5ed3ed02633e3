"""Every parameter of ``dynamics.Params`` in a number box, grouped as the note groups them.

A box accepts a plain number in SI units (``0.26``, ``1.2e-6``). A bad entry -- not a number, or a
value no arm can have -- is explained under the boxes and the previous valid parameters stay in use;
the message names the field, the rule and the value kept.
"""

from __future__ import annotations

from dataclasses import replace

import viser

from dynamics import GLOSSARY, PARAM_GROUPS, Params, problems
from lessons.i18n import ENGLISH, Translator

from ...inputs import parse_number
from ...safe_text import Notice
from ...session import Session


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
        gui.add_markdown("SI units. Hover a box for the parameter's place in the course note.")
        self.notice = Notice(gui)  # quotes what was typed: plain text, never Markdown
        for group, names in PARAM_GROUPS.items():
            with gui.add_folder(group.capitalize(), expand_by_default=group != "geometry"):
                for name in names:
                    entry = GLOSSARY[name]
                    gui.add_markdown(f"*{name}: {entry.meaning}*")
                    box = gui.add_text(
                        f"{name} [{entry.unit}]", initial_value=fmt(getattr(defaults, name)),
                        hint=f"{entry.meaning} (note: {entry.note})",
                    )  # fmt: skip
                    box.on_update(self._callback(name, box))
                    self.boxes[name] = box

    def _callback(self, name: str, box: viser.GuiTextHandle):
        def _(_: viser.GuiEvent) -> None:
            try:
                value = parse_number(name, box.value, GLOSSARY[name].unit)
            except ValueError as exc:
                self._errors[name] = str(exc)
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
                self._errors[name] = "; ".join(outcome) + f" — keeping {name} = {kept}"
            self._show_errors()

        return _

    def refuse(self, tried: Params, kept: Params, why: str) -> None:
        """Say why the parameters ``tried`` could not be used (the session went back to ``kept``)."""
        for name in self.boxes:
            value, previous = getattr(tried, name), getattr(kept, name)
            if value != previous:
                self._errors[name] = f"{name} = {fmt(value)}: {why} — keeping {name} = {fmt(previous)}"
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
