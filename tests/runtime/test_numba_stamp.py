"""``tracked_env.runtime.numba_stamp``: every kernel's numba cache is stamped with the whole
``tracked_env`` package, so an edit in any module recompiles the kernels that call into
it (numba alone would keep a caller's stale code when only a callee's file changed)."""

from __future__ import annotations

import shutil

from numba.core.registry import CPUDispatcher

import tracked_env.ground
import tracked_env.task.reward
from tracked_env.physics.jit_stats import _kernels
from tracked_env.runtime import numba_stamp as numba_stamp


def _module_kernels(module) -> dict:
    return {n: f for n, f in vars(module).items() if isinstance(f, CPUDispatcher)}


def test_every_kernel_carries_the_package_stamp():
    """The stamping locator was installed before any kernel was defined (it is imported
    first by ``tracked_env``), whatever module defines the kernel: the physics, the
    course geometry, the task's rule kernels."""
    kernels = dict(_kernels())
    for module in (tracked_env.ground, tracked_env.task.reward):
        found = _module_kernels(module)
        assert found, module.__name__
        kernels.update({f"{module.__name__}.{n}": f for n, f in found.items()})
    assert len(kernels) > 10  # the package's kernels were found at all
    for name, kernel in kernels.items():
        locator = kernel._cache._impl.locator
        assert isinstance(locator, numba_stamp.PackageStampLocator), name
        assert locator.get_source_stamp() == numba_stamp.package_stamp(), name


def test_the_stamp_follows_every_module(tmp_path):
    """Editing any one module of a copy of the package, in any subpackage, changes the
    stamp; files that are not Python sources do not."""
    copy = tmp_path / "tracked_env"
    shutil.copytree(numba_stamp.PACKAGE_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    base = numba_stamp.sources_stamp(str(copy))
    assert base == numba_stamp.package_stamp()  # the copy is the package
    (copy / "notes.txt").write_text("not a source")
    assert numba_stamp.sources_stamp(str(copy)) == base
    for module in (
        "physics/stations.py",
        "physics/layout.py",
        "ground/course_row.py",
        "task/reward.py",
    ):
        path = copy / module
        original = path.read_text()
        path.write_text(original + "\n# an edit\n")
        assert numba_stamp.sources_stamp(str(copy)) != base, module
        path.write_text(original)
        assert numba_stamp.sources_stamp(str(copy)) == base, module
