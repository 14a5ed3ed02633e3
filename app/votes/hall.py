"""Peer instruction in the lecture hall, on viser: the teacher's panel, every other tab's voting box.

Each tab has its own elements (``client.gui``): its box, its vote, its inventory answers; nobody is sent
another's vote. The teacher's panel sits on the teacher's page only, so no other tab can even address
its buttons (the gate finds them in no GUI of that tab), and each of its callbacks asks ``leads``
again. A box's button group is hidden while no vote is open (the gate refuses a hidden control's
value), its options are the choices' letters (the gate refuses any other), and ``Rounds`` refuses a
vote for a round that is not the one open. Explorers keep their box: it is no part of the lecture's
panels that "Explore on my own" hides; a tab that joins mid-round is shown the round open.

Every tab's elements are in that tab's own language (``language_of``, the language its page asked for):
a round is posed once, in English texts that remember their templates, and each box translates it, so
a French vote and an English one count for the same choice. The CSV downloads stay English (their
header and values are a data interface for scripts, the same whatever the teacher's language).
"""

from __future__ import annotations

import csv
import io
import logging
import secrets
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import viser
import viser.uplot

from lessons import concepts, inventory
from lessons.i18n import N_, Translator

from ..i18n import LANGUAGES, translator
from ..panels.charts import Chart
from ..safe_text import Notice, text_html
from ..serving import viser_private as vp
from ..state import ArmState
from . import views
from .inventory_run import PHASE_NAMES, PHASES, InventoryRun
from .rounds import CSV_HEADER as ROUND_HEADER
from .rounds import LETTERS, Phase, Refused, Rounds
from .shown import about_shown

log = logging.getLogger(__name__)
ASK_SHOWN = N_("Ask about what is shown")
PRINTED = "<code>python -m app --lecture</code>"
INVENTORY_TITLE = N_("Concept inventory (v0, not yet validated)")


@dataclass
class Tab:
    """One connected tab: its random anonymous id and its own elements."""

    client: viser.ClientHandle
    id: str
    teacher: bool
    tr: Translator  # its page's language
    ui: dict[str, Any] = field(default_factory=dict)
    questions: dict[str, concepts.ConceptQuestion | None] = field(default_factory=dict)  # a teacher's
    phases: dict[str, str] = field(default_factory=dict)  # a teacher's: the label shown -> the phase
    shown_round: int = 0  # the round its box shows (a vote names it)
    shown_item: int | None = None  # the inventory item its box shows
    lock: threading.Lock = field(default_factory=threading.Lock)


def _csv(header: Sequence[str], rows: Sequence[Sequence[str]]) -> bytes:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return out.getvalue().encode()


class Votes:
    """The hall's rounds and inventory run, and the elements that show them on each tab."""

    def __init__(
        self,
        server: viser.ViserServer,
        leads: Callable[[int], bool],
        state: Callable[[], concepts.HallState],
        shown: Callable[[], str],
        items: Sequence[inventory.Item] | None = None,
        language_of: Callable[[int], str] | None = None,
    ) -> None:
        """``leads(client_id)``: whether that tab is the teacher's; ``state()``: the arm the hall sees;
        ``shown()``: what the lecture shows now (the lesson open), for "Ask about what is shown";
        ``items``: the inventory's (all of ``lessons.inventory.items()`` by default);
        ``language_of(client_id)``: the language of that tab's page (English for all by default)."""
        self.server, self.leads, self.state, self.shown = server, leads, state, shown
        self.language_of = language_of or (lambda _: "en")
        self.rounds = Rounds()
        self.inventory = InventoryRun(inventory.items() if items is None else items)
        self._lock = threading.Lock()
        self._tabs: dict[int, Tab] = {}
        server.on_client_connect(self._connect)
        server.on_client_disconnect(self._disconnect)

    # -- tabs -------------------------------------------------------------------------------------------

    def _connect(self, client: viser.ClientHandle) -> None:
        cid = client.client_id
        tab = Tab(client, secrets.token_hex(6), self.leads(cid), translator(self.language_of(cid)))
        try:
            if tab.teacher:
                self._teacher_panel(tab)
            else:
                self._voting_box(tab)
        except Exception:  # the tab may have closed meanwhile
            log.exception("votes: setting up client %d failed", client.client_id)
            return
        with self._lock:
            self._tabs[client.client_id] = tab
        if tab.teacher:
            self._show_teacher([tab])
            self._show_inventory([tab])
        else:
            self._show_box(tab)
            self._show_item(tab)

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            self._tabs.pop(client.client_id, None)

    def _tab(self, client_id: int | None) -> Tab | None:
        with self._lock:
            return self._tabs.get(client_id) if client_id is not None else None

    def tabs(self, teacher: bool) -> list[Tab]:
        with self._lock:
            return [t for t in self._tabs.values() if t.teacher == teacher]

    # -- a student's box --------------------------------------------------------------------------------

    def _voting_box(self, tab: Tab) -> None:
        gui, ui, tr = tab.client.gui, tab.ui, tab.tr
        ui["folder"] = folder = gui.add_folder(tr._("Concept question"), order=-1e8 + 5, visible=False)
        with folder:
            ui["box"] = gui.add_html("")
            ui["vote"] = gui.add_button_group(tr._("Your vote"), ("A", "B"), visible=False)
        ui["inv"] = inv = gui.add_folder(tr._(INVENTORY_TITLE), order=-1e8 + 6, visible=False)
        with inv:
            ui["item"] = gui.add_html("")
            ui["answer"] = gui.add_button_group(tr._("Your answer"), ("A", "B"), visible=False)
        ui["vote"].on_click(lambda _: self._voted(tab))
        ui["answer"].on_click(lambda _: self._answered(tab))

    def _voted(self, tab: Tab) -> None:
        letter = tab.ui["vote"].value
        choice = LETTERS.index(letter) if letter in LETTERS else -1
        why = self.rounds.vote(tab.id, tab.shown_round, choice)
        self._show_box(tab, why or "")
        if why is None:
            self._show_teacher(self.tabs(teacher=True))

    def _show_box(self, tab: Tab, refusal: str = "") -> None:
        r = self.rounds.snapshot()
        ui = tab.ui
        with tab.lock:  # one tab's box at a time (its vote and the teacher's move may race)
            if r is None:
                ui["folder"].visible = False
                ui["vote"].visible = False
                return
            mine = r.votes().get(tab.id)  # its own vote of the vote now (the first, or the revote)
            tab.shown_round = r.number
            letters = tuple(LETTERS[: len(r.posed.choices)])
            if tuple(ui["vote"].options) != letters:
                ui["vote"].options = letters
            ui["vote"].visible = r.phase in (Phase.VOTING, Phase.REVOTING)  # before the text asks for it
            ui["folder"].visible = True
            ui["box"].content = views.voter_html(r, mine, refusal, tab.tr)

    def _answered(self, tab: Tab) -> None:
        index = tab.shown_item
        letter = tab.ui["answer"].value
        if index is None or index >= len(self.inventory.items):
            return
        choice = LETTERS.index(letter) if letter in LETTERS else -1
        why = self.inventory.answer(tab.id, self.inventory.items[index].id, choice)
        self._show_item(tab, why or "")
        if why is None:
            self._show_inventory(self.tabs(teacher=True))

    def _show_item(self, tab: Tab, refusal: str = "") -> None:
        ui, run, tr = tab.ui, self.inventory, tab.tr
        with tab.lock:
            phase = run.phase
            if phase is None:
                tab.shown_item = None
                ui["inv"].visible = False
                ui["answer"].visible = False
                return
            index = run.next_item(tab.id)
            tab.shown_item = index
            ui["inv"].visible = True
            if index is None:
                ui["answer"].visible = False
                done = tr._("Done: thank you. Your answers stay anonymous.")
                ui["item"].content = f"<div data-inventory-done='{phase}'>{done}</div>"
                return
            item = run.items[index]
            letters = tuple(LETTERS[: len(item.choices)])
            if tuple(ui["answer"].options) != letters:
                ui["answer"].options = letters
            ui["answer"].visible = True  # before the text asks for it
            # The inventory's texts are its catalogue's (lessons/locale, domain "inventory").
            choices = "".join(
                f"<li><b>{LETTERS[i]}</b> {text_html(tr.text(c.text), 300)}</li>"
                for i, c in enumerate(item.choices)
            )
            warn = f"<div style='color:#c92a2a'>{text_html(tr.text(refusal), 200)}</div>" if refusal else ""
            where = tr._(
                "{phase}, item {i} of {n}: alone, no marks",
                phase=tr._(PHASE_NAMES[phase]),
                i=index + 1,
                n=len(run.items),
            )
            ui["item"].content = (
                f"<div data-inventory-item='{text_html(item.id)}' data-phase='{phase}'>"
                f"<div style='font-size:0.85em'>{where}</div>"
                f"<p style='font-weight:600;margin:4px 0'>{text_html(tr.text(item.prompt), 600)}</p>"
                f"<ul style='list-style:none;padding-left:0;margin:0'>{choices}</ul>{warn}</div>"
            )

    # -- the teacher's panel ----------------------------------------------------------------------------

    def _teacher_panel(self, tab: Tab) -> None:
        gui, ui, tr = tab.client.gui, tab.ui, tab.tr
        # The dropdowns show the teacher's language; the gate checks the value against these labels and
        # each maps back to its question or phase.
        tab.questions = {tr._(ASK_SHOWN): None}
        for q in concepts.bank():
            tab.questions[tr._("{topic}: {id}", topic=tr._(q.topic), id=q.id)] = q
        tab.phases = {tr._(PHASE_NAMES[p]): p for p in PHASES}
        options, phases = tuple(tab.questions), tuple(tab.phases)
        with gui.add_folder(tr._("Peer instruction"), order=-1e8 + 1):
            ui["question"] = gui.add_dropdown(tr._("Question"), options, initial_value=options[0])
            ui["open"] = gui.add_button(tr._("Open the vote"), icon=viser.Icon.PLAYER_PLAY)
            ui["close"] = gui.add_button(tr._("Close the vote"), icon=viser.Icon.PLAYER_STOP)
            ui["reveal"] = gui.add_button(tr._("Show the hall the histogram"), icon=viser.Icon.CHART_BAR)
            ui["revote"] = gui.add_button(
                tr._("Discuss with your neighbour, then revote"), icon=viser.Icon.USERS
            )
            ui["answer"] = gui.add_button(tr._("Show the arm's answer"), icon=viser.Icon.BULB)
            ui["reset"] = gui.add_button(tr._("End the round"), icon=viser.Icon.X)
            ui["csv"] = gui.add_button(tr._("Download the round (CSV)"), icon=viser.Icon.DOWNLOAD)
            ui["said"] = Notice(gui, style="font-size:0.9em;color:#c92a2a")
            ui["round"] = gui.add_html("")
        with gui.add_folder(tr._(INVENTORY_TITLE), order=-1e8 + 2, expand_by_default=False):
            ui["phase"] = gui.add_dropdown(tr._("Test"), phases, initial_value=phases[0])
            ui["inv_open"] = gui.add_button(tr._("Open the test"), icon=viser.Icon.PLAYER_PLAY)
            ui["inv_close"] = gui.add_button(tr._("Close the test"), icon=viser.Icon.PLAYER_STOP)
            ui["inv_csv"] = gui.add_button(tr._("Download the answers (CSV)"), icon=viser.Icon.DOWNLOAD)
            ui["inv_reset"] = gui.add_button(tr._("Forget every answer (a new class)"), icon=viser.Icon.TRASH)
            ui["inv_counts"] = gui.add_html("")
            n = max(1, len(self.inventory.items))
            ui["inv_plot"] = Chart(  # per item: nothing to zoom into, no drag (WCAG 2.5.7)
                gui,
                (np.arange(1.0, n + 2), np.zeros(n + 1), np.zeros(n + 1)),
                (
                    viser.uplot.Series(label=tr._("item (the last: overall)")),
                    viser.uplot.Series(label=tr._("pre-test % right"), stroke="#868e96", width=2),
                    viser.uplot.Series(label=tr._("post-test % right"), stroke=views.BAR, width=2),
                ),
                title=tr._("share right per item, pre-test and post-test"),
                scales={
                    "x": viser.uplot.Scale(time=False, auto=True),
                    "y": viser.uplot.Scale(range=(0, 100)),
                },
                aspect=1.8,
                tr=tr,
                unit="%",
                zoom=False,
            )
        with gui.add_folder(tr._("Students' address"), order=-1e8 + 3, expand_by_default=False):
            ui["qr"] = gui.add_html(self._qr(tab.client, tr))
        rounds, picked = self.rounds, tab.questions
        phase_of = tab.phases
        actions: dict[str, Callable[[], Any]] = {
            "open": lambda: self._open(picked[str(ui["question"].value)]), "close": rounds.close,
            "reveal": rounds.reveal, "revote": rounds.revote, "answer": rounds.show_answer,
            "reset": rounds.reset, "inv_open": lambda: self.inventory.open(phase_of[str(ui["phase"].value)]),
            "inv_close": lambda: self.inventory.close(), "inv_reset": lambda: self.inventory.reset(),
        }  # fmt: skip
        for name, action in actions.items():
            ui[name].on_click(self._teacher_only(action, rounds=not name.startswith("inv")))
        ui["csv"].on_click(lambda e: self._download(e, round_csv=True))
        ui["inv_csv"].on_click(lambda e: self._download(e, round_csv=False))

    def _qr(self, client: viser.ClientHandle, tr: Translator) -> str:
        """The address the teacher's page came from, as the students' (the teacher opens the LAN address
        ``python -m app --lecture`` prints); a Host header that is not a plain host:port shows none."""
        conn = vp.live_websocket(self.server, client.client_id)
        request = getattr(conn, "request", None)
        host = views.safe_host(request.headers.get("Host") if request is not None else None)
        if host is None:
            said = tr._("The students' address: the first one {command} printed.", command=PRINTED)
            return f"<div>{said}</div>"
        return views.qr_html(f"http://{host}/", tr)

    def _teacher_only(self, action: Callable[[], Any], rounds: bool) -> Callable[[viser.GuiEvent], None]:
        def run(event: viser.GuiEvent) -> None:
            teacher = self._tab(event.client_id)
            if teacher is None or not teacher.teacher or not self.leads(teacher.client.client_id):
                log.warning("votes: client %s is not the teacher", event.client_id)  # no tab can reach it
                return
            try:
                action()
                teacher.ui["said"].text = ""
            except Refused as exc:  # a click that crossed another teacher's (the buttons follow the phase)
                teacher.ui["said"].text = teacher.tr._("Not now: {why}.", why=teacher.tr.text(str(exc)))
            self._show_everyone(rounds)

        return run

    def _open(self, question: concepts.ConceptQuestion | None) -> None:
        """A round on the question picked (None: the one about what the lecture shows), at the hall's
        state."""
        if question is None:  # what the hall shows is in the hall's language, whichever it is
            question = about_shown(self.shown(), concepts.bank(), [translator(lang) for lang in LANGUAGES])
        self.rounds.open(question.pose(self.state()))

    def open_question(self, question: concepts.ConceptQuestion) -> int:
        """Open a round on ``question`` at the hall's state now (the panel's "Open the vote")."""
        number = self.rounds.open(question.pose(self.state()))
        self._show_everyone(True)
        return number

    def _show_everyone(self, rounds: bool) -> None:
        if rounds:
            for tab in self.tabs(teacher=False):
                self._show_box(tab)
        else:
            for tab in self.tabs(teacher=False):
                self._show_item(tab)
        teachers = self.tabs(teacher=True)
        if rounds:
            self._show_teacher(teachers)
        else:
            self._show_inventory(teachers)

    def _show_teacher(self, tabs: list[Tab]) -> None:
        """The round on the teachers' panels (each vote: the inventory's part is not recomputed)."""
        r = self.rounds.snapshot()
        voters = len(self.tabs(teacher=False))
        phase = r.phase if r is not None else Phase.NONE
        allowed = {
            "open": True,
            "close": phase in (Phase.VOTING, Phase.REVOTING),
            "reveal": phase in (Phase.CLOSED, Phase.DONE),
            "revote": phase is Phase.CLOSED,
            "answer": phase in (Phase.CLOSED, Phase.DONE),
            "reset": phase is not Phase.NONE,
            "csv": r is not None and bool(r.first or r.second),
        }
        for tab in tabs:
            tab.ui["round"].content = views.teacher_html(r, voters, tab.tr)
            for name, ok in allowed.items():
                if tab.ui[name].disabled == ok:
                    tab.ui[name].disabled = not ok

    def _show_inventory(self, tabs: list[Tab]) -> None:
        run = self.inventory
        students = run.students()
        phase = run.phase
        plot = self._plot()
        for tab in tabs:
            tr = tab.tr
            fields = {"pre": students["pre"], "post": students["post"], "n": len(run.items)}
            said = (
                tr._(
                    "the {phase} is open; answered: {pre} pre-test, {post} post-test ({n} items)",
                    phase=tr._(PHASE_NAMES[phase]),
                    **fields,
                )
                if phase
                else tr._("closed; answered: {pre} pre-test, {post} post-test ({n} items)", **fields)
            )
            counts = (
                f"<div data-inventory-phase='{phase or 'closed'}' data-pre='{students['pre']}' "
                f"data-post='{students['post']}' style='font-size:0.9em'>{said}</div>"
            )
            tab.ui["inv_counts"].content = counts + (self._result_line(plot[1], tr) if plot else "")
            if plot is not None:
                tab.ui["inv_plot"].data = plot[0]
            tab.ui["inv_open"].disabled = phase is not None or not run.items
            tab.ui["inv_close"].disabled = phase is None
            tab.ui["inv_reset"].disabled = not (students["pre"] or students["post"])

    def _plot(self) -> tuple[tuple[np.ndarray, ...], tuple[str, str, str]] | None:
        """The class's pre/post share right per item and overall (``lessons.inventory``'s scoring)."""
        rows = self.inventory.rows()
        if not rows:
            return None
        result = inventory.score(rows, self.inventory.items)
        ids = [item.id for item in self.inventory.items]
        per = result["items"]
        pre = [100 * _nan(per[i]["pre_difficulty"]) for i in ids]
        post = [100 * _nan(per[i]["post_difficulty"]) for i in ids]
        pre_mean, post_mean, gain = (_nan(result[k]) for k in ("pre_mean", "post_mean", "gain"))
        x = np.arange(1.0, len(ids) + 2)
        data = (x, np.array([*pre, pre_mean]), np.array([*post, post_mean]))
        shown = ["–" if np.isnan(x) else f"{x:.0f} %" for x in (pre_mean, post_mean)]
        return data, (shown[0], shown[1], "–" if np.isnan(gain) else f"{gain:.2f}")

    @staticmethod
    def _result_line(shown: tuple[str, str, str], tr: Translator) -> str:
        """The class's means and normalised gain, in the teacher's language."""
        pre, post, gain = shown
        said = tr._(
            "over the tabs that took both: pre-test {pre}, post-test {post}, class gain ⟨g⟩ {gain}",
            pre=pre,
            post=post,
            gain=gain,
        )
        return (
            f"<div data-inventory-result data-pre-mean='{pre}' data-post-mean='{post}' data-gain='{gain}' "
            f"style='font-size:0.9em'>{said}</div>"
        )

    def _download(self, event: viser.GuiEvent, round_csv: bool) -> None:
        if event.client_id is None or event.client is None or not self.leads(event.client_id):
            return
        if round_csv:
            r = self.rounds.snapshot()
            if r is None:
                return
            name, data = f"round-{r.number}-{r.posed.question_id}.csv", _csv(ROUND_HEADER, r.csv_rows())
        else:
            name, data = "inventory.csv", inventory.write_csv(self.inventory.rows()).encode()
        event.client.send_file_download(name, data, save_immediately=True)


def hall_state(state: ArmState) -> concepts.HallState:
    """The arm the hall sees, as the question bank reads it."""
    return concepts.HallState(state.q, state.qd, state.qdd, state.params, state.gravity, state.friction)


def _nan(x: Any) -> float:
    return float("nan") if x is None else float(x)
