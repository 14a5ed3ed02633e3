"""How this project drives Debian's Chromium headless: the flags, a free port. Shared by the browser tests
and the benchmarks, so both measure the same browser the same way.

The flags: no GPU on these machines (``--enable-unsafe-swiftshader`` gives software WebGL), no sandbox
(we run as root in a container), and no background networking (the machine's network is closed: the
browser's own update and sync connections would be refused, many at a time).
"""

from __future__ import annotations

import argparse
import shutil
import socket
from typing import Any

CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
]  # fmt: skip


def free_port() -> int:
    """A TCP port of 127.0.0.1 that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def chromium_path() -> str | None:
    """Debian's chromium on PATH, or None."""
    return shutil.which("chromium")


def browser_tools(parser: argparse.ArgumentParser) -> tuple[str, Any]:
    """(Debian's chromium, Playwright's ``sync_playwright``) for a benchmark, or ``parser.error`` saying
    what to install."""
    chromium = chromium_path()
    if chromium is None:
        parser.error("needs Debian's chromium: apt-get install -y chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        parser.error("needs Playwright, from the test extra: pip install -e '.[test]'")
    return chromium, sync_playwright
