"""``python -m lessons.i18n update [--domain NAME]`` | ``check`` | ``stats``: the catalogues' upkeep.

update  extract every domain's texts (babel) and merge them into the French and German catalogues
check   list every text without a translation, or whose translation changes a placeholder (status 1)
stats   how many texts each catalogue has and how many are translated
"""

from __future__ import annotations

import argparse
import sys

from . import LANGUAGES
from .catalogues import DOMAINS, ROOT, domain, problems, read, template, update


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m lessons.i18n", description=(__doc__ or "").splitlines()[0]
    )
    parser.add_argument("command", choices=("update", "check", "stats"))
    parser.add_argument("--domain", action="append", help="only this domain (repeatable)")
    args = parser.parse_args(argv)
    try:
        chosen = [domain(name) for name in args.domain] if args.domain else list(DOMAINS)
    except KeyError as err:
        print(err.args[0], file=sys.stderr)
        return 2
    languages = LANGUAGES[1:]
    if args.command == "update":
        for d in chosen:
            for lang in languages:
                print(update(d, lang).relative_to(ROOT))
        return 0
    if args.command == "stats":
        for d in chosen:
            total = sum(1 for m in template(d) if m.id)
            done = []
            for lang in languages:
                cat = read(d, lang)
                n = (
                    0
                    if cat is None
                    else sum(
                        1
                        for m in cat
                        if m.id
                        and m.string
                        and not m.fuzzy
                        and all(m.string if isinstance(m.string, (list, tuple)) else [m.string])
                    )
                )
                done.append(f"{lang} {n}/{total}")
            print(f"{d.name:15} {'  '.join(done)}")
        return 0
    found = [p for d in chosen for lang in languages for p in problems(d, lang)]
    for line in found:
        print(line)
    print(f"{len(found)} problem(s)", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
