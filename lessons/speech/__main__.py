"""``python -m lessons.speech --write`` | ``--check``: the spoken form of every equation the page shows.

--write  regenerate lessons/speech/{en,fr,de}.json with the Speech Rule Engine (needs node and npm)
--check  list every equation without speech and every stale entry (status 1); needs no node
"""

from __future__ import annotations

import argparse
import sys
import time

from . import build


def main(argv: list[str] | None = None) -> int:
    summary = (__doc__ or "").splitlines()[0]
    parser = argparse.ArgumentParser(prog="python -m lessons.speech", description=summary)
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--write", action="store_true", help="regenerate the data (node and npm)")
    what.add_argument("--check", action="store_true", help="list missing and stale speech (status 1)")
    args = parser.parse_args(argv)
    if args.write:
        start = time.perf_counter()
        try:
            written = build.write()
        except RuntimeError as err:
            print(err, file=sys.stderr)
            return 1
        for language, (n, size) in written.items():
            print(f"{build.HERE.name}/{language}.json: {n} equations, {size / 1024:.0f} KiB")
        print(f"{time.perf_counter() - start:.1f} s (the equations enumerated, SRE once for all)")
    found = build.problems()
    for line in found:
        print(line)
    print(f"{len(found)} problem(s)", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
