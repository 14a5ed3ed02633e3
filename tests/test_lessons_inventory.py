"""The concept inventory: its items load and are checked, its CLI prints them, and the scores of a small
hand-made class agree with an independent computation (the 0/1 matrices written out by hand, scipy's
pearsonr); every kind of wrong CSV is refused with its line and exit status 2."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from scipy.stats import pearsonr

from lessons import inventory
from lessons.concepts import MISCONCEPTIONS
from lessons.content import mistake_hints
from lessons.inventory import InventoryError, Row, RowError
from lessons.inventory.__main__ import main
from lessons.inventory.items import parse

# Three items whose keys the class below is written against: B, C and D are right.
KEYS = ("h-depends-on", "gravity-horizontal-plane", "coriolis-at-rest")

CLASS = """student,phase,item,choice
s1,pre,h-depends-on,B
s1,pre,gravity-horizontal-plane,A
s1,pre,coriolis-at-rest,D
s2,pre,h-depends-on,A
s2,pre,gravity-horizontal-plane,C
s2,pre,coriolis-at-rest,A
s3,pre,h-depends-on,C
s3,pre,gravity-horizontal-plane,a
s4,pre,h-depends-on,B
s4,pre,gravity-horizontal-plane,C
s4,pre,coriolis-at-rest,D
s5,pre,h-depends-on,A
s1,post,h-depends-on,B
s1,post,gravity-horizontal-plane,C
s1,post,coriolis-at-rest,D
s2,post,h-depends-on,B
s2,post,gravity-horizontal-plane,C
s2,post,coriolis-at-rest,B
s3,post,h-depends-on,A
s3,post,gravity-horizontal-plane,C
s3,post,coriolis-at-rest,D
s4,post,h-depends-on,B
s4,post,gravity-horizontal-plane,C
s4,post,coriolis-at-rest,D
"""

# By hand, students s1-s4 (s5 took the pre-test only), items in KEYS' order; s3 left the last one blank.
PRE = np.array([[1, 0, 1], [0, 1, 0], [0, 0, 0], [1, 1, 1]])
POST = np.array([[1, 1, 1], [1, 1, 0], [0, 1, 1], [1, 1, 1]])


def test_the_answer_keys_the_class_is_written_against():
    by_id = inventory.by_id()
    assert [inventory.letter(by_id[k].answer) for k in KEYS] == ["B", "C", "D"]


def test_every_item_has_one_right_choice_and_names_each_distractors_misconception():
    known = set(mistake_hints()) | set(MISCONCEPTIONS)
    assert inventory.VERSION == "v0, not yet validated"
    ids = [i.id for i in inventory.items()]
    assert len(ids) == len(set(ids))
    for item in inventory.items():
        assert item.choices[item.answer].misconception is None, item.id
        wrong = [c.misconception for k, c in enumerate(item.choices) if k != item.answer]
        assert all(m in known for m in wrong), (item.id, wrong)


def test_scores_of_a_small_class_against_an_independent_computation():
    by_id = inventory.by_id()
    result = inventory.score(inventory.read_csv_text(CLASS), tuple(by_id[k] for k in KEYS))
    pre, post = PRE.mean(axis=1) * 100, POST.mean(axis=1) * 100
    assert result["pre_mean"] == pytest.approx(pre.mean())
    assert result["post_mean"] == pytest.approx(post.mean())
    assert result["gain"] == pytest.approx((post.mean() - pre.mean()) / (100 - pre.mean()))
    total = POST.sum(axis=1)
    for j, k in enumerate(KEYS):
        row = result["items"][k]
        assert row["pre_difficulty"] == pytest.approx(PRE[:, j].mean())
        assert row["post_difficulty"] == pytest.approx(POST[:, j].mean())
        if np.ptp(POST[:, j]) == 0:  # everyone right after: the correlation is undefined
            assert row["discrimination"] is None
        else:
            assert row["discrimination"] == pytest.approx(pearsonr(POST[:, j], total)[0])
    assert result["misconceptions"] == {
        "absolute_for_relative": {"pre": 1, "post": 1},  # s2 before, s3 after (s5 is left out)
        "gravity_in_horizontal_plane": {"pre": 2, "post": 0},
        "gravity_ignored": {"pre": 0, "post": 1},
        "inertia_constant": {"pre": 1, "post": 0},
        "speed_for_acceleration": {"pre": 1, "post": 0},
    }
    assert set(result) == {"pre_mean", "post_mean", "gain", "items", "misconceptions"}


def test_nobody_took_both_gives_nulls_not_a_division_by_zero():
    result = inventory.score([Row("s", "pre", KEYS[0], 1)])
    assert result["pre_mean"] is None and result["gain"] is None
    assert result["items"][KEYS[0]] == {
        "pre_difficulty": None,
        "post_difficulty": None,
        "discrimination": None,
    }


def test_the_csv_written_reads_back_the_same():
    rows = inventory.read_csv_text(CLASS)
    again = inventory.read_csv_text(inventory.write_csv(rows))
    assert [(r.student, r.phase, r.item, r.choice) for r in again] == [
        (r.student, r.phase, r.item, r.choice) for r in rows
    ]


def test_score_refuses_rows_no_file_could_hold():
    with pytest.raises(RowError, match="no choice 7"):
        inventory.score([Row("s", "pre", KEYS[0], 7)])
    with pytest.raises(RowError, match="twice"):
        inventory.score([Row("s", "pre", KEYS[0], 1), Row("s", "pre", KEYS[0], 2)])


@pytest.mark.parametrize(
    "text, line, words",
    [
        ("", 1, "empty"),
        ("student,phase,question,choice\n", 1, "header must be student,phase,item,choice"),
        ("student,phase,item,choice\ns1,pre,nowhere,A\n", 2, "no item 'nowhere'"),
        (
            "student,phase,item,choice\ns1,pre,h-depends-on,A\ns1,during,h-depends-on,A\n",
            3,
            "'pre' or 'post'",
        ),
        ("student,phase,item,choice\ns1,pre,gravity-horizontal-plane,D\n", 2, "choices A, B, C"),
        ("student,phase,item,choice\ns1,pre,h-depends-on,1\n", 2, "the choice is '1'"),
        ("student,phase,item,choice\ns1,pre,h-depends-on\n", 2, "expected 4 fields"),
        ("student,phase,item,choice\n,pre,h-depends-on,A\n", 2, "id is empty"),
        (
            "student,phase,item,choice\ns1,pre,h-depends-on,A\n\ns1,post,h-depends-on,B\ns1,pre,h-depends-on,B\n",
            5,
            "second time in the pre-test \\(first on line 2\\)",
        ),
    ],
)
def test_a_wrong_csv_names_its_line_on_stderr_and_exits_2(tmp_path, capsys, text, line, words):
    path = tmp_path / "class.csv"
    path.write_text(text, encoding="utf-8")
    assert main(["score", str(path), "--json"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert f"line {line}:" in err
    assert re.search(words, err), err


def test_a_missing_or_binary_file_is_refused_in_words(tmp_path, capsys):
    assert main(["score", str(tmp_path / "none.csv")]) == 2
    assert "cannot be read" in capsys.readouterr().err
    (tmp_path / "bin.csv").write_bytes(b"\xff\xfe\x00garbage")
    assert main(["score", str(tmp_path / "bin.csv")]) == 2
    assert "not UTF-8" in capsys.readouterr().err


def test_the_cli_prints_the_items_and_a_class_scores_as_json(tmp_path):
    path = tmp_path / "class.csv"
    path.write_text(CLASS, encoding="utf-8")
    run = [sys.executable, "-m", "lessons.inventory"]
    listed = json.loads(subprocess.run([*run, "--json"], capture_output=True, check=True, text=True).stdout)
    assert listed == {
        "items": [
            {"id": i.id, "prompt": i.prompt, "choices": [c.text for c in i.choices], "answer": i.answer}
            for i in inventory.items()
        ]
    }
    scored = subprocess.run([*run, "score", str(path), "--json"], capture_output=True, check=True, text=True)
    assert json.loads(scored.stdout) == json.loads(json.dumps(inventory.score(inventory.read_csv(path))))
    assert "1 student(s) took only one" in scored.stderr


def _item(prompt: str, *choices: str) -> str:
    head = f'[[item]]\nid = "x"\ntopic = "t"\nprompt = "{prompt}"\n'
    return head + "".join(f"[[item.choice]]\n{c}\n" for c in choices)


@pytest.mark.parametrize(
    "text, words",
    [
        (_item("p", 'text = "a"', 'text = "b"'), "exactly one choice is right"),
        (
            _item("p", 'text = "a"', 'text = "b"\nmisconception = "made_up"'),
            "unknown misconception 'made_up'",
        ),
        (_item("p <b>", 'text = "a"', 'text = "b"\nmisconception = "sign"'), "plain text"),
        (_item("p", 'text = "a"', 'text = "a"\nmisconception = "sign"'), "two choices read the same"),
    ],
)
def test_a_broken_inventory_file_names_the_item_and_the_problem(text, words):
    with pytest.raises(InventoryError, match=words):
        parse(text)


def _right_text(item_id: str) -> str:
    item = inventory.by_id()[item_id]
    return item.choices[item.answer].text


def test_the_items_right_answers_hold_in_the_model():
    """What the right choices claim, checked against dynamics (one derivation, many views)."""
    import dynamics
    from dynamics.model.base_params import base_parameters_of, random_states, stacked_regressor

    p, rng = dynamics.Params(), np.random.default_rng(5)
    q, qd, qdd = random_states(40, rng)
    names = dynamics.parameter_names("standard")
    W = stacked_regressor(q, qd, qdd, p, "standard")
    assert "appears nowhere" in _right_text("m1-unidentifiable") and not W[:, names.index("m1")].any()
    vf = dynamics.parameter_names("vertical_friction")
    W_flat = stacked_regressor(q, qd, qdd, dynamics.Params(g=0.0), "vertical_friction")
    assert [vf[j] for j in base_parameters_of(W_flat, vf).dependent] == ["MXa"]
    assert _right_text("identification-horizontal").startswith("MXa")
    E = dynamics.kinetic_energy(q, qd, p)
    np.testing.assert_allclose(dynamics.kinetic_energy(q, 2 * qd, p), 4 * E, rtol=1e-12)
    assert "multiplied by 4" in _right_text("kinetic-energy-speed-doubles")
    H = dynamics.inertia_matrix(q, p)
    H_more = dynamics.inertia_matrix(q, dynamics.Params(Ia1=2 * p.Ia1))
    np.testing.assert_allclose(H_more[..., 0, 0] - H[..., 0, 0], p.n1**2 * p.Ia1, rtol=1e-9)
    assert _right_text("rotor-reflected-inertia") == "n1² Ia1"
    spin = np.column_stack([q[:, 0], q[:, 1]]), np.column_stack([qd[:, 0], 0 * qd[:, 0]]), np.zeros((40, 2))
    centrifugal = dynamics.breakdown(*spin, p, gravity=False, friction=False)["coriolis"][:, 1]
    np.testing.assert_allclose(centrifugal, p.l1 * p.mx2 * np.sin(q[:, 1]) * qd[:, 0] ** 2, rtol=1e-9)
    at_rest = dynamics.breakdown(q, np.zeros((40, 2)), qdd, p)["friction"][:, 0]
    np.testing.assert_allclose(at_rest, p.o1)
    assert "o1 alone" in _right_text("friction-at-rest")
    backwards = dynamics.breakdown(q, -np.abs(qd), qdd, dynamics.Params(o1=0.0, Fv1=0.0))["friction"][:, 0]
    assert (backwards < 0).all() and _right_text("coulomb-direction").startswith("Negative")
    # Joint 1 held still: Ja, Fs1, Fv1 unexcited, MXa's column a multiple of o1's (the rank drops by 4).
    still = np.column_stack([np.full(40, 0.3), q[:, 1]]), qd * [0, 1], qdd * [0, 1]
    W_still = stacked_regressor(*still, p, "vertical_friction")
    assert (
        base_parameters_of(W_still, vf).rank
        == base_parameters_of(stacked_regressor(q, qd, qdd, p, "vertical_friction"), vf).rank - 4
    )
    assert base_parameters_of(W_still[:, [vf.index("MXa"), vf.index("o1")]], ("MXa", "o1")).rank == 1
    assert {"Ja", "Fs1", "Fv1", "MXa"} <= {
        w.strip(",.'s") for w in _right_text("identification-excitation").split()
    }
