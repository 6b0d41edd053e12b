"""Friction maps: the track-ground friction coefficient over the ground plane.

A map is a grid of square cells in world coordinates. The kernel samples it at every
track link's ground position every substep (:func:`.friction_sampling.sample_friction`);
a point off the grid takes the value of the nearest edge cell, so a two-cell grid is an
exact split or step over the whole plane.

The grid is held in tiles (:mod:`.friction_tiles`): a tile table over the cells'
bounding box and a pool of T x T tiles where every tile of one value is a shared
constant tile, so a map's memory grows with the length of its boundaries, not its area
(:attr:`FrictionMap.nbytes`). Every value at every point is the dense grid's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from .friction_sampling import sample_friction_many
from .friction_tiles import densify, tile_counts, tiles_of_grid
from .layout import MAP_CELL, MAP_NTX, MAP_NX, MAP_NY, MAP_TILE, MAP_X0, MAP_Y0, NMETA

#: [-] the largest friction coefficient a map accepts; dry rubber-pad tracks on
#: concrete are about 1, so 2 catches unit errors without limiting studies.
MU_MAX = 2.0


def _check_mu(name: str, mu: float) -> float:
    mu = float(mu)
    if not (math.isfinite(mu) and 0.0 <= mu <= MU_MAX):
        raise ValueError(f"{name} must be a friction coefficient in [0, {MU_MAX}], got {mu!r}")
    return mu


def _check_values(what: str, values: np.ndarray, where: Callable[[tuple], str]) -> None:
    bad = ~np.isfinite(values) | (values < 0.0) | (values > MU_MAX)
    if bad.any():
        at = tuple(int(k) for k in np.argwhere(bad)[0])
        raise ValueError(
            f"friction {what} values must be in [0, {MU_MAX}]; {where(at)} is {float(values[at])!r}"
        )


class FrictionMap:
    """Friction coefficients ``mu[j, i]`` on a grid of ny x nx cells; cell (i, j) covers
    ``[x0 + i*cell, x0 + (i+1)*cell) x [y0 + j*cell, y0 + (j+1)*cell)`` [m].

    ``FrictionMap(grid, x0, y0, cell)`` takes the dense grid (ny, nx) and tiles it;
    :meth:`from_tiles` takes the tiles themselves (the course scenarios' builder,
    ``tracked_env.ground.friction_fields``, makes them without a dense grid). Immutable: the
    arrays are read-only. :attr:`grid` rebuilds the dense grid on demand (ny x nx x 8
    bytes: costly for fine maps); :meth:`mu_at` samples without it.
    """

    __slots__ = ("_table", "_pool", "_nx", "_ny", "_x0", "_y0", "_cell")

    def __init__(self, grid: np.ndarray, x0: float = 0.0, y0: float = 0.0, cell: float = 1.0):
        grid = np.ascontiguousarray(grid, dtype=np.float64)
        if grid.ndim != 2 or grid.size == 0:
            raise ValueError(f"friction grid must be a non-empty 2-D array, got shape {grid.shape}")
        _check_values("grid", grid, lambda at: f"cell ({at[1]}, {at[0]})")
        _check_place(x0, y0, cell)
        table, pool = tiles_of_grid(grid)
        self._assign(table, pool, grid.shape[1], grid.shape[0], x0, y0, cell)

    @classmethod
    def from_tiles(
        cls,
        table: np.ndarray,
        pool: np.ndarray,
        nx: int,
        ny: int,
        x0: float = 0.0,
        y0: float = 0.0,
        cell: float = 1.0,
    ) -> FrictionMap:
        """A map of ``ny`` x ``nx`` cells from its tiles: ``table`` (nty, ntx) int32 tile
        numbers (nty, ntx = ceil(ny / T), ceil(nx / T), T = ``layout.MAP_TILE``) into
        ``pool`` (P, T, T); cell (i, j) is ``pool[table[j // T, i // T], j % T, i % T]``.
        Both are copied."""
        if not all(isinstance(n, (int, np.integer)) and n >= 1 for n in (nx, ny)):
            raise ValueError(f"friction map nx and ny must be ints >= 1, got {nx!r}, {ny!r}")
        ntx, nty = tile_counts(int(nx), int(ny))
        table = np.ascontiguousarray(table)
        pool = np.ascontiguousarray(pool, dtype=np.float64)
        if table.dtype != np.int32 or table.shape != (nty, ntx):
            raise ValueError(
                f"friction tile table must be int32 of shape ({nty}, {ntx}) for {ny} x {nx} "
                f"cells, got {table.dtype} {table.shape}"
            )
        if pool.ndim != 3 or pool.shape[1:] != (MAP_TILE, MAP_TILE) or pool.shape[0] < 1:
            raise ValueError(
                f"friction tile pool must have shape (P >= 1, {MAP_TILE}, {MAP_TILE}), "
                f"got {pool.shape}"
            )
        if table.min() < 0 or table.max() >= pool.shape[0]:
            raise ValueError(
                f"friction tile table entries must be in [0, {pool.shape[0]}) (the pool's "
                f"tiles), got {table.min()}..{table.max()}"
            )
        _check_values("tile", pool, lambda at: f"tile {at[0]} cell ({at[2]}, {at[1]})")
        _check_place(x0, y0, cell)
        # copies: the map's arrays are made read-only, the caller's stay as they were
        return cls._of_tiles(table.copy(), pool.copy(), int(nx), int(ny), x0, y0, cell)

    @classmethod
    def _of_tiles(cls, table, pool, nx, ny, x0, y0, cell) -> FrictionMap:
        """:meth:`from_tiles` without its checks, for builders whose parts are right by
        construction (checked values, laid out by :mod:`.friction_tiles`)."""
        out = cls.__new__(cls)
        out._assign(table, pool, nx, ny, x0, y0, cell)
        return out

    def _assign(self, table, pool, nx, ny, x0, y0, cell) -> None:
        table.setflags(write=False)
        pool.setflags(write=False)
        for name, value in (
            ("_table", table), ("_pool", pool), ("_nx", nx), ("_ny", ny),
            ("_x0", float(x0)), ("_y0", float(y0)), ("_cell", float(cell)),
        ):  # fmt: skip
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"FrictionMap is immutable (cannot set {name!r})")

    def __reduce__(self):
        return _from_parts, (self._table, self._pool, self._nx, self._ny, self._x0, self._y0,
                             self._cell)  # fmt: skip

    def __repr__(self) -> str:
        return (
            f"FrictionMap({self._ny} x {self._nx} cells of {self._cell:g} m from "
            f"({self._x0:g}, {self._y0:g}), {self._pool.shape[0]} tiles, "
            f"{self.nbytes / 1e6:.3g} MB)"
        )

    x0 = property(lambda self: self._x0, doc="[m] world x of the grid's first cell edge")
    y0 = property(lambda self: self._y0, doc="[m] world y of the grid's first cell edge")
    cell = property(lambda self: self._cell, doc="[m] cell size")
    table = property(lambda self: self._table, doc="(nty, ntx) int32 tile numbers")
    pool = property(lambda self: self._pool, doc="(P, T, T) the tiles' cells")

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx): the dense grid's shape."""
        return self._ny, self._nx

    @property
    def nbytes(self) -> int:
        """Bytes held: the tile table and the pool."""
        return self._table.nbytes + self._pool.nbytes

    @property
    def grid(self) -> np.ndarray:
        """The dense grid (ny, nx), rebuilt from the tiles on every access: ny x nx x 8
        bytes (26.6 MB for the widest default corner at 0.05 m): for inspection, not
        for sampling."""
        out = np.empty((self._ny, self._nx))
        densify(self._table.ravel(), self._pool, self._table.shape[1], self._ny, self._nx, out)
        out.setflags(write=False)
        return out

    @property
    def meta(self) -> np.ndarray:
        """The (NMETA,) metadata row the kernel takes."""
        meta = np.empty(NMETA)
        meta[MAP_X0], meta[MAP_Y0], meta[MAP_CELL] = self._x0, self._y0, self._cell
        meta[MAP_NX], meta[MAP_NY], meta[MAP_NTX] = self._nx, self._ny, self._table.shape[1]
        return meta

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the grid [m]."""
        return (
            self._x0,
            self._x0 + self._nx * self._cell,
            self._y0,
            self._y0 + self._ny * self._cell,
        )

    def mu_at(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Friction at world points, by the kernel's own sampling rule."""
        xs, ys = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        out = np.empty(xs.size)
        sample_friction_many(
            self._table.ravel(), self._pool, self.meta, xs.ravel().copy(), ys.ravel().copy(), out
        )
        return out.reshape(xs.shape)

    # ---------------------------------------------------------------- constructors
    @classmethod
    def uniform(cls, mu: float) -> FrictionMap:
        """The same friction everywhere."""
        pool = np.full((1, MAP_TILE, MAP_TILE), _check_mu("mu", mu))
        return cls._of_tiles(np.zeros((1, 1), dtype=np.int32), pool, 1, 1, 0.0, 0.0, 1.0)

    @classmethod
    def split(cls, mu_left: float, mu_right: float, y_split: float = 0.0) -> FrictionMap:
        """``mu_left`` where world y >= ``y_split``, ``mu_right`` below: driving along +x,
        the left track is on ``mu_left`` and the right on ``mu_right``."""
        grid = np.array([[_check_mu("mu_right", mu_right)], [_check_mu("mu_left", mu_left)]])
        return cls(grid, x0=0.0, y0=float(y_split) - 1.0, cell=1.0)

    @classmethod
    def step(cls, mu_before: float, mu_after: float, x_step: float) -> FrictionMap:
        """``mu_before`` where world x < ``x_step``, ``mu_after`` from there on."""
        grid = np.array([[_check_mu("mu_before", mu_before), _check_mu("mu_after", mu_after)]])
        return cls(grid, x0=float(x_step) - 1.0, y0=0.0, cell=1.0)

    @classmethod
    def patch(
        cls,
        mu_base: float,
        mu_patch: float,
        x_range: tuple[float, float],
        y_range: tuple[float, float],
        cell: float = 0.25,
    ) -> FrictionMap:
        """``mu_patch`` on the rectangle ``x_range x y_range`` [m] (edges rounded out to
        ``cell``), ``mu_base`` elsewhere."""
        (xa, xb), (ya, yb) = x_range, y_range
        if not (xb > xa and yb > ya):
            raise ValueError(f"patch ranges must be increasing, got x {x_range}, y {y_range}")
        x0 = math.floor(xa / cell) * cell - cell
        y0 = math.floor(ya / cell) * cell - cell
        nx = int(math.ceil((xb - x0) / cell)) + 1
        ny = int(math.ceil((yb - y0) / cell)) + 1
        xc = x0 + (np.arange(nx) + 0.5) * cell
        yc = y0 + (np.arange(ny) + 0.5) * cell
        inside = ((yc >= ya) & (yc < yb))[:, None] & ((xc >= xa) & (xc < xb))[None, :]
        grid = np.where(inside, _check_mu("mu_patch", mu_patch), _check_mu("mu_base", mu_base))
        return cls(grid, x0=x0, y0=y0, cell=cell)

    @classmethod
    def from_function(
        cls,
        mu: Callable[[np.ndarray, np.ndarray], np.ndarray],
        x_range: tuple[float, float],
        y_range: tuple[float, float],
        cell: float,
    ) -> FrictionMap:
        """Sample ``mu(x, y)`` (vectorised, [m] -> [-]) at the cell centres of a grid
        covering ``x_range x y_range``; off it, the nearest edge cell applies."""
        (xa, xb), (ya, yb) = x_range, y_range
        nx = max(1, int(math.ceil((xb - xa) / cell)))
        ny = max(1, int(math.ceil((yb - ya) / cell)))
        xc = xa + (np.arange(nx) + 0.5) * cell
        yc = ya + (np.arange(ny) + 0.5) * cell
        grid = np.asarray(mu(xc[None, :], yc[:, None]), dtype=np.float64)
        grid = np.broadcast_to(grid, (ny, nx))
        return cls(grid, x0=xa, y0=ya, cell=cell)


def _check_place(x0: float, y0: float, cell: float) -> None:
    for name, v in (("x0", x0), ("y0", y0)):
        if not math.isfinite(v):
            raise ValueError(f"friction map {name} must be finite, got {v!r}")
    if not (math.isfinite(cell) and cell > 0):
        raise ValueError(f"friction map cell must be > 0 m, got {cell!r}")


def _from_parts(table, pool, nx, ny, x0, y0, cell) -> FrictionMap:
    """Unpickling: the parts were checked when the map was made."""
    return FrictionMap._of_tiles(np.array(table), np.array(pool), nx, ny, x0, y0, cell)


def stack_maps(
    maps: Sequence[FrictionMap], tables: int = 0, tiles: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stack maps for the batch kernel: ``tables`` (G, Ct) int32, ``pools`` (G, Cp, T,
    T) and ``metas`` (G, NMETA), each map's table and pool at the start of its slot.
    Slots hold at least ``tables`` table entries and ``tiles`` tiles (room to grow);
    the entries past a map's own are never read (the sampling clamps to its cells)."""
    ct = max(tables, max(m.table.size for m in maps))
    cp = max(tiles, max(m.pool.shape[0] for m in maps))
    out_tables = np.zeros((len(maps), ct), dtype=np.int32)
    out_pools = np.empty((len(maps), cp, MAP_TILE, MAP_TILE))
    metas = np.empty((len(maps), NMETA))
    for g, m in enumerate(maps):
        put_map(out_tables, out_pools, metas, g, m)
    return out_tables, out_pools, metas


def put_map(tables: np.ndarray, pools: np.ndarray, metas: np.ndarray, g: int, m: FrictionMap):
    """Copy map ``m`` into slot ``g`` of stacked arrays (:func:`stack_maps`)."""
    tables[g, : m.table.size] = m.table.ravel()
    pools[g, : m.pool.shape[0]] = m.pool
    metas[g] = m.meta
