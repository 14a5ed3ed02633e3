"""Every HTTP response of the real server carries the policy; the teacher's page is served at its path;
a page asked for with another server's ``?websocket=`` is sent to this server's own (issue 28, item 5).

Over real sockets: http.client for the page requests (no redirect followed), websockets for an upgrade.
"""

from __future__ import annotations

import asyncio
import base64
import hashlib
import http.client
import logging
import re

import pytest
import viser
import websockets.asyncio.server as ws_server
import zstandard
from websockets.sync.client import connect

from app.server import start
from app.serving import http_headers
from tests.benchmarks.load import ready_client
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.waiting import until

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
TOKEN = "headers-test-token-Kq93zW"
NAMES = ("Content-Security-Policy", "X-Frame-Options", "X-Content-Type-Options", "Referrer-Policy")


@pytest.fixture(scope="module")
def lecture():
    a = start(port=free_port(), lecture=True, token=TOKEN)
    yield a
    a.stop()


def get(app, path: str, headers: dict[str, str] | None = None) -> http.client.HTTPResponse:
    conn = http.client.HTTPConnection("127.0.0.1", app.server.get_port(), timeout=30)
    conn.request("GET", path, headers=headers or {})
    response = conn.getresponse()
    response.body = response.read()  # type: ignore[attr-defined]
    conn.close()
    return response


def directives(csp: str) -> dict[str, list[str]]:
    return {d.split()[0]: d.split()[1:] for d in csp.split(";") if d.strip()}


def assert_guarded(headers) -> None:
    """The headers of one response: the policy once, as the page needs it and no looser."""
    for name in NAMES:
        assert len(headers.get_all(name) or []) == 1, f"{name}: {headers.get_all(name)}"
    assert headers["X-Frame-Options"] == "DENY"
    policy = directives(headers["Content-Security-Policy"])
    assert policy["connect-src"] == ["'self'", "data:"]  # no other host, no ws: or * wildcard
    assert policy["frame-ancestors"] == policy["object-src"] == policy["base-uri"] == ["'none'"]
    assert policy["default-src"] == ["'none'"]
    scripts = policy["script-src"]
    assert "'unsafe-inline'" not in scripts and "'self'" not in scripts and "'strict-dynamic'" not in scripts
    assert all(s.startswith("'sha256-") or s in ("'unsafe-eval'", "'wasm-unsafe-eval'") for s in scripts)


@pytest.mark.parametrize(
    "path, status",
    [
        ("/", 200),
        ("/index.html?x=1", 200),
        (f"/teach/{TOKEN}", 200),
        (f"/teach/{TOKEN}/", 200),
        ("/teach/not-the-token-at-all-x", 200),
        ("/no/such/file.js", 404),
        ("/%2e%2e/%2e%2e/etc/passwd", 404),
        ("/?websocket=ws://evil.example:9999/", 303),
    ],
)
def test_every_page_response_carries_the_policy(lecture, path, status):
    response = get(lecture, path)
    assert response.status == status
    assert_guarded(response.headers)


def test_a_websocket_upgrade_and_a_refused_one_carry_it_too(lecture):
    port = lecture.server.get_port()
    with connect(f"ws://127.0.0.1:{port}/", subprotocols=[f"viser-v{viser.__version__}"]) as ws:
        assert ws.response is not None and ws.response.status_code == 101
        policy = ws.response.headers.get_all("Content-Security-Policy")
        assert len(policy) == 1 and "frame-ancestors 'none'" in policy[0]
    # An upgrade websockets itself refuses (no key, an unknown version): its 4xx carries the headers.
    response = get(
        lecture, "/", {"Upgrade": "websocket", "Connection": "Upgrade", "Sec-WebSocket-Version": "7"}
    )
    assert 400 <= response.status < 500
    assert_guarded(response.headers)


def test_the_teachers_path_is_the_page_itself_and_names_no_token(lecture):
    page = get(lecture, "/", {"Accept-Encoding": "identity"})
    for path in (f"/teach/{TOKEN}", "/teach/a-wrong-token-follows-0"):
        teach = get(lecture, path, {"Accept-Encoding": "identity"})
        assert teach.headers["Content-Type"].startswith("text/html")
        assert teach.body == page.body and TOKEN.encode() not in teach.body  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    "path, location",
    [
        ("/?websocket=ws://evil.example:9999/", "/"),
        ("/?x=1&websocket=ws%3A%2F%2Fevil.example%3A9999", "/"),
        (f"/teach/{TOKEN}?websocket=ws://127.0.0.1:1/teach/{TOKEN}", f"/teach/{TOKEN}"),  # another port
        ("/?websocket=ws://HOST@evil.example/", "/"),  # the real host as user name, another server
        ("/?websocket=//evil.example/", "/"),  # scheme-relative
        ("/?websocket=ws://[::1", "/"),  # not an address at all
        ("//evil.example/?websocket=ws://evil.example/", "/evil.example/"),  # never an open redirect
    ],
)
def test_a_page_naming_another_servers_websocket_is_sent_to_this_ones(lecture, path, location):
    host = f"127.0.0.1:{lecture.server.get_port()}"
    response = get(lecture, path.replace("HOST", host))
    assert response.status == 303
    assert response.headers["Location"] == location
    assert "?" not in response.headers["Location"]


def test_a_page_naming_this_servers_own_websocket_is_served(lecture):
    host = f"127.0.0.1:{lecture.server.get_port()}"
    # What viser's client writes into the teacher's address bar, and the old teacher's link.
    for path in (
        f"/teach/{TOKEN}?websocket=ws://{host}/teach/{TOKEN}",
        f"/?websocket=ws://{host}/teach/{TOKEN}",
    ):
        assert get(lecture, path).status == 200


def test_the_teachers_page_leads_and_the_token_is_in_no_log(lecture, caplog, capfd):
    caplog.set_level(logging.INFO)
    assert get(lecture, f"/teach/{TOKEN}").status == 200
    assert get(lecture, f"/teach/{TOKEN}?websocket=ws://evil.example/").status == 303
    port = lecture.server.get_port()
    # The page at /teach/<token> connects to ws://HOST:PORT/teach/<token> (viser's client: the page's
    # own address, http -> ws): the server takes that socket for the teacher's.

    async def lead() -> None:
        client = await ready_client(f"ws://127.0.0.1:{port}/teach/{TOKEN}")
        try:
            assert lecture.lecture.counts()[0] == 1
        finally:
            await client.close()

    run_async(lead())
    assert until(lambda: lecture.lecture.counts() == (0, 0, 0), 30)
    out, err = capfd.readouterr()
    assert TOKEN not in caplog.text and TOKEN not in out and TOKEN not in err


def test_the_hashes_are_those_of_the_page_scripts_and_of_the_module_it_unpacks():
    html = http_headers.CLIENT_INDEX.read_text("utf-8")
    loader = re.search(r"<script data-p=[^>]*>(.*?)</script>", html, re.S)
    assert loader
    packed = re.search(r'data-p="([^"]*)" data-ss="(\d+)" data-cs="(\d+)"', html)
    assert packed
    # The loader's own decoding, written out as its JavaScript does it (digit by digit, not numpy's).
    digits = {
        c: i
        for i, c in enumerate(re.search(r'const A="([^"]*)"', loader.group(1)).group(1).replace("\\\\", "\\"))
    }
    text, raw = packed.group(1), bytearray()
    for i in range(0, len(text) - len(text) % 5, 5):
        v = 0
        for c in text[i : i + 5]:
            v = v * 88 + digits[c]
        raw += v.to_bytes(4, "big")
    assert http_headers.base88_decode(text)[: len(raw)] == bytes(raw)
    ss, cs = int(packed.group(2)), int(packed.group(3))
    unpacked = zstandard.ZstdDecompressor().decompress(
        http_headers.base88_decode(text), max_output_size=ss + cs
    )
    assert len(unpacked) == ss + cs
    expected = {
        "'sha256-" + base64.b64encode(hashlib.sha256(script).digest()).decode() + "'"
        for script in (loader.group(1).encode(), unpacked[ss:])
    }
    assert set(http_headers.client_script_hashes(html)) == expected


def test_only_visers_own_server_is_wrapped():
    http_headers.install()
    http_headers.install()  # idempotent: one wrapper
    assert ws_server.serve.wrapped_by_app  # type: ignore[attr-defined]
    seen = []

    def mine(connection, request):
        seen.append(request.path)
        return connection.respond(http.HTTPStatus.OK, "mine\n")

    async def serve_once(port: int) -> None:
        async with ws_server.serve(lambda c: None, "127.0.0.1", port, process_request=mine):
            await asyncio.to_thread(lambda: seen.append(get_raw(port)))

    def get_raw(port: int) -> tuple[int, str | None]:
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
        conn.request("GET", "/teach/x?websocket=ws://evil.example/")
        r = conn.getresponse()
        return r.status, r.headers.get("Content-Security-Policy")

    run_async(serve_once(free_port()))
    assert seen == ["/teach/x?websocket=ws://evil.example/", (200, None)]  # its own answer, untouched
