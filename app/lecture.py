"""Lecture mode: the teacher leads one arm that the whole hall sees; a student may step out to explore.

The lecture is one ``ArmView`` on ``server.gui`` / ``server.scene``: viser sends each of its changes to
every client, one render whatever the hall's size. The teacher is the client whose websocket path carries
the secret token (``/teach/<token>``: the page served there connects to its own path,
``app.serving.http_headers``); any other client follows.
A follower's controls are disabled for that client only (``GuiUpdateMessage`` with ``disabled`` sent to
it alone, after the broadcast that created them has reached it), and the gate refuses whatever a
non-teacher sends to a lecture handle: the page's look is a courtesy, the gate is the guard.

"Explore on my own" builds a private ``ArmView`` on ``client.gui`` / ``client.scene`` from a copy of the
lecture's state, with the lesson the lecture has open; the lecture's panels are hidden for that client,
and viser's per-client scene nodes shadow the broadcast ones of the same name. "Back to the lecture"
closes that view as a disconnect would and removes its elements: the lecture shows again.

What the teacher sees of the hall is anonymous counts kept in memory: how many follow and explore, and
per exercise of the lessons opened in the lecture, the attempts, the share correct and the commonest
typical mistake (the checker's own verdicts).
"""

from __future__ import annotations

import hmac
import logging
import threading
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Generic, Protocol, TypeVar

import viser

import lessons

from .safe_text import Notice, text_html
from .serving import viser_private as vp
from .serving.broadcast import share_encodings
from .serving.http_headers import TEACH_PATH
from .serving.presence import ClientGone

if TYPE_CHECKING:
    from .panels.lecture.lessons import LessonPanel
    from .serving.ingress import Gate
    from .session import Session

log = logging.getLogger(__name__)
MIN_TOKEN = 16  # characters: secrets.token_urlsafe(24) gives 32
NOT_STARTED = "The lecture has not started (the teacher is not connected)."
PAUSED = "The lecture is paused (the teacher is not connected)."
EXPLORE_AGAIN = 5.0  # s after "Back to the lecture" before "Explore on my own" is enabled again
RELAY_TICK = 0.05  # s between the relay's looks at what each client has received
TAB_FALLBACK = 0.4  # s between the tab group sent with one tab and whole again (pages render between)


class HallView(Protocol):
    """What the lecture uses of a view (the server's ``ArmView``): the server composes the lecture and
    hands it its views, so the lecture never imports the server."""

    @property
    def lessons(self) -> LessonPanel: ...
    @property
    def tabs(self) -> viser.GuiTabGroupHandle: ...
    @property
    def readouts(self) -> viser.PanelHandle: ...
    @property
    def session(self) -> Session: ...
    def close(self) -> None: ...


class Hall(Protocol):
    """What the lecture uses of the running server (the server's ``App``): its viser server and gate."""

    @property
    def server(self) -> viser.ViserServer: ...
    @property
    def gate(self) -> Gate: ...


View = TypeVar("View", bound=HallView)


def token_refusal(token: str) -> str | None:
    """Why ``token`` cannot be a lecture token (None: it can). It goes in an address's path.

    >>> token_refusal("short"), token_refusal("a/b" * 8), token_refusal("k3Y_-" * 4)
    ('at least 16 characters (got 5)', 'only letters, digits, - and _', None)
    """
    if len(token) < MIN_TOKEN:
        return f"at least {MIN_TOKEN} characters (got {len(token)})"
    if len(token) > 200:
        return "at most 200 characters"
    if not all(c.isascii() and (c.isalnum() or c in "-_") for c in token):
        return "only letters, digits, - and _"
    return None


def teacher_path(path: str | None, token: str) -> bool:
    """Whether a websocket's request path presents ``token`` (compared in constant time)."""
    if not path:
        return False
    given = path.partition("?")[0]
    return hmac.compare_digest(given.encode(), (TEACH_PATH + token).encode())


@dataclass
class Tally:
    """Anonymous counts per exercise: attempts, correct answers, typical mistakes recognised."""

    attempts: Counter[str] = field(default_factory=Counter)
    correct: Counter[str] = field(default_factory=Counter)
    mistakes: dict[str, Counter[str]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._lock = threading.Lock()

    def record(self, result: lessons.Result) -> None:
        if not result.counts:  # a typo of the syntax is not an attempt
            return
        with self._lock:
            self.attempts[result.exercise] += 1
            if result.ok:
                self.correct[result.exercise] += 1
            if result.kind == "mistake":  # told by the hint the checker gave for it
                self.mistakes.setdefault(result.exercise, Counter())[result.message] += 1

    def row(self, exercise_id: str) -> tuple[int, float, str, int]:
        """(attempts, share correct in [0, 1] or nan, the commonest typical mistake's hint or "", how
        often it came)."""
        with self._lock:
            n, ok = self.attempts[exercise_id], self.correct[exercise_id]
            common = self.mistakes.get(exercise_id, Counter()).most_common(1)
        name, times = common[0] if common else ("", 0)
        return n, (ok / n if n else float("nan")), name, times


@dataclass
class Member:
    """One connected client of the lecture."""

    client: viser.ClientHandle
    teacher: bool
    view: HallView | None = None  # an explorer's own view
    roots: list[Any] = field(default_factory=list)  # that view's top-level GUI elements
    busy: threading.Lock = field(default_factory=threading.Lock)  # held while its view is built or closed
    recalled: bool = False  # brought back by the teacher while its view was being built
    calm_until: float = 0.0  # time.monotonic() before which it may not explore again
    ui: dict[str, Any] = field(default_factory=dict)

    @property
    def exploring(self) -> bool:
        """A student with a view of their own, or one being built (or closed)."""
        return not self.teacher and (self.view is not None or self.busy.locked())


class Relay:
    """Per-client messages that must arrive after what the broadcast has sent so far.

    viser sends a client's own messages and the broadcast ones from two producers, in no set order,
    and a page drops an update of an element it has not been sent yet. So each message waits until
    the client's broadcast cursor has passed the broadcast as it was when the message was queued
    (and one tick more, for the window to be written)."""

    def __init__(self, server: viser.ViserServer) -> None:
        self._buffer = vp.broadcast_buffer(server)
        self._cond = threading.Condition()
        self._pending: dict[int, list[tuple[int, float | None, list[Any], Any]]] = {}
        self._closed = False
        self._thread = threading.Thread(target=self._run, name="lecture-relay", daemon=True)
        self._thread.start()

    def send(self, client: viser.ClientHandle, messages: list[Any]) -> None:
        target = self._buffer.message_counter - 1
        with self._cond:
            self._pending.setdefault(client.client_id, []).append((target, None, messages, client))
            self._cond.notify()

    def drop(self, client_id: int) -> None:
        with self._cond:
            self._pending.pop(client_id, None)

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._pending.clear()
            self._cond.notify()

    def idle(self) -> bool:
        with self._cond:
            return not any(self._pending.values())

    def _run(self) -> None:
        while True:
            with self._cond:
                while not self._closed and not self._pending:
                    self._cond.wait()
                if self._closed:
                    return
                ready = []
                now = time.monotonic()
                for cid, items in list(self._pending.items()):
                    cursor = self._buffer.generator_cursors.get(cid, -1)
                    keep = []
                    for target, seen, messages, client in items:
                        if cursor < target:
                            keep.append((target, None, messages, client))
                        elif seen is None:
                            keep.append((target, now, messages, client))  # written by the next tick
                        else:
                            ready.append((client, messages))
                    if keep:
                        self._pending[cid] = keep
                    else:
                        del self._pending[cid]
            for client, messages in ready:
                for message in messages:
                    vp.queue_to(client, message)
            time.sleep(RELAY_TICK)


def _input_uuids(gui: viser.GuiApi) -> list[str]:
    """The uuids of a GUI's elements that a person could change (those with a ``disabled`` prop)."""
    return [
        uuid
        for uuid, handle in vp.input_handles(gui).items()
        if hasattr(vp.handle_state(handle).props, "disabled") and not vp.handle_state(handle).removed
    ]


def _disable(uuids: list[str]) -> list[Any]:
    return [vp.GuiUpdateMessage(uuid, {"disabled": True}) for uuid in uuids]


class Lecture(Generic[View]):
    """The lecture of one server: its view, its teacher(s), followers and explorers, and their counts."""

    def __init__(
        self,
        app: Hall,
        view: View,
        token: str,
        build: Callable[[viser.ClientHandle, View], View],
    ) -> None:
        self.app, self.view, self.token = app, view, token
        self._build = build  # makes an explorer's own view, its state a copy of the lecture's
        self._lock = threading.RLock()
        self._members: dict[int, Member] = {}
        self._gone: set[int] = set()  # left before their connect callback ran
        self._taught = False  # a teacher has connected once
        self.tally = Tally()
        self._tab_lock = threading.Lock()
        self.opened: list[int] = [view.lessons._current]  # lessons opened in the lecture, in order
        self.relay = Relay(app.server)
        server = app.server
        self.status = Notice(server.gui, NOT_STARTED, style="font-weight:600;color:#c92a2a", order=-1e9)
        view.lessons.gui_pick.on_update(lambda _: self._lesson_opened())
        self._hook_broadcast()
        # One encoding of each change for the whole hall; the teacher's page is sent it first.
        cache = share_encodings(server, leads=self.presents_token)
        app.gate.may_change_server_gui = self.leads
        self._fan_out = cache.fan_out
        if self._fan_out is not None:  # the hall waits while the teacher's change is computed and sent
            app.gate.on_input = self._fan_out.lead_input
        server.on_client_connect(self._connect)
        server.on_client_disconnect(self._disconnect)

    # -- who is who -------------------------------------------------------------------------------------

    def leads(self, client_id: int) -> bool:
        """Whether ``client_id`` is a teacher (may change the lecture's controls)."""
        with self._lock:
            member = self._members.get(client_id)
            if member is not None:
                return member.teacher
        return self.presents_token(client_id)

    def presents_token(self, client_id: int) -> bool:
        """Whether this client's websocket address carries the token (no lock: the event loop asks)."""
        return teacher_path(self.app.gate.paths.get(client_id), self.token)

    def counts(self) -> tuple[int, int, int]:
        """(teachers, followers, explorers) connected."""
        with self._lock:
            members = list(self._members.values())
        teachers = sum(m.teacher for m in members)
        explorers = sum(m.exploring for m in members)
        return teachers, len(members) - teachers - explorers, explorers

    def explorers(self) -> list[int]:
        with self._lock:
            return [cid for cid, m in self._members.items() if m.view is not None]

    # -- connect and disconnect -------------------------------------------------------------------------

    def _connect(self, client: viser.ClientHandle) -> None:
        cid = client.client_id
        teacher = self.presents_token(cid)
        member = Member(client, teacher)
        with self._lock:
            if cid in self._gone:
                self._gone.discard(cid)
                return
            self._members[cid] = member
            if teacher:
                self._taught = True
        try:
            if teacher:
                self._teacher_panel(member)
            else:
                self._follower_banner(member)
                self.relay.send(client, _disable(_input_uuids(self.app.server.gui)))
        except Exception:  # the tab may have closed meanwhile
            log.exception("lecture: setting up client %d failed", cid)
        self._changed()

    def _disconnect(self, client: viser.ClientHandle) -> None:
        cid = client.client_id
        with self._lock:
            member = self._members.pop(cid, None)
            if member is None:
                self._gone.add(cid)
                return
            view, member.view = member.view, None
        self.relay.drop(cid)
        if view is not None:
            view.close()
        self._changed()

    # -- what each kind of client has of its own --------------------------------------------------------

    def _follower_banner(self, member: Member) -> None:
        gui = member.client.gui
        ui = member.ui
        ui["banner"] = gui.add_html(_banner_html(True), order=-1e8)
        ui["explore"] = gui.add_button("Explore on my own", icon=viser.Icon.COMPASS, order=-1e8 + 1)
        ui["back"] = gui.add_button(
            "Back to the lecture", icon=viser.Icon.ARROW_BACK_UP, order=-1e8 + 2, visible=False
        )
        cid = member.client.client_id

        def explore(_: viser.GuiEvent) -> None:
            self.explore(cid)

        def back(_: viser.GuiEvent) -> None:
            self.back(cid)

        ui["explore"].on_click(explore)
        ui["back"].on_click(back)

    def _teacher_panel(self, member: Member) -> None:
        gui = member.client.gui
        ui = member.ui
        with gui.add_folder("Lecture: the hall", order=-1e8):
            ui["counts"] = gui.add_html("")
            ui["bring"] = gui.add_button("Bring everyone back", icon=viser.Icon.USERS_GROUP)
            ui["exercises"] = gui.add_html("")
            labels = vp.tab_labels(self.view.tabs)
            ui["tab"] = gui.add_dropdown("Show the hall this tab", labels, initial_value=labels[0])

        def bring(_: viser.GuiEvent) -> None:
            self.bring_everyone_back()

        ui["bring"].on_click(bring)
        ui["tab"].on_update(lambda _: self.show_tab(ui["tab"].value))

    def _changed(self) -> None:
        """Membership, exercise counts or opened lessons changed: update the line and teachers' panels."""
        teachers, followers, explorers = self.counts()
        with self._lock:
            taught = self._taught
            panels = [m.ui for m in self._members.values() if m.teacher and "counts" in m.ui]
        self.status.text = "" if teachers else (PAUSED if taught else NOT_STARTED)
        if not panels:
            return
        counts = (
            f'<div data-lecture-counts style="font-size:0.9em"><b>{followers}</b> following, '
            f"<b>{explorers}</b> exploring on their own</div>"
        )
        table = self.exercises_html()
        for ui in panels:
            ui["counts"].content = counts
            ui["exercises"].content = table

    def exercises_html(self) -> str:
        """The counts per exercise of the lessons opened in the lecture, as an HTML table."""
        course = lessons.catalog()
        with self._lock:
            opened = list(self.opened)
        rows = []
        for index in opened:
            for ex in course[index].exercises:
                n, share, mistake, times = self.tally.row(ex.id)
                right = f"{100 * share:.0f} %" if n else "–"
                common = f"{text_html(mistake, 160)} ({times}×)" if mistake else "–"
                rows.append(
                    f'<tr data-exercise="{text_html(ex.id)}"><td>{text_html(ex.quantity)}</td>'
                    f"<td>{n}</td><td>{right}</td><td>{common}</td></tr>"
                )
        if not rows:
            return ""
        return (
            '<table style="font-size:0.8em;width:100%"><tr><th>exercise</th><th>attempts</th>'
            "<th>correct</th><th>commonest mistake</th></tr>" + "".join(rows) + "</table>"
        )

    def _lesson_opened(self) -> None:
        index = self.view.lessons.gui_pick.options.index(self.view.lessons.gui_pick.value)
        with self._lock:
            if index not in self.opened:
                self.opened.append(index)
        self._changed()

    def record(self, result: lessons.Result) -> None:
        """A student's answer was checked (in their own view): count it."""
        self.tally.record(result)
        self._changed()

    # -- explore and back -------------------------------------------------------------------------------

    def explore(self, client_id: int) -> bool:
        """Give this follower an arm of their own, from the lecture's current state. False if not.

        One change of a client's view at a time, and a click that finds it under way returns at once
        (it used to wait, holding a thread of the callback pool: a student clicking as fast as the page
        lets them took every thread). The page shows neither button meanwhile."""
        with self._lock:
            member = self._members.get(client_id)
        if member is None or member.teacher or not member.busy.acquire(blocking=False):
            return False
        try:
            if member.view is not None or time.monotonic() < member.calm_until:
                return False
            self._hold_buttons(member)
            return self._explore(client_id, member)
        finally:
            member.busy.release()
            if member.recalled:  # "Bring everyone back" came while this view was built
                self.back(client_id)
            self._changed()

    def _explore(self, client_id: int, member: Member) -> bool:
        client = member.client
        gui = client.gui
        before = set(vp.top_level(gui))
        view = None
        try:
            view = self._build(client, self.view)
            after = list(vp.top_level(gui).items())
            roots = [handle for uuid, handle in after if uuid not in before]
            pick = self.view.lessons.gui_pick.value
            if view.lessons.gui_pick.value != pick:
                view.lessons.gui_pick.value = pick  # the lesson the lecture has open
        except ClientGone:  # the tab left: what was built is closed
            roots = []
        except Exception:
            log.exception("lecture: building an explorer's view failed")
            roots = []
        with self._lock:
            here = self._members.get(client_id) is member
            if here and view is not None:
                member.view, member.roots = view, roots
        if view is not None and not here:  # the tab closed while its view was being built
            view.close()
            return False
        if view is None:
            self._show_lecture(member, True)  # its buttons back
            return False
        self._show_lecture(member, False)
        return True

    def back(self, client_id: int, recall: bool = False) -> bool:
        """Close this explorer's own view and show the lecture again. False if it was not exploring, or
        its view is being built or closed (a click returns at once). ``recall``: the teacher's "Bring
        everyone back"; a view being built is closed as soon as it is."""
        with self._lock:
            member = self._members.get(client_id)
        if member is None:
            return False
        if recall:
            member.recalled = True  # before trying: the build ending now sees it, or this call gets in
        if not member.busy.acquire(blocking=False):
            return False
        member.recalled = False
        with self._lock:
            view, roots = member.view, member.roots
            member.view, member.roots = None, []
        if view is None:
            member.busy.release()
            return False
        try:
            self._hold_buttons(member)
            view.close()
            view.session.join()  # no render may touch the elements removed below
            for handle in roots:
                try:
                    handle.remove()
                except Exception:  # already removed (the tab left)
                    log.debug("lecture: element already removed", exc_info=True)
            try:
                member.client.scene.reset()  # the lecture's nodes of the same names show again
            except Exception:
                log.debug("lecture: scene reset failed", exc_info=True)
            self._calm(member)  # disabled before it shows: the page never offers a click the gate refuses
            self._show_lecture(member, True)
        finally:
            member.busy.release()
            self._changed()
        return True

    def _calm(self, member: Member) -> None:
        """ "Explore on my own" stays disabled a few seconds after coming back: the whole hall waits while
        the server builds a view, and a script could ask for one after the other for ever (the gate
        refuses a disabled button's click)."""
        member.calm_until = time.monotonic() + EXPLORE_AGAIN
        button = member.ui.get("explore")
        if button is None:
            return
        button.disabled = True

        def enable() -> None:
            with self._lock:
                here = self._members.get(member.client.client_id) is member
            if here and not vp.handle_state(button).removed:
                button.disabled = False

        timer = threading.Timer(EXPLORE_AGAIN, enable)
        timer.daemon = True
        timer.start()

    @staticmethod
    def _hold_buttons(member: Member) -> None:
        """While a view is built or closed, its page shows neither button (the gate refuses both)."""
        ui = member.ui
        if "explore" in ui:
            ui["explore"].visible = False
            ui["back"].visible = False

    def show_tab(self, label: str) -> None:
        """Open tab ``label`` of the lecture's tab group on every page.

        viser keeps which tab is open in each page and offers no way to set it; a page whose tab group
        loses the open tab falls back to the first one left. So the group is sent with only the wanted
        tab, and then whole again: the wanted tab stays open. The handle's own props never change."""
        tabs = self.view.tabs
        labels = vp.tab_labels(tabs)
        if label not in labels:
            return
        ws = vp.websocket_server(self.app.server)
        with self._tab_lock:  # one choice at a time
            ws.queue_message(vp.tab_group_update(tabs, only=labels.index(label)))
            time.sleep(TAB_FALLBACK)
            ws.queue_message(vp.tab_group_update(tabs))

    def bring_everyone_back(self) -> int:
        """Every explorer back to following (one whose view is still being built too); how many came back."""
        with self._lock:
            out = [c for c, m in self._members.items() if m.exploring]
        return sum(self.back(cid, recall=True) for cid in out)

    def _show_lecture(self, member: Member, shown: bool) -> None:
        """Show or hide the lecture's own panels for this client only, and its banner's buttons."""
        for handle in self.lecture_roots():
            vp.queue_to(member.client, vp.GuiUpdateMessage(vp.handle_state(handle).uuid, {"visible": shown}))
        ui = member.ui
        if "banner" in ui:
            ui["banner"].content = _banner_html(shown)
            ui["explore"].visible = shown
            ui["back"].visible = not shown

    def lecture_roots(self) -> list[Any]:
        """The lecture view's top-level elements that take room on the page (its panel, its tabs)."""
        return [self.view.readouts, self.view.tabs]

    # -- the broadcast's controls stay disabled for followers -------------------------------------------

    def _hook_broadcast(self) -> None:
        ws = vp.websocket_server(self.app.server)
        queue = ws.queue_message

        def queue_and_disable(message: Any) -> None:
            queue(message)
            uuid = self._enabled_input(message)
            if uuid is not None:
                with self._lock:
                    others = [m.client for m in self._members.values() if not m.teacher]
                for client in others:
                    self.relay.send(client, _disable([uuid]))

        ws.queue_message = queue_and_disable  # type: ignore[method-assign]

    @staticmethod
    def _enabled_input(message: Any) -> str | None:
        """The uuid of a lecture input this broadcast message creates or enables, if it does."""
        if isinstance(message, vp.GuiUpdateMessage):
            return message.uuid if message.updates.get("disabled") is False else None
        uuid = getattr(message, "uuid", None)
        props = getattr(message, "props", None)
        return uuid if isinstance(uuid, str) and hasattr(props, "disabled") else None

    def close(self) -> None:
        with self._lock:
            views = [m.view for m in self._members.values() if m.view is not None]
            for m in self._members.values():
                m.view = None
        for view in views:
            view.close()
        self.relay.close()
        if self._fan_out is not None:
            self._fan_out.close()


def _banner_html(following: bool) -> str:
    if following:
        return (
            '<div data-lecture="following" style="background:#e7f5ff;border-left:4px solid #1c7ed6;'
            'padding:6px 8px;font-weight:600">Following the lecture</div>'
        )
    return (
        '<div data-lecture="exploring" style="background:#fff9db;border-left:4px solid #f08c00;'
        'padding:6px 8px;font-weight:600">Exploring on my own (the lecture goes on)</div>'
    )
