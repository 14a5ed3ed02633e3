"""``python -m tests.figures [--check | --write] [--fast] [NAME ...]``: check or rewrite the figure blocks.

Status 0 when every block checked shows what the code computes (or was rewritten), 1 when one differs
(each named, with the figure that differs), 2 for a bad option or an unknown figure name.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence

from . import FIGURES, Sources
from .blocks import compare, write


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.figures", description=__doc__.splitlines()[0])
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="report the blocks that differ (the default)")
    mode.add_argument("--write", action="store_true", help="rewrite the blocks with what the code computes")
    ap.add_argument("--fast", action="store_true", help="leave out the slow figures (closed-loop runs)")
    ap.add_argument("names", nargs="*", help="only these figures (default: all)")
    a = ap.parse_args(argv)
    known = {f.name for f in FIGURES}
    unknown = sorted(set(a.names) - known)
    if unknown:
        ap.error(f"unknown figure(s): {', '.join(unknown)}; known: {', '.join(sorted(known))}")
    chosen = [f for f in FIGURES if (not a.names or f.name in a.names) and not (a.fast and f.slow)]
    sources, differ = Sources(), 0
    for f in chosen:
        start = time.perf_counter()
        text = f.compute(sources)
        took = time.perf_counter() - start
        if a.write:
            changed = write(f.file, f.name, text)
            print(f"{f.path}: {f.name} {'rewritten' if changed else 'unchanged'} ({took:.1f} s)")
            continue
        d = compare(f.file, f.path, f.name, text)
        if d is None:
            print(f"{f.path}: {f.name} ok ({took:.1f} s)")
        else:
            differ += 1
            print(d)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
