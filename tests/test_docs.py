"""Every code block of docs/*.md runs, and prints what the page shows.

The pages are doctests: each block is a ``pycon`` block of ``>>>`` examples whose expected
output is what running it printed (``...`` stands for what varies between runs: a time, a
temporary path). A page with a block of another kind would have code nobody runs, so that
fails too. ``docs/update_outputs.py`` rewrites a page's outputs after a change.
"""

from __future__ import annotations

import doctest
import os
import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"
PAGES = sorted(DOCS.glob("*.md"))
FENCE = re.compile(r"^```(\S*)\s*$", re.MULTILINE)


def _blocks(text: str) -> list[tuple[str, str]]:
    """(language, body) of every fenced block of a markdown page."""
    marks = list(FENCE.finditer(text))
    if len(marks) % 2:
        raise AssertionError("a fenced block is not closed")
    return [(opening.group(1), text[opening.end():closing.start()])
            for opening, closing in zip(marks[::2], marks[1::2], strict=True)]


def test_the_pages_exist() -> None:
    assert {p.name for p in PAGES} >= {"tutorial.md", "audit.md"}


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_every_block_is_a_doctest(page: Path) -> None:
    blocks = _blocks(page.read_text(encoding="utf-8"))
    assert blocks, f"{page.name} has no code"
    for language, body in blocks:
        assert language == "pycon", f"{page.name}: a ```{language} block is not run"
        assert ">>> " in body, f"{page.name}: a block without examples"


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_page_runs_as_shown(page: Path, tmp_path: Path) -> None:
    here = os.getcwd()
    os.chdir(tmp_path)  # a page may write files; they go to a fresh folder
    try:
        result = doctest.testfile(
            str(page), module_relative=False, encoding="utf-8", verbose=False,
            optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
            globs={"__name__": f"docs.{page.stem}"}, report=True)
    finally:
        os.chdir(here)
    assert result.attempted > 0
    assert result.failed == 0, f"{page.name}: {result.failed} example(s) print otherwise"
