"""Every figure the documentation quotes from a computation is what the code computes now: each marked
block is recomputed (``tests.figures``) and compared at its shown precision; a block that differs fails
naming the file, the figure and the number. The closed-loop and Monte Carlo figures are ``slow``."""

from __future__ import annotations

import pytest

from tests.figures import FIGURES, ROOT, Figure, Sources
from tests.figures.__main__ import main
from tests.figures.blocks import blocks_of, compare, write


@pytest.fixture(scope="module")
def sources() -> Sources:
    return Sources()  # the expensive runs shared within this module only: nothing kept between runs


def _param(f: Figure):
    marks = [pytest.mark.slow] if f.slow else []
    return pytest.param(f, id=f"{f.path}:{f.name}", marks=marks)


@pytest.mark.parametrize("figure", [_param(f) for f in FIGURES])
def test_the_figure_shows_what_the_code_computes(figure: Figure, sources: Sources):
    difference = compare(figure.file, figure.path, figure.name, figure.compute(sources))
    assert difference is None, f"{difference}; run `python -m tests.figures --write {figure.name}`"


def test_every_block_in_the_files_is_a_registered_figure_and_the_reverse():
    registered = {(f.path, f.name) for f in FIGURES}
    found = {
        (path, name)
        for path in {f.path for f in FIGURES}
        for name in blocks_of((ROOT / path).read_text(encoding="utf-8"))
    }
    assert found == registered, (found - registered, registered - found)


TEXT = """Intro.
<!-- figures:table -->
| a | 1.2e-5, 3.0e-5 |
| b | 287 |
<!-- /figures -->
Inline: <!-- figures:count -->17 lessons<!-- /figures -->.
"""


def test_a_stale_figure_is_named_with_the_number_that_differs(tmp_path):
    path = tmp_path / "doc.md"
    path.write_text(TEXT, encoding="utf-8")
    assert compare(path, "doc.md", "table", "| a | 1.2e-5, 3.0e-5 |\n| b | 287 |") is None
    d = compare(path, "doc.md", "table", "| a | 1.1e-5, 2.8e-5 |\n| b | 302 |")
    assert d is not None
    assert str(d).startswith(
        "doc.md, figure 'table': line 1 of the block shows 1.2e-5 where the code computes 1.1e-5"
    )
    d = compare(path, "doc.md", "count", "18 lessons")
    assert d is not None and "shows 17 where the code computes 18" in str(d)
    assert "missing" in str(compare(path, "doc.md", "nowhere", "x"))


def test_write_replaces_only_the_block_and_keeps_its_framing(tmp_path):
    path = tmp_path / "doc.md"
    path.write_text(TEXT, encoding="utf-8")
    assert write(path, "table", "| a | 1.1e-5 |")
    assert write(path, "count", "18 lessons")
    assert not write(path, "count", "18 lessons")  # unchanged the second time
    text = path.read_text(encoding="utf-8")
    assert text == TEXT.replace("| a | 1.2e-5, 3.0e-5 |\n| b | 287 |", "| a | 1.1e-5 |").replace("17", "18")
    with pytest.raises(ValueError, match="no block 'other'"):
        write(path, "other", "x")


def test_a_name_used_twice_is_refused():
    with pytest.raises(ValueError, match="appears twice"):
        blocks_of("<!-- figures:a -->1<!-- /figures --> <!-- figures:a -->2<!-- /figures -->")


def test_the_command_names_an_unknown_figure(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--check", "no-such-figure"])
    assert exit_.value.code == 2 and "unknown figure(s): no-such-figure" in capsys.readouterr().err


def test_the_command_checks_the_fast_figures(capsys):
    assert main(["--check", "course-counts", "describe-ja"]) == 0
    out = capsys.readouterr().out
    assert "README.md: course-counts ok" in out and "dynamics/identification/README.md: describe-ja ok" in out
