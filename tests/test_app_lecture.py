"""Lecture mode over real websockets: the teacher (the token's address) leads, followers cannot change the
lecture and never receive the token, explorers get an arm of their own and give it back without leaving
anything behind, and the teacher sees anonymous counts from the checker's real verdicts."""

from __future__ import annotations

import asyncio
import gc
import math
import threading
from dataclasses import replace

import pytest

import lessons
from app.lecture import NOT_STARTED, PAUSED, Tally, teacher_path, token_refusal
from app.lecture import hall as hall_mod
from app.lecture.tally import exercise_label
from app.panels.presentation import LABEL as PRESENTATION
from app.safe_text import text_html
from app.server import ArmView, start
from app.serving.broadcast import share_encodings
from app.session import Session
from app.theme import PRESENTATION_CSS
from tests.benchmarks.load import THETA1, TORQUE_TABLE, ready_client
from tests.support import viser_client
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.hall import base, lecture
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
TOKEN = "lecture-test-token-Zq81xA"
OURS = ("session-render", "motion-player", "lessons-restore", "control-player")


@pytest.fixture(scope="module")
def served():
    yield from lecture(TOKEN)


async def teacher(app) -> ViserClient:
    return await ready_client(f"{base(app)}/teach/{TOKEN}")


async def quiet(app) -> None:
    """Every client's connect and disconnect callbacks have run (nobody connected)."""
    await eventually(lambda: app.lecture.counts() == (0, 0, 0) and not app.lecture.members.gone)


def status_text(client: ViserClient, app) -> str:
    """What the lecture's line (one element for every client) shows on this client's page."""
    return client.elements[app.lecture.status.handle._impl.uuid].text


def test_tokens_and_paths():
    assert token_refusal("x" * 15) is not None and token_refusal("x" * 16) is None
    assert token_refusal("a b" * 8) is not None and token_refusal("ü" * 20) is not None
    assert teacher_path(f"/teach/{TOKEN}", TOKEN) and teacher_path(f"/teach/{TOKEN}?x=1", TOKEN)
    assert not teacher_path(f"/teach/{TOKEN}x", TOKEN) and not teacher_path("/", TOKEN)
    assert not teacher_path(f"/teach/{TOKEN[:-1]}", TOKEN) and not teacher_path(None, TOKEN)
    with pytest.raises(ValueError, match="16 characters"):
        start(port=free_port(), lecture=True, token="short")


def test_only_the_teacher_changes_the_lecture_and_a_wrong_token_follows(served):
    async def scenario() -> None:
        await quiet(served)
        follower = await ready_client(base(served))
        guesser = await ready_client(f"{base(served)}/teach/{TOKEN[:-1]}X")  # a wrong token: a follower
        lead = await teacher(served)
        await eventually(lambda: served.lecture.counts() == (1, 2, 0))
        slider = lead.find("GuiSliderMessage", THETA1)
        # Followers' controls are disabled on their page, the teacher's are not.
        await follower.wait_for(lambda: follower.elements[slider].props.get("disabled") is True, 10)
        assert lead.elements[slider].props.get("disabled") is False
        # The teacher's panel is on the teacher's page only.
        assert "Bring everyone back" in [e.props.get("label") for e in lead.elements.values()]
        assert "Bring everyone back" not in [e.props.get("label") for e in guesser.elements.values()]
        assert "Explore on my own" in [e.props.get("label") for e in guesser.elements.values()]
        refused = sum(1 for _, _, why in served.gate.recent if why == "only the teacher changes the lecture")
        for intruder in (follower, guesser):
            await intruder.send(slider, 90.0)  # a crafted message: the page would not send it
        await eventually(
            lambda: (
                sum(1 for _, _, w in served.gate.recent if w == "only the teacher changes the lecture")
                == refused + 2
            )
        )
        assert served.lecture.view.session.state.q[0] == 0.0
        # The teacher's move reaches the follower's torque table.
        table = lead.find("GuiHtmlMessage", contains=TORQUE_TABLE)
        waiting = asyncio.ensure_future(
            follower.wait_message(lambda m: m.get("uuid") == table and "updates" in m, 10)
        )
        await asyncio.sleep(0)  # pause: one turn of the loop, so that the waiter listens first
        let_in: list[int] = []  # the inputs the gate lets in, told to the fan-out (which holds the hall)
        told = served.gate.on_input
        served.gate.on_input = lambda cid: (let_in.append(cid), told(cid))
        try:
            await lead.send(slider, 30.0)
            await waiting
        finally:
            served.gate.on_input = told
        assert let_in and all(served.lecture.presents_token(cid) for cid in let_in)
        assert math.isclose(served.lecture.view.session.state.q[0], math.radians(30.0))
        # The two followers are sent the fan-out's windows (one generator, one encoding for both), the
        # teacher its own.
        assert len(share_encodings(served.server).fan_out.members) == 2
        await asyncio.gather(follower.close(), guesser.close(), lead.close())
        await quiet(served)

    run_async(scenario())


def test_the_token_is_nowhere_in_what_a_follower_receives(served, monkeypatch):
    raw: list[bytes] = []
    decode = viser_client.decode_window

    def recording(data: bytes, zstd):
        inner_size = int.from_bytes(data[0:8], "little")
        compressed = int.from_bytes(data[8:16], "little")
        raw.append(zstd.decompress(data[16 : 16 + compressed], max_output_size=inner_size))
        raw.append(data[16 + compressed :])  # the binary buffers after the body
        return decode(data, zstd)

    async def scenario() -> None:
        await quiet(served)
        lead = await teacher(served)
        monkeypatch.setattr(viser_client, "decode_window", recording)
        follower = await ready_client(base(served))
        await eventually(lambda: served.lecture.counts() == (1, 1, 0))
        slider = lead.find("GuiSliderMessage", THETA1)
        await lead.send(slider, 45.0)  # the lecture moves; the follower explores and comes back
        await follower.send(follower.find("GuiButtonMessage", "Explore on my own"), True)
        await eventually(lambda: served.lecture.explorers() != [])
        await follower.wait_for(lambda: _shown(follower, "Back to the lecture"), 10)
        await follower.send(follower.find("GuiButtonMessage", "Back to the lecture"), True)
        await eventually(lambda: served.lecture.counts() == (1, 1, 0))
        await asyncio.sleep(0.5)  # pause: the explorer's closed view would send late messages meanwhile
        await asyncio.gather(follower.close(), lead.close())
        await quiet(served)

    run_async(scenario())
    assert len(raw) > 10
    for data in raw:
        assert TOKEN.encode() not in data and TOKEN.encode("utf-16-le") not in data


def our_threads() -> list[str]:
    return sorted(t.name for t in threading.enumerate() if t.name in OURS)


def alive(kind: type) -> int:
    gc.collect()
    return sum(isinstance(o, kind) for o in gc.get_objects())


def handles(member) -> tuple[int, ...]:
    """How many GUI elements, containers, panels and scene nodes the server holds for one client."""
    gui, scene = member.client.gui, member.client.scene
    return (
        len(gui._gui_input_handle_from_uuid),
        len(gui._container_handle_from_uuid),
        len(gui._panel_handle_from_uuid),
        len(scene._handle_from_node_name),
    )


def test_explore_and_back_leave_nothing_behind(served, monkeypatch):
    monkeypatch.setattr(hall_mod, "EXPLORE_AGAIN", 0.3)  # the cool-down after Back, short here

    async def scenario() -> None:
        await quiet(served)
        lead = await teacher(served)
        slider = lead.find("GuiSliderMessage", THETA1)
        await lead.send(slider, 60.0)
        await eventually(lambda: served.lecture.view.session.state.q[0] > 1.0)
        student = await ready_client(base(served))
        await eventually(lambda: any(not m.teacher for m in served.lecture.members.all()), 10)
        await asyncio.sleep(0.5)  # pause: the student's joining settles (its threads, its elements)
        (member,) = [m for m in served.lecture.members.all() if not m.teacher]
        baseline = (our_threads(), alive(ArmView), alive(Session), len(student.elements), handles(member))
        explore = student.find("GuiButtonMessage", "Explore on my own")
        back = student.find("GuiButtonMessage", "Back to the lecture")
        for cycle in range(4):
            await student.send(explore, True)
            await eventually(lambda: served.lecture.explorers() != [])
            (cid,) = served.lecture.explorers()
            own = served.lecture.members.by_id[cid].view
            assert own is not None and own.session.state.q == served.lecture.view.session.state.q
            if cycle == 0:  # the explorer's own slider moves its own arm, not the lecture's
                await eventually(lambda: len(student.elements) > baseline[3] + 50)
                mine = [
                    u
                    for u, e in student.elements.items()
                    if e.kind == "GuiSliderMessage" and e.props.get("label") == THETA1 and u != slider
                ]
                assert len(mine) == 1
                await student.send(mine[0], 10.0)
                await eventually(lambda own=own: math.isclose(own.session.state.q[0], math.radians(10.0)))
                assert math.isclose(served.lecture.view.session.state.q[0], math.radians(60.0))
            del own  # this test's own reference to it
            await student.wait_for(lambda: _shown(student, "Back to the lecture"), 10)  # as a person waits
            await student.send(back, True)
            await eventually(lambda: served.lecture.explorers() == [] and served.lecture.counts()[2] == 0)
            await student.wait_for(lambda: _enabled(student, "Explore on my own"), 10)
        await eventually(lambda: handles(member) == baseline[4])  # every element and node of its view removed
        await eventually(lambda: our_threads() == baseline[0])
        await eventually(lambda: alive(ArmView) == baseline[1] and alive(Session) == baseline[2])
        await asyncio.gather(student.close(), lead.close())
        await quiet(served)

    run_async(scenario())


def test_bring_everyone_back_and_the_counts_the_teacher_sees(served):
    async def scenario() -> None:
        await quiet(served)
        lead = await teacher(served)
        students = [await ready_client(base(served)) for _ in range(3)]
        counts = lead.find("GuiHtmlMessage", contains="data-lecture-counts")
        await lead.wait_for(lambda: "<b>3</b> following" in lead.elements[counts].text, 10)
        for s in students[:2]:
            await s.send(s.find("GuiButtonMessage", "Explore on my own"), True)
        await lead.wait_for(lambda: "<b>2</b> exploring" in lead.elements[counts].text, 20)
        assert "<b>1</b> following" in lead.elements[counts].text
        await lead.send(lead.find("GuiButtonMessage", "Bring everyone back"), True)
        await lead.wait_for(lambda: "<b>3</b> following" in lead.elements[counts].text, 20)
        assert served.lecture.explorers() == []
        for s in students:  # each one shows the lecture's banner again
            await s.wait_for(lambda s=s: _shown(s, "Explore on my own"), 10)
        await asyncio.gather(*(s.close() for s in students), lead.close())
        await quiet(served)

    run_async(scenario())


def _enabled(client: ViserClient, label: str) -> bool:
    props = client.elements[client.find("GuiButtonMessage", label)].props
    return props.get("visible") is True and props.get("disabled") is False


def _shown(client: ViserClient, label: str) -> bool:
    return client.elements[client.find("GuiButtonMessage", label)].props.get("visible") is True


def test_counts_per_exercise_come_from_the_checkers_verdicts(served):
    exercise = lessons.catalog()[0].exercises[0]  # the lesson the lecture opens first
    wrong = exercise.wrong[0].text
    right = lessons.solution(exercise.id).text
    verdicts = [lessons.check(exercise.id, text) for text in (wrong, wrong, right)]
    assert [v.kind for v in verdicts] == ["mistake", "mistake", "correct"]

    async def scenario() -> None:
        await quiet(served)
        before = served.lecture.tally.row(exercise.id)[0]
        lead = await teacher(served)
        student = await ready_client(base(served))
        lecture_elements = set(student.elements)
        await student.send(student.find("GuiButtonMessage", "Explore on my own"), True)
        label = f"{exercise.quantity} ="  # its own box, beside the (hidden) lecture's
        await student.wait_for(lambda: _own(student, lecture_elements, "GuiTextMessage", label), 30)
        await student.wait_for(
            lambda: _own(student, lecture_elements, "GuiButtonGroupMessage", exercise.quantity), 30
        )
        box = _own(student, lecture_elements, "GuiTextMessage", label)
        check = _own(student, lecture_elements, "GuiButtonGroupMessage", exercise.quantity)
        assert box is not None and check is not None
        for text in (wrong, wrong, right):
            await student.send(box, text)
            await student.send(check, "Check")
            await asyncio.sleep(0.3)  # pause: the checks come one after the other, as a student's would
        await eventually(lambda: served.lecture.tally.row(exercise.id)[0] == before + 3)
        table = lead.find("GuiHtmlMessage", contains="commonest mistake")
        row = f'data-exercise="{exercise.id}"'
        await lead.wait_for(lambda: f"<td>{before + 3}</td>" in _row(lead, table, row), 10)
        shown = _row(lead, table, row)
        assert text_html(verdicts[0].message, 160) in shown
        if before == 0:
            assert "<td>33 %</td>" in shown and "(2×)" in shown
        await asyncio.gather(student.close(), lead.close())
        await quiet(served)

    run_async(scenario())


def _own(client: ViserClient, known: set[str], kind: str, label: str) -> str | None:
    """The uuid of a client's own element (not one of ``known``) of this kind and label."""
    for uuid, e in client.elements.items():
        if uuid not in known and e.kind == kind and e.props.get("label") == label:
            return uuid
    return None


def _row(client: ViserClient, table: str, row: str) -> str:
    text = client.elements[table].text
    start = text.find(row)
    return text[start : text.find("</tr>", start)] if start >= 0 else ""


def test_without_a_teacher_followers_see_the_lecture_has_not_started_or_is_paused():
    app = start(port=free_port(), lecture=True)
    try:
        assert len(app.lecture.token) >= 32

        async def scenario() -> None:
            follower = await ready_client(base(app))
            assert NOT_STARTED in status_text(follower, app)
            lead = await ready_client(f"{base(app)}/teach/{app.lecture.token}")
            await follower.wait_for(lambda: status_text(follower, app) == "", 10)
            assert "Bring everyone back" in [e.props.get("label") for e in lead.elements.values()]
            await lead.close()
            await follower.wait_for(lambda: PAUSED in status_text(follower, app), 10)
            await follower.close()

        run_async(scenario())
    finally:
        app.stop()


def test_tally_counts_attempts_not_typos():
    t = Tally()
    ex = lessons.catalog()[0].exercises[0]
    for text in ("m2*c2", "m2/c2", "m2 *** c2", "m2*c2"):
        t.record(lessons.check(ex.id, text))
    n, share, mistake, times = t.row(ex.id)
    assert (n, share, times) == (3, 2 / 3, 1) and mistake == lessons.check(ex.id, "m2/c2").message


def test_tally_counts_one_mistake_made_in_two_languages_as_one():
    """A hall of French and English pages: the same typical mistake, its hint in two languages, is one
    mistake twice (counted by its name), and the teacher is shown its first hint."""
    t = Tally()
    ex = lessons.catalog()[0].exercises[1]
    english = lessons.check(ex.id, ex.wrong[0].text)
    assert english.kind == "mistake" and english.mistake
    french = replace(english, message="(le même indice, en français)")
    other = lessons.check(ex.id, lessons.solution(ex.id).text)
    for verdict in (english, french, other):
        t.record(verdict)
    n, share, mistake, times = t.row(ex.id)
    assert (n, times, mistake) == (3, 2, english.message) and math.isclose(share, 1 / 3)


@pytest.mark.parametrize(
    ("argv", "said"),
    [
        (["--token", "x" * 20], "add --lecture"),
        (["--lecture", "--token", "short"], "at least 16 characters"),
        (["--lecture", "--token", "has/a/slash/in/it"], "only letters, digits"),
        (["--lecture", "--shared"], "choose one"),
    ],
)
def test_the_lecture_flags_say_what_is_wrong(argv, said, capsys):
    from app.__main__ import parse_args

    with pytest.raises(SystemExit):
        parse_args(argv)
    assert said in capsys.readouterr().err


def test_the_two_addresses():
    from app.__main__ import addresses, parse_args

    assert parse_args(["--lecture", "--token", TOKEN]).token == TOKEN
    students, teacher_url = addresses("127.0.0.1", 8080, TOKEN)
    assert students == "http://127.0.0.1:8080/" and TOKEN not in students
    assert teacher_url == f"http://127.0.0.1:8080/teach/{TOKEN}"  # the server serves the page there
    lan, _ = addresses("0.0.0.0", 8080, TOKEN)
    assert "0.0.0.0" not in lan


def test_a_click_while_a_view_is_built_returns_at_once_and_the_hidden_buttons_are_refused(served):
    """A student clicking "Explore on my own" / "Back to the lecture" as fast as the gate allows once
    held a callback thread per click (each waited for the view being built): the whole pool. Now the page
    shows neither button while the view is built, the gate refuses hidden ones, and a click that gets
    through finds its member busy and returns at once."""
    release = threading.Event()
    build = served.lecture._build

    def slow_build(client, lecture_view):
        release.wait(30)  # the view takes as long as the test wants
        return build(client, lecture_view)

    def hidden_refusals() -> int:
        return sum(1 for _, kind, why in served.gate.recent if why == "hidden")

    async def scenario() -> None:
        await quiet(served)
        lead = await teacher(served)
        student = await ready_client(base(served))
        await eventually(lambda: served.lecture.counts() == (1, 1, 0))
        (cid,) = [c for c, m in served.lecture.members.by_id.items() if not m.teacher]
        member = served.lecture.members.by_id[cid]
        explore = student.find("GuiButtonMessage", "Explore on my own")
        back = student.find("GuiButtonMessage", "Back to the lecture")
        refused = hidden_refusals()
        await student.send(back, True)  # hidden while following: refused by the gate
        await eventually(lambda: hidden_refusals() == refused + 1)
        served.lecture._build = slow_build
        try:
            await student.send(explore, True)
            await eventually(lambda: member.busy.locked())
            await student.wait_for(lambda: student.elements[explore].props.get("visible") is False, 10)
            for i in range(30):  # as fast as the gate lets them in: every one refused, none queued
                await student.send(explore if i % 2 else back, True)
            await eventually(lambda: hidden_refusals() == refused + 31)
            assert served.callbacks.held(cid) == (1, 0)  # only the build, in one thread
            # A click that reached the lecture anyway (a message the gate let in just before the
            # buttons went) returns without waiting for the build, which is still under way.
            results: list[bool] = []
            for click in (served.lecture.explore, served.lecture.back):
                thread = threading.Thread(target=lambda click=click: results.append(click(cid)))
                thread.start()
                await eventually(lambda thread=thread: not thread.is_alive(), timeout=5)
            assert results == [False, False] and member.busy.locked()
        finally:
            release.set()
            served.lecture._build = build
        await eventually(lambda: served.lecture.explorers() == [cid])
        await student.wait_for(lambda: student.elements[back].props.get("visible") is True, 10)
        await student.send(back, True)  # shown now: it brings the student back
        await eventually(lambda: served.lecture.explorers() == [] and served.lecture.counts() == (1, 1, 0))
        # "Explore on my own" shows again, disabled for a few seconds (a view costs the hall a second
        # of the server's CPU): a click meanwhile is refused, and after it the button works again.
        await student.wait_for(lambda: _shown(student, "Explore on my own"), 10)
        assert student.elements[explore].props.get("disabled") is True
        disabled = sum(1 for c, _, why in served.gate.recent if c == cid and why == "disabled")
        await student.send(explore, True)
        await eventually(
            lambda: sum(1 for c, _, w in served.gate.recent if c == cid and w == "disabled") > disabled
        )
        await student.wait_for(lambda: _enabled(student, "Explore on my own"), 10)
        await student.send(explore, True)
        await eventually(lambda: served.lecture.explorers() == [cid])
        await asyncio.gather(student.close(), lead.close())
        await quiet(served)

    run_async(scenario())


def test_presentation_mode_is_each_pages_own(served):
    """Each page has one presentation checkbox, its own and enabled; ticking it styles that page only
    (the hall's shared GUI has none: a follower got the teacher's large text, its checkbox greyed)."""
    shared = [
        h
        for h in served.server.gui._gui_input_handle_from_uuid.values()
        if getattr(h, "label", None) == PRESENTATION
    ]
    assert shared == []

    def styled(client: ViserClient) -> int:
        return sum(PRESENTATION_CSS in e.text for e in client.elements.values())

    async def scenario() -> None:
        await quiet(served)
        lead = await teacher(served)
        follower = await ready_client(base(served))
        await eventually(lambda: served.lecture.counts() == (1, 1, 0))
        boxes = {}
        for who, client in (("teacher", lead), ("follower", follower)):
            (box,) = [u for u, e in client.elements.items() if e.props.get("label") == PRESENTATION]
            await client.wait_for(lambda c=client, b=box: c.elements[b].props.get("disabled") is False, 10)
            boxes[who] = box
        refused = len(served.gate.recent)
        await lead.send(boxes["teacher"], True)
        await lead.wait_for(lambda: styled(lead) == 1, 10)
        await follower.send(boxes["follower"], True)  # the follower's own: let in, its page styled
        await follower.wait_for(lambda: styled(follower) == 1, 10)
        await follower.send(boxes["follower"], False)
        await follower.wait_for(lambda: styled(follower) == 0, 10)
        assert styled(lead) == 1 and len(served.gate.recent) == refused
        await lead.send(boxes["teacher"], False)
        await lead.wait_for(lambda: styled(lead) == 0, 10)
        await asyncio.gather(follower.close(), lead.close())
        await quiet(served)

    run_async(scenario())


def test_a_follower_answers_in_the_lecture_their_answers_their_own(served):
    """A follower answers the open lesson's exercises in their own boxes without leaving the lecture:
    the verdicts are theirs (no other page gets them), the teacher's table counts them by exercise,
    the lesson's own boxes stay the teacher's, and the teacher's next lesson brings its exercises."""
    course = lessons.catalog()
    ex = course[0].exercises[1]  # the lesson the lecture opens first
    wrong, right = ex.wrong[0].text, lessons.solution(ex.id).text
    verdicts = [lessons.check(ex.id, text) for text in (wrong, right)]
    assert [v.kind for v in verdicts] == ["mistake", "correct"]
    label = f"{ex.quantity} ="

    async def scenario() -> None:
        await quiet(served)
        served.lecture.view.lessons.gui_pick.value = served.lecture.view.lessons.gui_pick.options[0]
        before = served.lecture.tally.row(ex.id)[0]
        lead = await teacher(served)
        student, neighbour = await ready_client(base(served)), await ready_client(base(served))
        await eventually(lambda: served.lecture.counts() == (1, 2, 0))
        hall = set(served.server.gui._gui_input_handle_from_uuid)  # the lecture's inputs, the teacher's
        shared = [
            u for u in hall if getattr(served.server.gui._gui_input_handle_from_uuid[u], "label", "") == label
        ]
        assert len(shared) == 1
        await student.wait_for(lambda: _own(student, hall, "GuiTextMessage", label) is not None, 20)
        box = _own(student, hall, "GuiTextMessage", label)
        check = _own(student, hall, "GuiButtonGroupMessage", ex.quantity)
        assert box is not None and check is not None
        assert student.elements[box].props.get("disabled") is False
        refused = sum(1 for _, _, why in served.gate.recent if why == "only the teacher changes the lecture")
        await student.send(shared[0], right)  # the lesson's own box: the teacher's
        await eventually(
            lambda: (
                sum(1 for _, _, w in served.gate.recent if w == "only the teacher changes the lecture")
                == refused + 1
            )
        )
        for text, verdict in zip((wrong, right), verdicts, strict=True):
            await student.send(box, text)
            await student.send(check, "Check")
            await student.wait_for(
                lambda v=verdict: any(f'data-result="{v.kind}"' in e.text for e in student.elements.values()),
                10,
            )
        table = lead.find("GuiHtmlMessage", contains="commonest mistake")
        row = f'data-exercise="{ex.id}"'
        await lead.wait_for(lambda: f"<td>{before + 2}</td>" in _row(lead, table, row), 10)
        assert f">{exercise_label(ex)}</td>" in _row(lead, table, row)
        # The verdicts and the answer reached the student alone (the teacher's table names the mistake).
        for other in (lead, neighbour):
            shown = " ".join(e.text for e in other.elements.values())
            assert not any(f'data-result="{v.kind}"' in shown for v in verdicts)
            assert all(e.value != right for e in other.elements.values())
        assert text_html(verdicts[0].message) not in " ".join(e.text for e in neighbour.elements.values())
        # The teacher opens lesson 2: the student's boxes become lesson 2's.
        pick = lead.find("GuiDropdownMessage", "Lesson")
        await lead.send(pick, served.lecture.view.lessons.gui_pick.options[1])
        second = course[1].exercises[0]
        # lesson 2's boxes, and lesson 1's gone (the page may hold both for a moment, as they arrive)
        await student.wait_for(
            lambda: (
                _own(student, hall, "GuiTextMessage", f"{second.quantity} =") is not None
                and (_own(student, hall, "GuiTextMessage", label) is None or ex.quantity == second.quantity)
            ),
            20,
        )
        await lead.send(pick, served.lecture.view.lessons.gui_pick.options[0])
        await asyncio.gather(student.close(), neighbour.close(), lead.close())
        await quiet(served)

    run_async(scenario())


def test_every_exercise_of_a_lesson_has_a_label_of_its_own():
    for lesson in lessons.catalog():
        labels = [exercise_label(ex) for ex in lesson.exercises]
        assert len(set(labels)) == len(labels), (lesson.number, labels)
    two = lessons.catalog()[1].exercises
    assert len({ex.quantity for ex in two}) < len(two)  # lesson 2 asks for U twice: the quantity would not do


def test_the_hall_can_be_shown_every_tab_the_left_panels_too(served):
    """The teacher's "Show the hall this tab" offers every tab of the page, the left panel's too, and a
    left-panel tab opens in each follower's left panel (sent alone, then the whole strip again)."""
    view = served.lecture.view
    right, left = tuple(view.tabs._tab_labels), tuple(view.readouts._tab_labels)
    assert {"Lessons", "Identification lab", "Control"} <= set(left)

    async def scenario() -> None:
        await quiet(served)
        lead = await teacher(served)
        follower = await ready_client(base(served))
        await eventually(lambda: served.lecture.counts() == (1, 1, 0))
        dropdown = lead.find("GuiDropdownMessage", "Show the hall this tab")
        assert tuple(lead.elements[dropdown].props["options"]) == right + left
        panel = view.readouts._impl.uuid
        sent: list[tuple[str, ...]] = []
        follower.on_message = lambda m: (
            sent.append(tuple(m["updates"]["_tab_labels"]))
            if m.get("uuid") == panel and "_tab_labels" in m.get("updates", {})
            else None
        )
        await lead.send(dropdown, "Lessons")
        await follower.wait_for(lambda: sent == [("Lessons",), left], 10)
        assert not served.lecture.show_tab("<script>")  # no such tab: nothing sent
        await asyncio.gather(follower.close(), lead.close())
        await quiet(served)

    run_async(scenario())
