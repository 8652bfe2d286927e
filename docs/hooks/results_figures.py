"""MkDocs hook: each experiment's committed ``docs/results/<exp>/summary.md`` is its page, shown with its figures.

The summaries are written by ``cpgwalk experiment`` / ``cpgwalk sim2sim`` and list their files (``figure.png``,
``convergence.png``) without showing them; this appends every PNG of the summary's directory that the page does
not already show. The committed file stays the page (nothing retyped, and its relative links keep working).
"""

from __future__ import annotations

from pathlib import Path

from mkdocs.config.defaults import MkDocsConfig
from mkdocs.structure.files import Files
from mkdocs.structure.pages import Page


def on_page_markdown(markdown: str, page: Page, config: MkDocsConfig, files: Files) -> str:
    src = Path(page.file.src_uri)
    if src.parts[:1] != ("results",) or src.name not in ("summary.md", "README.md"):
        return markdown
    folder = Path(page.file.abs_src_path).parent
    figures = [png.name for png in sorted(folder.glob("*.png")) if f"]({png.name})" not in markdown]
    if not figures:
        return markdown
    shown = "\n\n".join(f"![{name}]({name})" for name in figures)
    return f"{markdown.rstrip()}\n\n## Figures\n\n{shown}\n"
