"""``python -m app``: serve the 2R dynamics app on http://127.0.0.1:8080 (see ``--help``)."""

from __future__ import annotations

import argparse
import signal
import socket
import sys
import threading
import warnings

from .serving.jobs import default_workers  # light: worker processes import this module again

CLOSED_CONNECTION = r"Queued a \w+ on a closed connection"  # viser's words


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
    parser.add_argument(
        "--lecture",
        action="store_true",
        help="a lecture hall: the teacher's address (with a secret token) leads, every other tab follows "
        "read-only and may explore on its own",
    )
    parser.add_argument(
        "--token",
        help="with --lecture: the teacher's secret (at least 16 letters, digits, - or _; default: a new "
        "random one at each start)",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=default_workers(),
        help="processes for heavy work, e.g. the lab's trajectory design (default: cores - 1, at least 1)",
    )
    parser.add_argument(
        "--job-threads",
        action="store_true",
        help="run heavy work in threads of the server instead (to measure what that costs the others)",
    )
    from lessons.i18n import DEFAULT, LANGUAGES  # here: the job workers import this module again

    parser.add_argument(
        "--lang", choices=LANGUAGES, default=DEFAULT,
        help="the language of a page whose browser asks for none of ours, and of the shared/lecture screen "
        "(default en); each student's page follows its browser, ?lang=en|fr|de, or its selector",
    )  # fmt: skip
    parser.add_argument("--verbose", action="store_true", help="log viser's connections")  # fmt: skip
    args = parser.parse_args(argv)
    if not 1 <= args.port <= 65535:
        parser.error(f"--port must be between 1 and 65535, got {args.port}")
    if not 1 <= args.workers <= 64:
        parser.error(f"--workers must be between 1 and 64, got {args.workers}")
    if args.lecture and args.shared:
        parser.error("--lecture and --shared are two different modes: choose one")
    if args.token is not None:
        from .lecture import token_refusal  # here: a spawned job worker imports this module

        if not args.lecture:
            parser.error("--token is the teacher's secret of --lecture: add --lecture")
        why = token_refusal(args.token)
        if why is not None:
            parser.error(f"--token needs {why}")
    return args


def lan_address() -> str:
    """This machine's address on its network (what students type), or 127.0.0.1 if it has none.

    Connecting a UDP socket sends nothing; it only picks the interface that would route outwards."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        try:
            sock.connect(("10.255.255.255", 1))
            return str(sock.getsockname()[0])
        except OSError:
            return "127.0.0.1"


def addresses(host: str, port: int, token: str) -> tuple[str, str]:
    """(the students' address, the teacher's address) of a lecture served on ``host:port``."""
    shown = lan_address() if host in ("0.0.0.0", "::") else host
    shown = f"[{shown}]" if ":" in shown else shown
    base = f"http://{shown}:{port}"
    return (
        f"{base}/",
        f"{base}/teach/{token}",
    )  # the page there connects to its own path (app.serving.http_headers)


def main(argv: list[str] | None = None) -> int:
    from .server import start  # here, not at the top: a spawned job worker imports this module

    args = parse_args(argv)
    # A tab that closes while its view renders: viser drops what was queued for it and says so once
    # per tab. A hall leaving would fill the teacher's terminal with it (the connection tests check
    # that such views are closed and freed).
    warnings.filterwarnings("ignore", CLOSED_CONNECTION, UserWarning)
    # Ctrl+C, or SIGTERM (a service manager, a container, a benchmark): the same orderly stop, the job
    # worker processes included (a SIGTERM while starting stops the server as soon as it has started).
    stopping = threading.Event()
    signal.signal(signal.SIGTERM, lambda signum, frame: stopping.set())
    try:
        app = start(
            args.host, args.port, shared=args.shared, verbose=args.verbose,
            workers=args.workers, job_processes=not args.job_threads,
            lecture=args.lecture, token=args.token, language=args.lang,
        )  # fmt: skip
    except OSError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    shown = "127.0.0.1" if args.host in ("0.0.0.0", "::") else args.host
    mode = "shared: every tab controls the same arm" if args.shared else "each tab has its own arm"
    jobs = f"{args.workers} {'thread' if args.job_threads else 'process'}{'es' * (args.workers > 1)}"
    if app.lecture is not None:
        students, teacher = addresses(args.host, args.port, app.lecture.token)
        print(
            f"2R dynamics lecture (heavy work in {jobs}; Ctrl+C to stop)\n"
            f"  students open:  {students}\n"
            f"  teacher opens:  {teacher}\n"
            "  (keep the teacher's address to yourself: whoever opens it leads the lecture)",
            flush=True,
        )
    else:
        print(
            f"2R dynamics app on http://{shown}:{args.port}  ({mode}; heavy work in {jobs}; Ctrl+C to stop)",
            flush=True,
        )
    try:
        while not stopping.wait(3600):
            pass
    except KeyboardInterrupt:
        pass
    app.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
