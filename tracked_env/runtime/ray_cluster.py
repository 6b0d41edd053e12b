"""Ray, only when a Ray backend is asked for: connect to an existing cluster, or start a
local one that listens on loopback only.

Nothing here imports Ray at module level: ``import tracked_env`` never needs it. The
``[ray]`` extra pins the version this was tested with (:data:`RAY_VERSION`).
An existing cluster: ``address`` (or ``RAY_ADDRESS``), e.g. ``ray://head:10001`` or
``head:6379``; its nodes need this package (same version), and results come back to
the calling process. A local cluster (no address): a new one-node cluster sized to the
machine (or ``num_cpus``), no dashboard, usage statistics off, every listener on
127.0.0.1 (through the private, undocumented ``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0``,
guarded by ``tests/runtime/test_ray_cluster.py::test_local_cluster_listens_on_loopback_only``).
Workers get :data:`WORKER_ENV`: one numba (and OpenMP/MKL) thread each and numba's
``workqueue`` layer; they load the cached kernels, and ``NUMBA_CACHE_DIR``, if set here,
is passed on. The why of each: docs/ray.md."""

from __future__ import annotations

import os
import sys

#: the version the ``[ray]`` extra pins (pyproject.toml); a test checks they agree
RAY_VERSION = "2.60.0"

#: environment of every Ray worker process (set before numba or torch is imported)
WORKER_ENV = {
    "NUMBA_NUM_THREADS": "1",
    "NUMBA_THREADING_LAYER": "workqueue",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}

#: environment of a local cluster's processes (they inherit ours when ray.init starts them)
LOCAL_CLUSTER_ENV = {
    "RAY_USAGE_STATS_ENABLED": "0",  # documented: no usage statistics are collected or sent
    "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",  # private: listeners on 127.0.0.1 (see above)
}

LOOPBACK = "127.0.0.1"


class RayUnavailable(RuntimeError):
    """The Ray backend was asked for but Ray is not installed."""


def import_ray():
    try:
        import ray
    except ImportError as e:
        raise RayUnavailable(
            f"the ray backend needs Ray: pip install 'tracked-env[ray]' (ray=={RAY_VERSION})"
        ) from e
    return ray


def worker_env() -> dict[str, str]:
    env = dict(WORKER_ENV)
    if os.environ.get("NUMBA_CACHE_DIR"):
        env["NUMBA_CACHE_DIR"] = os.environ["NUMBA_CACHE_DIR"]
    return env


def connect(address: str | None = None, num_cpus: int | None = None):
    """The ``ray`` module, initialised: the running connection if there is one, else the
    cluster at ``address`` (or ``RAY_ADDRESS``), else a new loopback-only local cluster
    with ``num_cpus`` CPUs (default: all of this machine's). Raises ``ConnectionError``
    when the cluster at ``address`` cannot be joined."""
    running = sys.modules.get("ray")
    if running is not None and running.is_initialized():
        return running
    if num_cpus is not None and num_cpus < 1:
        raise ValueError(f"num_cpus must be >= 1, got {num_cpus}")
    address = address or os.environ.get("RAY_ADDRESS") or None
    if not address:
        # before Ray is imported: it reads these once, here and in every process it starts
        os.environ.update(LOCAL_CLUSTER_ENV)
    ray = import_ray()
    runtime_env = {"env_vars": worker_env()}
    if address:
        ray.init(address=address, runtime_env=runtime_env, log_to_driver=True)
        return ray
    from ray._private import ray_constants

    # Ray imported before the setting above (by the caller) read it as on; the node
    # address below must not be rewritten to a routable one either way.
    ray_constants.ENABLE_RAY_CLUSTER = False
    ray.init(
        address="local",  # a new cluster, never a `ray start` one found on this machine
        num_cpus=num_cpus,  # None: Ray's count (it respects container CPU limits)
        include_dashboard=False,
        _node_ip_address=LOOPBACK,
        runtime_env=runtime_env,
        log_to_driver=True,
    )
    return ray


def cluster_cpus(ray) -> int:
    """CPUs the connected cluster offers (at least 1)."""
    return max(1, int(ray.cluster_resources().get("CPU", 1)))
