"""viser's client page (and its standalone player) under a strict content security policy.

The page is one file: an inline loader decodes the packed client with WebAssembly and adds its style and its
module script to the document. Served with a nonce: the loader carries it, and hands it to the style and the
script it adds, so the policy allows exactly these and nothing injected (no 'unsafe-inline')."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

# Where the loader is patched; a viser release that changes its loader fails here, loudly, not in a browser.
ANCHORS = (
    ("<script data-p=", '<script nonce="{nonce}" data-p='),
    (
        "const d=document.currentScript.dataset;",
        "const d=document.currentScript.dataset;const N=document.currentScript.nonce;",
    ),
    ('e=document.createElement("style");', 'e=document.createElement("style");e.nonce=N;'),
    ('const e=document.createElement("script");', 'const e=document.createElement("script");e.nonce=N;'),
)


# The style elements viser's client adds as it starts, without a nonce: Mantine's theme variables and its
# responsive classes, and one more it adds and removes while starting. Their content is fixed for a viser release
# and the dashboard's theme, so the policy names them by hash; the browser test of every page fails when a viser
# release changes them (its console names the new hash).
STYLE_HASHES = (
    "nx2URlXrgSAPblMXYeO5Lb/4QEgqTWdMVygCjFSO5io=",  # <style data-mantine-styles="true">
    "85MITomVYL9ia0nDQdVnFyWjDvbLXHP0zhaa+rYCxKU=",  # <style data-mantine-styles="classes">
    "YnKuEvjaN783x0dCI08wT+XSJaOmEZ29BpHKUGflcY0=",
)


class UnknownLoader(RuntimeError):
    pass


def with_nonce(html: str, nonce: str) -> str:
    for anchor, replacement in ANCHORS:
        if html.count(anchor) != 1:
            raise UnknownLoader(f"viser's page loader changed: '{anchor}' appears {html.count(anchor)} times, not once")
        html = html.replace(anchor, replacement.format(nonce=nonce), 1)
    return html


def player_with_nonce(html: str, nonce: str) -> str:
    """The standalone player: the client's loader, and the recording it plays in a script of its own."""
    embed = "<script>window.__VISER_EMBED_DATA__="
    if html.count(embed) != 1:
        raise UnknownLoader("viser's player page changed: its embedded recording was not found once")
    return with_nonce(html.replace(embed, f'<script nonce="{nonce}">window.__VISER_EMBED_DATA__=', 1), nonce)


@lru_cache(maxsize=1)
def client_html() -> str:
    import viser

    return (Path(viser.__file__).parent / "client" / "build" / "index.html").read_text(encoding="utf-8")
