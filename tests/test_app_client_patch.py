"""The client patch (app.serving.client_patch) as served: in the page, first in <head>, allowed by the
page's Content-Security-Policy by its own hash, the page's language and marker in it, gzipped or not.

Over a real socket, on a bare viser server behind the app's serving (http_headers.install wraps every
viser server started after it): the page viser would serve, as the app serves it.
"""

from __future__ import annotations

import base64
import gzip
import hashlib
import html
import http.client
import json
import re
from pathlib import Path

import pytest
import viser

from app.serving import client_patch, http_headers
from lessons.i18n import PSEUDO, translator
from tests.support.chromium import free_port


@pytest.fixture(scope="module")
def server():
    http_headers.install()
    s = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield s
    s.stop()


def get(server, path: str, encoding: str) -> http.client.HTTPResponse:
    conn = http.client.HTTPConnection("127.0.0.1", server.get_port(), timeout=30)
    conn.request("GET", path, headers={"Accept-Encoding": encoding})
    response = conn.getresponse()
    response.body = response.read()  # type: ignore[attr-defined]
    conn.close()
    return response


@pytest.mark.parametrize("encoding", ["gzip", "identity"])
def test_the_served_page_runs_the_patch_first_and_its_policy_allows_it_by_hash(server, encoding):
    response = get(server, "/de/", encoding)
    body = response.body  # type: ignore[attr-defined]
    assert int(response.headers["Content-Length"]) == len(body)
    page = (gzip.decompress(body) if encoding == "gzip" else body).decode()
    source = client_patch.PATCH_JS.read_text("utf-8")
    scripts = re.findall(r"<script[^>]*>(.*?)</script>", page, re.S)
    assert scripts[0] == source  # the first script: it watches the page before viser's code runs
    assert re.search(r"<head>\s*<script>", page)
    digest = "'sha256-" + base64.b64encode(hashlib.sha256(source.encode()).digest()).decode() + "'"
    policy = response.headers["Content-Security-Policy"]
    script_src = next(d.split()[1:] for d in policy.split(";") if d.split()[0] == "script-src")
    assert digest in script_src and "'unsafe-inline'" not in script_src
    # Every inline script of the page has its hash there, and no other ran (viser's loader's module aside).
    for script in scripts:
        assert http_headers.sha256_source(script.encode()) in script_src
    assert re.match(r'<!doctype html>\s*<html lang="de">', page, re.I)  # the page's language from its path
    assert client_patch.page_marker(translator("de")) in page  # its words in German: "Schließen"
    assert "Schließen" in page


def test_the_other_files_are_viser_own(server):
    assert get(server, "/no/such/file.js", "gzip").status == 404


def test_the_marker_is_in_the_pages_language_and_escaped():
    marker = client_patch.page_marker(translator(PSEUDO))
    assert 'data-page-lang="qps"' in marker
    words = dict(re.findall(r'data-(\w+)="([^"]*)"', marker))
    viser = json.loads(html.unescape(words.pop("viser")))  # viser's own words: English -> the page's
    assert set(words) == {"close", "settings", "share"}  # the words client_patch.js reads
    assert all(v.startswith("⟦") and v.endswith("⟧") for v in words.values())  # each through the translator
    assert list(viser) == list(client_patch.VISER_WORDS)
    assert all(v == f"⟦{k}⟧" for k, v in viser.items())
    js = client_patch.PATCH_JS.read_text("utf-8")
    assert all(f'"{k}"]' in js for k in words) and "m.dataset.viser" in js


def test_viser_words_are_the_literals_of_its_client():
    """Each English word the patch translates is one viser's client writes (a new viser that renames one
    would leave it English: this fails, naming it)."""
    source = Path(viser.__file__).with_name("client") / "src"
    if not source.is_dir():
        pytest.skip("viser's client sources are not installed with it")
    text = "\n".join(p.read_text("utf-8") for p in source.rglob("*.tsx"))
    text = re.sub(r'"\s*\+\s*"', "", text)  # "a " + "b": one literal "a b"
    missing = [w for w in client_patch.VISER_WORDS if f'"{w}"' not in text]
    assert not missing, f"not in viser's client any more: {missing}"


def test_a_page_in_an_unknown_language_is_refused():
    with pytest.raises(ValueError, match="unknown language"):
        client_patch.patched_page("<html><head></head><body></body></html>", "xx")
