"""The house rule on module size: no module of the four packages over MAX_LINES lines.

Small modules with one job each (docs/layout.md); a module that outgrows the bound is
split along a seam, not given an exception here.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("tracked_env", "agents", "train", "eval")
#: [lines] about 400, with a tenth's tolerance for a docstring (docs/layout.md).
MAX_LINES = 440


def modules() -> list[Path]:
    return sorted(p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py"))


def test_the_packages_have_modules():
    assert len(modules()) > 50


def test_no_module_is_over_max_lines():
    sizes = {p.relative_to(ROOT): len(p.read_text().splitlines()) for p in modules()}
    over = {str(p): n for p, n in sizes.items() if n > MAX_LINES}
    assert not over, f"modules over {MAX_LINES} lines (split them): {over}"
