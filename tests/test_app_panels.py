"""The motion player, the presets and the lessons panel, driven on the server without a browser."""

from __future__ import annotations

import time

import numpy as np
import pytest

import lessons
from app.panels.arm.joints import FOLLOW_EVERY
from app.panels.arm.motion import RELEASE, SINUSOID, with_cursor
from app.panels.readouts import equations, torques
from app.readout import read
from app.server import EQUATIONS_PLAYING_EVERY, SIDE_TAB_EVERY, SIDE_TAB_PLAYING_EVERY
from dynamics import Params
from dynamics.simulation import sinusoid
from tests.support.storage import FakeStorage
from tests.support.waiting import until


def test_playing_a_sinusoid_puts_its_states_in_the_session(view):
    m = view.motion
    m.gui_kind.value = SINUSOID
    m.play()
    assert until(lambda: m.player.clock > 0.3, timeout=10)
    m.pause()  # returns once no frame is being shown
    clock = m.player.clock
    st = view.session.state
    expected = sinusoid([clock], [0, 0], np.deg2rad([40.0, 60.0]), [0.3, 0.5])
    assert 0 < clock < 2
    np.testing.assert_allclose(st.q, expected.q[0], atol=5e-4)  # linear between 10 ms samples
    assert view.session.wait_rendered()


def test_the_joint_sliders_follow_a_playing_motion_twice_a_second_and_catch_up_on_pause(view):
    m = view.motion
    m.gui_kind.value = SINUSOID
    follows = []
    shown = m._on_frame
    m._on_frame = lambda st: (follows.append(time.monotonic()), shown(st))
    try:
        m.play()
        assert until(lambda: len(follows) >= 4, timeout=10)
        m.stop()  # the Pause button
    finally:
        m._on_frame = shown
    gaps = np.diff(follows[:-1])  # the last: the pause's catch-up
    assert len(follows) >= 3 and gaps.min() >= FOLLOW_EVERY - 0.03
    slider = view.controls.sliders["q", 0]
    assert slider.value == pytest.approx(np.rad2deg(view.session.state.q[0]), abs=1e-9)
    assert m.gui_time.value == pytest.approx(m.player.clock, abs=0.006)


def test_the_side_tabs_follow_once_a_second_while_a_player_plays(view):
    def paces() -> set[float]:
        side = (view.newton_euler.render, view.properties.render)
        return {s.every for s in view.session._subscribers if s.render in side}

    assert paces() == {SIDE_TAB_EVERY}
    view.motion.gui_kind.value = SINUSOID
    view.motion.play()
    assert paces() == {SIDE_TAB_PLAYING_EVERY}
    view.motion.stop()
    assert paces() == {SIDE_TAB_EVERY}


def test_the_equations_follow_a_playing_motion_ten_times_a_second_and_show_its_last_state(view, monkeypatch):
    sent: dict[str, list[float]] = {"table": [], "values": []}

    def counted(name, build):
        return lambda r, *a: (sent[name].append(time.monotonic()), build(r, *a))[1]

    monkeypatch.setattr(torques, "table_html", counted("table", torques.table_html))
    monkeypatch.setattr(equations, "values_html", counted("values", equations.values_html))
    view.motion.gui_kind.value = SINUSOID
    start = time.monotonic()
    view.motion.play()
    assert until(lambda: len(sent["table"]) >= 20, timeout=10)  # the torque table follows every frame
    seconds = time.monotonic() - start
    table, values = len(sent["table"]), len(sent["values"]) // 2  # two joints a pass
    view.motion.stop()
    assert view.session.wait_rendered()
    assert values <= seconds / EQUATIONS_PLAYING_EVERY + 2 < table
    shown = view.equations.gui_values[0].content
    assert shown == equations.values_html(read(view.session.state), 0), "the last state, not a stale one"


def test_the_player_keeps_real_time_when_frames_are_slow(view):
    """A frame that takes longer than its slot is dropped: the motion's clock follows the wall clock."""
    m = view.motion
    m.gui_kind.value = SINUSOID
    slow = lambda _: time.sleep(0.12)  # noqa: E731 -- pause: a browser, or a server, that cannot keep up
    view.session.subscribe(slow)
    try:
        m.play()
        start = time.monotonic()
        time.sleep(1.0)  # pause: a second of wall clock, which the motion's clock must follow
        clock, wall = m.player.clock, time.monotonic() - start
        m.pause()
    finally:
        view.session.unsubscribe(slow)
    assert clock == pytest.approx(wall, abs=0.2)  # 1/fps a frame: < 0.5 s


def test_release_of_a_singular_arm_is_explained(view):
    singular = Params(zz1=0.0, mx1=0.0, Ia1=0.0, Ia2=0.0, zz2=0.036**2 / 0.26)
    view.apply(view.session.state.__class__(params=singular, friction=False))
    view.motion.gui_kind.value = RELEASE
    view.motion.play()
    assert "could not be integrated" in view.motion.notice.text
    assert not view.motion.player.playing


def test_released_arm_falls_and_its_energy_is_plotted(view):
    view.motion.gui_kind.value = RELEASE
    view.motion.play()
    view.motion.pause()
    t, _, U, total = view.motion.gui_energy.data
    assert len(t) > 100 and U[-1] < U[0]  # it fell
    assert np.ptp(total) < np.ptp(U)  # E + U decays slowly (friction), U swings


def test_the_chart_cursor_is_a_vertical_line_at_the_clock():
    t = np.linspace(0, 10, 11)
    data = with_cursor((t, t * 2, t * 3), 4.5)
    x, *ys, cursor = data
    i = int(np.flatnonzero(x == 4.5)[0])
    assert x[i + 1] == 4.5 and cursor[i] == 0.0 and cursor[i + 1] == 1.0
    assert ys[0][i] == pytest.approx(9.0) and (cursor[:i] < 0).all()


@pytest.mark.parametrize("preset", lessons.presets(), ids=lambda p: p.id)
def test_presets_set_their_state_and_say_what_to_watch(view, preset):
    view.presets.apply(preset)
    assert view.session.wait_rendered()
    si = preset.scene.as_si()
    st = view.session.state
    assert (st.q, st.qd, st.qdd, st.params, st.gravity, st.friction) == (
        si["q"],
        si["qd"],
        si["qdd"],
        si["params"],
        si["gravity"],
        si["friction"],
    )
    assert preset.title in view.presets.text and "<math" in view.presets.text  # the point, with its equation
    assert view.parameters.boxes["n1"].value == f"{st.params.n1:.6g}"


def test_a_lesson_sets_its_scene_and_checks_answers(view):
    panel = view.lessons
    panel.show(1)  # heights and U
    panel.set_scene()
    assert view.session.wait_rendered()
    scene = panel.course[1].scene
    np.testing.assert_allclose(view.session.state.q, np.deg2rad(scene.q))
    assert "watch gravity" in panel.gui_watch.content
    # The scene's controls, named as the page labels them: the joint sliders, a parameter's box.
    assert scene.sliders == ("q1", "q2", "m2", "mx2")
    assert "<b>Try:</b> θ1 [deg], θ2 [deg], m2 [kg] (Parameters), mx2 [kg·m]" in panel.gui_watch.content
    result = panel.progress.check("potential.zG2", "l1*sin(th1) + c2*sin(th1+th2)")
    assert result.ok and panel.progress.status("potential.zG2") == "solved"
    panel._update_progress()
    assert "Solved **1 of 3** here" in panel.gui_progress.content
    assert "2. Heights of G1 and G2, and the potential energy U: **1/3**" in panel.gui_course.content


@pytest.mark.parametrize(
    "stored",
    [
        '{"solved": {"potential.zG2": 1, "no.such": 5}}',
        "not json",
        "x" * 1_000_000,
        '{"solved": [1, 2]}',
        None,
    ],
)
def test_saved_progress_is_restored_and_junk_ignored(view, stored):
    from app.panels.course.lessons import LessonPanel

    storage = FakeStorage(stored)
    panel = LessonPanel(view.lessons.gui, view.apply, storage)
    panel._restore()
    expected = {"potential.zG2"} if stored and stored.startswith('{"solved": {') else set()
    assert set(panel.progress.solved) == expected
    panel.progress.check("potential.zG2", "l1*sin(th1) + c2*sin(th1+th2)")
    panel._save()
    assert '"potential.zG2"' in storage.saved


class LateStorage(FakeStorage):
    """A page that answers only when first shown (opened in a background tab): after any deadline."""

    def get_item(self, key, timeout=None):
        if timeout is not None:
            raise TimeoutError(f"no answer within {timeout} s")
        return self.value


def test_progress_is_restored_from_a_page_that_answers_late(view):
    from app.panels.course.lessons import LessonPanel

    panel = LessonPanel(view.lessons.gui, view.apply, LateStorage('{"solved": {"potential.zG2": 1}}'))
    panel._restore()
    assert set(panel.progress.solved) == {"potential.zG2"}


@pytest.mark.parametrize(
    ("stored", "said"),
    [
        (5, "not text of a sensible size"),  # a crafted answer: localStorage holds text
        (["a"], "not text of a sensible size"),
        ("[" * 40_000 + "]" * 40_000, "not readable JSON"),  # nested beyond what json reads
        ('{"solved": {"potential.zG2": 1, "no.such": 5}}', "solved: 1 entry ignored"),
        ('{"attempts": {"potential.zG2": "many"}, "x": 1}', "unknown field(s) ignored: x"),
        ("[1, 2]", "not a progress record (list)"),
    ],
)
def test_unreadable_saved_progress_is_left_out_and_the_student_told(view, stored, said):
    from app.panels.course.lessons import LessonPanel

    panel = LessonPanel(view.lessons.gui, view.apply, FakeStorage(stored))
    panel._restore()  # raises nothing, whatever the browser sent
    assert said in panel.restore_notice.text
    assert "could not be read and was left out" in panel.restore_notice.text
    assert panel.progress.check("potential.zG2", "l1*sin(th1) + c2*sin(th1+th2)").ok  # and it still works
