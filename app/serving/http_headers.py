"""Every HTTP response of the server says what its page may load and run; the teacher's page has a path.

viser's page connects its websocket to whatever ``?websocket=`` its address names. So a link to this
server that names another server ran that server's HTML (an ``<iframe srcdoc>``) in this server's
origin: it read the students' lesson progress in ``localStorage`` and opened a websocket to this
server that the gate let in (its ``Origin`` is this server's own). Now (issue 28, item 5):

- every response carries a Content-Security-Policy (:func:`policy`) and ``X-Frame-Options: DENY``.
  The page may connect to its own server only (CSP3: ``'self'`` covers the same host's ``ws://``), and
  run only the two scripts of viser's build: the inline loader of ``index.html`` and the module it
  unpacks (zstd, in WebAssembly), by their SHA-256 (:func:`client_script_hashes`, computed from the
  installed build at start). No other script runs, inline, in a frame (an ``<iframe srcdoc>`` has its
  parent's policy) or from any address; no plugin, no ``<base>``, no other site frames the page.
  ``'unsafe-eval'`` stays: viser's splat sorter builds its embind glue with ``Function`` as the page
  loads (without it, an uncaught error at every load). It lets only those two scripts evaluate strings;
  the one that evaluates a server's (``RunJavascriptMessage``) hears this server alone, which never
  sends it;
- a page asked for with a ``?websocket=`` that names another server is redirected to the same path
  without it (:func:`page_answer`): the student's link opens this server's page;
- the teacher's address is ``/teach/<token>``, served as the page itself: viser's client derives its
  websocket's address from the page's own (``ws://HOST:PORT/teach/<token>``, ``app.lecture``), so the
  teacher's link names no websocket. Any ``/teach/...`` is the same page (a wrong token follows); so
  is a homework link, ``/homework/<code>/<student id>`` (``app.panels.course.homework`` reads its path).

viser 1.1.1 starts ``websockets.asyncio.server.serve`` itself with its own ``process_request`` (the
client's files) and no ``process_response``, and keeps the server it made to itself. :func:`install`
wraps ``serve``, for viser's call only: viser's handler goes on serving the files, behind
:func:`page_answer`, and :func:`with_headers` is the ``process_response`` of every response websockets
sends (the files, 404s, redirects, websocket upgrades and refusals alike).
"""

from __future__ import annotations

import base64
import dataclasses
import functools
import gzip
import hashlib
import http
import re
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import Any
from urllib.parse import parse_qsl, quote, urlsplit

import numpy as np
import viser
import websockets.asyncio.server as ws_server
import zstandard
from websockets.datastructures import Headers
from websockets.http11 import Request, Response

from lessons.i18n import LANGUAGES, NAMES, negotiate

from . import client_patch
from . import viser_private as vp

LANGUAGE_PATHS = {f"/{lang}": lang for lang in LANGUAGES}  # /fr/..., /de/...: the page in that language
HOMEWORK_PATH = "/homework/"  # homework links: /homework/<code>/<student id> (app.panels.course.homework)
TEACH_PATH = "/teach/"  # the lecture's pages: /teach/<token> (app.lecture); their own websocket path
CLIENT_INDEX = Path(viser.__file__).resolve().parent / "client" / "build" / "index.html"
# viser 1.1.1's loader (index.html): the client's CSS and JS, zstd-compressed, in a base-88 attribute.
PACKED = re.compile(r'<script data-p="([^"]*)" data-ss="(\d+)" data-cs="(\d+)">(.*?)</script>', re.S)
BASE88 = "!#$%()*+,-./0123456789:;=?@ABCDEFGHIJKLMNOPQRSTUVWXYZ[\\]^_abcdefghijklmnopqrstuvwxyz{|}~"

ProcessRequest = Callable[[Any, Request], Response | Awaitable[Response | None] | None]


def base88_decode(text: str) -> bytes:
    """Bytes of viser's base-88 text (5 characters per 4 bytes, big-endian; its loader's ``de``).

    >>> base88_decode(BASE88[0] * 6 + BASE88[1])
    b'\\x00\\x00\\x00\\x00\\x01'
    """
    digits = np.frombuffer(text.encode("ascii"), np.uint8)
    table = np.zeros(128, np.int64)
    table[np.frombuffer(BASE88.encode(), np.uint8)] = np.arange(88)
    values = table[digits]
    whole, rest = divmod(len(values), 5)
    groups = values[: whole * 5].reshape(whole, 5) @ (88 ** np.arange(4, -1, -1))
    out = groups.astype(">u4").tobytes()
    if rest > 1:
        tail = int(values[whole * 5 :] @ (88 ** np.arange(rest - 1, -1, -1)))
        out += tail.to_bytes(rest - 1, "big")
    return out


def client_script_hashes(index_html: str) -> list[str]:
    """CSP sources (``'sha256-…'``) of every inline script of viser's page and of the module its
    loader unpacks and inserts as an inline ``<script type="module">``."""
    inline = re.findall(r"<script[^>]*>(.*?)</script>", index_html, re.S)
    hashes = [sha256_source(body.encode()) for body in inline]
    for packed, css_bytes, js_bytes in ((m[0], int(m[1]), int(m[2])) for m in PACKED.findall(index_html)):
        unpacked = zstandard.ZstdDecompressor().decompress(
            base88_decode(packed), max_output_size=css_bytes + js_bytes
        )
        hashes.append(sha256_source(unpacked[css_bytes:]))
    return hashes


def sha256_source(script: bytes) -> str:
    return "'sha256-" + base64.b64encode(hashlib.sha256(script).digest()).decode() + "'"


def policy(script_hashes: list[str]) -> str:
    """The Content-Security-Policy of every response, allowing the scripts ``script_hashes`` only."""
    directives = {
        "default-src": ["'none'"],  # whatever is not named below: frames, media, manifests, ...
        # The loader's zstd decoder is WebAssembly; viser's splat sorter, set up as the page loads, builds
        # its embind glue with ``Function`` (without 'unsafe-eval': an uncaught error at every load).
        "script-src": [*script_hashes, "'unsafe-eval'", "'wasm-unsafe-eval'"],
        "worker-src": ["blob:"],  # the websocket and the decoders run in workers made from blobs
        # This server; and data: URLs, which reach no server: viser's splat sorter fetches its wasm from
        # one as the page loads (without it, two refusals and an uncaught "Failed to fetch" at each load).
        "connect-src": ["'self'", "data:"],
        "img-src": ["data:", "blob:"],  # the icon; images viser sends
        "font-src": ["data:"],  # the math font (app.mathfont)
        "style-src": ["'unsafe-inline'"],  # the client's styles are inserted by script; style attributes
        "object-src": ["'none'"],
        "base-uri": ["'none'"],
        "form-action": ["'none'"],
        "frame-ancestors": ["'none'"],  # no other site frames the page (and X-Frame-Options below)
    }
    return "; ".join(f"{name} {' '.join(sources)}" for name, sources in directives.items())


@functools.cache
def headers() -> tuple[tuple[str, str], ...]:
    """The headers every response carries (the policy from the installed client's scripts)."""
    return (
        ("Content-Security-Policy", policy(client_script_hashes(page_html("en")))),
        ("X-Frame-Options", "DENY"),
        ("X-Content-Type-Options", "nosniff"),
        ("Referrer-Policy", "no-referrer"),  # the teacher's address (its token) goes nowhere
        ("Cross-Origin-Opener-Policy", "same-origin"),  # a page that opened this one keeps no handle
    )


def foreign_websocket(path: str, host: str | None) -> bool:
    """Whether the page's address ``path`` names a websocket of another server than ``host``.

    >>> foreign_websocket("/?websocket=ws://evil.example:9/", "10.0.0.5:8080")
    True
    >>> foreign_websocket("/teach/t?websocket=ws://10.0.0.5:8080/teach/t", "10.0.0.5:8080")
    False
    """
    query = path.partition("?")[2]
    named = [value for key, value in parse_qsl(query, keep_blank_values=True) if key == "websocket"]
    return any(_netloc(value) != (host or "").lower() for value in named)


def _netloc(address: str) -> str | None:
    """The host:port of ``address`` as written, lower case (None: not an address Python can read)."""
    try:
        return urlsplit(address).netloc.lower()
    except ValueError:  # e.g. an unclosed IPv6 bracket
        return None


def split_language(path: str) -> tuple[str | None, str]:
    """The language a page's path names (``/fr/...``) and the path without it.

    >>> split_language("/fr/teach/abc")
    ('fr', '/teach/abc')
    >>> split_language("/de")
    ('de', '/')
    >>> split_language("/homework/x/y")
    (None, '/homework/x/y')
    """
    head, _, rest = path.partition("?")[0].lstrip("/").partition("/")
    if f"/{head}" in LANGUAGE_PATHS:
        return LANGUAGE_PATHS[f"/{head}"], "/" + rest
    return None, path


def _language_redirect(path: str, query: str) -> Response:
    """``?lang=fr`` on any page: the same page at ``/fr/...`` (viser's client drops the query string
    from its websocket's address, so the language travels in the path), or a page that says which
    languages there are."""
    asked = [value for key, value in parse_qsl(query, keep_blank_values=True) if key == "lang"]
    rest = [(k, v) for k, v in parse_qsl(query, keep_blank_values=True) if k != "lang"]
    lang = asked[-1].strip().lower()
    if lang not in LANGUAGES:
        names = ", ".join(f"?lang={code} ({NAMES[code]})" for code in LANGUAGES)
        body = (
            f"This page is in English, French or German: {names}.\n"
            f"Cette page existe en anglais, en français et en allemand : {names}.\n"
            f"Diese Seite gibt es auf Englisch, Französisch und Deutsch: {names}.\n"
        ).encode()
        headers = Headers({"Content-Type": "text/plain; charset=utf-8"})
        return Response(http.HTTPStatus.BAD_REQUEST, "Bad Request", headers, body)
    _, bare = split_language(path)
    location = f"/{lang}" + ("" if bare == "/" else "/" + bare.lstrip("/"))
    location = quote(location, safe="/-._~!$&'()*+,;=:@%") + ("/" if bare == "/" else "")
    if rest:
        location += "?" + "&".join(f"{quote(k)}={quote(v)}" for k, v in rest)
    return Response(http.HTTPStatus.SEE_OTHER, "See Other", Headers(Location=location), b"")


def page_answer(request: Request) -> Request | Response:
    """What to serve for ``request``: a redirect, or the request viser's file handler should answer."""
    if request.headers.get("Upgrade", "").lower() == "websocket":
        return request
    path, _, query = request.path.partition("?")
    if foreign_websocket(request.path, request.headers.get("Host")):
        location = "/" + quote(path.lstrip("/"), safe="/-._~!$&'()*+,;=:@%")  # never //other.host
        return Response(http.HTTPStatus.SEE_OTHER, "See Other", Headers(Location=location), b"")
    if any(key == "lang" for key, _ in parse_qsl(query, keep_blank_values=True)):
        return _language_redirect(path, query)
    _, bare = split_language(path)
    if bare != path and bare in ("/", ""):
        return dataclasses.replace(request, path="/")  # /fr/: the page; its websocket goes to /fr/
    if bare.startswith((TEACH_PATH, HOMEWORK_PATH)):
        return dataclasses.replace(request, path="/")  # the page; its websocket goes to its own path
    return request


def serving_page(viser_files: ProcessRequest) -> ProcessRequest:
    """viser's ``process_request`` behind :func:`page_answer`, its page patched (:func:`patched`)."""

    def process_request(connection: Any, request: Request) -> Response | Awaitable[Response | None] | None:
        answer = page_answer(request)
        if isinstance(answer, Response):
            return answer
        response = viser_files(connection, answer)
        if not isinstance(response, Response):
            return response
        asked, _ = split_language(request.path)
        return patched(response, asked or negotiate(request.headers.get("Accept-Language")) or "en")

    return process_request


@functools.cache
def page_html(lang: str) -> str:
    """viser's page with the accessibility patch, in ``lang`` (``app.serving.client_patch``)."""
    return client_patch.patched_page(CLIENT_INDEX.read_text("utf-8"), lang)


@functools.cache
def _page_bytes(lang: str, gzipped: bool) -> bytes:
    raw = page_html(lang).encode()
    return gzip.compress(raw) if gzipped else raw


def patched(response: Response, lang: str) -> Response:
    """viser's answer, its page (the one HTML file it serves) replaced by :func:`page_html`."""
    if response.status_code != 200 or not response.headers.get("Content-Type", "").startswith("text/html"):
        return response
    body = _page_bytes(lang, response.headers.get("Content-Encoding") == "gzip")
    given = response.headers.copy()
    del given["Content-Length"]  # websockets' Headers keep every value set: one length, the new one
    given["Content-Length"] = str(len(body))
    return dataclasses.replace(response, headers=given, body=body)


def with_headers(connection: Any, request: Request, response: Response) -> Response:
    """``response`` with :func:`headers` (each once: any value the response had is replaced)."""
    given = response.headers.copy()
    for name, value in headers():
        if name in given:
            del given[name]
        given[name] = value
    return dataclasses.replace(response, headers=given)


def install() -> None:
    """Make every websockets server that viser starts from now on serve through this module (idempotent)."""
    if getattr(ws_server.serve, "wrapped_by_app", False):
        return
    headers()  # the hashes: computed now, not at the first page
    serve = ws_server.serve

    def serve_app(handler: Any, *args: Any, process_request: Any = None, **kwargs: Any) -> Any:
        if vp.is_viser_http_handler(process_request):  # viser's files
            process_request, kwargs["process_response"] = serving_page(process_request), with_headers
        return serve(handler, *args, process_request=process_request, **kwargs)

    serve_app.wrapped_by_app = True  # type: ignore[attr-defined]
    ws_server.serve = serve_app  # type: ignore[assignment]
