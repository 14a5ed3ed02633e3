"""Long equations broken between their terms (``lessons.wrap``): nothing lost, nothing broken inside a
parenthesis, each line within the width (the page's own test is tests/browser/test_lesson_layout.py)."""

from __future__ import annotations

from dynamics.model.derivation import derive
from dynamics.model.printing import note_latex
from lessons.wrap import WIDTH, lines, terms, visible_width, wrapped


def test_a_sum_splits_only_between_its_top_level_terms():
    latex = r"g \cos{\left(\theta_{1} + \theta_{2} \right)} - l_{1} \left(a + b\right) + {x + y}^{2}"
    assert terms(latex) == [r"g \cos{\left(\theta_{1} + \theta_{2} \right)}", r"- l_{1} \left(a + b\right)",
                            "+ {x + y}^{2}"]  # fmt: skip


def test_eq_23_becomes_two_named_rows_of_lines_that_fit_with_every_term_kept():
    rows = [note_latex(e) for e in derive()["Gamma_rigid"]]
    out = wrapped(r"\Gamma", rows)
    assert out is not None and r"\Gamma_{1} & =" in out and r"\Gamma_{2} & =" in out
    for row in rows:
        packed = lines(row, WIDTH - 4)
        assert " ".join(packed) == " ".join(terms(row))  # the same terms, in the same order
        assert all(visible_width(line) <= WIDTH - 4 or len(terms(line)) == 1 for line in packed)
    assert wrapped("H_{12}", [note_latex(derive()["H"][0, 1])]) is None  # a short one stays as it is
