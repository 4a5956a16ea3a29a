"""MkDocs hook: the Changelog page is the repository's CHANGELOG.md, read when the site is built, with its
links to pages under docs/ (written for a reader of the repository) made relative to the site's pages."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

CHANGELOG = Path(__file__).parents[2] / "CHANGELOG.md"
PAGE = "changelog.md"


def on_page_markdown(markdown: str, page: Any, **_: Any) -> str:
    if page.file.src_uri != PAGE:
        return markdown
    return re.sub(r"\]\(docs/", "](", CHANGELOG.read_text(encoding="utf-8"))
