"""Numba's compile statistics of the physics kernels, as plain data.

Every kernel is ``@njit(cache=True)``: a process either compiles a signature or loads it
from numba's on-disk cache beside the sources. :func:`compile_stats` says which happened
how often, per kernel, so a tool can tell a cold cache (or one a worker cannot see)
from a warm one without reaching into numba's dispatchers itself.
"""

from __future__ import annotations

import importlib
import pkgutil

from numba.core.dispatcher import Dispatcher


def _kernels() -> dict[str, Dispatcher]:
    """Every jitted function defined in a module of this package, by its name."""
    package = importlib.import_module(__package__)
    found: dict[str, Dispatcher] = {}
    for info in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module(f"{__package__}.{info.name}")
        for name, obj in vars(module).items():
            if isinstance(obj, Dispatcher) and obj.py_func.__module__ == module.__name__:
                if name in found:  # keys are bare names: keep them unambiguous
                    raise RuntimeError(f"two kernels named {name!r} in {__package__}")
                found[name] = obj
    return found


def compile_stats() -> dict[str, dict[str, int | str]]:
    """Per kernel of :mod:`tracked_env.physics` (keyed by function name), in this process:
    ``signatures``: the compiled type signatures it holds, each one either
    ``compiled`` (a numba cache miss: compiled here) or ``cache_hits`` (loaded from the
    on-disk cache), so ``signatures == compiled + cache_hits``; and ``module``.

    A kernel called only from other kernels holds signatures only if one of its callers
    was compiled here (a caller loaded from the cache brings its callees' code along).
    """
    stats = {}
    for name, kernel in sorted(_kernels().items()):
        stats[name] = {
            "module": kernel.py_func.__module__.rpartition(".")[2],
            "signatures": len(kernel.signatures),
            "compiled": int(sum(kernel.stats.cache_misses.values())),
            "cache_hits": int(sum(kernel.stats.cache_hits.values())),
        }
    return stats


def batch_compiles() -> int:
    """How many signatures of the batch drivers (the kernels a step calls) this process
    compiled instead of loading them from numba's cache: 0 on a warm, shared cache."""
    stats = compile_stats()
    return sum(stats[k]["compiled"] for k in ("advance_batch_parallel", "advance_batch_serial"))
