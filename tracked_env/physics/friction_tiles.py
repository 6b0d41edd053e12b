"""Tiling a friction map: the steps shared by every map builder.

A map of ny x nx cells is cut into T x T tiles (T = :data:`.layout.MAP_TILE`; the last
row and column of tiles reach past the map, their cells there repeating the nearest map
cell, which the sampling's clamp never reads). A builder classifies each tile
(``mixed[t]``, or else the one value ``value[t]`` all its cells hold:
:func:`classify_grid` for a dense grid, ``tracked_env.ground.friction_fields`` for a
course-frame field); numbers the tiles (:func:`number_tiles`: a map's uniform tiles of
one value share one constant tile, numbered first in order of first appearance, then
its mixed tiles in row order; the count is the map's memory, known before anything is
allocated); then allocates the pool and fills the constant tiles
(:func:`fill_constant_tiles`) and the mixed ones (:func:`fill_grid_tiles`, or the
field's own). Tiles of many maps are numbered in one call: map m's are
``[tile_start[m], tile_start[m + 1])`` of the flat arrays, row-major over its ``ntx[m]``
tile columns. Values compare bit for bit (0.0 and -0.0 differ)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.typed import Dict

from .layout import MAP_TILE


def tile_counts(nx: int, ny: int) -> tuple[int, int]:
    """(ntx, nty): tiles along x and y over ``nx`` x ``ny`` cells."""
    return -(-nx // MAP_TILE), -(-ny // MAP_TILE)


@njit(cache=True)
def same_bits(a, b):
    """Whether floats ``a`` and ``b`` (not NaN) are one bit pattern: == but telling
    0.0 from -0.0."""
    return a == b and (a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b))


@njit(cache=True)
def classify_grid(grid, ntx, nty, mixed, value):
    """Step 1 for a dense ``grid`` (ny, nx): ``mixed`` (nty * ntx,) and ``value``."""
    ny, nx = grid.shape
    for tj in range(nty):
        for ti in range(ntx):
            t = tj * ntx + ti
            j0, i0 = tj * MAP_TILE, ti * MAP_TILE
            first = grid[j0, i0]
            mix = False
            for j in range(j0, min(j0 + MAP_TILE, ny)):
                for i in range(i0, min(i0 + MAP_TILE, nx)):
                    if not same_bits(grid[j, i], first):
                        mix = True
                        break
                if mix:
                    break
            mixed[t] = mix
            value[t] = first


@njit(cache=True)
def number_tiles(mixed, value, tile_start, table, n_const, n_stored):
    """Step 2: ``table`` (tiles,) int32 each tile's number in its map's pool;
    ``n_const`` (M,) and ``n_stored`` (M,) (constant + mixed) tiles per map."""
    bits = value.view(np.int64)  # one key per bit pattern
    for m in range(tile_start.shape[0] - 1):
        a, b = tile_start[m], tile_start[m + 1]
        number = Dict.empty(key_type=types.int64, value_type=types.int64)
        for t in range(a, b):  # constant tiles, first appearance first
            if not mixed[t]:
                k = number.get(bits[t], -1)
                if k < 0:
                    k = len(number)
                    number[bits[t]] = k
                table[t] = k
        stored = len(number)
        n_const[m] = stored
        for t in range(a, b):
            if mixed[t]:
                table[t] = stored
                stored += 1
        n_stored[m] = stored


@njit(cache=True)
def fill_constant_tiles(mixed, value, table, tile_start, n_const, pool, pool_start):
    """Step 3, constant tiles: map m's tile k < ``n_const[m]`` is
    ``pool[pool_start[m] + k]``, every cell its value."""
    for m in range(tile_start.shape[0] - 1):
        done = 0
        for t in range(tile_start[m], tile_start[m + 1]):
            if done == n_const[m]:
                break
            k = table[t]
            if not mixed[t] and k == done:  # a constant's first tile
                pool[pool_start[m] + k, :, :] = value[t]
                done += 1


@njit(cache=True)
def fill_grid_tiles(grid, ntx, mixed, table, pool):
    """Step 3, mixed tiles of a dense ``grid`` (ny, nx) into its ``pool``; cells past
    the map repeat the nearest map cell."""
    ny, nx = grid.shape
    for t in range(mixed.shape[0]):
        if not mixed[t]:
            continue
        j0, i0 = (t // ntx) * MAP_TILE, (t % ntx) * MAP_TILE
        k = table[t]
        for cj in range(MAP_TILE):
            j = min(j0 + cj, ny - 1)
            for ci in range(MAP_TILE):
                pool[k, cj, ci] = grid[j, min(i0 + ci, nx - 1)]


@njit(cache=True)
def densify(table, pool, ntx, ny, nx, out):
    """The dense grid ``out`` (ny, nx) of a tiled map (``table`` flat)."""
    for j in range(ny):
        for i in range(nx):
            out[j, i] = pool[
                table[(j // MAP_TILE) * ntx + i // MAP_TILE], j % MAP_TILE, i % MAP_TILE
            ]


def tiles_of_grid(grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ``table`` (nty, ntx) int32 and ``pool`` (P, T, T) of a dense ``grid``."""
    ny, nx = grid.shape
    ntx, nty = tile_counts(nx, ny)
    mixed = np.empty(ntx * nty, dtype=np.bool_)
    value = np.empty(ntx * nty)
    classify_grid(grid, ntx, nty, mixed, value)
    table = np.empty(ntx * nty, dtype=np.int32)
    n_const, n_stored = np.empty(1, np.int64), np.empty(1, np.int64)
    starts = np.array([0, ntx * nty], dtype=np.int64)
    number_tiles(mixed, value, starts, table, n_const, n_stored)
    pool = np.empty((int(n_stored[0]), MAP_TILE, MAP_TILE))
    fill_constant_tiles(mixed, value, table, starts, n_const, pool, starts[:1])
    fill_grid_tiles(grid, ntx, mixed, table, pool)
    return table.reshape(nty, ntx), pool
