"""The README as the front door to the docs site: its relative links and pictures
resolve (to a file, and to a heading of a docs page where an anchor is given), its
Quickstart commands are the ones CI runs, and every docs page is in the site's nav.
(`mkdocs build --strict` in `.ci/run` checks the links inside the site itself.)"""

from __future__ import annotations

import re
import unicodedata
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = ROOT / "docs"

#: Markdown links and images, ``[text](target)`` / ``![alt](target)``, outside code.
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def _prose(text: str) -> str:
    """``text`` without fenced code blocks and inline code (links there are not links)."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.M | re.S)
    return re.sub(r"`[^`\n]*`", "", text)


def _slug(heading: str) -> str:
    """The anchor Python-Markdown's toc extension (mkdocs' default) gives a heading."""
    text = heading.replace("`", "")
    text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode()
    text = re.sub(r"[^\w\s-]", "", text).strip().lower()
    return re.sub(r"[-\s]+", "-", text)


def _anchors(page: Path) -> set[str]:
    body = re.sub(r"^```.*?^```", "", page.read_text(), flags=re.M | re.S)
    return {_slug(h) for h in re.findall(r"^#{1,6} (.+)$", body, flags=re.M)}


def _readme_links() -> list[str]:
    links = [t for t in LINK.findall(_prose(README.read_text())) if "://" not in t]
    assert len(links) >= 15, links  # the feature list links every page: not vacuous
    return links


@pytest.mark.parametrize("target", _readme_links())
def test_every_relative_link_in_the_readme_resolves(target):
    path, _, anchor = target.partition("#")
    file = (ROOT / path).resolve()
    assert file.is_file(), f"README links to {target!r}: no file {file}"
    if anchor:
        assert anchor in _anchors(file), f"README links to {target!r}: no such heading"


def test_the_slug_matches_headings_as_mkdocs_writes_them():
    assert _slug("The pace-relative action: use it with any RL library") == (
        "the-pace-relative-action-use-it-with-any-rl-library"
    )
    assert _slug("Beyond the paper: the vehicle's real limits") == (
        "beyond-the-paper-the-vehicles-real-limits"
    )
    assert _slug("`info`") == "info"


def _quickstart_commands() -> list[str]:
    text = README.read_text()
    m = re.search(r"^## Quickstart\n.*?^```bash\n(.*?)^```", text, flags=re.M | re.S)
    assert m, "README: a ```bash block under ## Quickstart"
    return m.group(1).strip().splitlines()


def test_the_readmes_quickstart_is_what_ci_runs():
    install, tests = _quickstart_commands()
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    steps = install.split(" && ")
    assert steps[:2] == ["python3 -m venv .venv", ". .venv/bin/activate"]
    assert steps[0] in ci and steps[1] in ci
    ci_install = [line for line in ci if line.startswith("pip install -q ") and "-e" in line]
    assert ci_install == [steps[2].replace("pip install ", "pip install -q ", 1)], (
        "README's install is not .ci/run's",
        steps[2],
        ci_install,
    )
    assert steps[3].startswith("python -m train.ppo ")
    assert tests == "python -m pytest" and tests in ci


def test_the_getting_started_page_shows_the_same_quickstart():
    page = (DOCS / "getting-started.md").read_text()
    for command in _quickstart_commands():
        assert command in page.splitlines(), command


def _nav_pages(node) -> list[str]:
    if isinstance(node, str):
        return [node]
    if isinstance(node, dict):
        return [p for v in node.values() for p in _nav_pages(v)]
    return [p for v in node for p in _nav_pages(v)]


def test_every_docs_page_is_in_the_nav_once():
    nav = _nav_pages(yaml.safe_load((ROOT / "mkdocs.yml").read_text())["nav"])
    pages = sorted(p.name for p in DOCS.glob("*.md"))
    assert len(pages) >= 10, pages
    assert sorted(nav) == pages
