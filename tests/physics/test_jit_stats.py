"""``tracked_env.physics.compile_stats``: numba's per-kernel compile and cache counts."""

from __future__ import annotations

import json

import numpy as np

from tracked_env.physics import FrictionMap, VehicleBatch, VehicleParams, compile_stats
from tracked_env.physics import layout as L
from tracked_env.physics.friction_sampling import sample_friction_many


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
    """A layout no caller uses (a strided 'A' grid) adds one signature, compiled or
    loaded, to the kernel called and to no other entry point."""
    before = compile_stats()
    grid = np.arange(12.0).reshape(3, 4)[:, ::2]  # non-contiguous: a signature of its own
    xs = np.array([0.5, 1.5])
    out = np.empty(2)
    sample_friction_many(grid, np.array([0.0, 0.0, 1.0]), xs, xs, out)
    assert out.tolist() == [grid[0, 0], grid[1, 1]]
    after = compile_stats()
    s0, s1 = before["sample_friction_many"], after["sample_friction_many"]
    assert s1["signatures"] == s0["signatures"] + 1
    assert s1["compiled"] + s1["cache_hits"] == s0["compiled"] + s0["cache_hits"] + 1
    assert after["advance_batch_serial"] == before["advance_batch_serial"]
