"""``python -m app``: serve the 2R dynamics app on http://127.0.0.1:8080 (see ``--help``)."""

from __future__ import annotations

import argparse
import sys
import time

from .server import start


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="python -m app",
        description="Serve the 2R robot dynamics teaching app in the browser.",
    )
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to listen on (default 127.0.0.1, this machine only; 0.0.0.0 for a classroom)",
    )
    parser.add_argument("--port", type=int, default=8080, help="port (default 8080)")
    parser.add_argument(
        "--shared",
        action="store_true",
        help="one arm for every tab: a lecture screen mirrored to the students' devices",
    )
    parser.add_argument("--verbose", action="store_true", help="log viser's connections")  # fmt: skip
    args = parser.parse_args(argv)
    if not 1 <= args.port <= 65535:
        parser.error(f"--port must be between 1 and 65535, got {args.port}")
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        app = start(args.host, args.port, shared=args.shared, verbose=args.verbose)
    except OSError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    shown = "127.0.0.1" if args.host in ("0.0.0.0", "::") else args.host
    mode = "shared: every tab controls the same arm" if args.shared else "each tab has its own arm"
    print(f"2R dynamics app on http://{shown}:{args.port}  ({mode}; Ctrl+C to stop)", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        app.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
