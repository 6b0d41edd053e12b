"""The import direction: the import-linter contracts in ``pyproject.toml`` (layers, no
cycle, only physics names a physics kernel, SB3 only in the adapters) hold, and they
catch a violation; no underscore name is imported from another module."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("tracked_env", "agents", "train", "eval")


def lint_imports(cwd: Path) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("lint-imports")
    return subprocess.run(
        [str(exe), "--config", str(cwd / "pyproject.toml")],
        cwd=cwd,
        env={"PYTHONPATH": str(cwd), "PATH": str(exe.parent)},
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_the_import_contracts_hold():
    got = lint_imports(ROOT)
    assert got.returncode == 0, got.stdout + got.stderr
    assert got.stdout.count("KEPT") >= 5 and "BROKEN" not in got.stdout


@pytest.mark.parametrize(
    ("module", "line", "contract"),
    [  # an upward import, even one for annotations only, and a kernel named outside physics
        (
            "tracked_env/physics/layout.py",
            "if TYPE_CHECKING:\n    from tracked_env.envs import CornerEnv\n",
            "tracked_env's layers",
        ),
        ("agents/outcomes.py", "import train.run\n", "the tools above the package"),
        ("eval/courses.py", "from tracked_env.physics.rhs import rhs\n", "only physics names"),
    ],
)
def test_a_violation_breaks_its_contract(tmp_path, module, line, contract):
    for pkg in PACKAGES:
        shutil.copytree(ROOT / pkg, tmp_path / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    path = tmp_path / module
    path.write_text("from typing import TYPE_CHECKING\n" + line + path.read_text())
    got = lint_imports(tmp_path)
    assert got.returncode != 0
    broken = [s for s in got.stdout.splitlines() if s.endswith("BROKEN")]
    assert any(s.startswith(contract) for s in broken), got.stdout


def test_no_underscore_name_is_imported_from_another_module():
    found = []
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.ImportFrom) and (node.module or node.level):
                    found += [
                        f"{path.relative_to(ROOT)}:{node.lineno} {a.name}"
                        for a in node.names
                        if a.name.startswith("_") and not a.name.startswith("__")
                    ]
    assert not found, found
