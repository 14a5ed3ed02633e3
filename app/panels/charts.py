"""The page's charts for a screen reader and without dragging (WCAG 1.1.1 and 2.5.7).

viser's uPlot charts are canvases: a screen reader finds nothing in them, and uPlot zooms on a drag
only. So every chart of the page is a :class:`Chart`: viser's chart and, right after it, a visually
hidden element (``data-chart-description``) that says in the page's language what the chart shows,
computed from the very data it is sent: its title, its x quantity and range, and per series its
smallest and largest value and where. The client patch (``app/serving/client_patch.js``, fix 12) makes
the plot area a ``role="img"`` named by the title and described by that text. A chart whose x is time
takes its x range from a :class:`TimeWindow` ("shown from [s]", "shown to [s]": a click on a
slider's track, its arrow keys, or a number typed); a chart whose zoom serves nothing is built with
``zoom=False`` (no drag).
"""

from __future__ import annotations

import html
import math
import re
import threading
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
import viser
import viser.uplot

from lessons.i18n import ENGLISH, Translator

from ..safe_text import Notice
from ..serving import viser_private as vp

DESCRIPTION = "data-chart-description"  # the attribute client_patch.js (fix 12) looks for
_UNIT = re.compile(r"\s*\[([^\]]+)\]")
DESCRIBE_EVERY = 1.0  # s, at most, between two descriptions of a chart's new data
NO_DRAG = viser.uplot.Cursor(drag=viser.uplot.Cursor_Drag(x=False, y=False, setScale=False))


def name_and_unit(label: str) -> tuple[str, str]:
    """A label as the chart shows it, split: ``"Γ1 [N·m]"`` -> ``("Γ1", "N·m")``.

    >>> name_and_unit("Γ1 [N·m]"), name_and_unit("E+U")
    (('Γ1', 'N·m'), ('E+U', ''))
    """
    m = _UNIT.search(label)
    if m is None:
        return label.strip(), ""
    return (label[: m.start()] + label[m.end() :]).strip(), m.group(1)


def number(x: float) -> str:
    """``x`` to 3 significant digits with a decimal point and a real minus sign (a screen reader says
    "minus"; "-" it may read as a dash).

    >>> number(-0.012345), number(1234.5), number(-0.0), number(2.0)
    ('−0.0123', '1.23e+03', '0', '2')
    """
    text = f"{x:.3g}"
    if text in ("-0", "0"):
        return "0"
    return text.replace("-", "−", 1) if text.startswith("-") else text


def quantity(x: float, unit: str) -> str:
    return f"{number(x)} {unit}" if unit else number(x)


def describe(
    data: Sequence[np.ndarray],
    labels: Sequence[str],
    tr: Translator = ENGLISH,
    *,
    unit: str = "",
    shown: Sequence[int] | None = None,
    window: tuple[float, float] | None = None,
) -> str:
    """What a chart of ``data`` (x first, then one array per series, uPlot's aligned data) shows, in
    words (its title is its name, said before: not repeated here).

    ``labels`` are the series' labels (x first), their unit in brackets; a series without one takes
    ``unit`` (the chart's title's). ``shown``: the series described (indices into ``data``; default all).
    ``window``: the x range shown; only the samples within it are described.
    """
    x_name, x_unit = name_and_unit(labels[0])
    x = np.asarray(data[0], dtype=np.float64)
    inside = np.ones(len(x), dtype=bool) if window is None else (x >= window[0]) & (x <= window[1])
    xs = x[inside]
    if len(xs) < 2 or not np.isfinite(xs).any() or np.nanmax(xs) == np.nanmin(xs):
        return tr._("No data yet.")
    start, end = float(np.nanmin(xs)), float(np.nanmax(xs))
    if window is not None:  # what is shown: the window, within the data
        start, end = max(window[0], float(np.nanmin(x))), min(window[1], float(np.nanmax(x)))
    sentences = [
        tr._("{x} from {start} to {end}.", x=x_name, start=quantity(start, x_unit), end=quantity(end, x_unit))
    ]
    for i in shown if shown is not None else range(1, len(data)):
        name, own_unit = name_and_unit(labels[i])
        y = np.asarray(data[i], dtype=np.float64)[inside]
        finite = np.isfinite(y)
        if not finite.any():
            sentences.append(tr._("{name}: no values.", name=name))
            continue
        u = own_unit or unit
        low = int(np.argmin(np.where(finite, y, np.inf)))
        high = int(np.argmax(np.where(finite, y, -np.inf)))
        sentences.append(
            tr._(
                "{name}: smallest {low} at {x} = {low_at}, largest {high} at {x} = {high_at}.",
                name=name, low=quantity(float(y[low]), u), high=quantity(float(y[high]), u), x=x_name,
                low_at=quantity(float(xs[low]), x_unit), high_at=quantity(float(xs[high]), x_unit),
            )
        )  # fmt: skip
    return " ".join(sentences)


def description_html(title: str, text: str) -> str:
    """The hidden element fix 12 points the chart at: its name (the title) and its description."""
    return (
        f'<div class="idm-visually-hidden" aria-hidden="true" {DESCRIPTION}>'
        f"<span data-chart-name>{html.escape(title)}</span> "
        f"<span data-chart-details>{html.escape(text)}</span></div>"
    )


class Chart:
    """viser's uPlot chart with its description, kept up to date with its data.

    Reads and writes like viser's handle (``data``, ``series``, ``scales``, ``visible``). New ``data``
    is described at most every ``every`` seconds (the last data always, a moment later): the words
    cost about what sending the chart does (``python -m tests.benchmarks.charts``), and a chart that
    updates live (a run's cursor, 4 a second; the live power chart) would double its server's work.
    The words are sent only when they changed: a cursor moving along a run's chart changes none.
    """

    def __init__(
        self,
        gui: viser.GuiApi,
        data: tuple[np.ndarray, ...],
        series: tuple[viser.uplot.Series, ...],
        *,
        title: str,
        tr: Translator = ENGLISH,
        unit: str | None = None,
        zoom: bool = True,
        window: TimeWindow | None = None,
        every: float = DESCRIBE_EVERY,
        **kwargs: Any,
    ) -> None:
        """``unit``: the series' unit where their labels have none (default: the title's, in brackets).
        ``zoom=False``: no drag-to-zoom (a chart whose zoom serves nothing); ``window``: the panel's
        shown-time control this chart's x follows."""
        self.tr, self.title = tr, title
        self.unit = name_and_unit(title)[1] if unit is None else unit
        self._lock = threading.Lock()
        self._text = ""
        self.every = every
        self._described = -math.inf  # time.monotonic() of the last description
        self._due: threading.Timer | None = None  # the description of the latest data, on its way
        self._shown: tuple[float, float] | None = None
        cursor = None if zoom else NO_DRAG
        self.handle = gui.add_uplot(data, series, title=title, cursor=cursor, **kwargs)
        self.base_scales = dict(self.handle.scales or {})
        self.gui_description = gui.add_html("", visible=self.handle.visible)
        self.window = window
        if window is not None:
            window.charts.append(self)
        self._describe()
        self._described = -math.inf  # the first data are described at once

    @property
    def data(self) -> tuple[np.ndarray, ...]:
        return self.handle.data

    @data.setter
    def data(self, value: tuple[np.ndarray, ...]) -> None:
        self.handle.data = value
        if self.window is not None:
            self.window.fit()
        self._throttled()

    @property
    def series(self) -> tuple[viser.uplot.Series, ...]:
        return self.handle.series

    @series.setter
    def series(self, value: tuple[viser.uplot.Series, ...]) -> None:
        self.handle.series = value
        self._describe()

    @property
    def scales(self) -> dict[str, viser.uplot.Scale] | None:
        return self.handle.scales

    @property
    def visible(self) -> bool:
        return self.handle.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.handle.visible = self.gui_description.visible = value

    @property
    def description(self) -> str:
        """The words a screen reader is given for this chart after its name (the title)."""
        return self._text

    def show_x(self, shown: tuple[float, float] | None) -> None:
        """Show x in ``shown`` (None: the whole data, uPlot's autoscale) and describe that part."""
        if shown == self._shown:
            return
        self._shown = shown
        x = viser.uplot.Scale(time=False, auto=True)
        if shown is not None:
            x = viser.uplot.Scale(time=False, auto=False, range=shown)
        self.handle.scales = {**self.base_scales, "x": x}
        self._describe()

    def _throttled(self) -> None:
        with self._lock:
            if self._due is not None:  # the latest data will be described when it fires
                return
            wait = self._described + self.every - time.monotonic()
            if wait > 0:
                self._due = threading.Timer(wait, self._describe_later)
                self._due.daemon = True
                self._due.start()
                return
        self._describe()

    def _describe_later(self) -> None:
        """The timer's: the page may have been rebuilt meanwhile (a language switch removes its elements)."""
        if vp.handle_state(self.gui_description).removed:
            return
        try:
            self._describe()
        except RuntimeError:  # removed between the check and the write: nothing left to describe
            if not vp.handle_state(self.gui_description).removed:
                raise

    def _describe(self) -> None:
        series = self.handle.series
        labels = [str(s.get("label", "")) for s in series]
        # what the chart shows: not a hidden series, nor one on a scale of its own (a run's cursor line)
        shown = [i for i, s in enumerate(series) if i and s.get("show", True) and s.get("scale", "y") == "y"]
        with self._lock:
            self._due, self._described = None, time.monotonic()
            text = describe(
                self.handle.data, labels, self.tr, unit=self.unit, shown=shown, window=self._shown
            )
            if text != self._text:
                self._text = text
                self.gui_description.content = description_html(self.title, text)


def _step(span: float) -> float:
    """A slider step of about a hundredth of ``span``, a power of ten (0.1 s for a 10 s run)."""
    return 10.0 ** math.floor(math.log10(span / 100.0)) if span > 0 else 0.01


class TimeWindow:
    """The part of the run a panel's time charts show, set without dragging: "shown from [s]" and
    "shown to [s]".

    Two sliders from the first to the last instant of the charts' data (viser's two-thumb slider has
    no keyboard access): a click on a track, the arrow keys on a focused thumb, or a number typed in
    the box beside it. Both at the ends: the whole run (uPlot's autoscale again). A value outside the
    bounds the page shows never reaches here (``app.serving.ingress`` refuses it); a start after the
    end is said in words and changes nothing.
    """

    def __init__(self, gui: viser.GuiApi, *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        self.charts: list[Chart] = []
        self._extent = (0.0, 1.0)
        self._lock = threading.Lock()
        hint = tr._("the part of the run the charts below show; both at the ends: the whole run")
        self.gui_from = gui.add_slider(
            tr._("shown from [s]"), min=0.0, max=1.0, step=0.01, initial_value=0.0, hint=hint
        )
        self.gui_to = gui.add_slider(
            tr._("shown to [s]"), min=0.0, max=1.0, step=0.01, initial_value=1.0, hint=hint
        )
        self.notice = Notice(gui)
        for handle in (self.gui_from, self.gui_to):
            handle.on_update(self._moved)

    @property
    def extent(self) -> tuple[float, float]:
        """The first and last instant of the charts' data (the sliders' bounds)."""
        return self._extent

    @property
    def value(self) -> tuple[float, float]:
        return float(self.gui_from.value), float(self.gui_to.value)

    def fit(self) -> None:
        """The charts' data changed: the sliders span their instants; a new extent shows it whole."""
        ends = [(float(c.data[0][0]), float(c.data[0][-1])) for c in self.charts if len(c.data[0]) >= 2]
        ends = [(a, b) for a, b in ends if math.isfinite(a) and math.isfinite(b) and b > a]
        if not ends:  # emptied (a new recording on its way): nothing to zoom into
            for chart in self.charts:
                chart.show_x(None)
            return
        extent = (min(a for a, _ in ends), max(b for _, b in ends))
        with self._lock:
            if extent == self._extent:
                return
            self._extent = extent
            step = _step(extent[1] - extent[0])
            for h, v in ((self.gui_from, extent[0]), (self.gui_to, extent[1])):
                h.min, h.max, h.step = extent[0], extent[1], step
                h.value = v
        self.notice.text = ""
        for chart in self.charts:
            chart.show_x(None)

    def _moved(self, event: viser.GuiEvent) -> None:
        if event.client is not None:  # a person's; the server's own (fit) shows the whole run itself
            self._shown()

    def _shown(self) -> None:
        t0, t1 = self.value
        a, b = self._extent
        if t0 >= t1:
            self.notice.text = self.tr._(
                "“{start}” must be before “{end}”: the charts still show what they showed.",
                start=self.tr._("shown from [s]"), end=self.tr._("shown to [s]"),
            )  # fmt: skip
            return
        self.notice.text = ""
        tolerance = 0.5 * float(self.gui_from.step)
        whole = t0 <= a + tolerance and t1 >= b - tolerance
        for chart in self.charts:
            chart.show_x(None if whole else (t0, t1))
