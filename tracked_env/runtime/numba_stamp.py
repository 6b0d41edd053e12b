"""Freshness stamps for numba's on-disk cache of this package's kernels.

Numba checks a cached kernel against its own file only. Here a kernel's stamp is the
hash of its module and of every package module that module imports at run time,
transitively (``TYPE_CHECKING`` imports are skipped: they cannot reach compiled code),
so an edit recompiles exactly the kernels that can see it. :func:`install` puts the
stamping locator first in numba's list; it rests on numba internals (``_CacheLocator``,
the locator list). If they are missing it warns once and falls back to a cache directory
named by the hash of the whole package: correct, only recompiling more often. Imported
first by ``tracked_env``. How and why: docs/layout.md (the numba cache).
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
import warnings

import numba
from numba.core import caching

#: The ``tracked_env`` package's directory: the kernels whose cache the stamp covers.
PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGE = "tracked_env"


def _module_file(module: str, directory: str = PACKAGE_DIR) -> str | None:
    """The source of package module ``module`` (dotted, from ``tracked_env``), or None."""
    parts = module.split(".")[1:]
    base = os.path.join(directory, *parts)
    for path in (base + ".py", os.path.join(base, "__init__.py")):
        if os.path.isfile(path):
            return path
    return None


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def run_time_imports(path: str, directory: str = PACKAGE_DIR) -> set[str]:
    """The package modules (dotted names) that the source at ``path`` imports when it
    runs: module and function level, ``TYPE_CHECKING`` blocks left out; ``from X import
    y`` counts ``X.y`` when ``y`` is a submodule, else ``X``."""
    st = os.stat(path)  # a file parsed once per version of it
    return set(_parsed_imports(os.path.abspath(path), directory, st.st_mtime_ns, st.st_size))


@functools.lru_cache(maxsize=1024)
def _parsed_imports(path: str, directory: str, mtime_ns: int, size: int) -> frozenset[str]:
    rel = os.path.relpath(path, directory).replace(os.sep, "/")[: -len(".py")].split("/")
    package = [PACKAGE, *rel[:-1]]  # a module's package; an ``__init__``'s own
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child):
                for sub in child.orelse:
                    visit_one(sub)
                continue
            visit_one(child)

    def visit_one(node: ast.AST) -> None:
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == PACKAGE)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module.split(".")[0] == PACKAGE:
                for alias in node.names:  # a submodule, else a name of ``module`` itself
                    sub = f"{module}.{alias.name}"
                    found.add(sub if _module_file(sub, directory) else module)
        visit(node)

    visit(tree)
    return frozenset(m for m in found if _module_file(m, directory))


def closure(path: str, directory: str = PACKAGE_DIR) -> list[str]:
    """``path`` and the sources of every package module it imports at run time,
    transitively, sorted."""
    seen = {os.path.abspath(path)}
    todo = [os.path.abspath(path)]
    while todo:
        for module in run_time_imports(todo.pop(), directory):
            source = os.path.abspath(_module_file(module, directory))
            if source not in seen:
                seen.add(source)
                todo.append(source)
    return sorted(seen)


def _digest(paths: list[str], directory: str) -> bytes:
    digest = hashlib.sha256()
    for path in paths:
        with open(path, "rb") as f:
            content = f.read()
        rel = os.path.relpath(path, directory).replace(os.sep, "/")
        digest.update(rel.encode() + b"\0" + hashlib.sha256(content).digest())
    return digest.digest()


def file_stamp(path: str, directory: str = PACKAGE_DIR) -> bytes:
    """SHA-256 over the relative paths and contents of :func:`closure` of ``path``."""
    return _digest(closure(path, directory), directory)


def sources_stamp(directory: str = PACKAGE_DIR) -> bytes:
    """SHA-256 over every ``.py`` file under ``directory`` (the fallback's key)."""
    paths = []
    for root, dirs, files in os.walk(directory):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        paths += [os.path.join(root, n) for n in sorted(files) if n.endswith(".py")]
    return _digest(paths, directory)


@functools.cache
def _cached_stamp(path: str) -> bytes:
    return file_stamp(path)


class _Unavailable(Exception):
    """The numba internals the stamping locator needs are not there."""


def _internals():
    if getattr(numba.config, "CACHE_LOCATOR_CLASSES", None):
        raise _Unavailable("NUMBA_CACHE_LOCATOR_CLASSES replaces numba's locator list")
    try:
        impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl
        return caching._CacheLocator, impl._locator_classes
    except AttributeError as e:
        raise _Unavailable(str(e)) from None


def _locator_class(base, locators):
    class PackageStampLocator(base):
        """Numba's own locator for a kernel of this package, with :func:`file_stamp`
        of its module in place of the file's own time stamp and size."""

        def __init__(self, inner, py_file):
            self._inner = inner
            self._py_file = os.path.abspath(py_file)

        def ensure_cache_path(self):
            self._inner.ensure_cache_path()

        def get_cache_path(self):
            return self._inner.get_cache_path()

        def get_source_stamp(self):
            return _cached_stamp(self._py_file)

        def get_disambiguator(self):
            return self._inner.get_disambiguator()

        @classmethod
        def from_function(cls, py_func, py_file):
            path = os.path.abspath(py_file)
            if os.path.commonpath([path, PACKAGE_DIR]) != PACKAGE_DIR:
                return None  # not a kernel of this package: numba's locators as usual
            for other in locators:
                if other is not cls:
                    inner = other.from_function(py_func, py_file)
                    if inner is not None:
                        return cls(inner, path)
            return None

    return PackageStampLocator


#: how :func:`install` left numba's cache: "stamped" (per-module stamps) or "fallback"
MODE = "unset"


def fallback_dir() -> str:
    """The fallback's cache directory: under ``NUMBA_CACHE_DIR`` (or the user's cache),
    named by :func:`sources_stamp` of the package, so no edit can reach an old entry."""
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.path.expanduser("~"), ".cache", "tracked_env-numba"
    )
    return os.path.join(base, "tracked_env-" + sources_stamp().hex()[:16])


def install() -> str:
    """Stamp the cache of every kernel defined from now on; returns :data:`MODE`.
    Idempotent. Never raises: without numba's internals it warns once and uses
    :func:`fallback_dir`."""
    global MODE
    if MODE != "unset":
        return MODE
    try:
        base, locators = _internals()
        locators.insert(0, _locator_class(base, locators))
        MODE = "stamped"
    except _Unavailable as e:
        numba.config.CACHE_DIR = fallback_dir()
        warnings.warn(
            f"tracked_env: numba {numba.__version__} lacks the cache internals the "
            f"per-module stamps use ({e}); kernels are cached under "
            f"{numba.config.CACHE_DIR}, keyed by the whole package (correct, recompiles "
            "after any edit)",
            RuntimeWarning,
            stacklevel=2,
        )
        MODE = "fallback"
    return MODE


install()
