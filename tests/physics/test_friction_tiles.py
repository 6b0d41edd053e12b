"""Tiled friction maps (tracked_env.physics.friction, friction_tiles): a dense grid
given to ``FrictionMap`` comes back cell for cell, every point samples as the dense
grid's clamp rule gives, equal tiles are stored once, and a batch of vehicles on maps
of different sizes steps each as it steps alone."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from tracked_env.physics import FrictionMap, VehicleBatch, settled_state
from tracked_env.physics import layout as L
from tracked_env.physics.friction import stack_maps

T = L.MAP_TILE


def _dense_sample(grid, x0, y0, cell, x, y):
    """The rule on a dense grid: the cell holding the point, clamped to the edges."""
    i = np.clip(np.floor((x - x0) / cell), 0.0, grid.shape[1] - 1.0).astype(np.int64)
    j = np.clip(np.floor((y - y0) / cell), 0.0, grid.shape[0] - 1.0).astype(np.int64)
    return grid[j, i]


def _blocky(rng, ny, nx, values):
    """A grid of rectangles of ``values``: uniform tiles and boundary tiles both."""
    grid = np.full((ny, nx), values[0])
    for _ in range(6):
        j0, i0 = rng.integers(0, ny), rng.integers(0, nx)
        grid[j0 : j0 + rng.integers(1, ny + 1), i0 : i0 + rng.integers(1, nx + 1)] = rng.choice(
            values
        )
    return grid


SHAPES = [(1, 1), (1, 7), (9, 1), (T, T), (T + 1, 2 * T - 1), (37, 53), (120, 90)]


@pytest.mark.parametrize("shape", SHAPES)
def test_a_dense_grid_comes_back_and_samples_as_the_dense_rule(shape):
    rng = np.random.default_rng(shape[0] * 100 + shape[1])
    for grid in (_blocky(rng, *shape, [0.2, 0.5, 0.9]), rng.uniform(0.0, 2.0, shape)):
        fmap = FrictionMap(grid, x0=-3.25, y0=11.0, cell=0.3)
        np.testing.assert_array_equal(fmap.grid, grid)
        assert fmap.shape == shape
        assert fmap.table.shape == (-(-shape[0] // T), -(-shape[1] // T))
        x0, x1, y0, y1 = fmap.extent
        xs = np.concatenate([rng.uniform(x0 - 20, x1 + 20, 5000), x0 + 0.3 * np.arange(-2, 60)])
        ys = np.concatenate([rng.uniform(y0 - 20, y1 + 20, 5000), y0 + 0.3 * np.arange(-2, 60)])
        np.testing.assert_array_equal(
            fmap.mu_at(xs, ys), _dense_sample(grid, -3.25, 11.0, 0.3, xs, ys)
        )


def test_uniform_tiles_of_one_value_share_one_tile():
    """Two values in four blocks of whole tiles: two constant tiles, nothing else; one
    boundary through a tile adds that tile alone."""
    grid = np.full((4 * T, 4 * T), 0.3)
    grid[: 2 * T, : 2 * T] = 0.8
    grid[3 * T :, 3 * T :] = 0.8
    fmap = FrictionMap(grid)
    assert fmap.pool.shape == (2, T, T)
    assert set(fmap.table.ravel().tolist()) == {0, 1}
    assert fmap.table[0, 0] == 0 and fmap.table[0, 3] == 1  # first appearance first
    grid[5, 5] = 0.1
    fmap = FrictionMap(grid)
    assert fmap.pool.shape == (3, T, T) and fmap.table[0, 0] == 2
    np.testing.assert_array_equal(fmap.grid, grid)
    assert fmap.nbytes == fmap.table.nbytes + 3 * T * T * 8


def test_zero_and_negative_zero_are_kept_apart():
    """Values compare bit for bit: a tile holding 0.0 and -0.0 is not uniform."""
    grid = np.zeros((T, T))
    grid[3, 4] = -0.0
    fmap = FrictionMap(grid)
    assert fmap.pool.shape[0] == 1 and fmap.table[0, 0] == 0
    back = fmap.grid
    assert np.signbit(back[3, 4]) and not np.signbit(back[3, 5])


def test_from_tiles_equals_the_dense_constructor_and_checks_its_parts():
    grid = _blocky(np.random.default_rng(4), 40, 70, [0.1, 0.7])
    a = FrictionMap(grid, 1.0, 2.0, 0.5)
    b = FrictionMap.from_tiles(a.table.copy(), a.pool.copy(), 70, 40, 1.0, 2.0, 0.5)
    np.testing.assert_array_equal(b.grid, grid)
    np.testing.assert_array_equal(b.meta, a.meta)
    bad_pool = a.pool.copy()
    bad_pool[0, 2, 3] = 2.5
    cases = [
        ((a.table.astype(np.int64), a.pool, 70, 40), "int32 of shape"),
        ((a.table, a.pool, 81, 40), r"shape \(3, 6\)"),
        ((a.table + a.pool.shape[0], a.pool, 70, 40), "entries must be in"),
        ((a.table, a.pool[:, :4], 70, 40), "pool must have shape"),
        ((a.table, bad_pool, 70, 40), r"tile 0 cell \(3, 2\) is 2.5"),
        ((a.table, a.pool, 0, 40), "nx and ny must be ints >= 1"),
    ]
    for args, word in cases:
        with pytest.raises(ValueError, match=word):
            FrictionMap.from_tiles(*args)


def test_a_map_is_immutable_and_pickles():
    fmap = FrictionMap.patch(0.8, 0.2, (3.0, 9.0), (-2.0, 2.0), cell=0.25)
    with pytest.raises(AttributeError, match="immutable"):
        fmap.cell = 1.0
    with pytest.raises(ValueError):
        fmap.pool[0, 0, 0] = 0.5
    back = pickle.loads(pickle.dumps(fmap))
    np.testing.assert_array_equal(back.grid, fmap.grid)
    assert (back.x0, back.y0, back.cell) == (fmap.x0, fmap.y0, fmap.cell)


def test_a_bad_dense_grid_names_the_cell():
    grid = np.full((3, 4), 0.5)
    grid[2, 1] = -0.1
    with pytest.raises(ValueError, match=r"cell \(1, 2\) is -0.1"):
        FrictionMap(grid)


def _maps():
    rng = np.random.default_rng(9)
    return [
        FrictionMap.uniform(0.6),
        FrictionMap(_blocky(rng, 30, 50, [0.2, 0.9]), x0=-5.0, y0=-10.0, cell=0.5),
        FrictionMap(rng.uniform(0.1, 1.0, (70, 90)), x0=-10.0, y0=-20.0, cell=0.25),
    ]


#: belt commands [m/s] of the three vehicles: turns of different radii
COMMANDS = np.array([[3.0, 5.0], [4.0, 3.5], [5.0, 2.0]])


def _drive(batch, cmd, steps=15):
    for _ in range(steps):
        batch.step(cmd)
    return batch.states.copy(), batch.outputs.copy()


def test_vehicles_on_maps_of_many_sizes_step_as_each_alone():
    """set_maps grows the slots (a bigger map after smaller ones) and leaves every
    vehicle's sampling as its own map's: each equals a batch of one on its map."""
    maps = _maps()
    starts = [settled_state(4.0, y=-1.0 + i, yaw=0.1 * i) for i in range(3)]
    batch = VehicleBatch(3, friction=maps[0], parallel=False)
    batch.set_maps([1], [maps[1]])
    batch.set_maps([2, 0], [maps[2], maps[0]])  # grows past the first slots
    assert batch.pools.shape[1] >= maps[2].pool.shape[0]
    batch.reset(np.arange(3), np.array(starts))
    batch.refresh(np.arange(3))
    first = batch.outputs.copy()
    states, outputs = _drive(batch, COMMANDS)
    assert np.ptp(outputs[:, L.MU_L]) > 0.1  # the maps differ where the vehicles drive
    for i, (m, s) in enumerate(zip(maps, starts, strict=True)):
        alone = VehicleBatch(1, friction=m, parallel=False)
        alone.reset(0, s)
        alone.refresh(0)
        np.testing.assert_array_equal(alone.outputs[0], first[i])
        st, out = _drive(alone, COMMANDS[i : i + 1])
        np.testing.assert_array_equal(st[0], states[i])
        np.testing.assert_array_equal(out[0], outputs[i])


def test_stacked_slots_hold_each_map_at_their_start():
    maps = _maps()
    tables, pools, metas = stack_maps(maps, tables=100, tiles=3)
    assert tables.dtype == np.int32 and tables.shape[1] >= 100
    for g, m in enumerate(maps):
        np.testing.assert_array_equal(tables[g, : m.table.size], m.table.ravel())
        np.testing.assert_array_equal(pools[g, : m.pool.shape[0]], m.pool)
        np.testing.assert_array_equal(metas[g], m.meta)


def test_batched_calls_over_no_vehicle_change_nothing():
    """A vector env's reset of no env: set_maps, reset and refresh of none."""
    batch = VehicleBatch(2, friction=FrictionMap.uniform(0.5), parallel=False)
    before = batch.outputs.copy(), batch.states.copy()
    none = np.array([], dtype=np.int64)
    batch.set_maps(none, [])
    batch.reset(none, np.empty((0, L.NX)))
    batch.refresh(none)
    np.testing.assert_array_equal(batch.outputs, before[0])
    np.testing.assert_array_equal(batch.states, before[1])
