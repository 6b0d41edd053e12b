"""Sampling a friction map under the track: the kernel's one view of the map.

A map is a tile ``table`` (nty * ntx,) int32, a tile ``pool`` (P, T, T) float64 and
``meta`` (NMETA,) (:mod:`.layout`'s ``MAP_*``, T = ``MAP_TILE``): cell (i, j) of the
map's ny x nx cells holds ``pool[table[(j // T) * ntx + i // T], j % T, i % T]``
(:class:`.friction.FrictionMap`). The rest of the kernel sees only
:func:`sample_point_friction`'s ``mu`` (2, n_links + 2), so the map's representation
can change here alone. [P] assumes one friction coefficient; a map per link is this
model's extension (docs/physics.md, "Friction maps").
"""

from __future__ import annotations

import math

from numba import njit

from .layout import MAP_CELL, MAP_NTX, MAP_NX, MAP_NY, MAP_TILE, MAP_X0, MAP_Y0, X, Y
from .rigid_body import rotation


@njit(cache=True)
def sample_friction(table, pool, meta, x, y):
    """Friction coefficient at world point (x, y) [m]: the map cell that holds the
    point, or off the map the nearest edge cell (clamped); then its tile, then the cell
    in the tile (one indirect load more than a dense grid, the same cell rule)."""
    cell = meta[MAP_CELL]
    fi = math.floor((x - meta[MAP_X0]) / cell)
    fj = math.floor((y - meta[MAP_Y0]) / cell)
    i = int(min(max(fi, 0.0), meta[MAP_NX] - 1.0))
    j = int(min(max(fj, 0.0), meta[MAP_NY] - 1.0))
    t = table[(j // MAP_TILE) * int(meta[MAP_NTX]) + i // MAP_TILE]
    return pool[t, j % MAP_TILE, i % MAP_TILE]


@njit(cache=True)
def sample_friction_many(table, pool, meta, xs, ys, out):
    """:func:`sample_friction` at many points (flat arrays ``xs``, ``ys`` -> ``out``)."""
    for k in range(xs.shape[0]):
        out[k] = sample_friction(table, pool, meta, xs[k], ys[k])


@njit(cache=True)
def sample_point_friction(y, table, pool, meta, susp, geo, mu):
    """Fill ``mu`` (2, n_links + 2) with the friction under every friction point of
    state ``y``: each track's links front first, then its front and rear run contact
    (at the ground below their hull-fixed points)."""
    if meta[MAP_NX] == 1.0 and meta[MAP_NY] == 1.0:  # uniform friction: no lookups
        mu[:, :] = pool[table[0], 0, 0]
        return
    r00, r01, r02, r10, r11, r12, _, _, _ = rotation(y)
    n_links = geo.xs_link.shape[0]
    for side in range(2):
        ys = 0.5 * susp.track_width if side == 0 else -0.5 * susp.track_width
        wx0 = y[X] + r01 * ys - r02 * geo.depth
        wy0 = y[Y] + r11 * ys - r12 * geo.depth
        for k in range(n_links):
            mu[side, k] = sample_friction(
                table, pool, meta, wx0 + r00 * geo.xs_link[k], wy0 + r10 * geo.xs_link[k]
            )
        for c in range(2):
            xr, dr = geo.xs_run[c], geo.depth_run[c]
            mu[side, n_links + c] = sample_friction(
                table,
                pool,
                meta,
                y[X] + r00 * xr + r01 * ys - r02 * dr,
                y[Y] + r10 * xr + r11 * ys - r12 * dr,
            )
