"""Measuring, in the real page, whether the displayed equations fit: shared by the lessons' layout test
and the side panels' (a browser does not break a MathML formula, so a wide one is cut or scrolls)."""

from __future__ import annotations

from typing import Any

# Per displayed equation in view (a ``.idm-eq`` box holding MathML): whether it is cut off (its box
# clips or scrolls it, or what it draws runs past its box or past its panel's column: the nearest
# ancestor that scrolls vertically, without its scrollbar), whether its equation number (or the value
# drawn beside it) overlaps what the formula draws (its first child, which overflows), and the widths
# that decide it (drawn, column).
MEASURE = """() => [...document.querySelectorAll('.idm-eq')]
  .filter(d => d.getClientRects().length && d.querySelector('math')).map(d => {
  const math = d.querySelector('math');
  const box = d.querySelector('.idm-eq-formula') || d;
  const next = d.nextElementSibling;  // the torques' rows: the cell their value is drawn over
  const label = d.querySelector('.idm-eq-label') || d.querySelector(':scope > span')
    || (next && next.matches('.idm-slot') ? next : null);
  const drawn = (math.firstElementChild || math).getBoundingClientRect(), outer = box.getBoundingClientRect();
  const whole = math.getBoundingClientRect();
  let panel = d.parentElement;
  while (panel && !/(auto|scroll)/.test(getComputedStyle(panel).overflowY)) panel = panel.parentElement;
  const p = (panel || document.documentElement).getBoundingClientRect();
  const right = panel ? p.left + panel.clientLeft + panel.clientWidth : document.documentElement.clientWidth;
  let overlap = false;
  if (label) {
    const l = label.getBoundingClientRect();
    overlap = l.left < drawn.right && drawn.left < l.right && l.top < drawn.bottom && drawn.top < l.bottom;
  }
  const ink = Math.max(drawn.right, whole.left + math.scrollWidth);
  const table = d.closest('table.idm-rows');  // the torques' rows: pushed wider, values drawn over them
  const pushed = !!table && table.getBoundingClientRect().width > table.parentElement.clientWidth + 1;
  return {text: (label ? label.innerText : '') + ' ' + math.textContent.slice(0, 30),
          cut: pushed || box.scrollWidth > box.clientWidth + 1 || ink > outer.right + 1 || ink > right + 1,
          overlap,
          widths: [Math.round(Math.max(box.scrollWidth, ink - outer.left)), Math.round(right - outer.left)]};
})"""

# What scrolls sideways, the page or a box in view that can scroll (a side panel: its horizontal
# scrollbar), an equation's own box left out (``MEASURE`` says which): its class, text and widths.
SCROLLS = """() => [document.documentElement, ...document.querySelectorAll('body *')].filter(e =>
  e.getClientRects().length && !e.closest('.idm-eq') && e.scrollWidth > e.clientWidth + 1
  && (e === document.documentElement || /(auto|scroll)/.test(getComputedStyle(e).overflowX)))
  .map(e => ({what: e.tagName + '.' + String(e.className).slice(0, 40),
              text: e.innerText.slice(0, 40), widths: [e.scrollWidth, e.clientWidth]}))"""


def equations_cut(page: Any) -> list[dict[str, Any]]:
    """The displayed equations in view that are cut off or overlapped by their number."""
    return [s for s in page.evaluate(MEASURE) if s["cut"] or s["overlap"]]


def sideways_scrolls(page: Any) -> list[dict[str, Any]]:
    """What in view scrolls sideways (the page, a panel), with its widths (content, box)."""
    return page.evaluate(SCROLLS)
