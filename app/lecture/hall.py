"""The lecture of one server: it composes the hall's membership, the relay, the counts, the teacher's
panel and the followers' banner, and moves a student between following and exploring."""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from typing import Any, Generic

import viser

import lessons
from lessons.i18n import ENGLISH, N_, Translator

from ..i18n import translator
from ..safe_text import Notice
from ..serving import viser_private as vp
from ..serving.broadcast import share_encodings
from ..serving.presence import ClientGone
from .answers import Answers
from .banner import Banner
from .members import Member, Members
from .protocols import Hall, View
from .relay import Relay, disable, input_uuids, keep_disabled
from .tally import Tally, exercises_html
from .teacher import TeacherPanel, counts_html
from .tokens import teacher_path

log = logging.getLogger(__name__)
NOT_STARTED = N_("The lecture has not started (the teacher is not connected).")
PAUSED = N_("The lecture is paused (the teacher is not connected).")
EXPLORE_AGAIN = 5.0  # s after "Back to the lecture" before "Explore on my own" is enabled again
TAB_FALLBACK = 0.4  # s between the tab group sent with one tab and whole again (pages render between)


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
        self.members = Members()
        self.tally = Tally()
        self._tab_lock = threading.Lock()
        self.opened: list[int] = [view.lessons._current]  # lessons opened in the lecture, in order
        self.relay = Relay(app.server)
        server = app.server
        self.tr = translator(app.language)  # the hall's shared view's: its line is one for every page
        self.status = Notice(
            server.gui, self.tr._(NOT_STARTED), style="font-weight:600;color:#c92a2a", order=-1e9
        )
        view.lessons.gui_pick.on_update(lambda _: self._lesson_opened())
        keep_disabled(server, self.relay, lambda: [m.client for m in self.members.all() if not m.teacher])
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
        member = self.members.get(client_id)
        if member is not None:
            return member.teacher
        return self.presents_token(client_id)

    def presents_token(self, client_id: int) -> bool:
        """Whether this client's websocket address carries the token (no lock: the event loop asks)."""
        return teacher_path(self.app.gate.paths.get(client_id), self.token)

    def counts(self) -> tuple[int, int, int]:
        """(teachers, followers, explorers) connected."""
        return self.members.counts()

    def explorers(self) -> list[int]:
        return [m.client.client_id for m in self.members.all() if m.view is not None]

    # -- connect and disconnect -------------------------------------------------------------------------

    def _connect(self, client: viser.ClientHandle) -> None:
        cid = client.client_id
        member = Member(client, self.presents_token(cid))
        if not self.members.join(member):
            return
        tr = translator(self.app.language_of(cid))  # this page's own elements are in its own language
        try:
            if member.teacher:
                member.panel = TeacherPanel(
                    client.gui, self.tab_labels(), self.bring_everyone_back, self.show_tab, tr=tr
                )
            else:
                member.banner = Banner(client.gui, lambda: self.explore(cid), lambda: self.back(cid), tr=tr)
                member.answers = Answers(client.gui, client.local_storage, self.record, order=-1e8 + 4, tr=tr)
                member.answers.show(self._open_lesson())
                member.answers.restore()
                self.relay.send(client, disable(input_uuids(self.app.server.gui)))
        except Exception:  # the tab may have closed meanwhile
            log.exception("lecture: setting up client %d failed", cid)
        self._changed()

    def _disconnect(self, client: viser.ClientHandle) -> None:
        cid = client.client_id
        member = self.members.leave(cid)
        if member is None:
            return
        with self.members.lock:
            view, member.view = member.view, None
        self.relay.drop(cid)
        if view is not None:
            view.close()
        self._changed()

    # -- what the teacher sees --------------------------------------------------------------------------

    def _changed(self) -> None:
        """Membership, exercise counts or opened lessons changed: update the line and teachers' panels."""
        teachers, followers, explorers = self.counts()
        members = self.members.all()
        self.status.text = "" if teachers else self.tr._(PAUSED if self.members.taught else NOT_STARTED)
        panels = [m.panel for m in members if m.panel is not None]
        if not panels:
            return
        for panel in panels:  # each teacher's in their page's language
            panel.show(counts_html(followers, explorers, panel.tr), self.exercises_html(panel.tr))

    def exercises_html(self, tr: Translator = ENGLISH) -> str:
        """The counts per exercise of the lessons opened in the lecture, as an HTML table."""
        with self.members.lock:
            opened = list(self.opened)
        return exercises_html(self.tally, opened, tr)

    def _open_lesson(self) -> int:
        pick = self.view.lessons.gui_pick
        return pick.options.index(pick.value)

    def _lesson_opened(self) -> None:
        """The teacher opened a lesson: it is counted, and each follower gets its exercises to answer."""
        index = self._open_lesson()
        with self.members.lock:
            if index not in self.opened:
                self.opened.append(index)
        for member in self.members.all():
            if member.answers is not None and member.answers.index != index:
                try:
                    member.answers.show(index)
                except Exception:  # the tab may have left meanwhile
                    log.debug("lecture: a follower's answers were not refilled", exc_info=True)
        self._changed()

    def record(self, result: lessons.Result) -> None:
        """A student's answer was checked (their own answer box, following or exploring): count it."""
        self.tally.record(result)
        self._changed()

    # -- explore and back -------------------------------------------------------------------------------

    def explore(self, client_id: int) -> bool:
        """Give this follower an arm of their own, from the lecture's current state. False if not.

        One change of a client's view at a time, and a click that finds it under way returns at once
        (it used to wait, holding a thread of the callback pool: a student clicking as fast as the page
        lets them took every thread). The page shows neither button meanwhile."""
        member = self.members.get(client_id)
        if member is None or member.teacher or not member.busy.acquire(blocking=False):
            return False
        try:
            if member.view is not None or time.monotonic() < member.calm_until:
                return False
            if member.banner is not None:
                member.banner.hold()
            return self._explore(member)
        finally:
            member.busy.release()
            if member.recalled:  # "Bring everyone back" came while this view was built
                self.back(client_id)
            self._changed()

    def _explore(self, member: Member) -> bool:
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
        with self.members.lock:
            here = self.members.by_id.get(client.client_id) is member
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
        member = self.members.get(client_id)
        if member is None:
            return False
        if recall:
            member.recalled = True  # before trying: the build ending now sees it, or this call gets in
        if not member.busy.acquire(blocking=False):
            return False
        member.recalled = False
        with self.members.lock:
            view, roots = member.view, member.roots
            member.view, member.roots = None, []
        if view is None:
            member.busy.release()
            return False
        try:
            if member.banner is not None:
                member.banner.hold()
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
            # "Explore on my own" disabled before it shows: the page never offers a click the gate refuses.
            member.calm_until = time.monotonic() + EXPLORE_AGAIN
            if member.banner is not None:
                member.banner.calm(EXPLORE_AGAIN, lambda: self.members.here(member))
            self._show_lecture(member, True)
        finally:
            member.busy.release()
            self._changed()
        return True

    def bring_everyone_back(self) -> int:
        """Every explorer back to following (one whose view is still being built too); how many came back."""
        out = [m.client.client_id for m in self.members.all() if m.exploring]
        return sum(self.back(cid, recall=True) for cid in out)

    def _show_lecture(self, member: Member, shown: bool) -> None:
        """Show or hide the lecture's own panels for this client only, and its banner's buttons."""
        for handle in self.lecture_roots():
            vp.queue_to(member.client, vp.GuiUpdateMessage(vp.handle_state(handle).uuid, {"visible": shown}))
        if member.banner is not None:
            member.banner.show(shown)
        if member.answers is not None:  # an explorer answers in their own lesson panel
            member.answers.visible = shown
            if shown:
                member.answers.restore()  # what they answered while exploring

    def lecture_roots(self) -> list[Any]:
        """The lecture view's top-level elements that take room on the page (its panel, its tabs)."""
        return [self.view.readouts, self.view.tabs]

    # -- the tab the hall sees --------------------------------------------------------------------------

    def tab_labels(self) -> tuple[str, ...]:
        """Every tab the hall can be shown: the right panel's (Arm, Motion, Parameters), then the left's."""
        return vp.tab_labels(self.view.tabs) + vp.tab_labels(self.view.readouts)

    def show_tab(self, label: str) -> bool:
        """Open tab ``label`` on every page: one of the right panel's tab group, or of the left panel
        (the followers' left panel goes where the teacher sends it). False if there is no such tab.

        viser keeps which tab is open in each page and offers no way to set it; a page whose tab group
        loses the open tab falls back to the first one left. So the group is sent with only the wanted
        tab, and then whole again: the wanted tab stays open. The handle's own props never change."""
        for tabs in (self.view.tabs, self.view.readouts):
            labels = vp.tab_labels(tabs)
            if label in labels:
                break
        else:
            return False
        ws = vp.websocket_server(self.app.server)
        with self._tab_lock:  # one choice at a time
            ws.queue_message(vp.tab_group_update(tabs, only=labels.index(label)))
            time.sleep(TAB_FALLBACK)
            ws.queue_message(vp.tab_group_update(tabs))
        return True

    def close(self) -> None:
        with self.members.lock:
            views = [m.view for m in self.members.by_id.values() if m.view is not None]
            for m in self.members.by_id.values():
                m.view = None
        for view in views:
            view.close()
        self.relay.close()
        if self._fan_out is not None:
            self._fan_out.close()
