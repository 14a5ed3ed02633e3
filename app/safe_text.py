"""Text that may hold what a client typed, on its way back into a page: always through here.

viser renders Markdown as raw HTML and puts HTML elements' content in ``innerHTML``; with ``--shared``
one tab's text reaches every tab. So a message that quotes a typed value ("m2: '<img …>' is not a
number"), a checker's verdict on an answer, the lab's messages: all are *plain text*, shown by
:class:`Notice` (an HTML element whose content is escaped here) or escaped by :func:`text_html` where
a panel builds its own HTML around it. Never through Markdown: Markdown turns ``[a](…)``, ``![i](…)``,
``**b**`` and bare addresses into elements, and escaping every way it does so is more fragile than not
using it.

>>> text_html('<img src=x onerror="alert(1)">')
'&lt;img src=x onerror=&quot;alert(1)&quot;&gt;'
"""

from __future__ import annotations

import html
import re

import viser

MAX_SHOWN = 2000  # characters of one piece of client text shown back; the rest is cut with "…"
# C0/C1 control characters (tab and newline are kept: newlines become line breaks in a Notice).
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")


def text_html(text: object, limit: int = MAX_SHOWN) -> str:
    """``text`` as HTML that shows exactly that text: markup escaped, control characters dropped, cut."""
    s = _CONTROL.sub("", str(text))
    if len(s) > limit:
        s = s[:limit] + "…"
    return html.escape(s, quote=True)


class Notice:
    """A line (or a few) of plain text on the page: the messages and warnings of a panel.

    ``notice.text = "..."`` shows the text as is, whatever it holds; ``notice.text`` reads it back.
    """

    def __init__(
        self, gui: viser.GuiApi, text: str = "", style: str = "font-size:0.9em", order: float | None = None
    ) -> None:
        self._text = ""
        self._style = style
        self.handle = gui.add_html("", order=order)
        self.text = text

    @property
    def text(self) -> str:
        return self._text

    @text.setter
    def text(self, value: str) -> None:
        self._text = str(value)
        lines = "<br>".join(text_html(line) for line in self._text.split("\n"))
        self.handle.content = f'<div class="idm-notice" style="{self._style}">{lines}</div>' if lines else ""
