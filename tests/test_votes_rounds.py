"""A peer-instruction round's rules and arithmetic, without a server: which teacher's action each phase
allows, one vote per tab per round (the last one counts), and the histogram, the switch matrix and the
shares recomputed here from the votes cast by other means (numpy)."""

from __future__ import annotations

import numpy as np
import pytest

from app.votes import views
from app.votes.inventory_run import InventoryRun
from app.votes.rounds import LETTERS, Phase, Refused, Rounds
from lessons import concepts, inventory


def posed(n: int = 4, answer: int = 2) -> concepts.Posed:
    choices = tuple(concepts.Choice(f"c{i}", None if i == answer else f"m{i}") for i in range(n))
    return concepts.Posed("q", "prompt", choices, answer, "numbers")


def test_each_phase_allows_only_its_actions():
    r = Rounds()
    for action in (r.close, r.revote, r.reveal, r.show_answer):
        with pytest.raises(Refused):
            action()
    n = r.open(posed())
    for action in (r.revote, r.reveal, r.show_answer):  # the vote is open: nothing to show yet
        with pytest.raises(Refused):
            action()
    assert r.close() is Phase.CLOSED
    assert r.vote("a", n, 0) == "the vote is closed"
    r.reveal()
    assert r.revote() is Phase.REVOTING and not r.current.revealed  # the revote hides the histogram
    with pytest.raises(Refused):
        r.revote()
    assert r.close() is Phase.DONE
    with pytest.raises(Refused):
        r.close()
    r.show_answer()
    assert r.current.answer_shown
    later = r.open(posed())
    assert later == n + 1 and r.vote("a", n, 0) == "this vote has ended: vote in the one open now"
    r.reset()
    assert r.current is None and r.vote("a", later, 0) is not None


def test_choices_outside_the_question_are_refused():
    r = Rounds()
    n = r.open(posed(3))
    assert [r.vote("a", n, c) is None for c in (-1, 0, 2, 3, 26)] == [False, True, True, False, False]
    with pytest.raises(ValueError):
        r.open(posed(1, 0))


def test_histogram_switches_and_shares_against_numpy():
    rng = np.random.default_rng(23)
    n_choices, answer, tabs = 4, 2, 60
    r = Rounds()
    n = r.open(posed(n_choices, answer))
    first = rng.integers(0, n_choices, tabs)
    for t, c in enumerate(first):
        assert r.vote(f"t{t}", n, int(rng.integers(0, n_choices))) is None  # changed later: replaced
        assert r.vote(f"t{t}", n, int(c)) is None
    r.close()
    r.revote()
    second = rng.integers(0, n_choices, tabs)
    both = rng.random(tabs) < 0.8  # some do not vote again
    for t in np.flatnonzero(both):
        r.vote(f"t{t}", n, int(second[t]))
    r.close()
    rnd = r.snapshot()
    assert rnd.histogram(False) == np.bincount(first, minlength=n_choices).tolist()
    assert rnd.histogram(True) == np.bincount(second[both], minlength=n_choices).tolist()
    a, b = first[both] == answer, second[both] == answer
    s = rnd.switches()
    assert (s.right_right, s.wrong_right, s.right_wrong, s.wrong_wrong) == (
        int(np.sum(a & b)), int(np.sum(~a & b)), int(np.sum(a & ~b)), int(np.sum(~a & ~b)),
    )  # fmt: skip
    assert rnd.share_right(False) == pytest.approx(np.mean(first == answer))
    assert rnd.share_right(True) == pytest.approx(np.mean(second[both] == answer))
    rows = rnd.csv_rows()
    assert len(rows) == tabs + int(both.sum())
    assert {row[4] for row in rows} <= set(LETTERS[:n_choices])
    assert all((row[5] == "1") == (row[4] == LETTERS[answer]) for row in rows)
    assert all((row[6] == "") == (row[5] == "1") for row in rows)  # a wrong choice names its misconception


def test_the_inventory_run_gives_the_inventorys_rows_in_the_items_order():
    items = inventory.items()[:2]
    i1, i2 = (item.id for item in items)
    run = InventoryRun(items)
    assert run.answer("s", i1, 0) == "the inventory is closed"
    run.open("pre")
    assert run.next_item("s") == 0
    assert run.answer("s", i2, 1) is None and run.next_item("s") == 0  # the first still to answer
    assert run.answer("s", i1, 2) is None and run.next_item("s") is None
    assert run.answer("s", i1, len(items[0].choices)) is not None and run.answer("s", "nope", 0) is not None
    run.open("post")
    run.answer("s", i1, 1)
    run.answer("r", i1, 0)
    got = [(r.student, r.phase, r.item, r.choice) for r in run.rows()]
    assert got == [("s", "pre", i1, 2), ("s", "pre", i2, 1), ("r", "post", i1, 0), ("s", "post", i1, 1)]
    text = inventory.write_csv(run.rows())
    assert text.splitlines()[0] == "student,phase,item,choice"
    assert [(r.student, r.choice) for r in inventory.read_csv_text(text)] == [(g[0], g[3]) for g in got]
    assert run.students() == {"pre": 1, "post": 2}
    with pytest.raises(ValueError):
        run.open("mid")


def test_the_boxes_show_text_as_text():
    hostile = '<img src=x onerror="alert(1)">'
    choices = (concepts.Choice(hostile), concepts.Choice("b", "friction_negligible"))
    r = Rounds()
    n = r.open(concepts.Posed("q<", hostile, choices, 0, hostile))
    r.vote("t", n, 1)
    r.close()
    r.reveal()
    r.show_answer()
    rnd = r.snapshot()
    for html in (views.voter_html(rnd, 1), views.teacher_html(rnd)):
        assert "<img" not in html and "&lt;img src=x onerror=&quot;alert(1)&quot;&gt;" in html
    assert concepts.MISCONCEPTIONS["friction_negligible"] in views.teacher_html(rnd)  # named for the teacher
    assert concepts.MISCONCEPTIONS["friction_negligible"] not in views.voter_html(rnd, 1)
    assert views.safe_host("10.0.0.5:8080") and views.safe_host("[::1]:8080")
    assert views.safe_host('x"><script>') is None and views.safe_host(None) is None


def test_ask_about_what_is_shown_finds_the_same_question_whatever_the_halls_language():
    """The lesson open is named in the hall's language: "Ask about what is shown" reads each topic in
    every language, so a French or German hall is asked what an English one would be."""
    import app.i18n  # noqa: F401  (the app's catalogues beside the lessons')
    from app.votes.shown import about_shown
    from lessons import catalog
    from lessons.i18n import LANGUAGES, translator

    bank, everyone = concepts.bank(), [translator(lang) for lang in LANGUAGES]
    english = catalog()
    for index in (0, 8):  # the robot and its parameters; the model linear in its parameters
        asked = about_shown(english[index].title, bank)
        assert asked is not bank[0]  # a topic found, not the first on a tie
        for lang in ("fr", "de"):
            title = catalog(lang)[index].title
            assert title != english[index].title
            assert about_shown(title, bank, everyone).topic == asked.topic, (lang, title)
    for lang in ("fr", "de"):  # the potential energy, friction: by the topic's own words in French, German
        assert about_shown(catalog(lang)[1].title, bank, everyone).topic == "energies and H"
        assert "friction" in about_shown(catalog(lang)[7].title, bank, everyone).id
