"""How long the checker takes on what students (and others) type, printed:
``python -m tests.benchmarks.lessons``.

The safety of the checker is structural -- a whitelisted grammar, bounds on length, depth, nodes and
exponents, nothing compiled or imported (the tests prove that) -- so its speed is a figure to watch, not a
test: on a loaded machine any wall-clock bound flakes. Printed, for a warm server: the hostile corpus
(every entry must be refused), legitimate but heavy formulas, every exercise's solution, honest checks
while a flood of hostile ones runs on other threads, and a cold process's import with its first refusal,
then with its first right answer (and what that answer was charged of the checker's CPU budget).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from lessons.checker import BUDGET, check
from lessons.course import catalog, solution, warm
from tests.benchmarks import results as recorded

EXERCISE = "potential.zG2"  # accepts theta1, theta2, l1, c2

CANARY = Path("/tmp/idm2r-lessons-canary")  # a file the hostile entries would create if they ran

HOSTILE = [
    "9**9**9**9",
    "9^9^9^9",
    "(9**9)**9",
    "2**99",
    "th1^th1",
    "th1^(1/3)",
    "th1^-1000",
    "((th1^6)^6)^6",
    "((((2^6)^6)^6)^6)^6",
    "10**1000000",
    "1e999999999",
    "9" * 400,
    "x" * 10_000_000,  # 10 MB
    "l1+" * 200,
    "*".join(["th1"] * 120),
    f"__import__('os').system('touch {CANARY}')",
    f'__import__("os").system("touch {CANARY}")',
    "().__class__.__bases__[0].__subclasses__()",
    "th1.__class__",
    "sin.__globals__",
    "l1.real",
    "lambda: 0",
    "lambda x: x",
    "(lambda: __import__('os'))()",
    "open('/etc/passwd').read()",
    "exec('import os')",
    "eval('1+1')",
    "compile('1', 'x', 'eval')",
    "globals()",
    "import os",
    "sympify('x')",
    "S('1')",
    "Symbol('x')",
    "N(pi, 10**9)",
    "factorial(10**9)",
    "th1 if 1 else 2",
    "[th1 for th1 in range(10**9)]",
    "{th1: 1}",
    "th1; import os",
    "th1\n__import__('os')",
    "th1 # comment",
    "a := 1",
    "th1 == th1",
    "`ls`",
    "$(ls)",
    "'a' * 10",
    "f'{1}'",
    "\x00",
    "\u202e th1",
    "(" * 1000 + "1" + ")" * 1000,
    "-" * 400 + "1",
    "sin(" * 100 + "th1" + ")" * 100,
    "(" * 31 + "th1" + ")" * 31,
    b"l1".decode() + "\\",
]


# Formulas that are legitimate but costly to expand: answered (wrongly) within the bound, not refused.
HEAVY = [
    "+".join(["(th1+th2)^6*(th1+th2)^6"] * 20),
    "(" + "+".join(["th1", "th2", "l1", "c2"] * 10) + ")^6",
    "sqrt(" + "*".join(["999983"] * 60) + ")",
    "cos(pi/65537) + sin(pi/257) + tan(pi/17)",
    "sin(sin(sin(sin(sin(sin(sin(sin(sin(sin(th1))))))))))",
]


def _timed(exercise: str, text: str) -> tuple[float, str]:
    t0 = time.perf_counter()
    r = check(exercise, text)
    return time.perf_counter() - t0, r.kind


def _line(label: str, seconds: list[float]) -> str:
    ms = [1e3 * s for s in seconds]
    return f"  {label:<44} median {statistics.median(ms):8.3f} ms   max {max(ms):8.3f} ms   ({len(ms)})"


def main() -> int:
    warm()
    solutions = [(ex.id, solution(ex.id).text) for lesson in catalog() for ex in lesson.exercises]
    for ex_id, text in solutions:  # answer keys built: the figures are a running server's
        check(ex_id, text)
    hostile = [_timed(EXERCISE, text) for text in HOSTILE]
    accepted = [
        HOSTILE[i][:40] for i, (_, kind) in enumerate(hostile) if kind not in ("refused", "syntax", "name")
    ]
    print(_line("hostile corpus, refused", [s for s, _ in hostile]))
    if accepted:
        print(f"  NOT refused: {accepted}")
    print(_line("heavy but legitimate formulas", [_timed(EXERCISE, text)[0] for text in HEAVY]))
    print(_line("every exercise's solution", [_timed(i, text)[0] for i, text in solutions]))
    good = ("kinetic-link1.E1", "(zz1 + n1^2 Ia1) thd1^2/2")
    with ThreadPoolExecutor(max_workers=4) as pool:
        flood = [pool.submit(check, EXERCISE, HOSTILE[i % len(HOSTILE)]) for i in range(4 * len(HOSTILE))]
        honest = [pool.submit(_timed, *good) for _ in range(40)]
        [f.result() for f in flood]
        print(_line("honest checks during a hostile flood", [f.result()[0] for f in honest]))
    code = (
        "import time; t = time.perf_counter(); import lessons; "
        "r = lessons.check('potential.zG2', '9**9**9**9'); print(r.kind, time.perf_counter() - t)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    kind, seconds = out.stdout.split()
    print(f"  {'cold process: import lessons + one refusal':<44} {1e3 * float(seconds):8.1f} ms ({kind})")
    code = (
        "import time; t = time.perf_counter(); import lessons; "
        "r = lessons.check('potential.zG2', 'l1*sin(theta1) + c2*sin(theta1+theta2)'); "
        "print(r.kind, time.perf_counter() - t, r.cpu)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    kind, seconds, cpu = out.stdout.split()
    print(
        f"  {'cold process: import lessons + a right one':<44} {1e3 * float(seconds):8.1f} ms ({kind}; "
        f"{1e3 * float(cpu):.1f} ms of CPU charged to the {1e3 * BUDGET:.0f} ms budget)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("lessons", main))
