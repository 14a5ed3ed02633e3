"""Homework: variants drawn per student, numbers marked against the derivation, the teacher's commands."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from dynamics import parameter_names, parameter_vector
from dynamics.model import symbols as s
from dynamics.model.consistency import check_consistency
from dynamics.model.derivation import derive
from lessons.homework import HomeworkError, keys, load, mark, parse_set, variant
from lessons.homework.__main__ import main
from lessons.homework.validate import validate

SECRET = b"a teacher's secret for the tests"
ROSTER = [f"s{n:04d}" for n in range(40)]
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def torques():
    return load("torques")


@pytest.fixture(scope="module")
def key(torques):
    return keys.set_key(SECRET, torques.name)


@pytest.fixture(scope="module")
def variants(torques, key):
    return {student: variant(torques, key, student) for student in ROSTER}


def _derived(name: str):
    """The derivation's expression of a torques quantity (sympy), independent of dynamics' kernels."""
    d = derive()
    table = {"H[1,1]": d["H"][0, 0], "H[1,2]": d["H"][0, 1], "H[2,2]": d["H"][1, 1]}
    table |= {"gravity[1]": d["gravity"][0], "gravity[2]": d["gravity"][1]}
    table |= {"Gamma[1]": d["Gamma"][0], "Gamma[2]": d["Gamma"][1]}
    return table[name]


def test_the_torques_set_has_the_issue_ids_and_lists_every_value_the_derivation_uses(torques):
    ids = ("gamma1", "gamma2", "H11", "H12", "H22", "G1", "G2")
    assert set(torques.ids) == {f"torques.{i}" for i in ids}
    for ex in torques.exercises:
        used = {sym.name for sym in _derived(ex.quantity).free_symbols}
        assert set(ex.values) == used, ex.id
    assert validate(torques) == []


def test_a_variant_is_the_same_for_the_same_inputs_and_differs_between_students(torques, key, variants):
    again = variant(torques, key, "s0007")
    assert again == variants["s0007"]
    other_key = keys.set_key(b"another teacher", torques.name)
    assert variant(torques, other_key, "s0007") != again
    arms = {tuple(v.asked[0].arm.values) for v in variants.values()}  # type: ignore[union-attr]
    assert len(arms) == len(ROSTER)
    # Spread: each drawn value covers its range (40 students), not a cluster.
    for name, lo, hi in (("q1", -np.pi, np.pi), ("m2", 0.2, 1.5), ("qdd2", -5.0, 5.0)):
        x = np.array([v.asked[0].arm.value(name) for v in variants.values()])  # type: ignore[union-attr]
        assert x.min() < lo + 0.25 * (hi - lo) and x.max() > hi - 0.25 * (hi - lo), name


def test_every_variant_is_a_robot_that_can_exist(variants):
    names = parameter_names("vertical_friction")
    for v in variants.values():
        p = v.asked[0].arm.params  # type: ignore[union-attr]
        assert check_consistency(names, parameter_vector(p, "vertical_friction"), p.l1).physical
        assert p.zz1 > p.mx1**2 / p.m1 and p.zz2 > p.mx2**2 / p.m2


def test_the_right_numbers_are_the_derivations_at_the_shown_values(variants):
    for v in list(variants.values())[:8]:
        for a in v.asked:
            shown = dict(a.values)
            expr = _derived(a.exercise.quantity).subs(
                {getattr(s, n): sp.Float(x, 30) for n, x in shown.items()}
            )
            assert float(expr) == pytest.approx(a.answer, rel=1e-12), (v.student, a.exercise.id)


def test_numbers_within_the_tolerance_are_right_and_outside_are_not(torques, variants):
    v = variants["s0001"]
    exact = {a.exercise.id: a.answer for a in v.asked}
    inside = mark(torques, v, {i: f"{x * (1 + 0.9e-3):.9g}" for i, x in exact.items()})
    assert {m.status for m in inside.marks.values()} == {"right"}
    assert inside.total(torques) == len(torques.ids)
    for i, x in exact.items():  # one at a time: all of them off by as much would follow through
        outside = mark(torques, v, {i: f"{x * (1 + 1.1e-3):.9g}"})
        assert outside.marks[i].status == "wrong" and outside.total(torques) == 0


def test_a_slip_in_H11_followed_into_gamma1_is_follow_through_and_says_which_answer(torques, variants):
    v = variants["s0002"]
    answers = {a.exercise.id: f"{a.answer:.8g}" for a in v.asked}
    H11, G1 = v.get("torques.H11").answer, v.get("torques.G1").answer
    qdd1 = v.get("torques.gamma1").arm.value("qdd1")  # type: ignore[union-attr]
    wrong_H11, wrong_G1 = 1.5 * H11, G1 - 0.3
    answers["torques.H11"], answers["torques.G1"] = f"{wrong_H11:.8g}", f"{wrong_G1:.8g}"
    # Γ1 recomputed by hand from the derivation with the student's H11 and G1 in place.
    d = derive()
    shown = {getattr(s, n): x for n, x in v.get("torques.gamma1").values}
    by_hand = float(
        (d["Gamma"][0] + (wrong_H11 - d["H"][0, 0]) * s.qdd1 + (wrong_G1 - d["gravity"][0])).subs(shown)
    )
    answers["torques.gamma1"] = f"{by_hand:.8g}"
    m = mark(torques, v, answers).marks["torques.gamma1"]
    assert m.status == "follow-through" and m.credit == torques.follow_through
    assert m.used == ("torques.H11", "torques.G1") and "torques.H11 = " in m.message
    assert qdd1 != 0
    # With the right H11 and G1 the same number is simply wrong.
    right_before = {**answers, "torques.H11": f"{H11:.8g}", "torques.G1": f"{G1:.8g}"}
    assert mark(torques, v, right_before).marks["torques.gamma1"].status == "wrong"


def test_typical_mistakes_get_the_lessons_hints(torques, variants):
    from dynamics import idm

    v = variants["s0003"]
    a = v.get("torques.gamma1")
    (q, qd, qdd), p = a.arm.state, a.arm.params  # type: ignore[union-attr]
    cases = {
        "missing_friction": idm(q, qd, qdd, p, friction=False)[0],
        "calculator_degrees": idm(q * np.pi / 180, qd, qdd, p)[0],
        "n1_not_squared": idm(q, qd, qdd, p.replace(n1=np.sqrt(p.n1)))[0],
        "sign": -a.answer,
    }
    told = [n for n, x in cases.items() if abs(x - a.answer) > 3 * torques.tolerance * abs(a.answer)]
    assert len(told) >= 3  # a mistake that changes Γ1 by less than the tolerance cannot be told
    for name in told:
        x = cases[name]
        m = mark(torques, v, {"torques.gamma1": f"{x:.8g}"}).marks["torques.gamma1"]
        assert (m.status, m.mistake) == ("mistake", name)
        assert m.message


@pytest.mark.parametrize(
    "text", ["__import__('os').system('ls')", "9**9**9**9", "theta1", "1" * 600, "1/0", "(", "sqrt(-1)"]
)
def test_hostile_or_broken_numbers_are_refused_in_words(torques, variants, text):
    m = mark(torques, variants["s0004"], {"torques.H11": text}).marks["torques.H11"]
    assert m.status == "unread" and m.credit == 0 and m.message


def test_codes_round_trip_and_refuse_typos():
    key = keys.set_key(SECRET, "torques")
    code = keys.make_code("torques", key)
    assert keys.read_code(code) == ("torques", key) and keys.read_code(f" {code.lower()} ") == (
        "torques",
        key,
    )
    broken = code[:-3] + ("A" if code[-3] != "A" else "B") + code[-2:]
    for bad in (broken, code[:-1], "torques", "", "x" * 500, None, "Torques!" + code[7:]):
        with pytest.raises(HomeworkError):
            keys.read_code(bad)
    assert SECRET.decode() not in code


def test_a_teachers_set_file_is_checked_with_the_file_and_field_named(tmp_path):
    with pytest.raises(HomeworkError, match=r"mine\.toml: .*quantity"):
        parse_set(
            'name = "mine"\n[[exercise]]\nid = "mine.a"\nquantity = "Gamma[3]"\nvalues = []', "mine.toml"
        )
    hs = parse_set('name = "mine"\n[[exercise]]\nid = "mine.a"\nquantity = "Gamma[1]"\nvalues = ["q1"]', "x")
    assert any("not listed in its values" in p for p in validate(hs))


# -- the commands --------------------------------------------------------------------------------------


@pytest.fixture()
def teacher(tmp_path):
    (tmp_path / "secret").write_bytes(SECRET + b"\n")
    (tmp_path / "roster.txt").write_text("# class 1\ns0001\n\ns0002\nnot an id!\ns0003\n", encoding="utf-8")
    return tmp_path


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_variants_json_lists_each_student_with_values(teacher, capsys, variants):
    code, out, err = _run(
        capsys, "variants", "--secret-file", str(teacher / "secret"), "--set", "torques",
        "--students", str(teacher / "roster.txt"), "--json",
    )  # fmt: skip
    assert code == 0 and "not an id!" in err
    data = json.loads(out)
    assert [d["student"] for d in data] == ["s0001", "s0002", "s0003"]
    assert {d["set"] for d in data} == {"torques"}
    first = data[0]["exercises"][0]
    assert set(first) == {"id", "prompt", "values"}
    assert first["values"] == dict(variants["s0001"].get(first["id"]).values)


@pytest.mark.parametrize("secret", [None, b"", b"  \n"])
def test_a_missing_or_empty_secret_is_a_clear_error(teacher, capsys, secret):
    path = teacher / "nosecret"
    if secret is not None:
        path.write_bytes(secret)
    code, out, err = _run(capsys, "code", "--secret-file", str(path), "--set", "torques")
    assert code == 2 and out == "" and "secret" in err and "Traceback" not in err


def _submit(
    folder: Path, name: str, student: object, answers: object, set_name: str = "torques", **more
) -> None:
    (folder / name).write_text(json.dumps({"set": set_name, "student": student, "answers": answers, **more}))


def test_grade_regrades_from_the_answers_and_writes_the_moodle_csv(teacher, capsys, torques, key, variants):
    subs = teacher / "subs"
    subs.mkdir()
    right = lambda st: {a.exercise.id: f"{a.answer:.7g}" for a in variants[st].asked}  # noqa: E731
    _submit(subs, "a.json", "s0001", right("s0001"), score=0, grade="F")  # claims nothing: ignored
    claimed = {i: "1" for i in torques.ids}
    _submit(subs, "b.json", "s0002", claimed, score=100, Total=7)  # a claimed grade is not a grade
    _submit(subs, "c.json", "s0003", right("s0001"))  # copied from s0001: wrong for s0003's own variant
    _submit(subs, "d.json", "s0099", right("s0099") if "s0099" in variants else {"torques.H11": "1"})
    _submit(subs, "e.json", "s0004", right("s0004"), set_name="derivation")  # another set: graded as torques
    (subs / "f.json").write_text("{not json")
    (subs / "g.json").write_text(json.dumps({"student": "x y", "answers": {}}))
    (subs / "h.json").write_text(json.dumps(["a list"]))
    (subs / "i.json").write_bytes(b"\xff\xfe\x00")
    out_csv = teacher / "grades.csv"
    code, out, err = _run(
        capsys, "grade", "--secret-file", str(teacher / "secret"), "--set", "torques", "--csv", str(out_csv),
        "--students", str(teacher / "roster.txt"), str(subs),
    )  # fmt: skip
    assert code == 0
    for name in ("f.json", "g.json", "h.json", "i.json"):
        assert any(line.startswith(name) and "skipped" in line for line in err.splitlines()), name
    assert "e.json: a submission for set 'derivation'" in err and "s0099 is not on the roster" in err
    with out_csv.open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["ID number", *torques.ids, "Total"]
    by_id = {r["ID number"]: r for r in rows}
    assert set(by_id) == {"s0001", "s0002", "s0003", "s0004", "s0099"}
    assert float(by_id["s0001"]["Total"]) == len(torques.ids) == float(by_id["s0004"]["Total"])
    assert float(by_id["s0002"]["Total"]) == 0 and float(by_id["s0003"]["Total"]) == 0
    assert all(float(by_id["s0001"][i]) == 1 for i in torques.ids)
    table = (teacher / "grades-summary.md").read_text(encoding="utf-8")
    assert "| torques.H11 | 40% |" in table and table in out
    png = (teacher / "grades-summary.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    # Grading again gives the same file: the grade is a function of the answers.
    first = out_csv.read_text()
    assert _run(capsys, "grade", "--secret-file", str(teacher / "secret"), "--set", "torques",
                "--csv", str(out_csv), str(subs))[0] == 0  # fmt: skip
    assert out_csv.read_text() == first


def test_the_command_runs_as_a_module(teacher):
    argv = ["code", "--secret-file", str(teacher / "secret"), "--set", "torques"]
    r = subprocess.run(
        [sys.executable, "-m", "lessons.homework", *argv],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    code = r.stdout.split()[0]
    assert keys.read_code(code) == ("torques", keys.set_key(SECRET, "torques"))


def test_hostile_formulas_get_the_parsers_refusal_and_nothing_runs(tmp_path):
    hs = load("derivation")
    v = variant(hs, keys.set_key(SECRET, hs.name), "s0001")
    canary = tmp_path / "ran"
    hostile = f"__import__('os').system('touch {canary}')"
    marks = mark(
        hs, v, {"derivation.zG2": hostile, "derivation.U": "9**9**9**9", "derivation.G1": "x" * 10_000}
    )
    for exercise_id in ("derivation.zG2", "derivation.U", "derivation.G1"):
        m = marks.marks[exercise_id]
        assert m.status == "unread" and m.credit == 0 and m.message, exercise_id
    assert lessons_check_message("potential.U", "9**9**9**9") == marks.marks["derivation.U"].message
    assert not canary.exists()


def lessons_check_message(exercise_id: str, text: str) -> str:
    import lessons

    return lessons.check(exercise_id, text).message


def test_a_formula_exercise_may_draw_what_is_asked_per_student():
    text = 'name = "mine"\n[[exercise]]\nid = "mine.part"\nlessons = ["idm.gravity1", "idm.coriolis1"]\n'
    hs = parse_set(text, "mine.toml")
    key = keys.set_key(SECRET, hs.name)
    picked = {s_id: variant(hs, key, s_id).asked[0].lesson for s_id in ROSTER}
    assert set(picked.values()) == {"idm.gravity1", "idm.coriolis1"}
    import lessons

    for s_id, lesson in list(picked.items())[:6]:
        right = {"mine.part": lessons.solution(lesson).text}
        assert mark(hs, variant(hs, key, s_id), right).marks["mine.part"].status == "right"
