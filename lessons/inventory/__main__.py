"""``python -m lessons.inventory``: the inventory's items, and a class's scores from its answers.

    python -m lessons.inventory [--json]                 # the items (JSON: id, prompt, choices, answer)
    python -m lessons.inventory score FILE.csv [--json]  # the scores of a CSV student,phase,item,choice

A wrong CSV is refused with the line that is wrong, on stderr, and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys

from . import VERSION, items, letter, read_csv, score
from .scoring import PHASES, RowError


def _items_json() -> dict:
    return {
        "items": [
            {"id": i.id, "prompt": i.prompt, "choices": [c.text for c in i.choices], "answer": i.answer}
            for i in items()
        ]
    }


def _print_items() -> None:
    print(f"The Manipulator Dynamics Concept Inventory, {VERSION}: {len(items())} items")
    for n, item in enumerate(items(), 1):
        print(f"\n{n}. [{item.topic}] {item.prompt}")
        for k, c in enumerate(item.choices):
            mark = "right" if k == item.answer else c.misconception
            print(f"   {letter(k)}. {c.text}  ({mark})")


def _fmt(x: float | None, unit: str = "") -> str:
    return "undefined" if x is None else f"{x:.2f}{unit}"


def _print_scores(result: dict) -> None:
    print(f"Inventory {VERSION}; over the students who took both tests:")
    print(f"pre {_fmt(result['pre_mean'], ' %')}, post {_fmt(result['post_mean'], ' %')}, ", end="")
    print(f"Hake's gain {_fmt(result['gain'])}")
    print("item: pre difficulty, post difficulty, discrimination")
    for item_id, row in result["items"].items():
        print(f"  {item_id}: {', '.join(_fmt(row[k]) for k in row)}")
    if result["misconceptions"]:
        print("misconceptions chosen (pre, post):")
        for name, n in result["misconceptions"].items():
            print(f"  {name}: {n['pre']}, {n['post']}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m lessons.inventory",
        description=f"The Manipulator Dynamics Concept Inventory ({VERSION}).",
    )
    parser.add_argument("--json", action="store_true", help="print the items as JSON")
    commands = parser.add_subparsers(dest="command")
    scorer = commands.add_parser("score", help="score a class's answers (CSV student,phase,item,choice)")
    scorer.add_argument("file", help="the CSV file")
    scorer.add_argument("--json", action="store_true", dest="score_json", help="print the scores as JSON")
    args = parser.parse_args(argv)
    if args.command is None:
        if args.json:
            print(json.dumps(_items_json(), ensure_ascii=False, indent=1))
        else:
            _print_items()
        return 0
    try:
        rows = read_csv(args.file)
    except RowError as err:
        print(f"{args.file}: {err}", file=sys.stderr)
        return 2
    except OSError as err:
        print(f"{args.file}: cannot be read ({err.strerror or err})", file=sys.stderr)
        return 2
    took = {phase: {r.student for r in rows if r.phase == phase} for phase in PHASES}
    alone = took["pre"] ^ took["post"]
    if alone:
        print(
            f"{len(alone)} student(s) took only one of the two tests: left out of the scores", file=sys.stderr
        )
    result = score(rows)
    if args.json or args.score_json:
        print(json.dumps(result, ensure_ascii=False, indent=1))
    else:
        _print_scores(result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
