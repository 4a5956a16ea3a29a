"""MkDocs hook: fills each `<!-- reference: NAME -->` placeholder of a page with the reference that
eacorl.devtools.reference generates from the code (CLI parser, config dataclasses, design-map loader, API
directives), when the site is built, so that no generated copy is committed to go stale."""

from __future__ import annotations

from typing import Any

from eacorl.devtools.reference import fill


def on_page_markdown(markdown: str, **_: Any) -> str:
    return fill(markdown)
