"""The one client-side patch of viser 1.1.1's page: what viser's components get wrong for a keyboard, a
screen reader or low vision, and that no public API of viser reaches (issue 26, "Accessible").

``client_patch.js`` (beside this module; each of its fixes names the defect of viser's client it works
around, and the upstream change that would let it go) is inlined as the first script of the page
(:func:`patched_page`); its SHA-256 is among the scripts the page's Content-Security-Policy allows
(``app.serving.http_headers`` computes the hashes from the patched page). What viser's public API does
reach is fixed there instead: labels and hints in the panels, ``configure_theme``, the colours of
``app.theme``.

The page's language: ``<html lang>`` is set when the page is served, and the page carries a hidden
marker, :func:`page_marker`: the language and the few words the patch itself adds (the notification's
close button's name), in that language. A page that switches language without reloading is sent a new
marker (``gui.add_html(page_marker(tr))``); the patch reads the newest one.
"""

from __future__ import annotations

import html
import json
import re
from functools import cache
from pathlib import Path

from lessons.i18n import ENGLISH, LANGUAGES, N_, Translator, translator

PATCH_JS = Path(__file__).with_name("client_patch.js")
MARKER = "data-page-lang"  # the marker's attribute, read by client_patch.js

# viser's own English words: the names and tooltips of the controls of its docked panels and plots, and
# its browser warnings (its client's dock/handles.tsx, TabGroupFrame.tsx, MinimizedBar.tsx,
# VerticalMinimizedColumn.tsx, UplotComponent.tsx, BrowserWarning.tsx): client_patch.js (fix 10) shows each
# in the page's language.
VISER_WORDS = (
    N_("Minimize panel"),
    N_("Expand panel"),
    N_("Minimize panels"),
    N_("Expand panels"),
    N_("Collapse panel area"),
    N_("Collapse column"),
    N_("Expand column"),
    N_("Minimize"),
    N_("Expand"),
    N_("Collapse"),
    N_("Expand plot"),
    # its browser warnings (BrowserWarning.tsx): a notification's title and message
    N_("Software WebGL rendering detected"),
    N_(
        "WebGL is running in software mode, not on your GPU. Performance may be degraded. "
        "If this is unexpected, check that hardware acceleration is enabled in your browser settings."
    ),
    N_("WebGL unavailable"),
    N_(
        "WebGL is unavailable. This may be caused by hardware acceleration being disabled — "
        "check your browser settings."
    ),
    N_("Could not detect browser version"),
    N_("Your browser version could not be detected. It may not be supported."),
)


@cache
def script() -> str:
    """The patch as the page's inline ``<script>`` element (its body is what the CSP's hash covers)."""
    return f"<script>{PATCH_JS.read_text('utf-8')}</script>"


def page_marker(tr: Translator = ENGLISH) -> str:
    r"""The hidden element that tells the patch the page's language and the patch's words in it.

    >>> print(page_marker().replace(" data-", "\n data-")[:185])
    <span hidden
     data-page-lang="en"
     data-close="Close"
     data-settings="Settings and diagnostics"
     data-share="Share"
     data-viser="{&quot;Minimize panel&quot;: &quot;Minimize panel&quot;,
    """
    words = {  # the names of viser's buttons that are an icon only, and (viser) its dock's English words
        "close": tr._("Close"),  # a notification's ×
        "settings": tr._("Settings and diagnostics"),  # the control panel's toggle of viser's own settings
        "share": tr._("Share"),  # viser's share button (hidden by the app, shown on a bare viser page)
    }
    words["viser"] = json.dumps({w: tr._(w) for w in VISER_WORDS}, ensure_ascii=False)
    data = "".join(f' data-{key}="{html.escape(value, quote=True)}"' for key, value in words.items())
    return f'<span hidden {MARKER}="{html.escape(tr.language, quote=True)}"{data}></span>'


def patched_page(index_html: str, lang: str = "en") -> str:
    """viser's ``index.html`` in language ``lang``: ``<html lang>``, the patch as the first script of
    ``<head>``, the page's marker first in ``<body>`` (outside viser's React root, which never touches it).

    >>> page = patched_page('<html lang="en"><head></head><body><div id="root"></div></body></html>', "fr")
    >>> page.startswith('<html lang="fr"><head><script>') and 'data-page-lang="fr"' in page
    True
    """
    if lang not in LANGUAGES:
        raise ValueError(f"unknown language {lang!r}")
    page = re.sub(r"<html\b[^>]*>", f'<html lang="{lang}">', index_html, count=1)
    page = page.replace("<head>", "<head>" + script(), 1)
    return re.sub(r"(<body\b[^>]*>)", lambda m: m.group(1) + page_marker(translator(lang)), page, count=1)
