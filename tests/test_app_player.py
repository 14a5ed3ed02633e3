"""The player both tabs' motions play on: wall clock, dropped frames rather than slow motion, the dearer
parts of a frame at their own pace, the end, the loop, pause, and a frame that fails."""

from __future__ import annotations

import itertools
import threading
import time

import pytest

from app.player import Player
from tests.support.waiting import until


class Frames:
    """A show function that records (wall time, clock, due) and may be slow or fail."""

    def __init__(self, cost: float = 0.0, fail_at: float | None = None) -> None:
        self.seen: list[tuple[float, float, frozenset[str]]] = []
        self.cost, self.fail_at = cost, fail_at
        self.lock = threading.Lock()

    def __call__(self, clock: float, due: frozenset[str]) -> None:
        if self.fail_at is not None and clock >= self.fail_at:
            self.fail_at = None
            raise RuntimeError("a broken frame")
        with self.lock:
            self.seen.append((time.monotonic(), clock, due))
        time.sleep(self.cost)  # pause: a frame that costs this long


@pytest.fixture
def make():
    players: list[Player] = []

    def build(frames: Frames, duration: float = 0.6, **kw) -> Player:
        players.append(Player(frames, lambda: duration, kw.pop("fps", 40.0), "test-player", **kw))
        return players[-1]

    yield build
    for p in players:
        p.close()


def test_slow_frames_are_dropped_and_the_clock_keeps_real_time(make):
    frames = Frames(cost=0.05)  # 20 frames a second at most, the player asks for 40
    player = make(frames, duration=0.6)
    start = time.monotonic()
    player.play()
    assert until(lambda: not player.playing, timeout=10.0)
    for wall, clock, _ in frames.seen:
        assert clock == pytest.approx(wall - start, abs=0.03)  # each frame shows the instant it is for
    assert frames.seen[-1][1] == 0.6  # the end is shown
    assert len(frames.seen) <= 0.6 / 0.05 + 2  # frames dropped, not the motion slowed


def test_the_dearer_parts_follow_at_their_pace_and_all_show_at_the_end(make):
    frames = Frames()
    player = make(frames, duration=0.5, every={"charts": 0.2})
    player.play()
    assert until(lambda: not player.playing, timeout=10.0)
    charts = [wall for wall, _, due in frames.seen if "charts" in due]
    assert frames.seen[0][2] == {"charts"} and frames.seen[-1][2] == {"charts"}
    assert all(b - a >= 0.2 * 0.95 for a, b in itertools.pairwise(charts[:-1]))
    assert len(frames.seen) > 2 * len(charts)


def test_looping_wraps_the_clock_and_pause_stops_after_the_frame_being_shown(make):
    frames = Frames(cost=0.01)
    player = make(frames, duration=0.3, loop=lambda: True)
    player.play()
    clocks = lambda: [clock for _, clock, _ in frames.seen]  # noqa: E731
    assert until(
        lambda: any(b < a for a, b in itertools.pairwise(clocks())), timeout=10.0
    )  # wrapped to the start
    player.pause()
    n = len(frames.seen)
    time.sleep(0.1)  # pause: a frame after the pause, wrongly, would come meanwhile
    assert len(frames.seen) == n and not player.playing


def test_a_failing_frame_pauses_the_player_and_it_plays_again(make):
    frames = Frames(fail_at=0.1)
    player = make(frames, duration=0.3)
    player.play()
    assert until(lambda: not player.playing, timeout=10.0)
    assert frames.seen and frames.seen[-1][1] < 0.1 + 0.05
    player.play(0.15)  # the thread lives on
    assert until(lambda: not player.playing, timeout=10.0)
    assert frames.seen[-1][1] == 0.3


@pytest.mark.parametrize("stop", ["pause", "end", "failure"])
def test_the_player_says_when_it_starts_and_stops(make, stop):
    frames = Frames(fail_at=0.1 if stop == "failure" else None)
    player = make(frames, duration=0.3 if stop == "end" else 5.0)
    told: list[bool] = []
    player.on_playing = told.append
    player.play()
    if stop == "pause":
        assert until(lambda: len(frames.seen) >= 2, timeout=10.0)
        player.pause()
    assert until(lambda: not player.playing and len(told) == 2, timeout=10.0)
    assert told == [True, False]


def test_pausing_a_paused_player_tells_nobody(make):
    player = make(Frames(), duration=5.0)
    told: list[bool] = []
    player.on_playing = told.append
    player.pause()  # what every slider move asks for
    assert told == []
    player.play()
    player.pause()
    player.pause()
    assert told == [True, False]


def test_fps_must_be_positive():
    with pytest.raises(ValueError, match="fps"):
        Player(lambda clock, due: None, lambda: 1.0, 0.0, "bad")
