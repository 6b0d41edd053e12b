"""Course-frame friction fields sampled into tiled friction maps, many maps per call.

A field is a rule over a course's frame (``FIELD_*``, bounds ``lo``, ``hi`` [m]): a
cell whose centre projects (:func:`tracked_env.course.project`) where the rule holds
takes ``mu_in``, every other cell ``mu_out``. Map m covers ``ny[m] x nx[m]`` cells of
``cell[m]`` metres from corner ``(x0[m], y0[m])``; cell (i, j)'s centre is
``(x0 + (i + 0.5) cell, y0 + (j + 0.5) cell)``.

The maps are built in tiles (:mod:`tracked_env.physics.friction_tiles`) in two
passes, so that a map's memory is known before it is allocated (:func:`plan_fields`
returns it, :func:`fill_fields` allocates and fills):

1. every cell centre of a tile is sampled until two differ (a mixed tile: the rest
   wait for pass 2) or all agree (a uniform tile: done);
2. the mixed tiles, the only ones stored, are sampled in full.

So every cell takes the value the dense grid of the same rule gives, bit for bit.
Serial on purpose: a ``prange`` version of the dense sampler measured slower on a busy
2-core machine (a short parallel region waits for its slowest thread).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from .course import project
from .physics import FrictionMap
from .physics.friction_tiles import (
    fill_constant_tiles,
    number_tiles,
    same_bits,
    tile_counts,
)
from .physics.layout import MAP_TILE

#: Field kinds: where a cell takes ``mu_in``.
FIELD_S_BAND = 0  # lo <= progress < hi (a patch; or, lo = -inf, a step at hi)
FIELD_LEFT = 1  # left of the centreline (lateral offset > 0)
FIELD_RIGHT = 2  # right of it (lateral offset < 0)


@njit(cache=True)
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
def classify_fields(
    courses, x0, y0, nx, ny, ntx, nty, cell, tile_start, kind, lo, hi, mu_in, mu_out,
    mixed, value,
):  # fmt: skip
    """Pass 1 over every map: map m's tiles at ``[tile_start[m], tile_start[m + 1])``."""
    for m in range(courses.shape[0]):
        a, b = tile_start[m], tile_start[m + 1]
        if same_bits(mu_in[m], mu_out[m]):  # one value whatever the rule: no sampling
            mixed[a:b] = False
            value[a:b] = mu_in[m]
            continue
        _classify(
            courses[m], x0[m], y0[m], nx[m], ny[m], ntx[m], nty[m], cell[m],
            kind[m], lo[m], hi[m], mu_in[m], mu_out[m], mixed[a:b], value[a:b],
        )  # fmt: skip


@njit(cache=True)
def fill_field_tiles(
    courses, x0, y0, nx, ny, ntx, cell, tile_start, kind, lo, hi, mu_in, mu_out,
    mixed, table, pool, pool_start,
):  # fmt: skip
    """Pass 2: every cell of every mixed tile into ``pool`` (map m's tile k at
    ``pool_start[m] + k``); cells past the map repeat the nearest map cell."""
    for m in range(courses.shape[0]):
        c = courses[m]
        for t in range(tile_start[m], tile_start[m + 1]):
            if not mixed[t]:
                continue
            local = t - tile_start[m]
            j0, i0 = (local // ntx[m]) * MAP_TILE, (local % ntx[m]) * MAP_TILE
            tile = pool[pool_start[m] + table[t]]
            for cj in range(MAP_TILE):
                y = y0[m] + (min(j0 + cj, ny[m] - 1) + 0.5) * cell[m]
                for ci in range(MAP_TILE):
                    x = x0[m] + (min(i0 + ci, nx[m] - 1) + 0.5) * cell[m]
                    tile[cj, ci] = _field_value(c, x, y, kind[m], lo[m], hi[m], mu_in[m], mu_out[m])


class FieldPlan(NamedTuple):
    """Pass 1 of :func:`plan_fields`: the maps' layout, tile numbers and memory."""

    args: tuple  # (courses, x0, y0, nx, ny, ntx, cell, tile_start, kind, lo, hi, mu_in, mu_out)
    mixed: np.ndarray  # (tiles,) bool
    value: np.ndarray  # (tiles,) a uniform tile's value
    table: np.ndarray  # (tiles,) int32 each tile's number in its map's pool
    n_const: np.ndarray  # (M,) constant tiles per map
    n_stored: np.ndarray  # (M,) tiles per map's pool (constant + mixed)
    nbytes: np.ndarray  # (M,) bytes each map will hold (its table and pool)


def plan_fields(courses, x0, y0, nx, ny, cell, kind, lo, hi, mu_in, mu_out) -> FieldPlan:
    """Pass 1 for M maps (each argument (M,), ``courses`` (M, NCOURSE)): which tiles
    are stored, and the bytes each map needs, before anything of its size exists."""
    nx, ny = np.asarray(nx, np.int64), np.asarray(ny, np.int64)
    ntx, nty = (np.array(v, dtype=np.int64) for v in zip(*map(tile_counts, nx, ny), strict=True))
    tile_start = np.concatenate([[0], np.cumsum(ntx * nty)]).astype(np.int64)
    mixed = np.empty(tile_start[-1], dtype=np.bool_)
    value = np.empty(tile_start[-1])
    f64 = [np.asarray(v, dtype=np.float64) for v in (x0, y0, cell, lo, hi, mu_in, mu_out)]
    x0, y0, cell, lo, hi, mu_in, mu_out = f64
    kind = np.asarray(kind, dtype=np.int64)
    classify_fields(
        courses, x0, y0, nx, ny, ntx, nty, cell, tile_start, kind, lo, hi, mu_in, mu_out,
        mixed, value,
    )  # fmt: skip
    table = np.empty(tile_start[-1], dtype=np.int32)
    n_const, n_stored = np.empty(nx.size, np.int64), np.empty(nx.size, np.int64)
    number_tiles(mixed, value, tile_start, table, n_const, n_stored)
    nbytes = np.diff(tile_start) * table.itemsize + n_stored * (MAP_TILE * MAP_TILE * 8)
    args = (courses, x0, y0, nx, ny, ntx, cell, tile_start, kind, lo, hi, mu_in, mu_out)
    return FieldPlan(args, mixed, value, table, n_const, n_stored, nbytes)


def fill_fields(plan: FieldPlan) -> list[FrictionMap]:
    """Pass 2: allocate the planned maps' pools, fill them, and make the maps."""
    courses, x0, y0, nx, ny, ntx, cell, tile_start, *_ = plan.args
    pool_start = np.concatenate([[0], np.cumsum(plan.n_stored)]).astype(np.int64)
    pool = np.empty((pool_start[-1], MAP_TILE, MAP_TILE))
    fill_constant_tiles(
        plan.mixed, plan.value, plan.table, tile_start, plan.n_const, pool, pool_start
    )
    fill_field_tiles(*plan.args, plan.mixed, plan.table, pool, pool_start)
    maps = []
    for m in range(nx.size):
        a, b = tile_start[m], tile_start[m + 1]
        table = plan.table[a:b].reshape(-1, ntx[m])
        tiles = pool[pool_start[m] : pool_start[m + 1]]
        if nx.size > 1:  # each map its own arrays, freed with it
            table, tiles = table.copy(), tiles.copy()
        maps.append(
            FrictionMap.from_tiles(table, tiles, int(nx[m]), int(ny[m]), x0[m], y0[m], cell[m])
        )
    return maps
