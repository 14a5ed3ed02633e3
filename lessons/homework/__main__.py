"""python -m lessons.homework: the teacher's commands (the class's code, the variants, the grading).

    python -m lessons.homework code --secret-file F --set NAME
    python -m lessons.homework variants --secret-file F --set NAME --students ROSTER [--json]
    python -m lessons.homework grade --secret-file F --set NAME --csv OUT DIR [--students ROSTER]

ROSTER: one student id a line (blank lines and lines starting with # are skipped). Bad input is named
on stderr; a missing or empty secret, an unknown set: a message and status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from dynamics import GLOSSARY

from . import gradebook
from .keys import HomeworkError, check_student, make_code, read_secret, set_key
from .sets import HomeworkSet, load
from .validate import validate
from .variants import variant


def _unit(name: str) -> str:
    unit = GLOSSARY[name].unit
    return "" if unit in ("", "1", "-") else unit


def _warn(message: str) -> None:
    print(message, file=sys.stderr)


def read_roster(path: str) -> list[str]:
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise HomeworkError(f"cannot read the roster {path}: {err}") from None
    out: list[str] = []
    for number, line in enumerate(lines, 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            student = check_student(line)
        except HomeworkError as err:
            _warn(f"{path}:{number}: {line.strip()[:40]!r} is not a student id ({err}); skipped")
            continue
        if student not in out:
            out.append(student)
    return out


def _set_and_key(args: argparse.Namespace) -> tuple[HomeworkSet, bytes]:
    secret = read_secret(args.secret_file)
    hs = load(args.set)
    problems = validate(hs)
    if problems:
        raise HomeworkError(f"{hs.source}: " + "; ".join(problems))
    return hs, set_key(secret, hs.name)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m lessons.homework", description=(__doc__ or "").split("\n")[0]
    )
    sub = parser.add_subparsers(dest="command", required=True)
    for name, what in (
        ("code", "print the code to give the class (the set's name and key, never the secret)"),
        ("variants", "print each student's variant"),
        ("grade", "grade a folder of submissions into a CSV for Moodle and a class summary"),
    ):
        p = sub.add_parser(name, help=what, description=what)
        p.add_argument("--secret-file", required=True, help="a file holding the teacher's secret (keep it)")
        p.add_argument("--set", required=True, help="a built-in set (torques, derivation) or a TOML file")
        if name == "variants":
            p.add_argument("--students", required=True, help="the roster: one student id a line")
            p.add_argument("--json", action="store_true", help="JSON instead of text sheets")
        if name == "grade":
            p.add_argument("--csv", required=True, help="the CSV to write (the summary goes beside it)")
            p.add_argument("--students", help="a roster: students not on it are named on stderr")
            p.add_argument("folder", metavar="DIR", help="the folder of submission files")
    args = parser.parse_args(argv)
    try:
        hs, key = _set_and_key(args)
        if args.command == "code":
            code = make_code(hs.name, key)
            print(code)
            print(f"Students type this code in the Homework tab, or open http://HOST:PORT/homework/{code}/ID")
        elif args.command == "variants":
            variants = [variant(hs, key, s).to_dict() for s in read_roster(args.students)]
            if args.json:
                print(json.dumps(variants, ensure_ascii=False, indent=1))
            else:
                for v in variants:
                    print(f"== {v['student']}: {hs.title}")
                    for ex in v["exercises"]:
                        values = ", ".join(
                            f"{n} = {x:g} {_unit(n)}".rstrip() for n, x in ex["values"].items()
                        )
                        print(f"- {ex['id']}: {ex['prompt']}" + (f" ({values})" if values else ""))
        else:
            roster = set(read_roster(args.students)) if args.students else None
            results = gradebook.grade(hs, key, Path(args.folder), _warn, roster)
            out = Path(args.csv)
            gradebook.write_csv(out, hs, results)
            rows = gradebook.summary(hs, results)
            table = gradebook.summary_table(rows, len(results))
            out.with_name(out.stem + "-summary.md").write_text(table, encoding="utf-8")
            gradebook.summary_plot(
                rows, out.with_name(out.stem + "-summary.png"), f"{hs.title} ({len(results)})"
            )
            print(table, end="")
            print(f"Wrote {out} ({len(results)} students) and its summary beside it.")
    except HomeworkError as err:
        _warn(f"error: {err}")
        return 2
    except OSError as err:
        _warn(f"error: {err}")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
