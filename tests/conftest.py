"""Set before any test module can import pygame: ``SDL_VIDEODRIVER=dummy``, so the
``render_mode="human"`` tests never open a window. The shared env fixtures live in
:mod:`tests.env_helpers`; here: slow tests counted as integration tests, and the
session's Ray cluster."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
if int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")) > 1:
    # several xdist workers fill the cores: one thread each for torch's and numba's
    # parallel code (as tracked_env.runtime.ray_cluster.WORKER_ENV gives Ray's workers),
    # set before either is imported; two threads a worker on two cores spin against
    # each other (a PPO test ran 5 times slower so)
    for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
        os.environ.setdefault(name, "1")

from tests.env_helpers import env_id  # noqa: E402, F401  (the fixture, for every test)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    """Every ``slow`` test is an ``integration`` test too, before ``-m`` selects: a
    ``-m`` on the command line replaces addopts' ``-m 'not slow'``, and the quick tier
    ``-m "not integration"`` must leave the slow tests out as the default run does."""
    for item in items:
        if item.get_closest_marker("slow") and not item.get_closest_marker("integration"):
            item.add_marker(pytest.mark.integration)


@pytest.fixture(scope="session")
def ray_cluster():
    """One small local Ray cluster (2 CPUs) for every test that needs one (the modules
    using it are in ``xdist_group("ray")``, so under xdist they share one worker and
    this one cluster); skipped when Ray is not installed."""
    ray = pytest.importorskip("ray")
    from tracked_env.runtime import ray_cluster as cluster

    if ray.is_initialized():
        ray.shutdown()
    r = cluster.connect(num_cpus=2)
    yield r
    r.shutdown()
