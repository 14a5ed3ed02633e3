"""The HTML of the voting box and of the teacher's panel, from a round's snapshot: pure functions, every
piece of text escaped (``app.safe_text``: a question's text is content, but nothing reaches a page
unescaped) and shown in the page's language (``tr``: the round is posed in English, each page
translates it, so the right choice is the same on every page)."""

from __future__ import annotations

import math
import re

import segno

from lessons import concepts
from lessons.i18n import ENGLISH, N_, Translator

from ..safe_text import text_html
from .rounds import LETTERS, Phase, Round, Switches

BAR = "#1c7ed6"
DISCUSS = N_("Discuss with your neighbour, then vote again.")
# A round's phase as the teacher's line names it.
PHASE_NAMES = {
    Phase.NONE: N_("no round"),
    Phase.VOTING: N_("voting"),
    Phase.CLOSED: N_("closed"),
    Phase.REVOTING: N_("revoting"),
    Phase.DONE: N_("done"),
}
RIGHT = "#2f9e44"
_HOST = re.compile(r"^[A-Za-z0-9.\-]{1,253}(:[0-9]{1,5})?$|^\[[0-9A-Fa-f:.]{2,45}\](:[0-9]{1,5})?$")


def misconception_text(key: str | None, tr: Translator = ENGLISH) -> str:
    """What a distractor's misconception says (the bank's words, or what a typical mistake holds)."""
    return tr.text(concepts.misconception_text(key)) if key else ""


def question_html(r: Round, tr: Translator = ENGLISH) -> str:
    """The prompt and the lettered choices, as every voter sees them (in ``tr``'s language)."""
    items = "".join(
        f"<li><b>{LETTERS[i]}</b> {text_html(tr.text(c.text), 300)}</li>"
        for i, c in enumerate(r.posed.choices)
    )
    return (
        f'<div data-vote-question="{text_html(r.posed.question_id)}" data-round="{r.number}" '
        f'lang="{text_html(tr.language)}">'
        f"<p style='margin:0 0 4px 0;font-weight:600'>{text_html(tr.text(r.posed.prompt), 600)}</p>"
        f"<ul style='list-style:none;padding-left:0;margin:0'>{items}</ul></div>"
    )


def histogram_html(r: Round, second: bool, teacher: bool, tr: Translator = ENGLISH) -> str:
    """Votes per choice as bars; the teacher's also name each distractor's misconception and mark the
    right choice (the hall sees the right choice once the answer is shown)."""
    counts = r.histogram(second)
    total = sum(counts)
    rows = []
    for i, (choice, n) in enumerate(zip(r.posed.choices, counts, strict=True)):
        right = i == r.posed.answer and (teacher or r.answer_shown)
        width = 100 * n / total if total else 0
        note = ""
        if teacher and choice.misconception:
            said = text_html(misconception_text(choice.misconception, tr), 200)
            note = f"<div style='font-size:0.85em;color:#868e96'>{said}</div>"
        rows.append(
            f'<tr data-choice="{LETTERS[i]}" data-count="{n}">'
            f"<td><b>{LETTERS[i]}</b>{' ✓' if right else ''}</td>"
            f"<td style='width:100%'><div style='background:{RIGHT if right else BAR};height:0.9em;"
            f"width:{width:.0f}%'></div>{note}</td><td>{n}</td></tr>"
        )
    stage = "revote" if second else "first vote"  # the data attribute: the tests' and scripts', English
    said = (
        tr.n_("revote: {n} vote", "revote: {n} votes", total)
        if second
        else tr.n_("first vote: {n} vote", "first vote: {n} votes", total)
    )
    return (
        f'<div data-histogram="{stage}"><div style="font-size:0.85em">{said}</div>'
        f'<table style="width:100%;font-size:0.9em">{"".join(rows)}</table></div>'
    )


def switches_html(s: Switches, before: float, after: float, tr: Translator = ENGLISH) -> str:
    """The switch matrix and the share right before and after, for the teacher."""

    def pct(x: float) -> str:
        return "–" if math.isnan(x) else f"{100 * x:.0f} %"

    return (
        f'<div data-switches data-rr="{s.right_right}" data-wr="{s.wrong_right}" data-rw="{s.right_wrong}" '
        f'data-ww="{s.wrong_wrong}" style="font-size:0.9em"><table>'
        f"<tr><th></th><th>{tr._('then right')}</th><th>{tr._('then wrong')}</th></tr>"
        f"<tr><th>{tr._('first right')}</th><td>{s.right_right}</td><td>{s.right_wrong}</td></tr>"
        f"<tr><th>{tr._('first wrong')}</th><td>{s.wrong_right}</td><td>{s.wrong_wrong}</td></tr></table>"
        f"<div data-share-before='{pct(before)}' data-share-after='{pct(after)}'>"
        + tr._(
            "right: {before} before, {after} after the discussion ({n} voted both times)",
            before=pct(before),
            after=pct(after),
            n=s.both,
        )
        + "</div></div>"
    )


def answer_html(r: Round, tr: Translator = ENGLISH) -> str:
    """The right choice and the arm's numbers that decide it."""
    said = tr._(
        "<b>{letter}</b> is right. The arm's numbers: {evidence}",
        letter=LETTERS[r.posed.answer],
        evidence=text_html(tr.text(r.posed.evidence), 800),
    )
    return (
        f'<div data-vote-answer style="border-left:4px solid {RIGHT};padding:2px 6px;font-size:0.9em">'
        f"{said}</div>"
    )


def voter_html(r: Round | None, mine: int | None, refusal: str = "", tr: Translator = ENGLISH) -> str:
    """What one voter's box shows: the question, their own vote only, and what the teacher revealed, in
    that voter's language (``refusal``: an English message of ``Rounds.vote``, translated here)."""
    if r is None:
        return ""
    parts = [question_html(r, tr)]
    open_ = r.phase in (Phase.VOTING, Phase.REVOTING)
    if r.phase is Phase.REVOTING:
        parts.insert(0, f"<div style='font-weight:600;color:#f08c00'>{tr._(DISCUSS)}</div>")
    if mine is not None:
        letter = LETTERS[mine]
        said = (
            tr._("Your vote: <b>{letter}</b> (you can change it until the vote closes)", letter=letter)
            if open_
            else tr._("Your vote: <b>{letter}</b>", letter=letter)
        )
        parts.append(f"<div data-my-vote='{letter}'>{said}</div>")
    elif open_:
        parts.append(f"<div data-my-vote=''>{tr._('Vote alone: pick a letter below.')}</div>")
    else:
        parts.append(f"<div>{tr._('The vote is closed.')}</div>")
    if refusal:
        parts.append(f"<div style='color:#c92a2a'>{text_html(tr.text(refusal), 200)}</div>")
    if r.revealed:
        parts.append(histogram_html(r, r.phase is Phase.DONE, teacher=False, tr=tr))
    if r.answer_shown:
        parts.append(answer_html(r, tr))
    return "".join(parts)


def teacher_html(r: Round | None, tabs: int = 0, tr: Translator = ENGLISH) -> str:
    """The teacher's live view of the round: counts and histogram(s), hidden from the hall until revealed;
    ``tabs``: how many tabs could vote (following or exploring)."""
    if r is None:
        return f"<div data-vote-phase='none'>{tr._('No round: pick a question and open the vote.')}</div>"
    counted = len(r.votes())
    fields = {"number": r.number, "phase": tr._(PHASE_NAMES[r.phase]), "counted": counted}
    line = (
        tr.n_(
            "Round {number}, {phase}: {counted} of {n} tab voted (the hall sees the histogram)",
            "Round {number}, {phase}: {counted} of {n} tabs voted (the hall sees the histogram)",
            tabs,
            **fields,
        )
        if r.revealed
        else tr.n_(
            "Round {number}, {phase}: {counted} of {n} tab voted",
            "Round {number}, {phase}: {counted} of {n} tabs voted",
            tabs,
            **fields,
        )
    )
    parts = [
        f"<div data-vote-phase='{r.phase.value}' data-vote-count='{counted}' style='font-size:0.9em'>"
        f"{line}</div>",
        question_html(r, tr),
        histogram_html(r, False, teacher=True, tr=tr),
    ]
    if r.phase in (Phase.REVOTING, Phase.DONE):
        parts.append(histogram_html(r, True, teacher=True, tr=tr))
    if r.phase is Phase.DONE:
        parts.append(switches_html(r.switches(), r.share_right(False), r.share_right(True), tr))
    parts.append(answer_html(r, tr) if r.answer_shown else "")
    return "".join(parts)


def safe_host(host: str | None) -> str | None:
    """The ``Host`` a page connected to, if it is a plain host[:port] (None: not one)."""
    return host if host is not None and _HOST.match(host) else None


def qr_html(url: str, tr: Translator = ENGLISH) -> str:
    """The students' address as a QR code (inline SVG, named for a screen reader) and as text."""
    svg = segno.make(url, error="m").svg_inline(scale=5, border=2)
    name = text_html(tr._("QR code of the students' address"))
    return (
        f'<div data-students-qr role="img" aria-label="{name}" style="text-align:center">{svg}'
        f'<div style="font-size:1.1em;font-weight:600">{text_html(url)}</div></div>'
    )
