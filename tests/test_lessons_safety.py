"""Typed answers are hostile until proven otherwise: each of these is refused, executing nothing.

A lecture server is shared by a class. The checker reads the text with a whitelisted grammar and never
compiles, evaluates or imports anything from it: an audit hook watches for compile/exec, processes,
file access and imports during the checks. How long the checks take is a figure, not a test:
``python -m tests.benchmarks.lessons`` prints it for the same corpus. What is tested is that the checker's
budget charges a text only its own work: right answers checked first in a fresh process, with CPU-bound
processes beside it, are accepted.
"""

from __future__ import annotations

import contextlib
import json
import subprocess
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import lessons
from lessons.checker import BUDGET
from lessons.content import exercises
from tests.benchmarks.lessons import CANARY, EXERCISE, HEAVY, HOSTILE


@pytest.fixture(scope="module")
def warm():
    """Load everything once (answer keys, printers), so the timings below are those of a running server."""
    lessons.warm()
    for lesson in lessons.catalog():
        for ex in lesson.exercises:
            lessons.check(ex.id, lessons.solution(ex.id).text)
    yield


class _Audit:
    """Records the audit events that would mean the text was run: compile, exec, processes, files."""

    WATCH = (
        "compile",
        "exec",
        "os.system",
        "os.exec",
        "os.posix_spawn",
        "subprocess.Popen",
        "open",
        "import",
    )

    def __init__(self) -> None:
        self.active = False
        self.events: list[tuple[str, str]] = []
        self.thread: int | None = None

    def __call__(self, event: str, args: tuple) -> None:
        if self.active and threading.get_ident() == self.thread and event.startswith(self.WATCH):
            self.events.append((event, repr(args)[:120]))


_AUDIT = _Audit()
sys.addaudithook(_AUDIT)  # cannot be removed; inert unless active


def _checked(text: str, exercise: str = EXERCISE):
    _AUDIT.events.clear()
    _AUDIT.thread = threading.get_ident()
    _AUDIT.active = True
    try:
        result = lessons.check(exercise, text)
    finally:
        _AUDIT.active = False
    return result, list(_AUDIT.events)


def _id(text: str) -> str:
    return repr(text[:40]) + (f"..({len(text)})" if len(text) > 40 else "")


@pytest.mark.parametrize("text", HOSTILE, ids=_id)
def test_hostile_input_is_refused_without_running_anything(warm, text):
    result, events = _checked(text)
    assert not result.ok
    assert result.kind in ("refused", "syntax", "name"), result
    assert result.message and len(result.message) < 400
    assert events == [], events
    assert not CANARY.exists()


@pytest.mark.parametrize("text", HEAVY, ids=_id)
def test_heavy_but_legitimate_formulas_are_answered(warm, text):
    result, events = _checked(text)
    assert result.kind == "wrong" and result.latex  # read and judged, not refused for its size
    assert events == []


def test_the_audit_hook_would_see_an_eval():
    _AUDIT.events.clear()
    _AUDIT.thread = threading.get_ident()
    _AUDIT.active = True
    try:
        eval("1 + 1")  # the very thing the checker must never do with a student's text
    finally:
        _AUDIT.active = False
    assert [e for e, _ in _AUDIT.events][:2] == ["compile", "exec"]


def test_the_worst_cases_are_refused_before_building_anything(warm):
    for text in ("9**9**9**9", "x" * 10_000_000, f"__import__('os').system('touch {CANARY}')", "lambda x: x"):
        result, _ = _checked(text)
        assert result.kind == "refused" and result.latex == "", (text, result)


def test_a_refusal_works_on_a_cold_server():
    code = "import lessons; print(lessons.check('potential.zG2', '9**9**9**9').kind)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=Path(__file__).parents[1]
    )
    assert out.stdout.split() == ["refused"], out.stderr


def test_refusing_hostile_text_loads_no_maths():
    """The boundary: a fresh process imports lessons, reads an exercise and refuses every hostile text
    (by ``lessons.check`` and by a student's ``Progress``) without sympy ever being imported."""
    texts = [*HOSTILE[:-3], "x + l1", "l1 +", "Ja"]  # the 10 MB one needs no subprocess pipe
    code = (
        "import json, sys; import lessons; texts = json.loads(sys.stdin.read()); "
        "ex = lessons.exercise('potential.zG2'); ex.names_help; p = lessons.Progress(); "
        "kinds = {lessons.check(ex.id, t).kind for t in texts} | {p.check(ex.id, t).kind for t in texts}; "
        "print(json.dumps([sorted(kinds), sorted(m for m in sys.modules if m.split('.')[0] == 'sympy')]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], input=json.dumps(texts), capture_output=True, text=True,
        cwd=Path(__file__).parents[1], check=True,
    )  # fmt: skip
    kinds, sympy_modules = json.loads(out.stdout)
    assert set(kinds) <= {"refused", "syntax", "name"}
    assert sympy_modules == []


def test_legitimate_answers_run_nothing_either(warm):
    for lesson in lessons.catalog():
        for ex in lesson.exercises:
            result, events = _checked(lessons.solution(ex.id).text, ex.id)
            assert result.ok and events == [], (ex.id, events)


def test_other_students_keep_working_while_hostile_input_comes_in(warm):
    good = ("kinetic-link1.E1", "(zz1 + n1^2 Ia1) thd1^2/2")

    def hostile(i: int):
        return lessons.check(EXERCISE, HOSTILE[i % len(HOSTILE)])

    def honest(_: int):
        return lessons.check(*good).ok

    with ThreadPoolExecutor(max_workers=4) as pool:
        bad = [pool.submit(hostile, i) for i in range(4 * len(HOSTILE))]
        fine = [pool.submit(honest, i) for i in range(40)]
        assert all(not f.result().ok for f in bad)
        assert all(f.result() for f in fine)


def test_the_lessons_package_has_no_import_circle():
    """Every import between the modules of lessons (at the top or inside a function) goes one way."""
    import ast

    root = Path(__file__).parents[1] / "lessons"
    graph: dict[str, set[str]] = {}
    for path in root.glob("*.py"):
        name = path.stem
        deps = graph.setdefault(name, set())
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                if node.module:
                    deps.add(node.module.split(".")[0])
                else:
                    deps.update(a.name for a in node.names)
    graph = {k: {d for d in v if d in graph and d != "__init__"} for k, v in graph.items()}

    def cycle_from(start: str, node: str, seen: tuple[str, ...]) -> tuple[str, ...] | None:
        for nxt in graph[node]:
            if nxt == start:
                return (*seen, nxt)
            if nxt not in seen:
                found = cycle_from(start, nxt, (*seen, nxt))
                if found:
                    return found
        return None

    for module in graph:
        assert cycle_from(module, module, (module,)) is None, cycle_from(module, module, (module,))


@contextlib.contextmanager
def _busy(seconds: float, processes: int = 2):
    """CPU-bound processes beside the test, each stopping by itself after ``seconds`` at the latest."""
    burn = f"import time\nend = time.monotonic() + {seconds}\nwhile time.monotonic() < end: pass"
    burners = [subprocess.Popen([sys.executable, "-c", burn]) for _ in range(processes)]
    try:
        yield
    finally:
        for b in burners:
            b.kill()
            b.wait()


def _cold_checks(answers: list[tuple[str, str]]) -> list[dict]:
    """Check ``answers`` in turn in a fresh process (nothing loaded, no answer key built) while two
    CPU-bound processes run beside it, as a student's first checks on a busy machine."""
    code = (
        "import json, sys; import lessons\n"
        "out = []\n"
        "for exercise, text in json.loads(sys.stdin.read()):\n"
        "    r = lessons.check(exercise, text)\n"
        "    out.append({'id': exercise, 'kind': r.kind, 'message': r.message, 'cpu': r.cpu})\n"
        "print(json.dumps(out))"
    )
    with _busy(seconds=300):
        out = subprocess.run(
            [sys.executable, "-c", code], input=json.dumps(answers), capture_output=True, text=True,
            cwd=Path(__file__).parents[1], check=True, timeout=900,  # against a hang, not a bound
        )  # fmt: skip
    return json.loads(out.stdout)


def _assert_accepted_and_charged_only_for_the_text(results: list[dict]) -> None:
    refused = [(r["id"], r["kind"], r["message"]) for r in results if r["kind"] != "correct"]
    assert refused == []
    # What the budget was charged is the text's own work (milliseconds), none of the loading (imports:
    # half a second of CPU; an answer key: up to 2 s): a test with teeth on an idle machine too.
    charged = max(results, key=lambda r: r["cpu"])
    assert charged["cpu"] < BUDGET / 10, charged


def test_right_answers_are_accepted_first_in_a_fresh_process_on_a_busy_machine():
    """The README's example, then the right answers whose exercise loads the most (Newton-Euler's
    answer key takes 2 s), each the first check of its exercise in a process where nothing is loaded."""
    answers = [
        ("potential.zG2", "l1*sin(theta1) + c2*sin(theta1+theta2)"),  # the README's example
        ("newton-euler.omega2", "thd1 + thd2"),
        ("control.Kv", "2*zeta*omega"),
        ("kinetic-link1.E1", "(zz1 + n1^2 Ia1) thd1^2/2"),
    ]
    _assert_accepted_and_charged_only_for_the_text(_cold_checks(answers))


@pytest.mark.slow
def test_every_solution_is_accepted_first_in_a_fresh_process_on_a_busy_machine():
    answers = [(ex.id, lessons.solution(ex.id).text) for ex in exercises().values()]
    _assert_accepted_and_charged_only_for_the_text(_cold_checks(answers))
