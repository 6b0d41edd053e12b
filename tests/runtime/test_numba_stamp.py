"""``tracked_env.runtime.numba_stamp``: a kernel's numba cache is stamped with its module
and the package modules that module imports at run time, so an edit recompiles the
kernels that can see it and no others; without numba's internals the import still works,
with one warning and a cache keyed by the whole package."""

from __future__ import annotations

import importlib
import json
import os
import pkgutil
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from numba.core.dispatcher import Dispatcher

import tracked_env
from tracked_env.runtime import numba_stamp

ROOT = Path(numba_stamp.PACKAGE_DIR)


def package_kernels() -> dict[str, Dispatcher]:
    """Every jitted function of the package, by ``module.name``."""
    found = {}
    for info in pkgutil.walk_packages(tracked_env.__path__, "tracked_env."):
        try:
            module = importlib.import_module(info.name)
        except ModuleNotFoundError as e:  # an optional extra (SB3) not installed
            if e.name.split(".")[0] == "tracked_env":
                raise
            continue
        for name, obj in vars(module).items():
            if isinstance(obj, Dispatcher) and obj.py_func.__module__ == module.__name__:
                found[f"{module.__name__}.{name}"] = obj
    return found


def kernel_files() -> set[str]:
    return {os.path.abspath(k.py_func.__code__.co_filename) for k in package_kernels().values()}


def test_every_kernel_carries_its_module_stamp():
    kernels = package_kernels()
    assert len(kernels) > 40  # physics, ground and task kernels were all found
    assert {name.split(".")[1] for name in kernels} >= {"physics", "ground", "task"}
    for name, kernel in kernels.items():
        locator = kernel._cache._impl.locator
        assert type(locator).__name__ == "PackageStampLocator", name
        path = kernel.py_func.__code__.co_filename
        assert locator.get_source_stamp() == numba_stamp.file_stamp(path), name


def test_no_kernel_sees_the_config_the_envs_or_the_adapters():
    """A kernel module's run-time imports stay among the kernels and their constants, so
    an edit to the settings table, an env or an adapter recompiles nothing."""
    for path in kernel_files():
        for source in numba_stamp.closure(path):
            rel = os.path.relpath(source, ROOT)
            assert rel.split(os.sep)[0] not in ("config", "envs", "adapters", "runtime"), (
                f"{os.path.relpath(path, ROOT)} imports {rel} at run time"
            )


def test_type_checking_imports_are_not_run_time_imports(tmp_path):
    pkg = tmp_path / "tracked_env"
    (pkg / "sub").mkdir(parents=True)
    for f in ("__init__.py", "sub/__init__.py", "sub/b.py", "sub/c.py", "d.py"):
        (pkg / f).write_text("")
    (pkg / "sub" / "a.py").write_text(
        "from typing import TYPE_CHECKING\nfrom . import b\nfrom ..d import x\n"
        "if TYPE_CHECKING:\n    from .c import C\n"
        "def f():\n    from tracked_env.sub import c as later\n"
    )
    got = numba_stamp.run_time_imports(str(pkg / "sub" / "a.py"), str(pkg))
    assert got == {"tracked_env.sub.b", "tracked_env.d", "tracked_env.sub.c"}
    (pkg / "sub" / "a.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .c import C\n"
    )
    assert numba_stamp.run_time_imports(str(pkg / "sub" / "a.py"), str(pkg)) == set()


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, path
    path.write_text(text.replace(old, new, 1))


def test_stamps_follow_exactly_the_edits_a_kernel_can_see(tmp_path):
    copy = tmp_path / "tracked_env"
    shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    files = sorted(os.path.relpath(p, ROOT) for p in kernel_files())

    def stamps():
        return {f: numba_stamp.file_stamp(str(copy / f), str(copy)) for f in files}

    base = stamps()
    assert base == {f: numba_stamp.file_stamp(str(ROOT / f)) for f in files}  # a true copy
    _edit(copy / "config" / "table.py", '"""', '"""An edited docstring. ')
    (copy / "notes.txt").write_text("not a source")
    assert stamps() == base
    _edit(copy / "physics" / "layout.py", "\n", "\n# an edit\n")
    after = stamps()
    changed = {f for f in files if after[f] != base[f]}
    assert os.path.join("physics", "rhs.py") in changed
    assert os.path.join("physics", "batch.py") in changed
    assert os.path.join("ground", "piece_geometry.py") not in changed
    _edit(copy / "ground" / "course_row.py", "\n", "\n# an edit\n")
    again = stamps()
    assert (
        again[os.path.join("ground", "projection.py")]
        != after[os.path.join("ground", "projection.py")]
    )
    assert again[os.path.join("physics", "rhs.py")] == after[os.path.join("physics", "rhs.py")]


COMPILE_STATS = (
    "import json, tracked_env\n"
    "from tracked_env.runtime import numba_stamp\n"
    "from tracked_env.ground import make_course, project\n"
    "c = make_course(20.0, 10.0, 1.5, 1, 20.0, 6.0)\n"
    "project(c, 25.0, 3.0)\n"
    "print(json.dumps({'mode': numba_stamp.MODE,\n"
    "    'misses': sum(project.stats.cache_misses.values()),\n"
    "    'hits': sum(project.stats.cache_hits.values())}))\n"
)


def _run(code: str, cwd: Path, **env: str) -> subprocess.CompletedProcess:
    full = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    full.update(PYTHONPATH=str(cwd), **env)
    return subprocess.run(
        [sys.executable, "-W", "always", "-c", code],
        cwd=cwd,
        env=full,
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.mark.integration
def test_a_config_docstring_edit_recompiles_no_kernel(tmp_path):
    """In a copy of the package: the second run loads ``project`` from the cache, after
    an edit to ``config/table.py``'s docstring too; after an edit to the course row's
    layout it compiles again."""
    shutil.copytree(ROOT, tmp_path / "tracked_env", ignore=shutil.ignore_patterns("__pycache__"))

    def stats():
        got = _run(COMPILE_STATS, tmp_path)
        assert got.returncode == 0, got.stderr
        return json.loads(got.stdout.strip().splitlines()[-1])

    first = stats()
    assert first["mode"] == "stamped" and first["misses"] == 1
    assert stats() == {"mode": "stamped", "misses": 0, "hits": 1}
    _edit(tmp_path / "tracked_env" / "config" / "table.py", '"""', '"""An edit. ')
    assert stats() == {"mode": "stamped", "misses": 0, "hits": 1}
    _edit(tmp_path / "tracked_env" / "ground" / "course_row.py", "\n", "\n# an edit\n")
    assert stats()["misses"] == 1


@pytest.mark.integration
def test_without_numbas_internals_the_import_warns_once_and_caches_by_package(tmp_path):
    hide = "import numba.core.caching as caching\ndel caching._CacheLocator\n"
    got = _run(hide + COMPILE_STATS, ROOT.parent, NUMBA_CACHE_DIR=str(tmp_path))
    assert got.returncode == 0, got.stderr
    warned = [line for line in got.stderr.splitlines() if "RuntimeWarning" in line]
    assert len(warned) == 1 and "_CacheLocator" in warned[0], got.stderr
    result = json.loads(got.stdout.strip().splitlines()[-1])
    assert result == {"mode": "fallback", "misses": 1, "hits": 0}
    (stamped_dir,) = tmp_path.iterdir()  # one directory, named by the package's hash
    assert stamped_dir.name == "tracked_env-" + numba_stamp.sources_stamp().hex()[:16]
    assert any(p.suffix == ".nbi" for p in stamped_dir.rglob("*"))  # the kernel was cached
    again = _run(hide + COMPILE_STATS, ROOT.parent, NUMBA_CACHE_DIR=str(tmp_path))
    assert json.loads(again.stdout.strip().splitlines()[-1])["hits"] == 1
