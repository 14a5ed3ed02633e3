"""The HTML of the voting box and of the teacher's panel, from a round's snapshot: pure functions, every
piece of text escaped (``app.safe_text``: a question's text is content, but nothing reaches a page
unescaped)."""

from __future__ import annotations

import math
import re

import segno

from lessons import concepts

from ..safe_text import text_html
from .rounds import LETTERS, Phase, Round, Switches

BAR = "#1c7ed6"
DISCUSS = "Discuss with your neighbour, then vote again."
RIGHT = "#2f9e44"
_HOST = re.compile(r"^[A-Za-z0-9.\-]{1,253}(:[0-9]{1,5})?$|^\[[0-9A-Fa-f:.]{2,45}\](:[0-9]{1,5})?$")


def misconception_text(key: str | None) -> str:
    """What a distractor's misconception says (the bank's words), or the mistake rule's name in words."""
    if not key:
        return ""
    return concepts.MISCONCEPTIONS.get(key, key.replace("_", " "))


def question_html(r: Round) -> str:
    """The prompt and the lettered choices, as every voter sees them."""
    items = "".join(
        f"<li><b>{LETTERS[i]}</b> {text_html(c.text, 300)}</li>" for i, c in enumerate(r.posed.choices)
    )
    return (
        f'<div data-vote-question="{text_html(r.posed.question_id)}" data-round="{r.number}">'
        f"<p style='margin:0 0 4px 0;font-weight:600'>{text_html(r.posed.prompt, 600)}</p>"
        f"<ul style='list-style:none;padding-left:0;margin:0'>{items}</ul></div>"
    )


def histogram_html(r: Round, second: bool, teacher: bool) -> str:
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
            said = text_html(misconception_text(choice.misconception), 200)
            note = f"<div style='font-size:0.85em;color:#868e96'>{said}</div>"
        rows.append(
            f'<tr data-choice="{LETTERS[i]}" data-count="{n}">'
            f"<td><b>{LETTERS[i]}</b>{' ✓' if right else ''}</td>"
            f"<td style='width:100%'><div style='background:{RIGHT if right else BAR};height:0.9em;"
            f"width:{width:.0f}%'></div>{note}</td><td>{n}</td></tr>"
        )
    stage = "revote" if second else "first vote"
    return (
        f'<div data-histogram="{stage}"><div style="font-size:0.85em">{stage}: {total} votes</div>'
        f'<table style="width:100%;font-size:0.9em">{"".join(rows)}</table></div>'
    )


def switches_html(s: Switches, before: float, after: float) -> str:
    """The switch matrix and the share right before and after, for the teacher."""

    def pct(x: float) -> str:
        return "–" if math.isnan(x) else f"{100 * x:.0f} %"

    return (
        f'<div data-switches data-rr="{s.right_right}" data-wr="{s.wrong_right}" data-rw="{s.right_wrong}" '
        f'data-ww="{s.wrong_wrong}" style="font-size:0.9em"><table>'
        "<tr><th></th><th>then right</th><th>then wrong</th></tr>"
        f"<tr><th>first right</th><td>{s.right_right}</td><td>{s.right_wrong}</td></tr>"
        f"<tr><th>first wrong</th><td>{s.wrong_right}</td><td>{s.wrong_wrong}</td></tr></table>"
        f"<div data-share-before='{pct(before)}' data-share-after='{pct(after)}'>right: {pct(before)} "
        f"before, {pct(after)} after the discussion ({s.both} voted both times)</div></div>"
    )


def answer_html(r: Round) -> str:
    """The right choice and the arm's numbers that decide it."""
    return (
        f'<div data-vote-answer style="border-left:4px solid {RIGHT};padding:2px 6px;font-size:0.9em">'
        f"<b>{LETTERS[r.posed.answer]}</b> is right. The arm's numbers: "
        f"{text_html(r.posed.evidence, 800)}</div>"
    )


def voter_html(r: Round | None, mine: int | None, refusal: str = "") -> str:
    """What one voter's box shows: the question, their own vote only, and what the teacher revealed."""
    if r is None:
        return ""
    parts = [question_html(r)]
    open_ = r.phase in (Phase.VOTING, Phase.REVOTING)
    if r.phase is Phase.REVOTING:
        parts.insert(0, f"<div style='font-weight:600;color:#f08c00'>{DISCUSS}</div>")
    if mine is not None:
        later = " (you can change it until the vote closes)" if open_ else ""
        parts.append(f"<div data-my-vote='{LETTERS[mine]}'>Your vote: <b>{LETTERS[mine]}</b>{later}</div>")
    elif open_:
        parts.append("<div data-my-vote=''>Vote alone: pick a letter below.</div>")
    else:
        parts.append("<div>The vote is closed.</div>")
    if refusal:
        parts.append(f"<div style='color:#c92a2a'>{text_html(refusal, 200)}</div>")
    if r.revealed:
        parts.append(histogram_html(r, r.phase is Phase.DONE, teacher=False))
    if r.answer_shown:
        parts.append(answer_html(r))
    return "".join(parts)


def teacher_html(r: Round | None, tabs: int = 0) -> str:
    """The teacher's live view of the round: counts and histogram(s), hidden from the hall until revealed;
    ``tabs``: how many tabs could vote (following or exploring)."""
    if r is None:
        return "<div data-vote-phase='none'>No round: pick a question and open the vote.</div>"
    counted = len(r.votes())
    parts = [
        f"<div data-vote-phase='{r.phase.value}' data-vote-count='{counted}' "
        f"style='font-size:0.9em'>Round {r.number}, {r.phase.value}: {counted} of {tabs} tabs voted"
        f"{' (the hall sees the histogram)' if r.revealed else ''}</div>",
        question_html(r),
        histogram_html(r, False, teacher=True),
    ]
    if r.phase in (Phase.REVOTING, Phase.DONE):
        parts.append(histogram_html(r, True, teacher=True))
    if r.phase is Phase.DONE:
        parts.append(switches_html(r.switches(), r.share_right(False), r.share_right(True)))
    parts.append(answer_html(r) if r.answer_shown else "")
    return "".join(parts)


def safe_host(host: str | None) -> str | None:
    """The ``Host`` a page connected to, if it is a plain host[:port] (None: not one)."""
    return host if host is not None and _HOST.match(host) else None


def qr_html(url: str) -> str:
    """The students' address as a QR code (inline SVG) and as text, for the projector."""
    svg = segno.make(url, error="m").svg_inline(scale=5, border=2)
    return (
        f'<div data-students-qr style="text-align:center">{svg}<div style="font-size:1.1em;font-weight:600">'
        f"{text_html(url)}</div></div>"
    )
