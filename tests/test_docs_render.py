"""The docs as mkdocs renders them (Python-Markdown with ``mkdocs.yml``'s extensions):
no indented code block outside a fence. A note's body indented 8 spaces instead of 4
renders as code, and ``mkdocs build --strict`` does not warn about it; every code
block in these docs is fenced, so one left after the fences are taken out is an
accident, named with the admonition it sits in. Skipped without the docs extra."""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

# the docs extra (mkdocs brings Python-Markdown; mkdocs.yml's extensions are pymdownx's)
markdown = pytest.importorskip("markdown")
pytest.importorskip("pymdownx")

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

#: a fenced block (at any indentation, ``` or ~~~), up to its closing fence
FENCE = re.compile(r"^([ \t]*)(`{3,}|~{3,})[^\n]*\n.*?^\1\2[ \t]*$", re.M | re.S)


def render(text: str) -> str:
    """``text`` as mkdocs renders it (the extensions and their settings of mkdocs.yml)."""
    names, configs = [], {}
    for ext in yaml.safe_load((ROOT / "mkdocs.yml").read_text())["markdown_extensions"]:
        name, config = next(iter(ext.items())) if isinstance(ext, dict) else (ext, None)
        names.append(name)
        configs[name] = config or {}
    return markdown.markdown(text, extensions=names, extension_configs=configs)


class _CodeBlocks(HTMLParser):
    """The ``<pre>`` blocks of a page, each with the title of the admonition (or
    ``details``) it sits in, ``None`` outside one."""

    def __init__(self):
        super().__init__()
        self.stack: list[str | None] = []  # per open div/details: admonition or not
        self.titles: list[str] = []  # the titles of the open admonitions
        self.found: list[str | None] = []
        self._title = False

    def handle_starttag(self, tag, attrs):
        classes = (dict(attrs).get("class") or "").split()
        if tag in ("div", "details"):
            boxed = tag == "details" or "admonition" in classes
            self.stack.append("box" if boxed else None)
            if boxed:
                self.titles.append("")
        elif tag in ("p", "summary") and ("admonition-title" in classes or tag == "summary"):
            self._title = True
        elif tag == "pre":
            self.found.append(self.titles[-1] if self.titles else None)

    def handle_endtag(self, tag):
        if tag in ("div", "details") and self.stack and self.stack.pop() == "box":
            self.titles.pop()
        elif tag in ("p", "summary"):
            self._title = False

    def handle_data(self, data):
        if self._title and self.titles:
            self.titles[-1] += data


def indented_code_blocks(text: str) -> list[str | None]:
    """The code blocks ``text`` renders once its fences are taken out (each fence left as
    a line at its indentation): the admonition title of each, ``None`` outside one."""
    parser = _CodeBlocks()
    parser.feed(render(FENCE.sub(lambda m: f"{m.group(1)}fenced", text)))
    return parser.found


def test_an_over_indented_note_is_caught():
    bad = '!!! note "Not shipped"\n        It did not beat the driver.\n    More prose.\n'
    assert indented_code_blocks(bad) == ["Not shipped"]
    good = '!!! note "Shipped"\n    Prose.\n\n    ```bash\n    ls\n    ```\n'
    assert indented_code_blocks(good) == []
    assert indented_code_blocks("Text.\n\n    code\n") == [None]  # outside a note too


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_no_indented_code_block_in_the_docs(page):
    found = indented_code_blocks(page.read_text())
    where = [f"in the admonition {t!r}" if t is not None else "outside any admonition"
             for t in found]  # fmt: skip
    assert not found, f"{page.name}: an indented (unfenced) code block {', '.join(where)}"
