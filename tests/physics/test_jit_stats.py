"""``tracked_env.physics.compile_stats``: numba's per-kernel compile and cache counts."""

from __future__ import annotations

import json

import numpy as np

from tracked_env.physics import FrictionMap, VehicleBatch, VehicleParams, compile_stats
from tracked_env.physics import layout as L
from tracked_env.physics.ros2 import cholesky_inplace


def test_every_kernel_is_counted_as_plain_data():
    """Every jitted function of the kernel modules is there, once, as JSON-able ints,
    and each signature it holds was either compiled here or loaded from the cache."""
    VehicleBatch(1, VehicleParams(), FrictionMap.uniform(0.8), 0.1, parallel=False).step(
        np.zeros((1, L.NU))
    )
    stats = compile_stats()
    assert json.loads(json.dumps(stats)) == stats
    for name in ("advance_batch_serial", "advance_batch_parallel", "rhs", "assemble_matrix"):
        assert name in stats
    assert stats["advance_batch_serial"]["module"] == "batch"
    assert stats["advance_batch_serial"]["signatures"] >= 1  # the step above needed one
    for name, s in stats.items():
        assert s["signatures"] == s["compiled"] + s["cache_hits"], name


def test_a_new_signature_is_counted_once():
    """A layout no caller uses (a Fortran-ordered matrix) adds one signature, compiled
    or loaded, to the kernel called and to no other entry point."""
    before = compile_stats()
    m = np.random.default_rng(0).normal(size=(6, 6))
    spd = m @ m.T + 6.0 * np.eye(6)
    a = np.asfortranarray(spd)  # 'F' layout: a signature of its own
    cholesky_inplace(a)
    np.testing.assert_allclose(np.tril(a), np.linalg.cholesky(spd), rtol=1e-12)
    after = compile_stats()
    s0, s1 = before["cholesky_inplace"], after["cholesky_inplace"]
    assert s1["signatures"] == s0["signatures"] + 1
    assert s1["compiled"] + s1["cache_hits"] == s0["compiled"] + s0["cache_hits"] + 1
    assert after["advance_batch_serial"] == before["advance_batch_serial"]
