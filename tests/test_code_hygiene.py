"""The code says what is true now: no tracker numbers or files outside the repository in
any source or test file, and short module docstrings (what the module does, units,
shapes, the paper's equation; the rationale and measurements live on the docs pages).
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("tracked_env", "agents", "train", "eval")
#: [lines] the most a module docstring of the four packages may hold.
MAX_DOCSTRING_LINES = 16

# Built from pieces, so this file does not match its own patterns.
_ISSUE = "iss" + "ue"
#: A tracker reference: the word, optionally plural, then a number, optionally after "#".
ISSUE_TOKEN = re.compile(r"\b" + _ISSUE + r"s? ?#?\d+", re.IGNORECASE)
#: Files outside the repository: a reader of the repository cannot open them.
OUTSIDE_FILES = re.compile(
    "|".join(re.escape(name) for name in ("DESIGN" + ".md", "STYLE" + ".md", "../" + "shared"))
)


def _sources(*dirs: str) -> list[Path]:
    return sorted(p for d in dirs for p in (ROOT / d).rglob("*.py"))


def _offences(text: str) -> list[str]:
    found = []
    for n, line in enumerate(text.splitlines(), 1):
        for pattern in (ISSUE_TOKEN, OUTSIDE_FILES):
            found += [f"line {n}: {m.group(0)!r}" for m in pattern.finditer(line)]
    return found


def test_the_patterns_catch_what_they_are_for():
    issue = _ISSUE
    assert _offences(f"# see {issue} 7 and {issue.title()} #18; {issue}s 3")
    assert len(_offences(f"{issue} 7, {issue}#8")) == 2
    assert _offences("as " + "DESIGN" + ".md section 2 writes") == [
        "line 1: " + repr("DESIGN" + ".md")
    ]
    assert _offences("(``" + "../" + "shared/reference``)")
    assert not _offences(f"the {issue}s/1833 URL, an {issue} tracker, design.md docs")


def test_this_file_does_not_match_its_own_patterns():
    assert not _offences(Path(__file__).read_text())


@pytest.mark.parametrize("top", (*PACKAGES, "tests"))
def test_no_tracker_numbers_or_outside_files(top):
    bad = {
        str(p.relative_to(ROOT)): hits
        for p in _sources(top)
        if (hits := _offences(p.read_text(encoding="utf-8")))
    }
    assert _sources(top), f"no .py files under {top}/"
    assert not bad, f"name the docs page or the test instead: {bad}"


def _docstring_lines(path: Path) -> int:
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")), clean=False)
    return len(doc.splitlines()) if doc else 0


@pytest.mark.parametrize("package", PACKAGES)
def test_module_docstrings_are_short(package):
    long = {
        str(p.relative_to(ROOT)): n
        for p in _sources(package)
        if (n := _docstring_lines(p)) > MAX_DOCSTRING_LINES
    }
    assert not long, (
        f"module docstrings over {MAX_DOCSTRING_LINES} lines (file: lines); move the "
        f"rationale and measurements to the docs page beside their command: {long}"
    )
