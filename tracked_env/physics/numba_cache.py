"""One freshness stamp for numba's on-disk cache of every kernel in this package.

Numba keys a cached function's freshness on its own source file only: a change in a
function it calls from another file, or in a module-level constant it reads from one,
leaves the old machine code in use (numba's documented cache limitation, numba issue
#1833). The kernels live in several modules of this package (``rhs`` calls
``stations``, ``batch`` calls ``rhs``, all read ``layout``), so each kernel's stamp here is
the hash of every module of the package instead: any edit to the physics recompiles
all of it, as the one-file kernel did. The cache's place is numba's usual one (beside
the sources, or numba's fallbacks); only the stamp differs.

Imported first by the package's ``__init__`` (before any kernel is defined), which
installs :class:`PackageStampLocator` at the head of numba's locator list.
"""

from __future__ import annotations

import functools
import hashlib
import os

from numba.core import caching

#: This package's directory: the kernels whose cache the package stamp covers.
PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
#: Numba's class holding the locator list (``CacheImpl`` from 0.68, ``_CacheImpl`` before).
_CACHE_IMPL = getattr(caching, "CacheImpl", None) or caching._CacheImpl


def sources_stamp(directory: str) -> bytes:
    """SHA-256 over the names and contents of every ``.py`` file in ``directory``."""
    digest = hashlib.sha256()
    for name in sorted(os.listdir(directory)):
        if name.endswith(".py"):
            with open(os.path.join(directory, name), "rb") as f:
                content = f.read()
            digest.update(name.encode() + b"\0" + hashlib.sha256(content).digest())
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
        if os.path.dirname(os.path.abspath(py_file)) != PACKAGE_DIR:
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
