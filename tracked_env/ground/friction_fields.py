"""Course-frame friction fields sampled into tiled friction maps, many maps per call.

A field is a rule over a course's frame (``FIELD_*``, bounds ``lo``, ``hi`` [m]): a
cell whose centre projects (:func:`tracked_env.ground.project`) where the rule holds
takes ``mu_in``, every other cell ``mu_out``. Map m covers ``ny[m] x nx[m]`` cells of
``cell[m]`` metres from corner ``(x0[m], y0[m])``; cell (i, j)'s centre is
``(x0 + (i + 0.5) cell, y0 + (j + 0.5) cell)``.

Two passes over the tiles (:mod:`tracked_env.physics.friction_tiles`), so a map's
memory is known before it is allocated: :func:`plan_fields` samples each tile's cell
centres until two differ (mixed) or all agree (uniform) and returns the memory;
:func:`fill_fields` allocates and samples the mixed tiles in full. A small map
(:data:`DENSE_CELLS`) is sampled whole once into a bounded scratch grid instead. Every
cell takes the value the dense grid of the same rule gives, bit for bit. Serial on
purpose (measured): docs/physics.md, "Friction maps"."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from ..physics import FrictionMap
from ..physics.friction_tiles import (
    classify_grid,
    fill_constant_tiles,
    fill_grid_tiles,
    number_tiles,
    same_bits,
)
from ..physics.layout import MAP_TILE
from .projection import project

#: Field kinds: where a cell takes ``mu_in``.
FIELD_S_BAND = 0  # lo <= progress < hi (a patch; or, lo = -inf, a step at hi)
FIELD_LEFT = 1  # left of the centreline (lateral offset > 0)
FIELD_RIGHT = 2  # right of it (lateral offset < 0)


@njit(cache=True, inline="always")
def _field_value(c, x, y, kind, lo, hi, mu_in, mu_out):
    s, e, _, _ = project(c, x, y)
    if kind == FIELD_S_BAND:
        return mu_in if lo <= s < hi else mu_out
    if kind == FIELD_LEFT:
        return mu_in if e > 0.0 else mu_out
    return mu_in if e < 0.0 else mu_out


@njit(cache=True)
def _classify(c, x0, y0, nx, ny, ntx, nty, cell, kind, lo, hi, mu_in, mu_out, mixed, value):
    """Pass 1 over one map: ``mixed`` and ``value`` (its nty * ntx tiles)."""
    for tj in range(nty):
        for ti in range(ntx):
            t = tj * ntx + ti
            j0, i0 = tj * MAP_TILE, ti * MAP_TILE
            first = _field_value(
                c, x0 + (i0 + 0.5) * cell, y0 + (j0 + 0.5) * cell, kind, lo, hi, mu_in, mu_out
            )
            mix = False
            for j in range(j0, min(j0 + MAP_TILE, ny)):
                y = y0 + (j + 0.5) * cell
                for i in range(i0, min(i0 + MAP_TILE, nx)):
                    v = _field_value(c, x0 + (i + 0.5) * cell, y, kind, lo, hi, mu_in, mu_out)
                    if not same_bits(v, first):
                        mix = True
                        break
                if mix:
                    break
            mixed[t] = mix
            value[t] = first


@njit(cache=True)
def _dense_grid(c, x0, y0, nx, ny, cell, kind, lo, hi, mu_in, mu_out, out):
    """Every cell of one map into ``out`` (ny, nx), row by row."""
    for j in range(ny):
        y = y0 + (j + 0.5) * cell
        for i in range(nx):
            out[j, i] = _field_value(c, x0 + (i + 0.5) * cell, y, kind, lo, hi, mu_in, mu_out)


@njit(cache=True)
def plan_kernel(
    courses, x0, y0, nx, ny, ntx, nty, cell, tile_start, dense_start, kind, lo, hi,
    mu_in, mu_out, scratch, mixed, value, table, n_const, n_stored,
):  # fmt: skip
    """Pass 1 over every map (map m's tiles at ``[tile_start[m], tile_start[m + 1])``)
    and the tile numbers (:func:`~tracked_env.physics.friction_tiles.number_tiles`). A
    map with ``dense_start[m] >= 0`` is small: sampled once, whole, into ``scratch``
    from there, and classified from it (pass 2 then copies its mixed tiles)."""
    for m in range(courses.shape[0]):
        a, b = tile_start[m], tile_start[m + 1]
        if same_bits(mu_in[m], mu_out[m]):  # one value whatever the rule: no sampling
            mixed[a:b] = False
            value[a:b] = mu_in[m]
        elif dense_start[m] >= 0:
            d = dense_start[m]
            grid = scratch[d : d + nx[m] * ny[m]].reshape((ny[m], nx[m]))
            _dense_grid(
                courses[m], x0[m], y0[m], nx[m], ny[m], cell[m],
                kind[m], lo[m], hi[m], mu_in[m], mu_out[m], grid,
            )  # fmt: skip
            classify_grid(grid, ntx[m], nty[m], mixed[a:b], value[a:b])
        else:
            _classify(
                courses[m], x0[m], y0[m], nx[m], ny[m], ntx[m], nty[m], cell[m],
                kind[m], lo[m], hi[m], mu_in[m], mu_out[m], mixed[a:b], value[a:b],
            )  # fmt: skip
    number_tiles(mixed, value, tile_start, table, n_const, n_stored)


@njit(cache=True)
def fill_kernel(
    courses, x0, y0, nx, ny, ntx, cell, tile_start, dense_start, kind, lo, hi,
    mu_in, mu_out, scratch, mixed, value, table, n_const, pool, pool_start,
):  # fmt: skip
    """Pass 2: the constant tiles, then every mixed tile into ``pool`` (map m's tile k
    at ``pool_start[m] + k``): a small map's from its scratch grid, a large one's by
    sampling every cell; cells past the map repeat the nearest map cell."""
    fill_constant_tiles(mixed, value, table, tile_start, n_const, pool, pool_start)
    for m in range(courses.shape[0]):
        a, b = tile_start[m], tile_start[m + 1]
        tiles = pool[pool_start[m] :]
        if dense_start[m] >= 0:
            d = dense_start[m]
            grid = scratch[d : d + nx[m] * ny[m]].reshape((ny[m], nx[m]))
            fill_grid_tiles(grid, ntx[m], mixed[a:b], table[a:b], tiles)
            continue
        c = courses[m]
        for t in range(a, b):
            if not mixed[t]:
                continue
            j0, i0 = ((t - a) // ntx[m]) * MAP_TILE, ((t - a) % ntx[m]) * MAP_TILE
            tile = tiles[table[t]]
            for cj in range(MAP_TILE):
                y = y0[m] + (min(j0 + cj, ny[m] - 1) + 0.5) * cell[m]
                for ci in range(MAP_TILE):
                    x = x0[m] + (min(i0 + ci, nx[m] - 1) + 0.5) * cell[m]
                    tile[cj, ci] = _field_value(c, x, y, kind[m], lo[m], hi[m], mu_in[m], mu_out[m])


class FieldPlan(NamedTuple):
    """Pass 1 of :func:`plan_fields`: the maps' layout, tile numbers and memory."""

    args: tuple  # (courses, x0, y0, nx, ny, ntx, cell, tile_start, dense_start, kind, lo,
    #               hi, mu_in, mu_out, scratch)
    mixed: np.ndarray  # (tiles,) bool
    value: np.ndarray  # (tiles,) a uniform tile's value
    table: np.ndarray  # (tiles,) int32 each tile's number in its map's pool
    n_const: np.ndarray  # (M,) constant tiles per map
    n_stored: np.ndarray  # (M,) tiles per map's pool (constant + mixed)
    nbytes: np.ndarray  # (M,) bytes each map will hold (its table and pool)


#: [cells] a map of at most this many cells is sampled whole into a scratch grid in
#: pass 1 (its bytes, 1 MB at most, are freed with the plan) and its mixed tiles are
#: copied from it, so each cell is sampled once; a larger map samples its mixed tiles
#: again in pass 2 (a few per cent of its cells). The default 1 m maps are ~5,000 cells.
DENSE_CELLS = 2**17


def plan_fields(courses, x0, y0, nx, ny, cell, kind, lo, hi, mu_in, mu_out) -> FieldPlan:
    """Pass 1 for M maps (each argument (M,), ``courses`` (M, NCOURSE)): which tiles
    are stored, and the bytes each map needs, before anything of its size exists."""
    nx, ny = np.asarray(nx, np.int64), np.asarray(ny, np.int64)
    ntx, nty = -(-nx // MAP_TILE), -(-ny // MAP_TILE)
    tile_start = np.zeros(nx.size + 1, dtype=np.int64)
    np.cumsum(ntx * nty, out=tile_start[1:])
    cells = nx * ny
    small = cells <= DENSE_CELLS
    dense_start = np.where(small, np.cumsum(np.where(small, cells, 0)) - cells, -1)
    scratch = np.empty(int(cells[small].sum()))
    tiles = int(tile_start[-1])
    mixed, value = np.empty(tiles, dtype=np.bool_), np.empty(tiles)
    table = np.empty(tiles, dtype=np.int32)
    n_const, n_stored = np.empty(nx.size, np.int64), np.empty(nx.size, np.int64)
    x0, y0, cell, lo, hi, mu_in, mu_out = (
        np.asarray(v, dtype=np.float64) for v in (x0, y0, cell, lo, hi, mu_in, mu_out)
    )
    kind = np.asarray(kind, dtype=np.int64)
    args = (courses, x0, y0, nx, ny, ntx, cell, tile_start, dense_start, kind, lo, hi,
            mu_in, mu_out, scratch)  # fmt: skip
    plan_kernel(*args[:6], nty, *args[6:], mixed, value, table, n_const, n_stored)
    nbytes = np.diff(tile_start) * table.itemsize + n_stored * (MAP_TILE * MAP_TILE * 8)
    return FieldPlan(args, mixed, value, table, n_const, n_stored, nbytes)


def fill_fields(plan: FieldPlan) -> list[FrictionMap]:
    """Pass 2: allocate the planned maps' pools, fill them, and make the maps."""
    _, x0, y0, nx, ny, ntx, cell, tile_start, *_ = plan.args
    pool_start = np.zeros(nx.size + 1, dtype=np.int64)
    np.cumsum(plan.n_stored, out=pool_start[1:])
    pool = np.empty((pool_start[-1], MAP_TILE, MAP_TILE))
    fill_kernel(*plan.args, plan.mixed, plan.value, plan.table, plan.n_const, pool, pool_start)
    maps = []
    for m in range(nx.size):
        table = plan.table[tile_start[m] : tile_start[m + 1]].reshape(-1, ntx[m])
        tiles = pool[pool_start[m] : pool_start[m + 1]]
        if nx.size > 1:  # each map its own arrays, freed with it
            table, tiles = table.copy(), tiles.copy()
        # values mu_in / mu_out (checked draws), laid out by the kernels: no checks
        maps.append(
            FrictionMap._of_tiles(
                table, tiles, int(nx[m]), int(ny[m]), float(x0[m]), float(y0[m]), float(cell[m])
            )
        )
    return maps
