"""One freshness stamp for numba's on-disk cache of every kernel in ``tracked_env``.

Numba keys a cached function's freshness on its own source file only: a change in a
function it calls from another file, or in a module-level constant it reads from one,
leaves the old machine code in use (numba's documented cache limitation,
https://github.com/numba/numba/issues/1833). The kernels live in many modules
(``physics.rhs`` calls ``physics.stations``, ``physics.batch`` calls ``physics.rhs``,
all read ``physics.layout``; the ``ground`` kernels call one another; the task's rule
kernels read ``physics.layout``), so each kernel's stamp here is the hash of every
module of the package and its subpackages instead: any edit to ``tracked_env``
recompiles all of its kernels (about 50 s on 2 cores), never leaving stale machine
code. The cache's place is numba's usual one (beside the sources, or numba's
fallbacks); only the stamp differs.

Imported first by ``tracked_env/__init__.py`` (before any kernel is defined), which
installs :class:`PackageStampLocator` at the head of numba's locator list."""

from __future__ import annotations

import functools
import hashlib
import os

from numba.core import caching

#: The ``tracked_env`` package's directory: the kernels whose cache the stamp covers.
PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: Numba's class holding the locator list (``CacheImpl`` from 0.68, ``_CacheImpl`` before).
_CACHE_IMPL = getattr(caching, "CacheImpl", None) or caching._CacheImpl


def sources_stamp(directory: str) -> bytes:
    """SHA-256 over the relative paths and contents of every ``.py`` file under
    ``directory`` (subpackages included, ``__pycache__`` skipped)."""
    digest = hashlib.sha256()
    for root, dirs, files in os.walk(directory):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            if name.endswith(".py"):
                path = os.path.join(root, name)
                with open(path, "rb") as f:
                    content = f.read()
                rel = os.path.relpath(path, directory).replace(os.sep, "/")
                digest.update(rel.encode() + b"\0" + hashlib.sha256(content).digest())
    return digest.digest()


@functools.cache
def package_stamp() -> bytes:
    """:func:`sources_stamp` of this package, once per process."""
    return sources_stamp(PACKAGE_DIR)


class PackageStampLocator(caching._CacheLocator):
    """Numba's own cache locator for a kernel of this package, with the package's stamp
    (:func:`package_stamp`) in place of its file's."""

    def __init__(self, inner: caching._CacheLocator):
        self._inner = inner

    def ensure_cache_path(self):
        self._inner.ensure_cache_path()

    def get_cache_path(self):
        return self._inner.get_cache_path()

    def get_source_stamp(self):
        return package_stamp()

    def get_disambiguator(self):
        return self._inner.get_disambiguator()

    @classmethod
    def from_function(cls, py_func, py_file):
        if os.path.commonpath([os.path.abspath(py_file), PACKAGE_DIR]) != PACKAGE_DIR:
            return None  # not a kernel of this package: numba's locators as usual
        for other in _CACHE_IMPL._locator_classes:
            if other is not cls:
                inner = other.from_function(py_func, py_file)
                if inner is not None:
                    return cls(inner)
        return None


def install() -> None:
    """Put :class:`PackageStampLocator` first in numba's locator list (idempotent)."""
    locators = _CACHE_IMPL._locator_classes
    if PackageStampLocator not in locators:
        locators.insert(0, PackageStampLocator)


install()
